//! The figures' style: physical size (mm), font sizes (pt), line widths (pt) and palette, by default
//! for a journal's single column (85 mm wide, text at 8 pt), or read from a user's YAML file
//! (`ashev report --figure-style FILE`, `ashev run --report --figure-style FILE`). Unknown keys and
//! values out of range are refused with the file, line and column.
//!
//! Figures are drawn on a canvas of [`PX_PER_PT`] units per typographic point, and the SVG's `width` and
//! `height` are written in millimetres, so the PDF page is the style's size and every font size in it
//! is the style's size in points.

use std::path::Path;

use plotters::style::RGBColor;
use serde::Deserialize;

use crate::error::{Error, Result};

/// Canvas units per point (1/72 in): fine enough that plotters' integer coordinates do not show.
pub const PX_PER_PT: f64 = 4.0;
/// Plotters' font size over the `font-size` it writes (its SVG backend writes `size / 1.24`): a
/// font asked of plotters at `1.24 s` comes out at `s`.
const PLOTTERS_FONT: f64 = 1.24;
/// Points per millimetre.
const PT_PER_MM: f64 = 72.0 / 25.4;

/// The style of every figure of a report.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FigureStyle {
    /// Figure width, mm (85: a journal's single column; 175: a full page width).
    pub width_mm: f64,
    /// Height of one panel, mm (a figure stacks its panels and adds its legend above).
    pub panel_height_mm: f64,
    /// Font families, in order of preference (CSS `font-family`).
    pub font_family: String,
    /// Size of tick labels, axis labels and legend, pt.
    pub font_pt: f64,
    /// Size of panel titles, pt.
    pub title_pt: f64,
    /// Width of a data line, pt.
    pub line_pt: f64,
    /// The variants' colours, `#rrggbb`, in the scenario's variant order (repeated past the end).
    pub palette: Vec<String>,
}

impl Default for FigureStyle {
    fn default() -> Self {
        Self {
            width_mm: 85.0,
            panel_height_mm: 52.0,
            font_family: "DejaVu Sans, Liberation Sans, Arial, sans-serif".into(),
            font_pt: 7.5,
            title_pt: 8.0,
            line_pt: 0.6,
            // Okabe-Ito: distinct for colour-blind readers and in greyscale print.
            palette: [
                "#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9", "#000000",
                "#f0e442",
            ]
            .map(String::from)
            .to_vec(),
        }
    }
}

/// Allowed ranges: `(key, low, high, unit)`.
const RANGES: [(&str, f64, f64, &str); 5] = [
    ("width_mm", 40.0, 400.0, "mm"),
    ("panel_height_mm", 20.0, 300.0, "mm"),
    ("font_pt", 5.0, 24.0, "pt"),
    ("title_pt", 5.0, 30.0, "pt"),
    ("line_pt", 0.1, 5.0, "pt"),
];

impl FigureStyle {
    /// Read and check a style file (YAML, keys of [`FigureStyle`], every key optional).
    pub fn load(path: &Path) -> Result<Self> {
        let text = crate::input::read_text(path, crate::input::FileKind::Scenario)?;
        Self::parse(&text, path)
    }

    /// Parse and check style text; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Self> {
        let at = |key: &str, message: String| {
            let pos = crate::scenario::locate::locate(text, key);
            Error::Scenario {
                path: path.to_path_buf(),
                line: pos.map(|p| p.0),
                column: pos.map(|p| p.1),
                field: key.into(),
                message,
            }
        };
        let style: FigureStyle = if text.trim().is_empty() {
            Self::default()
        } else {
            serde_yaml::from_str(text).map_err(|e| {
                let loc = e.location();
                Error::Scenario {
                    path: path.to_path_buf(),
                    line: loc.as_ref().map(|l| l.line()),
                    column: loc.as_ref().map(|l| l.column()),
                    field: String::new(),
                    message: format!(
                        "not a figure style ({e}); keys: width_mm, panel_height_mm, font_family, \
                         font_pt, title_pt, line_pt, palette"
                    ),
                }
            })?
        };
        for (key, lo, hi, unit) in RANGES {
            let v = style.value(key);
            if !(lo..=hi).contains(&v) {
                return Err(at(key, format!("must be in [{lo}, {hi}] {unit}, got {v}")));
            }
        }
        if style.font_family.trim().is_empty() {
            return Err(at("font_family", "must name a font family".into()));
        }
        if style.palette.is_empty() {
            return Err(at("palette", "must hold at least one colour".into()));
        }
        for (i, c) in style.palette.iter().enumerate() {
            if parse_hex(c).is_none() {
                return Err(at(
                    &format!("palette[{i}]"),
                    format!("must be a colour `#rrggbb`, got `{c}`"),
                ));
            }
        }
        Ok(style)
    }

    fn value(&self, key: &str) -> f64 {
        match key {
            "width_mm" => self.width_mm,
            "panel_height_mm" => self.panel_height_mm,
            "font_pt" => self.font_pt,
            "title_pt" => self.title_pt,
            _ => self.line_pt,
        }
    }

    /// Canvas units of `pt` points, at least 1.
    pub fn px(&self, pt: f64) -> u32 {
        (pt * PX_PER_PT).round().max(1.0) as u32
    }

    /// Canvas units of `mm` millimetres.
    pub fn px_mm(&self, mm: f64) -> u32 {
        self.px(mm * PT_PER_MM)
    }

    /// Canvas width.
    pub fn width_px(&self) -> u32 {
        self.px_mm(self.width_mm)
    }

    /// Canvas height of one panel.
    pub fn panel_px(&self) -> u32 {
        self.px_mm(self.panel_height_mm)
    }

    /// Font size of labels as plotters takes it (written as `font_pt` in canvas units).
    pub fn font_px(&self) -> u32 {
        (self.font_pt * PX_PER_PT * PLOTTERS_FONT).ceil() as u32
    }

    /// Font size of titles as plotters takes it (written as `title_pt` in canvas units).
    pub fn title_px(&self) -> u32 {
        (self.title_pt * PX_PER_PT * PLOTTERS_FONT).ceil() as u32
    }

    /// Width of a data line, canvas units.
    pub fn line_px(&self) -> u32 {
        self.px(self.line_pt)
    }

    /// The colour of the `k`-th variant.
    pub fn colour(&self, k: usize) -> RGBColor {
        parse_hex(&self.palette[k % self.palette.len()]).unwrap_or(RGBColor(0, 0, 0))
    }

    /// The canvas's physical size as the SVG's `width` and `height` attributes.
    pub fn physical(&self, w_px: u32, h_px: u32) -> (String, String) {
        let mm = |px: u32| px as f64 / PX_PER_PT / PT_PER_MM;
        (format!("{:.2}mm", mm(w_px)), format!("{:.2}mm", mm(h_px)))
    }
}

/// `#rrggbb` as a colour.
fn parse_hex(s: &str) -> Option<RGBColor> {
    let h = s.strip_prefix('#')?;
    if h.len() != 6 || !h.is_ascii() {
        return None;
    }
    let c = |i: usize| u8::from_str_radix(&h[i..i + 2], 16).ok();
    Some(RGBColor(c(0)?, c(2)?, c(4)?))
}
