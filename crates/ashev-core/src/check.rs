//! Small range checks that produce an [`Invalid`] naming the field, the allowed range and the value.

use crate::error::Invalid;

/// Result of a check.
pub type Check = Result<(), Invalid>;

/// `value` must be finite.
pub fn finite(field: &str, value: f64, unit: &str) -> Check {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Invalid::new(
            field,
            format!(
                "must be a finite number{}, got {}",
                unit_suffix(unit),
                num(value)
            ),
        ))
    }
}

/// `value` must be finite and > 0.
pub fn positive(field: &str, value: f64, unit: &str) -> Check {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(Invalid::new(
            field,
            format!(
                "must be in (0, inf){}, got {}",
                unit_suffix(unit),
                num(value)
            ),
        ))
    }
}

/// `value` must be finite and >= 0.
pub fn non_negative(field: &str, value: f64, unit: &str) -> Check {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(Invalid::new(
            field,
            format!(
                "must be in [0, inf){}, got {}",
                unit_suffix(unit),
                num(value)
            ),
        ))
    }
}

/// `value` must lie in the closed interval `[lo, hi]`.
pub fn in_range(field: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Check {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(Invalid::new(
            field,
            format!(
                "must be in [{lo}, {hi}]{}, got {}",
                unit_suffix(unit),
                num(value)
            ),
        ))
    }
}

/// `value` must lie in the half-open interval `(lo, hi]`.
pub fn in_range_open_low(field: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Check {
    if value.is_finite() && value > lo && value <= hi {
        Ok(())
    } else {
        Err(Invalid::new(
            field,
            format!(
                "must be in ({lo}, {hi}]{}, got {}",
                unit_suffix(unit),
                num(value)
            ),
        ))
    }
}

/// A value as a person reads it: plain digits for ordinary magnitudes, exponent form for huge or tiny ones.
pub fn num(v: f64) -> String {
    if v != 0.0 && v.is_finite() && (v.abs() >= 1e9 || v.abs() < 1e-6) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A computed value (a bound derived from others) to four significant digits, as a person reads it:
/// `0.1111`, `2500`, `1.235e-7`.
pub fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    if (-4..4).contains(&mag) {
        let decimals = (3 - mag).max(0) as usize;
        let s = format!("{v:.decimals$}");
        match s.contains('.') {
            true => s.trim_end_matches('0').trim_end_matches('.').to_string(),
            false => s,
        }
    } else {
        format!("{v:.3e}")
    }
}

fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// The one kind of a one-key mapping (`road: {bumps: ..}`, `control: {skyhook: ..}`): `kinds` are the
/// kinds present, `section` names the mapping and `what` its kinds in the message, `allowed` lists them.
/// Refused with that list when none or several are given.
pub fn exactly_one<T>(
    section: &str,
    what: &str,
    allowed: &[&str],
    kinds: Vec<(&str, T)>,
) -> Result<T, String> {
    let given: Vec<&str> = kinds.iter().map(|(name, _)| *name).collect();
    match <[_; 1]>::try_from(kinds) {
        Ok([(_, spec)]) => Ok(spec),
        Err(_) => Err(format!(
            "{section} needs exactly one {what}, one of: {}; got {}",
            allowed.join(", "),
            if given.is_empty() {
                "none".to_string()
            } else {
                given.join(", ")
            }
        )),
    }
}

/// `names` for a message: all of them up to 12, else the first 12 and how many more.
pub fn listed(names: &[&str]) -> String {
    const SHOWN: usize = 12;
    if names.len() <= SHOWN {
        return names.join(", ");
    }
    format!(
        "{}, ... and {} more",
        names[..SHOWN].join(", "),
        names.len() - SHOWN
    )
}

#[cfg(test)]
mod tests {
    use super::sig;

    #[test]
    fn sig_keeps_four_significant_digits() {
        assert_eq!(sig(0.11111111111111112), "0.1111");
        assert_eq!(sig(2500.0), "2500");
        assert_eq!(sig(123456.0), "1.235e5");
        assert_eq!(sig(1.23456e-7), "1.235e-7");
        assert_eq!(sig(-0.05), "-0.05");
        assert_eq!(sig(0.0), "0");
    }
}
