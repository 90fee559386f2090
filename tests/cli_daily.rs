//! `ashev run`'s table as a user reads it in a terminal: a sweep summarised per metric within 100
//! columns (checked against the sweep.csv it names), `--report` with `--formats none` for a sweep, and
//! the note beside a semi-active damper's energy.

use std::path::PathBuf;
use std::process::{Command, Output};

fn ashev(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ashev"))
        .args(args)
        .output()
        .expect("run ashev")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ashev-daily-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A value of the table (4 significant digits) is the value `exact` rounded.
fn close(shown: &str, exact: f64) -> bool {
    let v: f64 = shown.parse().unwrap_or(f64::NAN);
    (v - exact).abs() <= 5e-4 * exact.abs().max(1e-12)
}

/// Issue 35, acceptance 3: the shipped 36-run sweep with `--formats none --report` exits 0, prints no
/// line wider than 100 columns, and its fuel row's min, max, baseline and best run are those of the
/// sweep.csv it names (read here with the csv column of the fuel, not by the code that printed them).
#[test]
fn a_sweep_is_summarised_per_metric_within_100_columns() {
    let dir = scratch("sweep");
    let o = ashev(&[
        "run",
        "builtin:csky_sweep",
        "--formats",
        "none",
        "--report",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for line in stdout.lines() {
        assert!(line.chars().count() <= 100, "{line}");
    }
    assert!(dir.join("report.html").is_file());
    let csv = std::fs::read_to_string(dir.join("csky_sweep/sweep.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "powertrain.fuel_l_per_100km")
        .unwrap();
    let fuel: Vec<f64> = lines
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    assert_eq!(fuel.len(), 36);
    let min = fuel.iter().copied().fold(f64::INFINITY, f64::min);
    let max = fuel.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let best_row = 1 + fuel.iter().position(|f| *f == min).unwrap();
    let row: Vec<&str> = stdout
        .lines()
        .find(|l| l.starts_with("fuel [L/100km]"))
        .unwrap()
        .split_whitespace()
        .collect();
    // fuel [L/100km] MIN MAX BASELINE BEST row N
    assert!(close(row[2], min), "{row:?} {min}");
    assert!(close(row[3], max), "{row:?} {max}");
    assert!(close(row[4], fuel[0]), "{row:?} {}", fuel[0]);
    assert!(close(row[5], min), "{row:?}");
    assert_eq!(row[7], best_row.to_string(), "{row:?}");
    // The row named is listed with its variant and point (row 6: hev_active at the first gain, scale 1).
    let named = format!("row {best_row}: ");
    let listed = stdout.lines().find(|l| l.starts_with(&named)).unwrap();
    let csv_row = csv.lines().nth(best_row).unwrap();
    let mut fields = csv_row.split(',');
    let (variant, point) = (fields.next().unwrap(), fields.next().unwrap());
    assert_eq!(listed, format!("{named}{variant} at {point}"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--report` with `--formats none` on a scenario that is not a sweep says what it needs and why (exit 2,
/// nothing written).
#[test]
fn report_without_csv_names_the_scenario_that_is_not_a_sweep() {
    let dir = scratch("no-csv");
    let out = dir.join("out");
    let o = ashev(&[
        "run",
        "builtin:ride_bump",
        "--formats",
        "none",
        "--report",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("`ride_bump` (not a sweep)") && err.contains("add csv to --formats"),
        "{err}"
    );
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A semi-active damper's AS energy is 0 beside a nonzero mean power: the table says its valve power is
/// not modelled, once, under the block.
#[test]
fn a_semi_active_damper_is_noted_beside_its_energy() {
    let dir = scratch("semi");
    let file = dir.join("semi.yaml");
    std::fs::write(
        &file,
        "version: 1\nname: semi\nvehicle: {base: small_car}\nroad:\n  bumps: {height_m: 0.05}\n\
         cycle:\n  constant: {speed_kmh: 30, duration_s: 6}\nsimulation: {dt_s: 0.001}\n\
         variants:\n  - name: passive\n  - name: damper\n    suspension:\n      control:\n        \
         semi_active: {law: skyhook, c_sky_n_s_per_m: 2500.0, c_min_n_s_per_m: 300.0, c_max_n_s_per_m: 5000.0}\n",
    )
    .unwrap();
    let out = dir.join("out");
    let o = ashev(&[
        "run",
        file.to_str().unwrap(),
        "--formats",
        "none",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let notes: Vec<&str> = stdout.lines().filter(|l| l.starts_with("note: ")).collect();
    assert_eq!(notes.len(), 1, "{stdout}");
    assert!(
        notes[0].starts_with("note: damper: the semi-active damper's valve power is not modelled")
    );
    let summary = std::fs::read_to_string(out.join("semi/damper/summary.json")).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&summary).unwrap();
    assert_eq!(doc["active_suspension"]["energy_j"], 0.0);
    assert!(doc["active_suspension"]["mean_power_w"].as_f64().unwrap() < 0.0);
    std::fs::remove_dir_all(&dir).unwrap();
}
