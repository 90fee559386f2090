//! A figure's legend: one strip above its panels (never on the data), an entry per distinct label with
//! a swatch drawn as its series is (line, dashed line, band, point; a reference wide and translucent),
//! the entries laid out in rows that fit the figure's width.

use plotters::prelude::*;

use super::chart::{Area, Kind, Line, REFERENCE_ALPHA};
use super::style::FigureStyle;

/// One legend entry.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    label: String,
    kind: Kind,
    colour: RGBColor,
    reference: bool,
}

/// The distinct labels of `lines` in order of first appearance.
pub fn entries<'a>(lines: impl Iterator<Item = &'a Line>) -> Vec<Entry> {
    let mut out: Vec<Entry> = Vec::new();
    for l in lines {
        // A variant drawn as a band and as a line (a whole run and its zoom windows) shows its line.
        if let Some(e) = out.iter_mut().find(|e| e.label == l.label) {
            if e.kind == Kind::Band && l.kind == Kind::Solid {
                e.kind = Kind::Solid;
            }
            continue;
        }
        if !l.label.is_empty() {
            out.push(Entry {
                label: l.label.clone(),
                kind: l.kind,
                colour: l.colour,
                reference: l.reference,
            });
        }
    }
    out
}

/// Estimated width of `text` at `font_px` (a sans-serif's mean advance is about 0.55 em).
fn text_px(text: &str, font_px: u32) -> u32 {
    (text.chars().count() as f64 * 0.56 * font_px as f64).ceil() as u32
}

fn swatch_px(style: &FigureStyle) -> u32 {
    style.px(style.font_pt * 2.2)
}

/// The rows of entries (indices) that fit `width`.
fn rows(entries: &[Entry], width: u32, style: &FigureStyle) -> Vec<Vec<usize>> {
    let f = style.font_px();
    let pad = style.px(style.font_pt * 1.2);
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = width;
    for (i, e) in entries.iter().enumerate() {
        let w = swatch_px(style) + f / 3 + text_px(&e.label, f) + pad;
        if used + w > width.saturating_sub(2 * pad) && !rows.last().is_some_and(Vec::is_empty) {
            rows.push(Vec::new());
            used = 0;
        }
        if let Some(r) = rows.last_mut() {
            r.push(i);
        }
        used += w;
    }
    rows
}

fn row_px(style: &FigureStyle) -> u32 {
    style.px(style.font_pt * 1.45)
}

/// Height of the strip, canvas units (a small margin when there is nothing to list).
pub fn height(entries: &[Entry], width: u32, style: &FigureStyle) -> u32 {
    let n = rows(entries, width, style).len() as u32;
    style.px(2.0) + n * row_px(style)
}

/// Draw the strip on `area`.
pub fn draw(area: &Area, entries: &[Entry], style: &FigureStyle) -> Result<(), String> {
    let (width, _) = area.dim_in_pixel();
    let f = style.font_px();
    let font = (style.font_family.as_str(), f)
        .into_font()
        .color(&BLACK)
        .pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Left,
            plotters::style::text_anchor::VPos::Center,
        ));
    let pad = style.px(style.font_pt * 1.2);
    let sw = swatch_px(style);
    for (r, row) in rows(entries, width, style).iter().enumerate() {
        let y = (style.px(1.0) + r as u32 * row_px(style) + row_px(style) / 2) as i32;
        let mut x = pad as i32;
        for &i in row {
            let e = &entries[i];
            swatch(area, e, (x, y), sw, style)?;
            let tx = x + sw as i32 + (f / 3) as i32;
            area.draw(&Text::new(e.label.clone(), (tx, y), font.clone()))
                .map_err(|e| e.to_string())?;
            x = tx + text_px(&e.label, f) as i32 + pad as i32;
        }
    }
    Ok(())
}

fn swatch(
    area: &Area,
    e: &Entry,
    (x, y): (i32, i32),
    w: u32,
    style: &FigureStyle,
) -> Result<(), String> {
    let w = w as i32;
    let alpha = if e.reference { REFERENCE_ALPHA } else { 1.0 };
    let width = if e.reference {
        style.px(style.line_pt * 2.2)
    } else {
        style.line_px().max(style.px(0.9))
    };
    let c = e.colour;
    let h = (style.font_px() / 3) as i32;
    match e.kind {
        Kind::Solid => area.draw(&PathElement::new(
            vec![(x, y), (x + w, y)],
            c.mix(alpha).stroke_width(width),
        )),
        Kind::Dashed => {
            let seg = w / 5;
            (0..3).try_for_each(|k| {
                let x0 = x + 2 * k * seg;
                area.draw(&PathElement::new(
                    vec![(x0, y), (x0 + seg, y)],
                    c.mix(alpha).stroke_width(width),
                ))
            })
        }
        Kind::Band => area.draw(&Rectangle::new(
            [(x, y - h), (x + w, y + h)],
            c.mix(if e.reference { REFERENCE_ALPHA } else { 0.6 })
                .filled(),
        )),
        Kind::Shape(k) => {
            let (p, r) = ((x + w / 2, y), style.px(style.line_pt * 2.0).max(2));
            let sw = r / 2 + 1;
            match k % 4 {
                0 => area.draw(&Circle::new(p, r, c.filled())),
                1 => area.draw(&TriangleMarker::new(p, r + r / 3, c.filled())),
                2 => area.draw(&Cross::new(p, r, c.stroke_width(sw))),
                _ => area.draw(&Circle::new(p, r, c.stroke_width(sw))),
            }
        }
    }
    .map_err(|e| e.to_string())
}
