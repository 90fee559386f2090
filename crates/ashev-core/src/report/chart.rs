//! Drawing one figure as SVG with plotters: panels stacked under one legend strip (outside the data),
//! each a chart of lines, min/max bands or points on shared axes, linear, log-log or with categories on
//! x, optionally with a colour bar at its right. Reference lines (a passive twin, a baseline) are drawn
//! first, wider and translucent, so the lines compared with them stay visible on top. Sizes come from
//! the [`FigureStyle`] and the SVG carries its physical size in millimetres.

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::legend;
use super::style::FigureStyle;
use crate::error::{Error, Result};

/// How a line is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A solid line through the points.
    Solid,
    /// A dashed line (a derived quantity beside the line it comes from).
    Dashed,
    /// A filled translucent band: `points` is its outline (the upper edge, then the lower edge
    /// backwards), as [`band`] makes it.
    Band,
    /// A point per sample, not joined (a sweep's runs), in marker shape `k` (circle, triangle, cross,
    /// ring, repeating).
    Shape(usize),
}

/// One series of a panel.
#[derive(Debug, Clone)]
pub struct Line {
    /// Legend label.
    pub label: String,
    /// The points, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub kind: Kind,
    /// Its colour.
    pub colour: RGBColor,
    /// A reference (passive twin, baseline): drawn first, wider and translucent.
    pub reference: bool,
}

/// A colour scale at the right of a panel: `map` takes the value's position in `[0, 1]`.
#[derive(Clone)]
pub struct ColourBar {
    /// The quantity and its unit.
    pub label: String,
    /// The values at the bottom and top.
    pub range: Range<f64>,
    /// The colour of a position in `[0, 1]`.
    pub map: fn(f64) -> RGBColor,
    /// Tick values and their labels.
    pub ticks: Vec<(f64, String)>,
}

impl std::fmt::Debug for ColourBar {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ColourBar({}, {:?})", self.label, self.range)
    }
}

/// One panel: title, axis labels (with units), the lines and the axes.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Caption over the panel.
    pub title: String,
    /// X axis label with its unit.
    pub x_label: String,
    /// Y axis label with its unit.
    pub y_label: String,
    /// The series.
    pub lines: Vec<Line>,
    /// Both axes logarithmic (a spectrum).
    pub log_log: bool,
    /// X is categorical: these names at positions 0, 1, ...
    pub x_categories: Option<Vec<String>>,
    /// The x range shown (default: the data's).
    pub x_range: Option<Range<f64>>,
    /// A colour scale at the right.
    pub colour_bar: Option<ColourBar>,
}

/// A linear axis with ticks at given values only (categories, a colour bar's levels).
struct Ticked {
    inner: RangedCoordf64,
    keys: Vec<f64>,
}

impl Ticked {
    fn new(r: Range<f64>, keys: Vec<f64>) -> Self {
        Self {
            inner: r.into(),
            keys,
        }
    }
}

impl Ranged for Ticked {
    type ValueType = f64;
    type FormatOption = DefaultFormatting;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(v, limit)
    }

    fn key_points<H: KeyPointHint>(&self, _hint: H) -> Vec<f64> {
        self.keys.clone()
    }

    fn range(&self) -> Range<f64> {
        self.inner.range()
    }
}

/// The outline of the band between `lower` and `upper` (same x, in order): upper edge, lower edge back.
pub fn band(upper: &[(f64, f64)], lower: &[(f64, f64)]) -> Vec<(f64, f64)> {
    upper.iter().chain(lower.iter().rev()).copied().collect()
}

pub(super) fn draw_error(figure: &str, e: impl std::fmt::Display) -> Error {
    Error::Data {
        file: figure.into(),
        field: String::new(),
        message: format!("could not draw the figure: {e}"),
    }
}

pub(super) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// The panels stacked under one legend in one SVG document named `figure` (for errors).
pub fn svg(figure: &str, panels: &[Panel], style: &FigureStyle) -> Result<String> {
    let entries = legend::entries(panels.iter().flat_map(|p| &p.lines));
    let w = style.width_px();
    let legend_h = legend::height(&entries, w, style);
    let h = legend_h + style.panel_px() * panels.len().max(1) as u32;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| draw_error(figure, e))?;
        let (top, body) = root.split_vertically(legend_h);
        legend::draw(&top, &entries, style).map_err(|e| draw_error(figure, e))?;
        let areas = body.split_evenly((panels.len().max(1), 1));
        for (panel, area) in panels.iter().zip(&areas) {
            draw_panel(panel, area, style).map_err(|e| draw_error(figure, e))?;
        }
        root.present().map_err(|e| draw_error(figure, e))?;
    }
    Ok(with_physical_size(&out, w, h, style))
}

/// The SVG's `width`/`height` in millimetres (the viewBox keeps the canvas units).
pub(super) fn with_physical_size(svg: &str, w: u32, h: u32, style: &FigureStyle) -> String {
    let (wm, hm) = style.physical(w, h);
    svg.replacen(
        &format!("width=\"{w}\" height=\"{h}\""),
        &format!("width=\"{wm}\" height=\"{hm}\""),
        1,
    )
}

/// The range of the points' coordinate `c`, widened when empty or flat; positive values only on a log
/// axis.
fn range(lines: &[Line], c: fn(&(f64, f64)) -> f64, log: bool) -> Range<f64> {
    let values = lines
        .iter()
        .flat_map(|l| l.points.iter().map(c))
        .filter(|v| v.is_finite() && (!log || *v > 0.0));
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !lo.is_finite() {
        return if log { 1e-3..1.0 } else { 0.0..1.0 };
    }
    if log {
        if hi > lo {
            lo..hi
        } else {
            lo / 2.0..hi * 2.0
        }
    } else if hi > lo {
        let pad = 0.05 * (hi - lo);
        lo - pad..hi + pad
    } else {
        let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        lo - pad..hi + pad
    }
}

/// A tick on a log axis: 2 significant digits, plain between 0.01 and 10^5, else with an exponent.
pub(super) fn tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if (0.01..1e5).contains(&v.abs()) {
        let digits = (1 - v.abs().log10().floor() as i32).clamp(0, 4) as usize;
        trim(format!("{v:.digits$}"))
    } else {
        format!("{v:.1e}")
    }
}

/// A tick on a linear axis spanning `span`: as many decimals as a fifth of the span needs, so
/// neighbouring ticks never read the same; an exponent beyond 10^5.
pub(super) fn tick_linear(v: f64, span: f64) -> String {
    if v.abs() >= 1e5 {
        return format!("{v:.1e}");
    }
    let step = (span / 5.0).abs();
    let decimals = if step > 0.0 && step.is_finite() {
        (-step.log10()).ceil().clamp(0.0, 8.0) as usize
    } else {
        2
    };
    let s = trim(format!("{v:.decimals$}"));
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

fn trim(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn draw_panel(panel: &Panel, area: &Area, style: &FigureStyle) -> std::result::Result<(), String> {
    let (plot, bar) = match &panel.colour_bar {
        Some(_) => {
            let w = area.dim_in_pixel().0;
            let (p, b) = area.split_horizontally(w - colour_bar_px(style));
            (p, Some(b))
        }
        None => (area.clone(), None),
    };
    let x = panel
        .x_range
        .clone()
        .unwrap_or_else(|| range(&panel.lines, |p| p.0, panel.log_log));
    let y = range(&panel.lines, |p| p.1, panel.log_log);
    let mut builder = ChartBuilder::on(&plot);
    if !panel.title.is_empty() {
        builder.caption(&panel.title, (style.font_family.as_str(), style.title_px()));
    }
    builder
        .margin(style.px(3.0))
        .margin_right(style.px(if bar.is_some() { 2.0 } else { 6.0 }))
        .x_label_area_size(style.px(style.font_pt * 2.6))
        .y_label_area_size(style.px(style.font_pt * 4.4));
    if panel.log_log {
        let chart = builder
            .build_cartesian_2d(x.log_scale(), y.log_scale())
            .map_err(|e| e.to_string())?;
        finish(chart, panel, style, None, &|p| p.0 > 0.0 && p.1 > 0.0)?;
    } else if let Some(names) = &panel.x_categories {
        let n = names.len().max(1);
        let keys: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let spans = Some((1.0, y.end - y.start));
        let chart = builder
            .build_cartesian_2d(Ticked::new(-0.5..n as f64 - 0.5, keys), y)
            .map_err(|e| e.to_string())?;
        finish(chart, panel, style, spans, &|_| true)?;
    } else {
        let spans = Some((x.end - x.start, y.end - y.start));
        let chart = builder
            .build_cartesian_2d(x, y)
            .map_err(|e| e.to_string())?;
        finish(chart, panel, style, spans, &|_| true)?;
    }
    if let (Some(b), Some(cb)) = (bar, &panel.colour_bar) {
        colour_bar(&b, cb, style)?;
    }
    Ok(())
}

fn finish<'a, X, Y>(
    mut chart: ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>,
    panel: &Panel,
    style: &FigureStyle,
    spans: Option<(f64, f64)>,
    keep: &dyn Fn(&(f64, f64)) -> bool,
) -> std::result::Result<(), String>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let font = (style.font_family.as_str(), style.font_px());
    let names = panel.x_categories.clone();
    let x_fmt = move |v: &f64| match (&names, spans) {
        (Some(n), _) => n.get(v.round() as usize).cloned().unwrap_or_default(),
        (None, Some((sx, _))) => tick_linear(*v, sx),
        (None, None) => tick(*v),
    };
    let y_fmt = move |v: &f64| match spans {
        Some((_, sy)) => tick_linear(*v, sy),
        None => tick(*v),
    };
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .x_labels(6)
        .y_labels(5)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(font)
        .axis_desc_style(font)
        .light_line_style(BLACK.mix(0.06))
        .bold_line_style(BLACK.mix(0.15))
        .draw()
        .map_err(|e| e.to_string())?;
    // References first, then the rest in their order: what is compared sits on top.
    let ordered = panel
        .lines
        .iter()
        .filter(|l| l.reference)
        .chain(panel.lines.iter().filter(|l| !l.reference));
    for line in ordered {
        let pts: Vec<(f64, f64)> = line.points.iter().copied().filter(|p| keep(p)).collect();
        draw_line(&mut chart, line, pts, style)?;
    }
    Ok(())
}

/// Opacity of a reference line and of a band.
pub(super) const REFERENCE_ALPHA: f64 = 0.45;
/// Opacity of a band that is not a reference.
const BAND_ALPHA: f64 = 0.6;

fn draw_line<'a, X, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>,
    line: &Line,
    points: Vec<(f64, f64)>,
    style: &FigureStyle,
) -> std::result::Result<(), String>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let c = line.colour;
    let (alpha, width) = if line.reference {
        (REFERENCE_ALPHA, style.px(style.line_pt * 2.2))
    } else {
        (1.0, style.line_px())
    };
    let stroke = c.mix(alpha).stroke_width(width);
    let r = style.px(style.line_pt * 2.0);
    match line.kind {
        Kind::Shape(k) => {
            let r = r.max(2);
            let w = r / 2 + 1;
            let pts = points.into_iter();
            match k % 4 {
                0 => chart
                    .draw_series(pts.map(|p| Circle::new(p, r, c.filled())))
                    .map(|_| ()),
                1 => chart
                    .draw_series(pts.map(|p| TriangleMarker::new(p, r + r / 3, c.filled())))
                    .map(|_| ()),
                2 => chart
                    .draw_series(pts.map(|p| Cross::new(p, r, c.stroke_width(w))))
                    .map(|_| ()),
                _ => chart
                    .draw_series(pts.map(|p| Circle::new(p, r, c.stroke_width(w))))
                    .map(|_| ()),
            }
        }
        Kind::Band => {
            let a = if line.reference {
                REFERENCE_ALPHA
            } else {
                BAND_ALPHA
            };
            chart
                .draw_series(std::iter::once(Polygon::new(points, c.mix(a).filled())))
                .map(|_| ())
        }
        Kind::Dashed => {
            let (d, g) = (style.px(2.5), style.px(1.5));
            chart
                .draw_series(DashedLineSeries::new(points, d, g, stroke))
                .map(|_| ())
        }
        Kind::Solid => chart
            .draw_series(LineSeries::new(points, stroke))
            .map(|_| ()),
    }
    .map_err(|e| e.to_string())
}

/// Width of a colour bar with its ticks and label, canvas units.
pub(super) fn colour_bar_px(style: &FigureStyle) -> u32 {
    style.px(style.font_pt * 7.6)
}

/// A colour scale: a strip of the map from bottom to top, ticks and the label at its right.
pub(super) fn colour_bar(
    area: &Area,
    bar: &ColourBar,
    style: &FigureStyle,
) -> std::result::Result<(), String> {
    let font = (style.font_family.as_str(), style.font_px());
    let (lo, hi) = (bar.range.start, bar.range.end);
    let mut chart = ChartBuilder::on(area)
        .margin_top(style.px(style.title_pt * 1.8))
        .margin_bottom(style.px(style.font_pt * 2.6 + 3.0))
        .margin_left(style.px(1.0))
        .margin_right(style.px(style.font_pt * 0.6))
        .set_label_area_size(LabelAreaPosition::Right, style.px(style.font_pt * 4.6))
        .build_cartesian_2d(
            0.0..1.0,
            Ticked::new(lo..hi, bar.ticks.iter().map(|t| t.0).collect()),
        )
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(&bar.label)
        .y_label_formatter(&|v| {
            bar.ticks
                .iter()
                .min_by(|a, b| (a.0 - v).abs().total_cmp(&(b.0 - v).abs()))
                .map(|t| t.1.clone())
                .unwrap_or_default()
        })
        .label_style(font)
        .axis_desc_style(font)
        .draw()
        .map_err(|e| e.to_string())?;
    const STEPS: usize = 48;
    let cells = (0..STEPS).map(|i| {
        let (t0, t1) = (i as f64 / STEPS as f64, (i + 1) as f64 / STEPS as f64);
        let mid = 0.5 * (t0 + t1);
        Rectangle::new(
            [(0.0, lo + (hi - lo) * t0), (1.0, lo + (hi - lo) * t1)],
            (bar.map)(mid).filled(),
        )
    });
    chart.draw_series(cells).map_err(|e| e.to_string())?;
    Ok(())
}

/// A sequential colour map (viridis, five stops linearly blended) at `t` in `[0, 1]`.
pub fn viridis(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}
