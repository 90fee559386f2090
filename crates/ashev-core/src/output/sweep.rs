//! `sweep.csv`: one row per run of a sweep (every declared variant at every point): the variant, the
//! point, the swept values and the metrics (summary values named by dotted paths, [`metric_values`]).
//! Written to a hidden file beside the target and renamed into place, so it appears only complete.

use crate::error::{Error, Result};
use crate::record::Summary;
use crate::scenario::path::FieldPath;
use crate::scenario::sweep::Sweep;
use serde_yaml::Value;
use std::path::{Path, PathBuf};

/// The number at each of `metrics` (dotted paths into the summary, as in `summary.json`); None where
/// the summary has no such number (a ride metric of a powertrain-only run, an HEV value of the
/// conventional car).
pub fn metric_values(summary: &Summary, metrics: &[String]) -> Vec<Option<f64>> {
    let doc = serde_yaml::to_value(summary).unwrap_or(Value::Null);
    metrics
        .iter()
        .map(|m| {
            FieldPath::parse(m)
                .ok()
                .and_then(|p| p.get(&doc).and_then(Value::as_f64))
        })
        .collect()
}

/// The header of `sweep.csv`: `variant`, `point`, the swept keys, the metrics, `error`.
pub fn sweep_header(sweep: &Sweep) -> Vec<String> {
    let mut h = vec!["variant".to_string(), "point".to_string()];
    h.extend(sweep.keys.iter().cloned());
    h.extend(sweep.metrics.iter().cloned());
    h.push("error".to_string());
    h
}

/// A swept value as a CSV cell (numbers in their shortest round-trip form).
fn cell(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) if !n.is_f64() => i.to_string(),
            (_, Some(x)) => ryu::Buffer::new().format(x).to_string(),
            _ => n.to_string(),
        },
        Value::Bool(b) => b.to_string(),
        _ => serde_yaml::to_string(v)
            .map(|s| s.trim().to_string())
            .unwrap_or_default(),
    }
}

/// Write `dir/sweep.csv` for `sweep` with one result per run (a summary, or the run's error message),
/// in [`Sweep::runs`] order. Returns the file's path.
pub fn write_sweep_csv(
    dir: &Path,
    sweep: &Sweep,
    results: &[std::result::Result<&Summary, String>],
) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(Error::io(dir))?;
    let path = dir.join("sweep.csv");
    let tmp = dir.join(format!(".sweep.csv.partial-{}", super::process_tag()));
    let write = || -> Result<()> {
        let mut w = csv::Writer::from_path(&tmp).map_err(|e| csv_error(&tmp, e))?;
        w.write_record(sweep_header(sweep))
            .map_err(|e| csv_error(&tmp, e))?;
        for (run, result) in sweep.runs.iter().zip(results) {
            let point = &sweep.points[run.point];
            let mut row = vec![run.variant.clone(), point.name.clone()];
            row.extend(point.values.iter().map(cell));
            match result {
                Ok(s) => {
                    row.extend(metric_values(s, &sweep.metrics).into_iter().map(|v| {
                        v.map(|x| ryu::Buffer::new().format(x).to_string())
                            .unwrap_or_default()
                    }));
                    row.push(String::new());
                }
                Err(e) => {
                    row.extend(sweep.metrics.iter().map(|_| String::new()));
                    row.push(e.clone());
                }
            }
            w.write_record(&row).map_err(|e| csv_error(&tmp, e))?;
        }
        w.flush().map_err(Error::io(&tmp))
    };
    if let Err(e) = write() {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, &path).map_err(Error::io(&path))?;
    Ok(path)
}

fn csv_error(path: &Path, e: csv::Error) -> Error {
    let source = match e.into_kind() {
        csv::ErrorKind::Io(io) => io,
        other => std::io::Error::other(format!("{other:?}")),
    };
    Error::Io {
        path: path.to_path_buf(),
        source,
    }
}
