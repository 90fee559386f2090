//! The report of an output folder: per scenario, figures named after the paper's (`figures/NAME.svg`,
//! `.pdf` and `.png` beside its variants), each comparing the variants on shared axes, and one
//! self-contained HTML page for the whole folder with Table 3, the figures inline and the run settings.
//!
//! Reads what [`crate::output`] wrote (`results`: `summary.json` and `channels.csv` of every variant, a
//! sweep's `sweep.csv`, and `comparison`: the scenario's order, baseline and pairs), draws with
//! plotters' SVG backend in a [`FigureStyle`] (`style`; `chart`, `legend`, `figures` with the zoom
//! `windows`, `engine_figure`; `sweep_figures` with its axis `labels`; long runs as min/max bands,
//! spectra by Welch's method, `series`), converts each SVG to PDF and PNG (`export`) and fills the
//! page's template with minijinja (`page`). Everything is made in memory first; then each scenario's
//! `figures` folder is replaced whole and the page is written to a temporary file and renamed, so an
//! error leaves nothing half-written.

mod channels;
mod chart;
pub mod comparison;
mod engine_figure;
mod export;
mod figures;
pub mod labels;
mod legend;
mod page;
mod results;
mod series;
pub mod style;
mod sweep_figures;
#[cfg(test)]
mod tests;
mod windows;

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::output::{write_file_atomic, StagedDir};

pub use figures::Figure;
pub use page::semi_active_note;
pub use results::{
    read, read_variant, Channels, ScenarioResults, SweepRow, SweepTable, VariantResult,
};
pub use series::{min_max_envelope, welch_psd};
pub use style::FigureStyle;

/// What [`write()`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// The HTML page.
    pub html: PathBuf,
    /// Every figure file: each figure as SVG, PDF and PNG.
    pub figures: Vec<PathBuf>,
    /// Result folders left out as an earlier run's (`scenario/variant`): the last run did not write
    /// them. The page says so too.
    pub left_out: Vec<String>,
}

/// The figures of one scenario, in the paper's order, and the notes for its page (a sweep's metrics
/// left out as constant).
pub fn scenario_figures(
    s: &ScenarioResults,
    style: &FigureStyle,
) -> Result<(Vec<Figure>, Vec<String>)> {
    let mut figs = figures::scenario_figures(s, style)?;
    if let Some(engine) = engine_figure::engine_figure(s, style)? {
        let at = figs
            .iter()
            .position(|f| f.name.as_str() > engine.name.as_str() && f.name.starts_with("fig"))
            .unwrap_or(figs.len());
        figs.insert(at, engine);
    }
    let mut notes = Vec::new();
    if !s.left_out.is_empty() {
        const SHOWN: usize = 8;
        let mut names: Vec<&str> = s.left_out.iter().take(SHOWN).map(String::as_str).collect();
        let more = format!("and {} more", s.left_out.len().saturating_sub(SHOWN));
        if s.left_out.len() > SHOWN {
            names.push(&more);
        }
        notes.push(format!(
            "Left out, results of an earlier run that the last run did not write (a variant that \
             failed or was dropped since, a sweep point no longer swept): {}.",
            names.join(", ")
        ));
    }
    if let Some(t) = &s.sweep {
        let (sweep, constant) = sweep_figures::sweep_figures(t, style)?;
        figs.extend(sweep);
        if !constant.is_empty() {
            notes.push(format!(
                "Not drawn, the same in every run of the sweep: {}.",
                constant.join(", ")
            ));
        }
    }
    Ok((figs, notes))
}

/// The report of the output folder `results_dir`: `figures/NAME.svg`, `.pdf` and `.png` in each
/// scenario's folder and the page at `html` (default `results_dir/report.html`), the figures in
/// `style`. Errors name the file: a folder with no results, a result without channels, a summary that
/// is not ashev's.
pub fn write(results_dir: &Path, html: Option<&Path>, style: &FigureStyle) -> Result<Written> {
    let scenarios = read(results_dir)?;
    let left_out: Vec<String> = scenarios
        .iter()
        .flat_map(|s| s.left_out.iter().map(move |v| format!("{}/{v}", s.name)))
        .collect();
    let mut made = Vec::with_capacity(scenarios.len());
    for s in scenarios {
        let (figs, notes) = scenario_figures(&s, style)?;
        made.push((s, figs, notes));
    }
    let page = page::html(&results_dir.display().to_string(), &made)?;
    let mut written = Vec::new();
    for (s, figs, _) in &made {
        let staged = StagedDir::new(s.dir.join("figures"))?;
        let mut names = Vec::new();
        for f in figs {
            let files: [(&str, Vec<u8>); 3] = [
                ("svg", f.svg.clone().into_bytes()),
                ("pdf", export::pdf(&f.name, &f.svg)?),
                ("png", export::png(&f.name, &f.svg)?),
            ];
            for (ext, bytes) in files {
                let name = format!("{}.{ext}", f.name);
                let p = staged.path().join(&name);
                fs::write(&p, bytes).map_err(Error::io(&p))?;
                names.push(name);
            }
        }
        let dir = staged.commit()?;
        written.extend(names.iter().map(|n| dir.join(n)));
    }
    let html = html.map_or_else(|| results_dir.join("report.html"), Path::to_path_buf);
    write_file_atomic(&html, &page)?;
    Ok(Written {
        html,
        figures: written,
        left_out,
    })
}
