//! Drive cycles from a CSV file, read by the one CSV reader of the crate ([`CsvTable`]): `time_s` and
//! exactly one speed column of [`SPEED_COLUMNS`], each row checked by [`check_sample`]. Other
//! columns are ignored.

use super::sample::{check_sample, SpeedColumn, SPEED_COLUMNS};
use crate::csv_table::CsvTable;
use crate::error::Result;

/// Parse a cycle CSV into (time s, speed m/s), checking every row. `file` names the source in errors.
pub(super) fn parse_csv(text: &str, file: &str) -> Result<(Vec<f64>, Vec<f64>)> {
    let csv = CsvTable::parse(text, file)?;
    let time_col = csv.column("time_s").ok_or_else(|| {
        let hint = csv
            .separator_hint()
            .map(|(hint, _)| format!("{hint}; a cycle CSV is separated by ',' (write it so)"));
        csv.error(
            "header",
            hint.unwrap_or_else(|| {
                format!(
                    "needs a `time_s` column; found columns: {}",
                    csv.columns_listed()
                )
            }),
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
