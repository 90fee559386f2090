//! A figure's SVG as PDF (vector, its text as text in the embedded fonts, the page the SVG's physical
//! size) with svg2pdf, and as PNG at [`PNG_DPI`] with resvg; both parse the SVG with usvg against the
//! system's fonts (fontdb), the generic `sans-serif` resolved to the first of DejaVu Sans, Liberation
//! Sans or Arial that is installed.

use std::sync::{Arc, OnceLock};

use crate::error::{Error, Result};

/// Resolution of the PNG files, dots per inch.
pub const PNG_DPI: f32 = 300.0;
/// usvg's CSS pixel: 1/96 in.
const CSS_DPI: f32 = 96.0;

fn fonts() -> Arc<svg2pdf::usvg::fontdb::Database> {
    static DB: OnceLock<Arc<svg2pdf::usvg::fontdb::Database>> = OnceLock::new();
    DB.get_or_init(|| {
        let mut db = svg2pdf::usvg::fontdb::Database::new();
        db.load_system_fonts();
        let installed = |f: &str| {
            db.faces()
                .any(|face| face.families.iter().any(|(n, _)| n == f))
        };
        if let Some(f) = ["DejaVu Sans", "Liberation Sans", "Arial"]
            .into_iter()
            .find(|f| installed(f))
        {
            db.set_sans_serif_family(f);
        }
        Arc::new(db)
    })
    .clone()
}

fn bad(figure: &str, what: &str, e: impl std::fmt::Display) -> Error {
    Error::Data {
        file: figure.into(),
        field: String::new(),
        message: format!("could not write the figure as {what}: {e}"),
    }
}

/// The PDF of the SVG `svg` of figure `figure` (for errors).
pub fn pdf(figure: &str, svg: &str) -> Result<Vec<u8>> {
    use svg2pdf::usvg;
    let options = usvg::Options {
        fontdb: fonts(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options).map_err(|e| bad(figure, "PDF", e))?;
    let page = svg2pdf::PageOptions { dpi: CSS_DPI };
    svg2pdf::to_pdf(&tree, svg2pdf::ConversionOptions::default(), page)
        .map_err(|e| bad(figure, "PDF", e))
}

/// The PNG at [`PNG_DPI`] of the SVG `svg` of figure `figure` (for errors).
pub fn png(figure: &str, svg: &str) -> Result<Vec<u8>> {
    use resvg::{tiny_skia, usvg};
    let db = fonts();
    let options = usvg::Options {
        fontdb: Arc::new((*db).clone()),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options).map_err(|e| bad(figure, "PNG", e))?;
    let scale = PNG_DPI / CSS_DPI;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .ok_or_else(|| bad(figure, "PNG", "the figure has no size"))?;
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| bad(figure, "PNG", "the figure is too large"))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(|e| bad(figure, "PNG", e))
}
