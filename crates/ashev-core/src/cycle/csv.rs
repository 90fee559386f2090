//! Drive cycles as CSV samples, read by the one CSV reader of the crate ([`CsvTable`]).
//!
//! Required: `time_s` (s, starting at 0, strictly increasing) and exactly one speed column of
//! [`SPEED_COLUMNS`] (finite, ≥ 0). Other columns are ignored.

use super::spec::MAX_CONSTANT_SPEED_KMH;
use crate::csv_table::CsvTable;
use crate::error::Result;
use crate::units::{KMH_PER_MPH, KMH_PER_M_PER_S};

/// Latest sample time of a cycle CSV, s: the bound of `simulation.duration_s`.
const MAX_TIME_S: f64 = 1e7;

/// A speed column's name and its value in m/s.
type SpeedColumn = (&'static str, fn(f64) -> f64);

/// The allowed speed columns, each with its conversion to m/s.
const SPEED_COLUMNS: [SpeedColumn; 3] = [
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
        match t_s.last() {
            None if t != 0.0 => {
                return Err(csv.cell_error(
                    row,
                    "time_s",
                    format!("the first sample must be at 0 s, got {t}"),
                ))
            }
            Some(&prev) if t <= prev => {
                return Err(csv.cell_error(
                    row,
                    "time_s",
                    format!("time must be strictly increasing, but {t} s follows {prev} s"),
                ))
            }
            _ => {}
        }
        if v < 0.0 {
            return Err(csv.cell_error(row, speed_name, format!("speed must be >= 0, got {v}")));
        }
        let kmh = to_m_per_s(v) * KMH_PER_M_PER_S;
        if kmh > MAX_CONSTANT_SPEED_KMH * (1.0 + 1e-12) {
            return Err(csv.cell_error(
                row,
                speed_name,
                format!("must be at most {MAX_CONSTANT_SPEED_KMH} km/h (as a constant cycle), got {v} ({kmh:.1} km/h)"),
            ));
        }
        if t > MAX_TIME_S {
            return Err(csv.cell_error(
                row,
                "time_s",
                format!("must be in [0, {MAX_TIME_S:e}] s (as simulation.duration_s), got {t}"),
            ));
        }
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
