//! The HTML page: per scenario Table 3 (the [headline metrics](crate::record::headline), variants as columns in the scenario's
//! order, Δ % of each variant against its reference: its `compare:` pair's, else the baseline), the figures inline and the run settings, from the template
//! `report.html.j2` (minijinja, HTML auto-escaping). One self-contained file: no script, no network.

use minijinja::{context, Environment};
use serde::Serialize;

use super::figures::Figure;
use super::results::ScenarioResults;
use crate::error::{Error, Result};
use crate::record::headline::HEADLINE_METRICS;
use crate::ride::SEMI_ACTIVE_DESCRIPTION;

/// The note beside Table 3 for the variants `names` with a semi-active damper.
pub fn semi_active_note(names: &[&str]) -> String {
    format!(
        "{}: the semi-active damper's valve power is not modelled (it draws no supply energy), so its AS \
         energy, mean positive and peak power are 0; its AS mean power is the (negative) power the \
         damper dissipates.",
        names.join(", ")
    )
}

#[derive(Serialize)]
struct Cell {
    text: String,
    class: &'static str,
}

#[derive(Serialize)]
struct Row {
    label: String,
    /// The metric's one-line explanation (the label's tooltip and the glossary under the table).
    meaning: &'static str,
    cells: Vec<Cell>,
}

#[derive(Serialize)]
struct Setting {
    name: String,
    text: String,
    /// The variant's `scenario.yaml` ("" if its folder has none).
    scenario_yaml: String,
}

#[derive(Serialize)]
struct FigureView<'a> {
    name: &'a str,
    caption: &'a str,
    svg: &'a str,
}

#[derive(Serialize)]
struct ScenarioView<'a> {
    name: &'a str,
    columns: Vec<String>,
    rows: Vec<Row>,
    figures: Vec<FigureView<'a>>,
    settings: Vec<Setting>,
    notes: Vec<String>,
}

/// A number with 4 significant digits (no exponent in the table's usual range).
fn sig4(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    format!("{v:.digits$}")
}

fn scenario_view<'a>(
    s: &'a ScenarioResults,
    figures: &'a [Figure],
    notes: &'a [String],
) -> ScenarioView<'a> {
    // Each variant with a reference gets its Δ % column: against its pair's, else the baseline.
    let compare = s.comparison.compare();
    let pos = |n: &str| s.variants.iter().position(|o| o.name == n);
    let pairs: Vec<(usize, usize)> = s
        .variants
        .iter()
        .enumerate()
        .filter_map(|(i, v)| Some((i, pos(compare.reference_of(&v.name)?)?)))
        .collect();
    let mut columns: Vec<String> = s.variants.iter().map(|v| v.name.clone()).collect();
    columns.extend(
        pairs
            .iter()
            .map(|&(a, r)| format!("Δ % {} vs {}", s.variants[a].name, s.variants[r].name)),
    );
    let rows: Vec<Row> = HEADLINE_METRICS
        .iter()
        .filter(|m| s.variants.iter().any(|v| v.number(m.path).is_some()))
        .map(|m| {
            let (path, scale) = (m.path, m.scale);
            let label = format!("{} ({})", m.label, m.unit);
            let mut cells: Vec<Cell> = s
                .variants
                .iter()
                .map(|v| Cell {
                    text: v.number(path).map_or("–".into(), |x| sig4(x * scale)),
                    class: "",
                })
                .collect();
            for &(a, p) in &pairs {
                let (x, y) = (s.variants[a].number(path), s.variants[p].number(path));
                cells.push(match (x, y) {
                    (Some(x), Some(y)) if y != 0.0 => {
                        let d = 100.0 * (x - y) / y.abs();
                        Cell {
                            text: format!("{d:+.2}"),
                            class: if d > 0.0 { "up" } else { "down" },
                        }
                    }
                    _ => Cell {
                        text: "–".into(),
                        class: "",
                    },
                });
            }
            Row {
                label,
                meaning: m.meaning,
                cells,
            }
        })
        .collect();
    let settings = s
        .variants
        .iter()
        .map(|v| {
            let keys = ["cycle", "road", "suspension", "powertrain"];
            let mut parts: Vec<String> = keys
                .iter()
                .filter_map(|k| Some(format!("{k}: {}", v.text(&format!("run.{k}"))?)))
                .collect();
            if let (Some(dt), Some(d)) = (v.number("run.dt_s"), v.number("run.duration_s")) {
                parts.push(format!("{d} s at dt {dt} s"));
            }
            Setting {
                name: v.name.clone(),
                text: parts.join("; "),
                scenario_yaml: v.scenario_yaml.clone().unwrap_or_default(),
            }
        })
        .collect();
    let semi: Vec<&str> = s
        .variants
        .iter()
        .filter(|v| {
            v.text("run.suspension")
                .is_some_and(|d| d.starts_with(SEMI_ACTIVE_DESCRIPTION))
        })
        .map(|v| v.name.as_str())
        .collect();
    let mut notes = notes.to_vec();
    if !semi.is_empty() && !rows.is_empty() {
        notes.insert(0, semi_active_note(&semi));
    }
    ScenarioView {
        name: &s.name,
        notes,
        columns,
        rows,
        figures: figures
            .iter()
            .map(|f| FigureView {
                name: &f.name,
                caption: &f.caption,
                svg: &f.svg,
            })
            .collect(),
        settings,
    }
}

/// The page for `scenarios` (each with its figures), read from `source`.
pub fn html(
    source: &str,
    scenarios: &[(ScenarioResults, Vec<Figure>, Vec<String>)],
) -> Result<String> {
    let mut env = Environment::new();
    env.add_template("report.html", include_str!("report.html.j2"))
        .map_err(|e| template_error(&e))?;
    let views: Vec<ScenarioView> = scenarios
        .iter()
        .map(|(s, f, n)| scenario_view(s, f, n))
        .collect();
    let title = scenarios
        .iter()
        .map(|(s, _, _)| s.name.as_str())
        .collect::<Vec<_>>()
        .join(", ");
    env.get_template("report.html")
        .and_then(|t| {
            t.render(context! {
                title => title,
                version => env!("CARGO_PKG_VERSION"),
                source => source,
                scenarios => views,
            })
        })
        .map_err(|e| template_error(&e))
}

fn template_error(e: &minijinja::Error) -> Error {
    Error::Data {
        file: "report.html.j2".into(),
        field: String::new(),
        message: format!("the report template failed: {e}"),
    }
}
