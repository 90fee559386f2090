//! The report as a reader meets it: `ashev run --report` on the study's bumpy road (cut to 20 s), then a
//! real headless Chromium opens `report.html` from file://. Its DOM holds Table 3 and every figure, and
//! its screenshot is not blank. The screenshot is kept under `target/tmp/report-browser/`.
//!
//! Needs Chromium (`chromium` on PATH, or its path in `CHROMIUM`): `tests/all.sh` installs it and runs
//! this test; plain `cargo test` lists it as ignored.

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
        // Cut to 20 s, without the HEV's zero-ΔSOC iteration: the first 20 s of ECE-15 have no start SOC
        // that ends where it began to the study's 1e-6, and the report does not need one.
        text.replace("  dt_s: 0.001\n", "  dt_s: 0.001\n  duration_s: 20.0\n")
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
    let figures: Vec<String> = std::fs::read_dir(out.join("bumpy_ece/figures"))
        .unwrap()
        .map(|e| {
            e.unwrap()
                .path()
                .file_stem()
                .unwrap()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    assert_eq!(figures.len(), 8, "{figures:?}");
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
            "--window-size=1000,2400",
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
