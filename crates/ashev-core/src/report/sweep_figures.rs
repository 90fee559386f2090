//! The figures of a sweep (`sweep.csv`): each metric against one swept axis on x (a categorical one,
//! such as an ISO 8608 class, when there is one: its names as categories), a second axis as the
//! points' colour with a labelled colour bar, a marker shape per declared variant; and the Pareto
//! scatter of comfort (ISO 2631 Wk RMS) against the active suspension's energy. Axis labels name the
//! quantity and its unit ([`super::labels`]). A metric that is the same in every run (or in none) is
//! not drawn; the list of those is returned for the page.

use super::chart::{tick, viridis, ColourBar, Kind, Line, Panel};
use super::figures::{figure, panel, Figure};
use super::labels::label;
use super::results::{SweepRow, SweepTable};
use super::style::FigureStyle;
use crate::error::Result;
use plotters::style::{RGBColor, BLACK};

/// A swept axis: numbers, or names placed at 0, 1, ... in order of appearance.
struct Axis {
    values: Vec<f64>,
    names: Option<Vec<String>>,
}

fn axis(rows: &[SweepRow], k: usize) -> Axis {
    let numbers: Option<Vec<f64>> = rows.iter().map(|r| r.values[k].parse().ok()).collect();
    if let Some(values) = numbers {
        return Axis {
            values,
            names: None,
        };
    }
    let mut names: Vec<String> = Vec::new();
    let values = rows
        .iter()
        .map(|r| {
            let v = &r.values[k];
            let i = names.iter().position(|n| n == v).unwrap_or_else(|| {
                names.push(v.clone());
                names.len() - 1
            });
            i as f64
        })
        .collect();
    Axis {
        values,
        names: Some(names),
    }
}

/// The declared variants in order of appearance.
fn variants(rows: &[SweepRow]) -> Vec<&str> {
    let mut out: Vec<&str> = Vec::new();
    for r in rows {
        if !out.contains(&r.variant.as_str()) {
            out.push(&r.variant);
        }
    }
    out
}

/// How the points are coloured: by the second axis (its range and colour bar), else by variant.
struct Colouring {
    by: Option<(Axis, ColourBar)>,
}

impl Colouring {
    fn new(t: &SweepTable, k: Option<usize>) -> Self {
        let Some(k) = k else { return Self { by: None } };
        let a = axis(&t.rows, k);
        let (lo, hi) = a
            .values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                (l.min(v), h.max(v))
            });
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            (lo - 0.5, lo + 0.5)
        };
        let mut distinct: Vec<f64> = a.values.clone();
        distinct.sort_by(f64::total_cmp);
        distinct.dedup();
        let ticks = distinct
            .iter()
            .take(12)
            .map(|&v| {
                let text = match &a.names {
                    Some(n) => n.get(v as usize).cloned().unwrap_or_default(),
                    None => tick(v),
                };
                (v, text)
            })
            .collect();
        let bar = ColourBar {
            label: label(&t.keys[k]).text,
            range: lo..hi,
            map: viridis,
            ticks,
        };
        Self { by: Some((a, bar)) }
    }

    fn colour(&self, row: usize, variant: usize, style: &FigureStyle) -> RGBColor {
        match &self.by {
            Some((a, bar)) => {
                let r = &bar.range;
                viridis((a.values[row] - r.start) / (r.end - r.start))
            }
            None => style.colour(variant),
        }
    }
}

/// The series of one panel: per variant a marker shape, per point the colour of its row; x shifted a
/// little per variant on a categorical axis so the variants stand side by side.
fn scatter(
    t: &SweepTable,
    x: &Axis,
    colours: &Colouring,
    y: impl Fn(&SweepRow) -> Option<f64>,
    style: &FigureStyle,
) -> Vec<Line> {
    let names = variants(&t.rows);
    let n = names.len() as f64;
    let mut out = Vec::new();
    for (k, name) in names.iter().enumerate() {
        let shift = if x.names.is_some() {
            (k as f64 - (n - 1.0) / 2.0) * 0.5 / n.max(1.0)
        } else {
            0.0
        };
        let shape = Kind::Shape(k);
        if colours.by.is_some() {
            // The legend's entry for the variant (its shape, in black); the points follow unlabelled.
            out.push(Line {
                label: name.to_string(),
                points: Vec::new(),
                kind: shape,
                colour: BLACK,
                reference: false,
            });
        }
        for (i, r) in t.rows.iter().enumerate() {
            if r.variant != *name || !x.values[i].is_finite() {
                continue;
            }
            let Some(v) = y(r) else { continue };
            out.push(Line {
                label: if colours.by.is_some() {
                    String::new()
                } else {
                    name.to_string()
                },
                points: vec![(x.values[i] + shift, v)],
                kind: shape,
                colour: colours.colour(i, k, style),
                reference: false,
            });
        }
    }
    out
}

/// Whether metric `m` takes one value in every run that has it (or is in none).
fn constant(t: &SweepTable, m: usize) -> bool {
    let mut vals = t.rows.iter().filter_map(|r| r.metrics[m]);
    let Some(first) = vals.next() else {
        return true;
    };
    vals.all(|v| (v - first).abs() <= 1e-12 * first.abs().max(1e-300))
}

/// The x axis (a categorical key if there is one, else the first) and the colour axis (the next other).
fn choose_axes(t: &SweepTable) -> (usize, Option<usize>) {
    let categorical = (0..t.keys.len()).find(|&k| axis(&t.rows, k).names.is_some());
    let x = categorical.unwrap_or(0);
    let c = (0..t.keys.len()).find(|&k| k != x);
    (x, c)
}

/// Every figure of the sweep `t`, and the metrics left out as constant (their labels).
pub fn sweep_figures(t: &SweepTable, style: &FigureStyle) -> Result<(Vec<Figure>, Vec<String>)> {
    let mut out = Vec::new();
    let mut left_out = Vec::new();
    let (xk, ck) = choose_axes(t);
    let x = axis(&t.rows, xk);
    let colours = Colouring::new(t, ck);
    let x_label = label(&t.keys[xk]).text;
    let key_name = |k: usize| {
        t.keys[k]
            .rsplit('.')
            .next()
            .unwrap_or(&t.keys[k])
            .to_string()
    };
    for (m, metric) in t.metrics.iter().enumerate() {
        let l = label(metric);
        if constant(t, m) {
            left_out.push(l.text);
            continue;
        }
        let lines = scatter(
            t,
            &x,
            &colours,
            |r| r.metrics[m].map(|v| v * l.scale),
            style,
        );
        let name_m = metric.rsplit('.').next().unwrap_or(metric);
        let title = format!("{} against {}", l.text, x_label);
        let mut p = Panel {
            x_categories: x.names.clone(),
            colour_bar: colours.by.as_ref().map(|(_, b)| b.clone()),
            ..panel("", &x_label, &l.text, lines)
        };
        if let Some(n) = &x.names {
            p.x_range = Some(-0.5..n.len() as f64 - 0.5);
        }
        let name = format!("sweep_{name_m}_vs_{}", key_name(xk));
        out.extend(figure(&name, &title, vec![p], style)?);
    }
    let col = |path: &str| t.metrics.iter().position(|m| m == path);
    if let (Some(e), Some(w)) = (
        col("active_suspension.energy_j"),
        col("ride.iso2631_wk_rms_m_per_s2"),
    ) {
        let (le, lw) = (label(&t.metrics[e]), label(&t.metrics[w]));
        let energy = Axis {
            values: t
                .rows
                .iter()
                .map(|r| r.metrics[e].map_or(f64::NAN, |v| v * le.scale))
                .collect(),
            names: None,
        };
        let lines = scatter(t, &energy, &colours, |r| r.metrics[w], style);
        let title = "Comfort against energy: ISO 2631 Wk RMS against AS energy, a point per run";
        let p = Panel {
            colour_bar: colours.by.as_ref().map(|(_, b)| b.clone()),
            ..panel("", &le.text, &lw.text, lines)
        };
        out.extend(figure(
            "sweep_pareto_comfort_vs_energy",
            title,
            vec![p],
            style,
        )?);
    }
    Ok((out, left_out))
}
