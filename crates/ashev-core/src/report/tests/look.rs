//! How the figures look, checked in their files: the comparison of Figs 10-11 visible (references
//! drawn first and translucent, the variants compared with them opaque on top), every figure as SVG,
//! PDF and PNG, text of at least 7 pt at a journal's single column, no empty panel, and the figure
//! style file checked like other input.

use std::fs;
use std::path::Path;

use super::{scratch, study_results, texts};
use crate::report::{read, write, FigureStyle};

/// Every drawn series element (`polyline`, `polygon`) with its colour and opacity, and every panel
/// title, in document order: what is drawn over what.
#[derive(Debug, PartialEq)]
enum Mark {
    Title(String),
    Series { colour: String, opacity: f64 },
}

fn marks(svg: &str) -> Vec<Mark> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter_map(|n| match n.tag_name().name() {
            "text" => {
                let t = n.text().unwrap_or_default().trim();
                t.starts_with('(').then(|| Mark::Title(t.to_string()))
            }
            "polyline" | "polygon" => {
                let colour = n.attribute("stroke").or(n.attribute("fill"))?.to_string();
                let opacity = n.attribute("opacity").map_or(1.0, |o| o.parse().unwrap());
                Some(Mark::Series { colour, opacity })
            }
            _ => None,
        })
        .collect()
}

/// The palette's colour of variant `k` as plotters writes it.
fn hex(k: usize) -> String {
    FigureStyle::default().palette[k].to_uppercase()
}

#[test]
fn figs_10_and_11_draw_each_reference_first_and_translucent_and_its_variant_on_top() {
    let results = study_results("look");
    write(&results, None, &FigureStyle::default()).unwrap();
    let s = &read(&results).unwrap()[0];
    let order: Vec<&str> = s.variants.iter().map(|v| v.name.as_str()).collect();
    // The scenario's order and its declared pairs (bumpy_ece's `compare:`).
    assert_eq!(
        order,
        [
            "conventional_passive",
            "conventional_active",
            "hev_passive",
            "hev_active"
        ]
    );
    let figures = s.dir.join("figures");
    for name in ["fig10_bounce_acceleration", "fig11_pitch_acceleration"] {
        let svg = fs::read_to_string(figures.join(format!("{name}.svg"))).unwrap();
        let m = marks(&svg);
        let titles: Vec<&Mark> = m.iter().filter(|x| matches!(x, Mark::Title(_))).collect();
        // The whole run as bands, and two zoom windows.
        assert_eq!(titles.len(), 3, "{name}: {titles:?}");
        let panels: Vec<&[Mark]> = m
            .split(|x| matches!(x, Mark::Title(_)))
            // What comes before the first title is the legend's swatches.
            .skip(1)
            .collect();
        assert_eq!(panels.len(), 3, "{name}");
        for (i, panel) in panels.iter().enumerate() {
            let at = |k: usize| {
                panel.iter().enumerate().filter_map(move |(j, x)| match x {
                    Mark::Series { colour, opacity } if *colour == hex(k) => Some((j, *opacity)),
                    _ => None,
                })
            };
            // Pairs (reference, variant): conventional_passive/_active and hev_passive/_active.
            for (r, v) in [(0, 1), (2, 3)] {
                let refs: Vec<(usize, f64)> = at(r).collect();
                let vars: Vec<(usize, f64)> = at(v).collect();
                assert!(!refs.is_empty() && !vars.is_empty(), "{name} panel {i}");
                let last_ref = refs.iter().map(|x| x.0).max().unwrap();
                let first_var = vars.iter().map(|x| x.0).min().unwrap();
                assert!(
                    last_ref < first_var,
                    "{name} panel {i}: {order:?} drawn out of order"
                );
                assert!(
                    refs.iter().all(|x| x.1 < 0.5),
                    "{name} panel {i}: reference opaque"
                );
                assert!(
                    vars.iter().all(|x| x.1 > 0.5),
                    "{name} panel {i}: variant faint"
                );
            }
        }
        // The legend is above the panels: its entries come before the first panel's title.
        let t = texts(&svg);
        let first_title = t.iter().position(|x| x.starts_with("(a)")).unwrap();
        for v in &order {
            let at = t.iter().position(|x| x == v).unwrap();
            assert!(
                at < first_title,
                "{name}: legend entry {v} not above the panels"
            );
        }
    }
    fs::remove_dir_all(results.parent().unwrap()).unwrap();
}

/// `(width_mm, viewBox width)` of an SVG and every font size in it.
fn size_and_fonts(svg: &str) -> (f64, f64, Vec<f64>) {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let root = doc.root_element();
    let mm: f64 = root
        .attribute("width")
        .unwrap()
        .strip_suffix("mm")
        .unwrap()
        .parse()
        .unwrap();
    let vb: f64 = root
        .attribute("viewBox")
        .unwrap()
        .split(' ')
        .nth(2)
        .unwrap()
        .parse()
        .unwrap();
    let fonts = doc
        .descendants()
        .filter_map(|n| n.attribute("font-size"))
        .map(|f| f.trim_end_matches("px").parse().unwrap())
        .collect();
    (mm, vb, fonts)
}

/// The first page's `/MediaBox` width of a PDF, pt.
fn media_box_width_pt(pdf: &[u8]) -> f64 {
    let text = String::from_utf8_lossy(pdf);
    let at = text.find("/MediaBox [").expect("a page with a media box");
    let nums: Vec<f64> = text[at + 11..]
        .split(']')
        .next()
        .unwrap()
        .split_whitespace()
        .map(|n| n.parse().unwrap())
        .collect();
    nums[2] - nums[0]
}

#[test]
fn every_figure_is_svg_pdf_and_png_with_text_of_at_least_7_pt_at_single_column_width() {
    let results = study_results("formats");
    let w = write(&results, None, &FigureStyle::default()).unwrap();
    let svgs: Vec<&Path> = w
        .figures
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .map(|p| p.as_path())
        .collect();
    assert_eq!(svgs.len() * 3, w.figures.len());
    for svg_path in svgs {
        let svg = fs::read_to_string(svg_path).unwrap();
        let (mm, vb, fonts) = size_and_fonts(&svg);
        assert!(
            (mm - 85.0).abs() < 0.1,
            "{}: {mm} mm wide",
            svg_path.display()
        );
        assert!(!fonts.is_empty());
        // A font size in canvas units, at the figure's physical width, in points.
        let pt_per_unit = mm / vb * 72.0 / 25.4;
        for f in fonts {
            assert!(
                f * pt_per_unit >= 7.0 - 1e-9,
                "{}: {:.2} pt",
                svg_path.display(),
                f * pt_per_unit
            );
        }
        let pdf = fs::read(svg_path.with_extension("pdf")).unwrap();
        assert!(pdf.starts_with(b"%PDF-"));
        // The page is the figure's size, so the fonts above are the PDF's sizes.
        let width = media_box_width_pt(&pdf);
        assert!((width - mm * 72.0 / 25.4).abs() < 0.5, "{width} pt");
        let png = fs::read(svg_path.with_extension("png")).unwrap();
        assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"));
        let px = u32::from_be_bytes(png[16..20].try_into().unwrap()) as f64;
        // 300 dpi at the figure's width.
        assert!((px - mm / 25.4 * 300.0).abs() <= 2.0, "{px} px");
    }
    fs::remove_dir_all(results.parent().unwrap()).unwrap();
}

#[test]
fn a_powertrain_only_report_draws_no_road_panel_and_no_ride_figure() {
    let out = scratch("pt-only");
    let text = fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/pt_udds_hot.yaml"),
    )
    .unwrap();
    let file = out.join("pt.yaml");
    fs::write(
        &file,
        text.replace("simulation:\n", "simulation:\n  duration_s: 60.0\n"),
    )
    .unwrap();
    let s = crate::scenario::load(&file).unwrap();
    for v in &s.variants {
        let p = crate::sim::Prepared::new(&s.name, v, &s.base_dir).unwrap();
        let dir = out.join("results").join(&s.name).join(&v.name);
        crate::output::write_result_with(
            &dir,
            &[crate::output::Format::Summary, crate::output::Format::Csv],
            |sink| p.run(sink),
        )
        .unwrap();
    }
    let results = out.join("results");
    write(&results, None, &FigureStyle::default()).unwrap();
    let s = &read(&results).unwrap()[0];
    let (figs, _) = crate::report::scenario_figures(s, &FigureStyle::default()).unwrap();
    let cycle = figs
        .iter()
        .find(|f| f.name == "fig07_09_road_and_cycle")
        .unwrap();
    let t = texts(&cycle.svg);
    assert!(t.iter().any(|x| x.contains("speed (km/h)")), "{t:?}");
    assert!(
        !t.iter().any(|x| x.contains("road")),
        "an empty road panel: {t:?}"
    );
    for f in &figs {
        assert!(
            !f.name.starts_with("fig10") && !f.name.starts_with("fig11"),
            "{}",
            f.name
        );
    }
    fs::remove_dir_all(&out).unwrap();
}

#[test]
fn a_figure_style_file_sets_the_size_and_is_checked_with_its_line() {
    let dir = scratch("style");
    let p = dir.join("style.yaml");
    let s = FigureStyle::parse("width_mm: 175\nfont_pt: 9\npalette: ['#112233']\n", &p).unwrap();
    assert_eq!(s.width_mm, 175.0);
    assert_eq!(s.font_pt, 9.0);
    assert_eq!(s.width_px(), (175.0 / 25.4 * 72.0 * 4.0_f64).round() as u32);
    assert_eq!(s.panel_height_mm, FigureStyle::default().panel_height_mm);
    let e = FigureStyle::parse("font_pt: 7\nwidth_mm: 3\n", &p)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("style.yaml:2:") && e.contains("width_mm") && e.contains("[40, 400]"),
        "{e}"
    );
    let e = FigureStyle::parse("palette: ['#12345']\n", &p)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("style.yaml:1:") && e.contains("palette[0]"),
        "{e}"
    );
    let e = FigureStyle::parse("font_size: 8\n", &p)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("style.yaml:1:") && e.contains("font_size"),
        "{e}"
    );
    fs::remove_dir_all(&dir).unwrap();
}
