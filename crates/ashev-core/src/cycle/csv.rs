//! Drive cycles as samples: from a CSV file, read by the one CSV reader of the crate ([`CsvTable`]),
//! or written in the scenario (`cycle: {samples: {...}}`); both are checked sample by sample by
//! [`check_sample`].
//!
//! Required: `time_s` (s, starting at 0, strictly increasing) and exactly one speed column of
//! [`SPEED_COLUMNS`] (finite, ≥ 0). Other CSV columns are ignored.

use super::spec::MAX_CONSTANT_SPEED_KMH;
use crate::csv_table::CsvTable;
use crate::error::Result;
use crate::units::{KMH_PER_MPH, KMH_PER_M_PER_S};

/// Latest sample time of a cycle, s: the bound of `simulation.duration_s`.
const MAX_TIME_S: f64 = 1e7;

/// A speed column's name and its value in m/s.
pub(super) type SpeedColumn = (&'static str, fn(f64) -> f64);

/// The allowed speed columns, each with its conversion to m/s.
pub(super) const SPEED_COLUMNS: [SpeedColumn; 3] = [
    ("speed_kmh", |v| v / KMH_PER_M_PER_S),
    ("speed_m_per_s", |v| v),
    // via km/h so that the km/h value is exactly mph × 1.609344
    ("speed_mph", |v| v * KMH_PER_MPH / KMH_PER_M_PER_S),
];

/// Parse a cycle CSV into (time s, speed m/s), checking every row. `file` names the source in errors.
pub(super) fn parse_csv(text: &str, file: &str) -> Result<(Vec<f64>, Vec<f64>)> {
    let csv = CsvTable::parse(text, file)?;
    let time_col = csv.column("time_s").ok_or_else(|| {
        csv.error(
            "header",
            format!(
                "needs a `time_s` column; found columns: {}",
                csv.columns_listed()
            ),
        )
    })?;
    let allowed = SPEED_COLUMNS.map(|(name, _)| name).join(", ");
    let speed_cols: Vec<(usize, SpeedColumn)> = SPEED_COLUMNS
        .iter()
        .filter_map(|c| csv.column(c.0).map(|i| (i, *c)))
        .collect();
    let (speed_col, (speed_name, to_m_per_s)) = match speed_cols.as_slice() {
        [one] => *one,
        [] => {
            return Err(csv.error(
                "header",
                format!(
                    "needs one speed column ({allowed}); found columns: {}",
                    csv.columns_listed()
                ),
            ))
        }
        _ => {
            return Err(csv.error(
                "header",
                format!("needs exactly one speed column ({allowed}), found several"),
            ))
        }
    };
    let mut t_s: Vec<f64> = Vec::with_capacity(csv.len());
    let mut v_m_per_s: Vec<f64> = Vec::with_capacity(csv.len());
    for row in 0..csv.len() {
        let t = csv.number(row, time_col, "time_s")?;
        let v = csv.number(row, speed_col, speed_name)?;
        check_sample(t_s.last().copied(), t, v, (speed_name, to_m_per_s))
            .map_err(|(column, message)| csv.cell_error(row, column, message))?;
        t_s.push(t);
        v_m_per_s.push(to_m_per_s(v));
    }
    if t_s.len() < 2 {
        return Err(csv.error(
            "rows",
            format!("needs at least 2 samples, got {}", t_s.len()),
        ));
    }
    Ok((t_s, v_m_per_s))
}

/// One sample of a cycle, `t` s after the sample at `prev` s (None for the first), at speed `v` in the
/// units of `speed`: the first at 0 s, times strictly increasing and at most [`MAX_TIME_S`], speed ≥ 0
/// and at most the constant cycle's bound. Else the column to blame (`time_s` or the speed's) and why.
pub(super) fn check_sample(
    prev: Option<f64>,
    t: f64,
    v: f64,
    (speed_name, to_m_per_s): SpeedColumn,
) -> std::result::Result<(), (&'static str, String)> {
    match prev {
        None if t != 0.0 => {
            return Err((
                "time_s",
                format!("the first sample must be at 0 s, got {t}"),
            ))
        }
        Some(prev) if t.is_nan() || t <= prev => {
            return Err((
                "time_s",
                format!("time must be strictly increasing, but {t} s follows {prev} s"),
            ))
        }
        _ => {}
    }
    if t > MAX_TIME_S {
        return Err((
            "time_s",
            format!("must be in [0, {MAX_TIME_S:e}] s (as simulation.duration_s), got {t}"),
        ));
    }
    if v.is_nan() || v < 0.0 {
        return Err((speed_name, format!("speed must be >= 0, got {v}")));
    }
    let kmh = to_m_per_s(v) * KMH_PER_M_PER_S;
    if kmh > MAX_CONSTANT_SPEED_KMH * (1.0 + 1e-12) {
        return Err((
            speed_name,
            format!("must be at most {MAX_CONSTANT_SPEED_KMH} km/h (as a constant cycle), got {v} ({kmh:.1} km/h)"),
        ));
    }
    Ok(())
}
