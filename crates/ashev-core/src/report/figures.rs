//! The figures of one scenario, named after the paper's, each comparing the scenario's variants on shared
//! axes, from their channels. A panel whose channel no variant has (or has only as zeros) is left out,
//! and a figure with no panel left.
//!
//! The comparison is kept visible: references (the baseline, each pair's reference) are drawn first,
//! wide and translucent, the variants measured against them on top; a whole run is drawn as each
//! variant's min/max band, and the ride figures add zoom windows at full resolution on the largest road
//! input (a hump) and in the longest stretch of steady speed ([`super::windows`]).

use std::ops::Range;

use super::chart::{self, band, Kind, Line, Panel};
use super::results::{ScenarioResults, VariantResult};
use super::series::{min_max_envelope, welch_psd};
use super::style::FigureStyle;
use super::windows::{hump_window, steady_window};
use crate::error::Result;
use crate::record::iso2631::wk_gain_analog;
use crate::units::KMH_PER_M_PER_S;

/// One figure: its file name (`figures/NAME.svg`), its caption and the SVG text.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File name without extension, e.g. `fig10_bounce_acceleration`.
    pub name: String,
    /// What it shows, for the page.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
    /// Number of data series drawn (for checks).
    pub series: usize,
}

/// Buckets of a whole run's min/max band.
const BAND_BUCKETS: usize = 400;
/// Points per drawn line at most (twice the min/max buckets).
const BUCKETS: usize = 1500;

/// The colour and the reference flag of variant `k` of `s`.
fn look(s: &ScenarioResults, k: usize, style: &FigureStyle) -> (plotters::style::RGBColor, bool) {
    let v = &s.variants[k];
    (
        style.colour(k),
        s.comparison.compare().is_reference(&v.name) && s.variants.len() > 1,
    )
}

/// The min/max band of `y` over `t` in [`BAND_BUCKETS`] runs of samples.
fn min_max_band(t: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    let buckets = BAND_BUCKETS.min(n.max(1));
    let (mut upper, mut lower) = (Vec::new(), Vec::new());
    for b in 0..buckets {
        let (lo, hi) = (b * n / buckets, ((b + 1) * n / buckets).min(n));
        if lo >= hi {
            continue;
        }
        let run = &y[lo..hi];
        let (mn, mx) = run
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        upper.push((t[lo], mx));
        upper.push((t[hi - 1], mx));
        lower.push((t[lo], mn));
        lower.push((t[hi - 1], mn));
    }
    band(&upper, &lower)
}

/// `y · scale` against time for every variant that has channel `y`: a min/max band over the whole
/// run (`Kind::Band`), or a line, in `window` only when one is given.
fn over_time(
    s: &ScenarioResults,
    y: &str,
    scale: f64,
    kind: Kind,
    window: Option<&Range<f64>>,
    style: &FigureStyle,
) -> Vec<Line> {
    (0..s.variants.len())
        .filter_map(|k| {
            let v = &s.variants[k];
            let t = v.channels.get("time_s")?;
            let y: Vec<f64> = v.channels.get(y)?.iter().map(|v| v * scale).collect();
            let (t, y): (Vec<f64>, Vec<f64>) = match window {
                Some(w) => t
                    .iter()
                    .zip(&y)
                    .filter(|(t, _)| w.contains(t))
                    .map(|(t, y)| (*t, *y))
                    .unzip(),
                None => (t.to_vec(), y),
            };
            let points = match kind {
                Kind::Band => min_max_band(&t, &y),
                _ => min_max_envelope(&t, &y, BUCKETS),
            };
            let (colour, reference) = look(s, k, style);
            Some(Line {
                label: v.name.clone(),
                points,
                kind,
                colour,
                reference,
            })
        })
        .collect()
}

pub(super) fn panel(title: &str, x_label: &str, y_label: &str, lines: Vec<Line>) -> Panel {
    Panel {
        title: title.into(),
        x_label: x_label.into(),
        y_label: y_label.into(),
        lines,
        ..Panel::default()
    }
}

/// A panel with nothing to show: no line, or every line only zeros.
fn empty(p: &Panel) -> bool {
    p.lines
        .iter()
        .all(|l| l.points.iter().all(|&(_, y)| y == 0.0))
}

pub(super) fn figure(
    name: &str,
    caption: &str,
    panels: Vec<Panel>,
    style: &FigureStyle,
) -> Result<Option<Figure>> {
    let panels: Vec<Panel> = panels.into_iter().filter(|p| !empty(p)).collect();
    if panels.is_empty() {
        return Ok(None);
    }
    let series: usize = panels.iter().map(|p| p.lines.len()).sum();
    Ok(Some(Figure {
        name: name.into(),
        caption: caption.into(),
        svg: chart::svg(name, &panels, style)?,
        series,
    }))
}

/// A time-series figure of one channel: the whole run as bands, and for the ride's channels the zoom
/// windows at full resolution.
fn time_figure(
    s: &ScenarioResults,
    names: (&str, &str),
    channel: &str,
    y_label: &str,
    zoom: bool,
    style: &FigureStyle,
) -> Result<Option<Figure>> {
    let (name, caption) = names;
    let whole_kind = if zoom { Kind::Band } else { Kind::Solid };
    let mut panels = vec![panel(
        if zoom {
            "(a) whole run, min/max band"
        } else {
            "whole run"
        },
        "time (s)",
        y_label,
        over_time(s, channel, 1.0, whole_kind, None, style),
    )];
    if zoom {
        let mut windows = Vec::new();
        if let Some(w) = hump_window(s) {
            windows.push((
                format!("(b) largest road input, {:.1}-{:.1} s", w.start, w.end),
                w,
            ));
        }
        if let Some((w, kmh)) = steady_window(s) {
            let t = format!("(c) steady {kmh:.0} km/h, {:.1}-{:.1} s", w.start, w.end);
            windows.push((t, w));
        }
        for (title, w) in windows {
            let lines = over_time(s, channel, 1.0, Kind::Solid, Some(&w), style);
            let mut p = panel(&title, "time (s)", y_label, lines);
            p.x_range = Some(w);
            panels.push(p);
        }
    }
    figure(name, caption, panels, style)
}

/// Sample interval of a variant's channels, s (the first step of `time_s`).
fn sample_dt_s(v: &VariantResult) -> Option<f64> {
    let t = v.channels.get("time_s")?;
    let dt = t.get(1)? - t.first()?;
    (dt > 0.0).then_some(dt)
}

/// PSD of bounce acceleration per variant, and its W_k-weighted PSD dashed.
fn bounce_psd(s: &ScenarioResults, style: &FigureStyle) -> Result<Option<Figure>> {
    let mut lines = Vec::new();
    for (k, v) in s.variants.iter().enumerate() {
        let (Some(a), Some(dt)) = (v.channels.get("bounce_acc_m_per_s2"), sample_dt_s(v)) else {
            continue;
        };
        // Segments of about 20 s: 0.05 Hz resolution, many segments averaged on a study's run.
        let seg = ((20.0 / dt) as usize).max(64);
        let psd = welch_psd(a, dt, seg);
        if psd.is_empty() {
            continue;
        }
        let weighted = psd
            .iter()
            .map(|&(f, p)| (f, p * wk_gain_analog(f).powi(2)))
            .collect();
        let (colour, reference) = look(s, k, style);
        lines.push(Line {
            label: v.name.clone(),
            points: psd,
            kind: Kind::Solid,
            colour,
            reference,
        });
        lines.push(Line {
            label: format!("{} (Wk)", v.name),
            points: weighted,
            kind: Kind::Dashed,
            colour,
            reference: false,
        });
    }
    let caption = "Power spectral density of bounce acceleration, raw and ISO 2631-1 Wk weighted \
                   (dashed)";
    let mut p = panel(
        "bounce acceleration PSD",
        "frequency (Hz)",
        "PSD ((m/s²)²/Hz)",
        lines,
    );
    p.log_log = true;
    figure("bounce_acceleration_psd", caption, vec![p], style)
}

/// Every figure of a scenario but the engine map's (see `engine_figure`), in the paper's order.
pub fn scenario_figures(s: &ScenarioResults, style: &FigureStyle) -> Result<Vec<Figure>> {
    let line = |ch: &str, scale: f64| over_time(s, ch, scale, Kind::Solid, None, style);
    let road = panel(
        "road under the front-left wheel",
        "time (s)",
        "road height (m)",
        line("road_fl_m", 1.0),
    );
    let speed = panel(
        "vehicle speed (drive cycle)",
        "time (s)",
        "speed (km/h)",
        line("speed_m_per_s", KMH_PER_M_PER_S),
    );
    let candidates = [
        figure(
            "fig07_09_road_and_cycle",
            "Figs 7-9: road profile and cycle speed",
            vec![road, speed],
            style,
        )?,
        time_figure(
            s,
            (
                "fig10_bounce_acceleration",
                "Fig. 10: body bounce acceleration",
            ),
            "bounce_acc_m_per_s2",
            "bounce acc. (m/s²)",
            true,
            style,
        )?,
        time_figure(
            s,
            (
                "fig11_pitch_acceleration",
                "Fig. 11: body pitch acceleration",
            ),
            "pitch_acc_rad_per_s2",
            "pitch acc. (rad/s²)",
            true,
            style,
        )?,
        time_figure(
            s,
            (
                "fig12_13_as_supply_power",
                "Figs 12-13: active suspension supply power",
            ),
            "as_supply_power_w",
            "AS supply power (W)",
            true,
            style,
        )?,
        time_figure(
            s,
            (
                "fig16_17_engine_torque_demand",
                "Figs 16-17: engine torque demand",
            ),
            "engine_torque_demand_n_m",
            "torque demand (N m)",
            false,
            style,
        )?,
        time_figure(
            s,
            ("fig18_19_soc", "Figs 18-19: battery state of charge"),
            "soc",
            "SOC (-)",
            false,
            style,
        )?,
        bounce_psd(s, style)?,
    ];
    Ok(candidates.into_iter().flatten().collect())
}
