//! The report of an output folder: per scenario, SVG figures named after the paper's (`figures/*.svg`
//! beside its variants), each comparing the variants on shared axes, and one self-contained HTML page
//! for the whole folder with Table 3, the figures inline and the run settings.
//!
//! Reads what [`crate::output`] wrote (`results`: `summary.json` and `channels.csv` of every variant, and
//! a sweep's `sweep.csv`), draws with plotters' SVG backend (`chart`, `figures`, `engine_figure`;
//! `sweep_figures`: each metric against each swept value, comfort against energy; long runs thinned by
//! a min/max envelope so peaks survive, spectra by Welch's method, `series`) and fills the page's
//! template with
//! minijinja (`page`). Everything is made in memory first; then each scenario's `figures` folder is
//! replaced whole and the page is written to a temporary file and renamed, so an error leaves nothing
//! half-written.

mod chart;
mod engine_figure;
mod figures;
mod page;
mod results;
mod series;
mod sweep_figures;
#[cfg(test)]
mod tests;

use std::fs;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::output::{write_file_atomic, StagedDir};

pub use figures::Figure;
pub use results::{
    read, read_variant, Channels, ScenarioResults, SweepRow, SweepTable, VariantResult,
};
pub use series::{min_max_envelope, welch_psd};

/// What [`write()`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// The HTML page.
    pub html: PathBuf,
    /// Every figure file.
    pub figures: Vec<PathBuf>,
}

/// The figures of one scenario, in the paper's order.
pub fn scenario_figures(s: &ScenarioResults) -> Result<Vec<Figure>> {
    let mut figs = figures::scenario_figures(s)?;
    if let Some(engine) = engine_figure::engine_figure(s)? {
        let at = figs
            .iter()
            .position(|f| f.name.as_str() > engine.name.as_str() && f.name.starts_with("fig"))
            .unwrap_or(figs.len());
        figs.insert(at, engine);
    }
    if let Some(t) = &s.sweep {
        figs.extend(sweep_figures::sweep_figures(t)?);
    }
    Ok(figs)
}

/// The report of the output folder `results_dir`: `figures/*.svg` in each scenario's folder and the page
/// at `html` (default `results_dir/report.html`). Errors name the file: a folder with no results, a
/// result without channels, a summary that is not ashev's.
pub fn write(results_dir: &Path, html: Option<&Path>) -> Result<Written> {
    let scenarios = read(results_dir)?;
    let mut made = Vec::with_capacity(scenarios.len());
    for s in scenarios {
        let figs = scenario_figures(&s)?;
        made.push((s, figs));
    }
    let page = page::html(&results_dir.display().to_string(), &made)?;
    let mut written = Vec::new();
    for (s, figs) in &made {
        let staged = StagedDir::new(s.dir.join("figures"))?;
        for f in figs {
            let p = staged.path().join(format!("{}.svg", f.name));
            fs::write(&p, &f.svg).map_err(Error::io(&p))?;
        }
        let dir = staged.commit()?;
        written.extend(figs.iter().map(|f| dir.join(format!("{}.svg", f.name))));
    }
    let html = html.map_or_else(|| results_dir.join("report.html"), Path::to_path_buf);
    write_file_atomic(&html, &page)?;
    Ok(Written {
        html,
        figures: written,
    })
}
