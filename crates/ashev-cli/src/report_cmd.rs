//! The report's side of the command line: the figure style of `--figure-style FILE`, each scenario's
//! `comparison.json` written after a run, and the report written with its one-line note.

use std::path::Path;
use std::process::ExitCode;

use ashev_core::report::{self, comparison::Comparison, FigureStyle};
use ashev_core::scenario::Scenario;

use crate::files::EXIT_BAD_INPUT;
use crate::stdout::say;

/// The figure style of `--figure-style FILE`, or the default; a bad file is reported (exit 2).
pub fn load_style(path: Option<&Path>) -> Result<FigureStyle, ExitCode> {
    match path.map(FigureStyle::load).transpose() {
        Ok(s) => Ok(s.unwrap_or_default()),
        Err(e) => {
            eprintln!("error: {e}");
            Err(ExitCode::from(EXIT_BAD_INPUT))
        }
    }
}

pub fn write_report(
    results: &Path,
    html: Option<&Path>,
    quiet: bool,
    style: &FigureStyle,
) -> ExitCode {
    match ashev_core::report::write(results, html, style) {
        Ok(w) => {
            if !w.left_out.is_empty() {
                let shown: Vec<&str> = w.left_out.iter().take(8).map(String::as_str).collect();
                let more = match w.left_out.len() > shown.len() {
                    true => format!(" and {} more", w.left_out.len() - shown.len()),
                    false => String::new(),
                };
                eprintln!(
                    "note: left out of the report, results of an earlier run that the last run did \
                     not write: {}{more}",
                    shown.join(", ")
                );
            }
            if !quiet {
                say!(
                    "report written to {} ({} figure(s), each as SVG, PDF and PNG)",
                    w.html.display(),
                    w.figures.len() / 3
                );
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
}

/// Write each scenario's variant order and declared comparison beside its variants (the report reads
/// it; a sweep's report reads its sweep.csv): the variants of `ran` (`(scenario, variant)` pairs that
/// finished), in the scenario's order. Returns how many could not be written (each reported).
pub fn write_comparisons(scenarios: &[Scenario], ran: &[(&str, &str)], out: &Path) -> usize {
    let mut failed = 0;
    let ran: std::collections::HashSet<&(&str, &str)> = ran.iter().collect();
    for s in scenarios.iter().filter(|s| s.sweep.is_none()) {
        let names: Vec<String> = s
            .variants
            .iter()
            .filter(|v| ran.contains(&(s.name.as_str(), v.name.as_str())))
            .map(|v| v.name.clone())
            .collect();
        if names.is_empty() {
            continue;
        }
        let c = Comparison::new(names, &s.compare);
        if let Err(e) = report::comparison::write(&out.join(&s.name), &c) {
            eprintln!("error: {e}");
            failed += 1;
        }
    }
    failed
}
