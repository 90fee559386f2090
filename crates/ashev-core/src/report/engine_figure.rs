//! Figs 14-15: the engine's operating points of every variant over its map: bands of brake efficiency,
//! labelled contours and a colour bar, the maximum-torque curve and the Eq. (6) optimal line (default weights), from the engine map named in
//! the summary (`powertrain.engine_map`, scaled to `powertrain.engine_max_power_kw`).

use plotters::prelude::*;

use super::chart::{
    colour_bar, colour_bar_px, draw_error, tick_linear, with_physical_size, ColourBar, Kind, Line,
};
use super::figures::Figure;
use super::legend;
use super::results::ScenarioResults;
use super::style::FigureStyle;
use crate::error::Result;
use crate::map_file;
use crate::powertrain::engine::map::EngineMap;
use crate::powertrain::strategy::optimal_line::{OptimalLine, OptimalLineSpec};
use crate::units::RPM_PER_RAD_PER_S;

/// Points per variant at most (evenly thinned).
const MAX_POINTS: usize = 1500;
/// Cells of the efficiency bands: speed x torque.
const GRID: (usize, usize) = (48, 32);
/// Lower edges of the efficiency bands (the last band is open above).
const BANDS: [f64; 7] = [0.0, 0.10, 0.15, 0.20, 0.25, 0.30, 0.35];

/// The map of the first variant that names one, scaled as it ran; `None` when no variant has an engine.
fn engine_map(s: &ScenarioResults) -> Result<Option<EngineMap>> {
    let Some(v) = s
        .variants
        .iter()
        .find(|v| v.text("powertrain.engine_map").is_some())
    else {
        return Ok(None);
    };
    let name = v.text("powertrain.engine_map").unwrap_or_default();
    let map: EngineMap = map_file::load_builtin(name)?;
    match v.number("powertrain.engine_max_power_kw") {
        Some(kw) if (kw * 1000.0 - map.max_power_w()).abs() > 1e-6 * map.max_power_w() => map
            .scaled_to_max_power(kw * 1000.0)
            .map_err(|e| e.in_file(name)),
        _ => Ok(map),
    }
    .map(Some)
}

fn band_colour(eff: f64) -> RGBColor {
    let k = BANDS.iter().rposition(|&b| eff >= b).unwrap_or(0);
    // From pale to dark green as the efficiency rises.
    let t = k as f64 / (BANDS.len() - 1) as f64;
    let mix = |a: f64, b: f64| (a + (b - a) * t) as u8;
    RGBColor(mix(245.0, 30.0), mix(248.0, 120.0), mix(240.0, 60.0))
}

/// Top of the colour bar, as an efficiency.
const BAR_TOP: f64 = 0.40;

/// Efficiency levels drawn as labelled contours.
const CONTOURS: [f64; 4] = [0.20, 0.25, 0.30, 0.35];

/// The points where the brake efficiency crosses `level`, found along speed columns and torque rows
/// of a fine grid (linear interpolation between neighbours), inside the full-load curve.
fn contour(map: &EngineMap, level: f64, w: (f64, f64), t_hi: f64) -> Vec<(f64, f64)> {
    const N: usize = 160;
    let at = |i: usize, n: usize, lo: f64, hi: f64| lo + (hi - lo) * i as f64 / n as f64;
    let eff = |w: f64, t: f64| (t <= map.torque_max_n_m(w)).then(|| map.brake_efficiency(w, t));
    let mut out = Vec::new();
    for i in 0..=N {
        let wi = at(i, N, w.0, w.1);
        for j in 0..N {
            let (t0, t1) = (at(j, N, 0.0, t_hi), at(j + 1, N, 0.0, t_hi));
            if let (Some(a), Some(b)) = (eff(wi, t0), eff(wi, t1)) {
                if (a - level) * (b - level) < 0.0 {
                    out.push((wi, t0 + (t1 - t0) * (level - a) / (b - a)));
                }
            }
            let tj = at(j, N, 0.0, t_hi);
            let (w0, w1) = (at(j, N, w.0, w.1), at(j + 1, N, w.0, w.1));
            if let (Some(a), Some(b)) = (eff(w0, tj), eff(w1, tj)) {
                if (a - level) * (b - level) < 0.0 {
                    out.push((w0 + (w1 - w0) * (level - a) / (b - a), tj));
                }
            }
        }
    }
    out
}

/// The figure, or `None` when no variant ran an engine.
pub fn engine_figure(s: &ScenarioResults, style: &FigureStyle) -> Result<Option<Figure>> {
    let Some(map) = engine_map(s)? else {
        return Ok(None);
    };
    let line = OptimalLine::compute(&map, &OptimalLineSpec::default())
        .map_err(|e| e.in_file("optimal line"))?;
    let (w_lo, w_hi) = (map.speed_min_rad_per_s(), map.speed_max_rad_per_s());
    let t_hi = map
        .speed_axis_rad_per_s()
        .iter()
        .map(|&w| map.torque_max_n_m(w))
        .fold(0.0, f64::max)
        * 1.05;
    let rpm = |w: f64| w * RPM_PER_RAD_PER_S;
    let name = "fig14_15_engine_operating_points";
    let bad = |e: String| draw_error(name, e);
    let mut keyed = vec![
        Line {
            label: "maximum torque".into(),
            points: Vec::new(),
            kind: Kind::Solid,
            colour: BLACK,
            reference: false,
        },
        Line {
            label: "optimal line, Eq. (6)".into(),
            points: Vec::new(),
            kind: Kind::Dashed,
            colour: BLACK,
            reference: false,
        },
    ];
    let mut operating = Vec::new();
    for (k, v) in s.variants.iter().enumerate() {
        let ch = &v.channels;
        let (Some(w), Some(t), Some(on)) = (
            ch.get("engine_speed_rad_per_s"),
            ch.get("engine_torque_n_m"),
            ch.get("engine_on"),
        ) else {
            continue;
        };
        let points: Vec<(f64, f64)> = w
            .iter()
            .zip(t)
            .zip(on)
            .filter(|(_, &on)| on > 0.5)
            .map(|((&w, &t), _)| (rpm(w), t))
            .collect();
        let step = points.len().div_ceil(MAX_POINTS).max(1);
        let points: Vec<(f64, f64)> = points.into_iter().step_by(step).collect();
        keyed.push(Line {
            label: v.name.clone(),
            points: Vec::new(),
            kind: Kind::Shape(0),
            colour: style.colour(k),
            reference: false,
        });
        operating.push((style.colour(k), points));
    }
    let entries = legend::entries(keyed.iter());
    let w_px = style.width_px();
    let legend_h = legend::height(&entries, w_px, style);
    let h_px = legend_h + (style.panel_px() as f64 * 1.5) as u32;
    let font = (style.font_family.as_str(), style.font_px());
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w_px, h_px)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| bad(e.to_string()))?;
        let (top, body) = root.split_vertically(legend_h);
        legend::draw(&top, &entries, style).map_err(bad)?;
        let bar_w = colour_bar_px(style);
        let (plot, bar_area) = body.split_horizontally(w_px - bar_w);
        let mut chart = ChartBuilder::on(&plot)
            .caption(
                format!("operating points on {}", map.info().name),
                (style.font_family.as_str(), style.title_px()),
            )
            .margin(style.px(3.0))
            .margin_right(style.px(2.0))
            .x_label_area_size(style.px(style.font_pt * 2.6))
            .y_label_area_size(style.px(style.font_pt * 4.4))
            .build_cartesian_2d(rpm(w_lo)..rpm(w_hi), 0.0..t_hi)
            .map_err(|e| bad(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("engine speed (rpm)")
            .y_desc("engine torque (N m)")
            .x_labels(6)
            .y_labels(5)
            .x_label_formatter(&|v| tick_linear(*v, rpm(w_hi) - rpm(w_lo)))
            .y_label_formatter(&|v| tick_linear(*v, t_hi))
            .label_style(font)
            .axis_desc_style(font)
            .disable_mesh()
            .draw()
            .map_err(|e| bad(e.to_string()))?;
        let (nw, nt) = GRID;
        let cells = (0..nw)
            .flat_map(|i| (0..nt).map(move |j| (i, j)))
            .filter_map(|(i, j)| {
                let w0 = w_lo + (w_hi - w_lo) * i as f64 / nw as f64;
                let w1 = w_lo + (w_hi - w_lo) * (i + 1) as f64 / nw as f64;
                let (t0, t1) = (
                    t_hi * j as f64 / nt as f64,
                    t_hi * (j + 1) as f64 / nt as f64,
                );
                let (wm, tm) = (0.5 * (w0 + w1), 0.5 * (t0 + t1));
                (tm <= map.torque_max_n_m(wm)).then(|| {
                    // A little wider than the cell, so no seam shows between neighbours.
                    let (dw, dt) = (0.02 * (w1 - w0), 0.02 * (t1 - t0));
                    Rectangle::new(
                        [(rpm(w0 - dw), t0 - dt), (rpm(w1 + dw), t1 + dt)],
                        band_colour(map.brake_efficiency(wm, tm)).filled(),
                    )
                })
            });
        chart.draw_series(cells).map_err(|e| bad(e.to_string()))?;
        // Labelled contours of brake efficiency, as fine dots along the crossing points.
        let dot = style.px(0.35);
        for level in CONTOURS {
            let pts = contour(&map, level, (w_lo, w_hi), t_hi);
            if pts.is_empty() {
                continue;
            }
            chart
                .draw_series(
                    pts.iter().map(|&(w, t)| {
                        Circle::new((rpm(w), t), dot, RGBColor(60, 60, 60).filled())
                    }),
                )
                .map_err(|e| bad(e.to_string()))?;
            // The label at the crossing nearest the middle of the speed range, above the contour.
            let mid = 0.5 * (w_lo + w_hi);
            if let Some(&(w, t)) = pts
                .iter()
                .min_by(|a, b| (a.0 - mid).abs().total_cmp(&(b.0 - mid).abs()))
            {
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!("{:.0} %", level * 100.0),
                        (rpm(w), t),
                        font.into_font().color(&RGBColor(30, 30, 30)),
                    )))
                    .map_err(|e| bad(e.to_string()))?;
            }
        }
        let speeds: Vec<f64> = (0..=100)
            .map(|i| w_lo + (w_hi - w_lo) * i as f64 / 100.0)
            .collect();
        let thick = BLACK.stroke_width(style.px(style.line_pt * 1.6));
        chart
            .draw_series(LineSeries::new(
                speeds.iter().map(|&w| (rpm(w), map.torque_max_n_m(w))),
                thick,
            ))
            .map_err(|e| bad(e.to_string()))?;
        chart
            .draw_series(DashedLineSeries::new(
                speeds.iter().map(|&w| (rpm(w), line.torque_n_m(w))),
                style.px(2.5),
                style.px(1.5),
                BLACK.stroke_width(style.line_px()),
            ))
            .map_err(|e| bad(e.to_string()))?;
        let r = style.px(style.line_pt * 1.5);
        for (c, points) in &operating {
            chart
                .draw_series(
                    points
                        .iter()
                        .map(|&p| Circle::new(p, r, c.mix(0.7).filled())),
                )
                .map_err(|e| bad(e.to_string()))?;
        }
        let bar = ColourBar {
            label: "brake efficiency (%)".into(),
            range: 0.0..BAR_TOP * 100.0,
            map: |t| band_colour(t * BAR_TOP),
            ticks: BANDS
                .iter()
                .chain(std::iter::once(&BAR_TOP))
                .map(|b| (b * 100.0, format!("{:.0}", b * 100.0)))
                .collect(),
        };
        colour_bar(&bar_area, &bar, style).map_err(bad)?;
        root.present().map_err(|e| bad(e.to_string()))?;
    }
    Ok(Some(Figure {
        name: name.into(),
        caption: format!(
            "Figs 14-15: engine operating points over the map {} (brake efficiency in bands from \
             {:.0} % in steps of 5 %, labelled contours at 20-35 %), its maximum-torque curve and \
             the Eq. (6) optimal line with default weights",
            map.info().name,
            BANDS[1] * 100.0
        ),
        svg: with_physical_size(&svg, w_px, h_px, style),
        series: operating.len(),
    }))
}
