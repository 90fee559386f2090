//! The divergence check of a run: every value the run hands on (the AS energies to the powertrain,
//! each channel row to the sink, each ride metric in the summary) is finite, else the run stops as
//! [`Error::Diverged`] naming the simulated time and the channel. A ride-only run is checked as a
//! coupled one is.

use crate::error::{Error, Result};
use crate::powertrain::AsLoad;

/// The first non-finite value of `row` (channel `names[i]`) at time `t_s`, as [`Error::Diverged`].
#[inline]
pub(super) fn check_row(names: &[&str], row: &[f64], t_s: f64) -> Result<()> {
    if sum_is_finite(row) {
        return Ok(());
    }
    match row.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(Error::Diverged {
            t_s,
            channel: names.get(i).copied().unwrap_or("channel").to_string(),
        }),
        // Finite values whose sum overflows: nothing diverged.
        None => Ok(()),
    }
}

/// Whether the sum of `values` is finite: one test for all of them, since a non-finite entry makes the
/// sum non-finite (inf − inf is NaN); false also for finite values whose sum overflows, which the caller
/// tells apart by looking for the entry. Summed in four lanes, so that the test is not one long chain of
/// dependent additions (it runs on every ride step).
#[inline]
pub(super) fn sum_is_finite(values: &[f64]) -> bool {
    let mut lanes = [0.0f64; 4];
    let chunks = values.chunks_exact(4);
    let rest: f64 = chunks.remainder().iter().sum();
    for c in chunks {
        for (lane, v) in lanes.iter_mut().zip(c) {
            *lane += v;
        }
    }
    ((lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + rest).is_finite()
}

/// The active suspension's energies handed to the powertrain at `t_s`, finite.
#[inline]
pub(super) fn check_as_load(load: &AsLoad, t_s: f64) -> Result<()> {
    let named = [
        ("as_supply_energy_j", load.supply_energy_j),
        ("as_regenerated_energy_j", load.regenerated_energy_j),
        ("as_copper_loss_j", load.copper_loss_j),
    ];
    match named.iter().find(|(_, v)| !v.is_finite()) {
        Some((name, _)) => Err(Error::Diverged {
            t_s,
            channel: (*name).to_string(),
        }),
        None => Ok(()),
    }
}

/// Every number of a summary section whose fields are all plain `f64` (the ride and AS metrics)
/// finite at the end of the run (`t_s`); the channel is named `section.field`. JSON holds no
/// non-finite number (serde_json writes it as `null`), so a `null` is one.
pub(super) fn check_section(section: &str, value: &impl serde::Serialize, t_s: f64) -> Result<()> {
    let Ok(serde_json::Value::Object(map)) = serde_json::to_value(value) else {
        return Ok(());
    };
    let named: Vec<(String, f64)> = map
        .iter()
        .map(|(k, v)| (format!("{section}.{k}"), v.as_f64().unwrap_or(f64::NAN)))
        .collect();
    check_values(named.iter().map(|(k, v)| (k.as_str(), *v)), t_s)
}

/// Each `(name, value)` of a summary section finite, at the end of the run (`t_s`).
pub(super) fn check_values<'a>(
    values: impl IntoIterator<Item = (&'a str, f64)>,
    t_s: f64,
) -> Result<()> {
    match values.into_iter().find(|(_, v)| !v.is_finite()) {
        Some((name, _)) => Err(Error::Diverged {
            t_s,
            channel: name.to_string(),
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_non_finite_channel_is_named_with_its_time() {
        let names = ["time_s", "bounce_m", "pitch_rad"];
        assert!(check_row(&names, &[0.5, 1.0, 2.0], 0.5).is_ok());
        // Large finite values whose sum overflows are not a divergence.
        assert!(check_row(&names, &[0.5, f64::MAX, f64::MAX], 0.5).is_ok());
        let e = check_row(&names, &[0.5, f64::INFINITY, f64::NAN], 0.5).unwrap_err();
        assert_eq!(
            e.to_string(),
            "simulation diverged at t = 0.5 s: bounce_m is not finite"
        );
        let load = AsLoad {
            supply_energy_j: 1.0,
            regenerated_energy_j: f64::NAN,
            copper_loss_j: 0.0,
        };
        let e = check_as_load(&load, 2.0).unwrap_err().to_string();
        assert!(e.contains("t = 2 s: as_regenerated_energy_j"), "{e}");
        let e = check_values([("a_j", 1.0), ("b_w", f64::NEG_INFINITY)], 3.0).unwrap_err();
        assert!(e.to_string().contains("b_w is not finite"), "{e}");
        #[derive(serde::Serialize)]
        struct M {
            rms_m: f64,
            peak_m: f64,
        }
        let ok = M {
            rms_m: 1.0,
            peak_m: 2.0,
        };
        assert!(check_section("ride", &ok, 1.0).is_ok());
        let bad = M {
            rms_m: 1.0,
            peak_m: f64::INFINITY,
        };
        let e = check_section("ride", &bad, 1.0).unwrap_err().to_string();
        assert!(e.contains("ride.peak_m is not finite"), "{e}");
    }
}
