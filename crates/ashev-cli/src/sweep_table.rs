//! A sweep's block of the comparison table: one row per metric of its `sweep.csv` (the headline metrics
//! unless the sweep names its `metrics:`) with the smallest and largest value over the runs, the
//! baseline's value (the first run, sweep.csv's row 1, the reference of a sweep's Δ %) and the best
//! value and the row it is on (for a metric where less is better, the smallest; none for a state such as
//! the SOC, or for a metric the headline table does not rank). The rows named are listed under the block
//! with their variant and point, every line at most [`WIDTH`] characters, so a sweep of any size reads
//! in a terminal; every run's values are in `sweep.csv`.
use crate::table::{significant, TableForm, SIGNIFICANT};
use ashev_core::output::metric_values;
use ashev_core::record::headline::HEADLINE_METRICS;
use ashev_core::record::Summary;
use ashev_core::report::labels::label;
use ashev_core::scenario::sweep::Sweep;

/// The widest line the block prints, characters.
pub const WIDTH: usize = 100;

/// One metric's row: label, and over the runs the min, max, baseline and best (value, 0-based run).
struct Row {
    label: String,
    min: Option<f64>,
    max: Option<f64>,
    baseline: Option<f64>,
    best: Option<(f64, usize)>,
}

fn rows(sweep: &Sweep, results: &[Result<&Summary, String>]) -> Vec<Row> {
    let values: Vec<Vec<Option<f64>>> = results
        .iter()
        .map(|r| match r {
            Ok(s) => metric_values(s, &sweep.metrics),
            Err(_) => vec![None; sweep.metrics.len()],
        })
        .collect();
    sweep
        .metrics
        .iter()
        .enumerate()
        .filter_map(|(k, path)| {
            let headline = HEADLINE_METRICS.iter().find(|m| m.path == path);
            let (text, scale) = match headline {
                Some(m) => (format!("{} [{}]", m.label, m.unit), m.scale),
                None => {
                    let l = label(path);
                    (l.text, l.scale)
                }
            };
            let column: Vec<(usize, f64)> = values
                .iter()
                .enumerate()
                .filter_map(|(run, v)| Some((run, v[k]? * scale)))
                .collect();
            if column.is_empty() {
                return None;
            }
            let min = column.iter().map(|c| c.1).fold(f64::INFINITY, f64::min);
            let max = column.iter().map(|c| c.1).fold(f64::NEG_INFINITY, f64::max);
            let best = headline
                .filter(|m| m.lower_is_better)
                .and_then(|_| column.iter().find(|c| c.1 == min))
                .map(|&(run, v)| (v, run));
            Some(Row {
                label: text,
                min: Some(min),
                max: Some(max),
                baseline: values.first().and_then(|v| v[k]).map(|x| x * scale),
                best,
            })
        })
        .collect()
}

fn cell(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |v| significant(v, SIGNIFICANT))
}

/// The row of `sweep.csv` (1-based, after its header) of run `run`.
fn csv_row(run: usize) -> String {
    format!("row {}", run + 1)
}

/// `text` filled into lines of at most [`WIDTH`] characters, broken after a space or a `--` where it
/// can (and anywhere in a word longer than a line); lines after the first start with `indent` spaces.
pub fn wrap(text: &str, indent: usize) -> String {
    let pieces = text
        .split_inclusive(' ')
        .flat_map(|word| word.split_inclusive("--"));
    let mut lines: Vec<String> = vec![String::new()];
    for piece in pieces {
        let chars: Vec<char> = piece.chars().collect();
        for chunk in chars.chunks(WIDTH - indent) {
            let chunk: String = chunk.iter().collect();
            let last = lines.last_mut().expect("one line at least");
            if last.chars().count() + chunk.trim_end().chars().count() <= WIDTH {
                last.push_str(&chunk);
            } else {
                let line = format!("{}{chunk}", " ".repeat(indent));
                lines.push(line);
            }
        }
    }
    let mut out: Vec<&str> = lines.iter().map(|l| l.trim_end()).collect();
    out.retain(|l| !l.is_empty());
    let mut out = out.join("\n");
    out.push('\n');
    out
}

/// The block of the sweep of scenario `name`, with one result per run in [`Sweep::runs`] order (as
/// `sweep.csv`'s rows), in the text or Markdown form.
pub fn render(
    name: &str,
    sweep: &Sweep,
    results: &[Result<&Summary, String>],
    csv_path: &std::path::Path,
    form: TableForm,
) -> String {
    let rows = rows(sweep, results);
    let variants = sweep.runs.len() / sweep.points.len().max(1);
    let failed = results.iter().filter(|r| r.is_err()).count();
    let mut out = wrap(
        &format!(
            "{name}: a sweep of {} runs ({} points x {variants} variant(s)), each a row of {}; per metric{}:",
            sweep.runs.len(),
            sweep.points.len(),
            csv_path.display(),
            match failed {
                0 => String::new(),
                n => format!(" over the {} that ran ({n} failed: see the error column)", results.len() - n),
            }
        ),
        2,
    );
    let header = ["metric", "min", "max", "baseline", "best", "best at"].map(String::from);
    let grid: Vec<[String; 6]> = rows
        .iter()
        .map(|r| {
            [
                r.label.clone(),
                cell(r.min),
                cell(r.max),
                cell(r.baseline),
                cell(r.best.map(|b| b.0)),
                r.best.map_or("-".to_string(), |b| csv_row(b.1)),
            ]
        })
        .collect();
    match form {
        TableForm::Markdown => {
            out.push('\n');
            out.push_str(&format!("| {} |\n", header.join(" | ")));
            out.push_str("|:--|--:|--:|--:|--:|--:|\n");
            for r in &grid {
                out.push_str(&format!("| {} |\n", r.join(" | ")));
            }
            out.push('\n');
        }
        _ => {
            let widths: Vec<usize> = (0..6)
                .map(|c| {
                    std::iter::once(&header)
                        .chain(&grid)
                        .map(|r| r[c].chars().count())
                        .max()
                        .unwrap_or(0)
                })
                .collect();
            let line = |r: &[String; 6]| {
                let mut l = format!("{:<w$}", r[0], w = widths[0]);
                for c in 1..6 {
                    l.push_str(&format!("  {:>w$}", r[c], w = widths[c]));
                }
                l.push('\n');
                l
            };
            out.push_str(&line(&header));
            out.push_str(&"-".repeat(widths.iter().sum::<usize>() + 10));
            out.push('\n');
            for r in &grid {
                out.push_str(&line(r));
            }
        }
    }
    // The rows named: the baseline and each best, once, in row order.
    let mut named: Vec<usize> = rows.iter().filter_map(|r| r.best.map(|b| b.1)).collect();
    named.push(0);
    named.sort_unstable();
    named.dedup();
    for run in named {
        let Some(r) = sweep.runs.get(run) else {
            continue;
        };
        let point = sweep.points.get(r.point).map_or("", |p| p.name.as_str());
        let role = if run == 0 { " (the baseline)" } else { "" };
        out.push_str(&wrap(
            &format!("{}{role}: {} at {point}", csv_row(run), r.variant),
            4,
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapped_lines_stay_within_the_width_and_keep_every_character() {
        let long = format!("row 1: v at {}", vec!["key_name_0p5"; 20].join("--"));
        let w = wrap(&long, 4);
        assert!(w.lines().all(|l| l.chars().count() <= WIDTH), "{w}");
        let joined: String = w.lines().map(str::trim_start).collect::<Vec<_>>().join(" ");
        assert_eq!(joined.replace("-- ", "--"), long);
        let one_piece = "x".repeat(250);
        let w = wrap(&one_piece, 4);
        assert!(w.lines().all(|l| l.chars().count() <= WIDTH), "{w}");
        assert_eq!(
            w.lines().map(str::trim_start).collect::<String>(),
            one_piece
        );
    }
}
