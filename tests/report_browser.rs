//! The report as a reader meets it: `ashev run --report` on the study's bumpy road (cut to 30 s), then a
//! real headless Chromium opens `report.html` from file://. Its DOM holds Table 3 and every figure, and
//! its screenshot (1400 px wide) is not blank. The screenshot is kept under
//! `target/tmp/report-browser/`.
//!
//! Needs Chromium (`chromium` on PATH, or its path in `CHROMIUM`): `tests/all.sh` installs it and runs
//! this test; plain `cargo test` lists it as ignored. The sweep's report (`--formats none --report`,
//! only `sweep.csv`) needs no browser and always runs.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn chromium() -> String {
    std::env::var("CHROMIUM").unwrap_or_else(|_| "chromium".into())
}

/// Chromium's output for `args` on the page at `url`.
fn browser(args: &[&str], url: &str) -> std::process::Output {
    Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
        ])
        .args(args)
        .arg(url)
        .output()
        .unwrap_or_else(|e| panic!("cannot start `{}` ({e}): install chromium", chromium()))
}

#[test]
#[ignore = "needs chromium: tests/all.sh installs it and runs this test"]
fn the_report_opens_in_a_real_browser_with_its_table_and_every_figure() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("report-browser");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(repo().join("scenarios/bumpy_ece.yaml")).unwrap();
    let scenario = dir.join("bumpy_ece.yaml");
    std::fs::write(
        &scenario,
        // Cut to 30 s (the first bumps), without the HEV's zero-ΔSOC iteration: the first 30 s of
        // ECE-15 have no start SOC that ends where it began to the study's 1e-6, and the report does
        // not need one.
        text.replace("  dt_s: 0.001\n", "  dt_s: 0.001\n  duration_s: 30.0\n")
            .replace(
                "    simulation:\n      soc_balance: {tolerance: 1.0e-6, max_runs: 12}\n",
                "",
            ),
    )
    .unwrap();
    let out = dir.join("results");
    let run = Command::new(env!("CARGO_BIN_EXE_ashev"))
        .args(["run", "--report", "-q", "--formats", "csv", "--out"])
        .arg(&out)
        .arg(&scenario)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let html = out.join("report.html");
    let files: Vec<PathBuf> = std::fs::read_dir(out.join("bumpy_ece/figures"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    let figures: Vec<String> = files
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(figures.len(), 8, "{figures:?}");
    // Each figure also as PDF and PNG.
    assert_eq!(files.len(), 3 * figures.len(), "{files:?}");
    let url = format!("file://{}", html.canonicalize().unwrap().display());

    let dom = browser(&["--dump-dom"], &url);
    let dom = String::from_utf8_lossy(&dom.stdout);
    assert!(
        dom.contains("id=\"table3-bumpy_ece\""),
        "no Table 3 in the DOM"
    );
    assert!(dom.contains("ISO 2631 Wk RMS"), "Table 3 has no rows");
    for f in &figures {
        assert!(
            dom.contains(&format!("id=\"bumpy_ece-{f}\"")),
            "figure {f} not in the DOM"
        );
    }
    assert_eq!(dom.matches("<svg").count(), figures.len());

    let shot = dir.join("report.png");
    let r = browser(
        &[
            &format!("--screenshot={}", shot.display()),
            "--window-size=1400,2400",
        ],
        &url,
    );
    assert!(
        shot.is_file(),
        "no screenshot: {}",
        String::from_utf8_lossy(&r.stderr)
    );
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&shot).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = info.color_type.samples();
    assert!(channels >= 3, "{:?}", info.color_type);
    let luma: Vec<f64> = buf[..info.buffer_size()]
        .chunks(channels)
        .map(|p| 0.299 * p[0] as f64 + 0.587 * p[1] as f64 + 0.114 * p[2] as f64)
        .collect();
    let mean = luma.iter().sum::<f64>() / luma.len() as f64;
    let var = luma.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / luma.len() as f64;
    // A blank page has variance 0; text, lines and the map's bands give hundreds.
    assert!(
        var > 100.0,
        "the screenshot looks blank: luminance variance {var:.1}"
    );
    assert!(
        mean > 100.0,
        "the screenshot is mostly dark: mean luminance {mean:.1}"
    );
}

#[test]
fn report_refuses_a_folder_without_results_naming_it() {
    let dir = std::env::temp_dir().join(format!("ashev-report-empty-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let r = Command::new(env!("CARGO_BIN_EXE_ashev"))
        .arg("report")
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        err.contains(&dir.display().to_string()) && err.contains("no results"),
        "{err}"
    );
    assert!(!dir.join("report.html").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn run_report_needs_the_csv_channels() {
    let r = Command::new(env!("CARGO_BIN_EXE_ashev"))
        .args([
            "run",
            "--report",
            "--formats",
            "mcap",
            "--out",
            "/nonexistent/never",
        ])
        .arg(repo().join("scenarios/ride_bump.yaml"))
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("--report needs the CSV channels"));
}

/// The contents of every `<text>` element of an SVG whose opening tag satisfies `tag`.
fn svg_texts(svg: &str, tag: impl Fn(&str) -> bool) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let (open, rest) = t.split_once('>')?;
            let body = rest.split("</text>").next()?;
            tag(open).then(|| body.trim().to_string())
        })
        .collect()
}

#[test]
fn a_sweep_report_from_sweep_csv_alone_shows_classes_speed_colour_and_units() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("report-sweep");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(repo().join("scenarios/road_class_sweep.yaml")).unwrap();
    let scenario = dir.join("road_class_sweep.yaml");
    // The shipped sweep (classes A-E x 40, 60, 80 km/h, four variants) cut to 4 s a run.
    let cut = text.replace("duration_s: 195.0", "duration_s: 4.0");
    assert_ne!(cut, text, "the sweep's duration is where this test cuts it");
    std::fs::write(&scenario, cut).unwrap();
    let out = dir.join("results");
    let run = Command::new(env!("CARGO_BIN_EXE_ashev"))
        .args(["run", "--formats", "none", "--report", "-q", "--out"])
        .arg(&out)
        .arg(&scenario)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let figures = out.join("road_class_sweep/figures");
    let svgs: Vec<PathBuf> = std::fs::read_dir(&figures)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    assert!(!svgs.is_empty());
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    // The start SOC (one value for every HEV run, none for the conventional car) is listed, not drawn.
    assert!(
        html.contains("Not drawn, the same in every run of the sweep"),
        "no list of constant metrics"
    );
    assert!(
        !svgs
            .iter()
            .any(|p| p.to_string_lossy().contains("soc_start")),
        "{svgs:?}"
    );
    for p in &svgs {
        let svg = std::fs::read_to_string(p).unwrap();
        let all = svg_texts(&svg, |_| true);
        let name = p.file_name().unwrap().to_string_lossy();
        if !name.contains("pareto") {
            // The class axis as categories A-E, no half-class ticks.
            for c in ["A", "B", "C", "D", "E"] {
                assert!(all.iter().any(|t| t == c), "{name}: class {c} missing");
            }
            assert!(!all.iter().any(|t| t == "0.5" || t == "1.5"), "{name}");
            assert!(
                all.iter().any(|t| t == "ISO 8608 road class (A-H)"),
                "{name}"
            );
        }
        // The speed as the points' colour, its bar labelled with its unit and its three values.
        assert!(
            all.iter().any(|t| t == "constant speed (km/h)"),
            "{name}: {all:?}"
        );
        for v in ["40", "60", "80"] {
            assert!(
                all.iter().any(|t| t == v),
                "{name}: speed {v} not on the colour bar"
            );
        }
        // Every axis label (the rotated y labels, the colour bar's, and the x label under the plot)
        // names its unit in parentheses.
        let rotated = svg_texts(&svg, |open| open.contains("rotate("));
        assert!(rotated.len() >= 2, "{name}: {rotated:?}");
        for l in &rotated {
            assert!(
                l.ends_with(')') && l.contains(" ("),
                "{name}: axis label `{l}` has no unit"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
