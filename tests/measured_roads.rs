//! Issue 29: measured roads (CSV, samples) are never silently stretched, and a road CSV may name its
//! own columns, units and separator. A road shorter than the drive is refused naming both lengths
//! unless `past_end` says what follows, which the summary then names; a profile in millimetres with
//! other column names runs as the same profile in metres; a missing column or the wrong separator is
//! one located line, exit 2, nothing written.

use ashev_core::record::{MemorySink, Summary};
use ashev_core::scenario::{self, Scenario};
use ashev_core::sim::Prepared;
use ashev_core::Error;
use std::path::{Path, PathBuf};
use std::process::Command;

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ashev-measured-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Load and build every variant: the scenario, or the first refusal.
fn checked(yaml: &str, d: &Path) -> Result<Scenario, Error> {
    let s = scenario::load_str(yaml, &d.join("s.yaml"))?;
    Prepared::all(&s)?;
    Ok(s)
}

fn run(s: &Scenario) -> Summary {
    let v = &s.variants[0];
    let p = Prepared::new(&s.name, v, &s.base_dir).unwrap();
    p.run(&mut MemorySink::default()).unwrap()
}

/// A 100 m profile of 1-cos bumps (0.04 m high, 4 m long, every 20 m from 10 m) at 0.25 m spacing,
/// heights rounded to 1 µm (written with 6 decimals in metres, the same digits in mm).
fn bumpy_profile() -> Vec<(f64, f64)> {
    (0..=400)
        .map(|i| {
            let x = i as f64 * 0.25;
            let s = (x - 10.0).rem_euclid(20.0);
            let z = if x >= 10.0 && s < 4.0 {
                0.02 * (1.0 - (2.0 * std::f64::consts::PI * s / 4.0).cos())
            } else {
                0.0
            };
            (x, (z * 1e6).round() / 1e6)
        })
        .collect()
}

fn write_metres(d: &Path) {
    let mut t = String::from("distance_m,height_m\n");
    for (x, z) in bumpy_profile() {
        t.push_str(&format!("{x},{z:.6}\n"));
    }
    std::fs::write(d.join("road_m.csv"), t).unwrap();
}

const HEAD: &str = "version: 1\nvehicle: {base: small_car}\nsuspension: {mode: skyhook}\n";
/// ECE-15 drives 1018 m, far past a 100 m profile.
const ECE: &str = "cycle: {builtin: ece15}\n";

#[test]
fn a_100_m_road_on_a_longer_cycle_is_refused_with_both_lengths() {
    let d = dir("short");
    write_metres(&d);
    let yaml = format!("{HEAD}{ECE}road: {{csv: {{path: road_m.csv}}}}\n");
    let e = checked(&yaml, &d)
        .expect_err("a short road must be refused")
        .to_string();
    let at = format!(
        "{}:5:8: road.csv: the road ends at 100 m but the cycle drives ",
        d.join("s.yaml").display()
    );
    assert!(e.starts_with(&at), "{e}");
    assert!(e.contains("give past_end: repeat, hold or flat"), "{e}");
    // The cycle's distance, named: ECE-15 as built in drives 1018.3 m.
    let driven: f64 = e
        .split("the cycle drives ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap();
    assert_eq!(driven, 1018.3, "{e}");
    // Samples, too.
    let pts: Vec<(f64, f64)> = bumpy_profile();
    let xs: Vec<String> = pts.iter().map(|p| p.0.to_string()).collect();
    let zs: Vec<String> = pts.iter().map(|p| format!("{:.6}", p.1)).collect();
    let yaml = format!(
        "{HEAD}{ECE}road: {{samples: {{distance_m: [{}], height_m: [{}]}}}}\n",
        xs.join(", "),
        zs.join(", ")
    );
    let e = checked(&yaml, &d)
        .expect_err("short samples must be refused")
        .to_string();
    assert!(
        e.contains("road.samples: the road ends at 100 m but the cycle drives "),
        "{e}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn past_end_runs_the_short_road_and_the_summary_says_so() {
    let d = dir("past");
    write_metres(&d);
    let mut bounce = Vec::new();
    for past in ["repeat", "hold", "flat"] {
        let yaml = format!("{HEAD}{ECE}road: {{csv: {{path: road_m.csv, past_end: {past}}}}}\n");
        let s = checked(&yaml, &d).unwrap_or_else(|e| panic!("{past}: {e}"));
        let sum = run(&s);
        let run_json = serde_json::to_value(&sum).unwrap()["run"].to_string();
        assert!(
            run_json.contains(&format!("CSV road_m.csv, past its end: {past}")),
            "{past}: {run_json}"
        );
        bounce.push(sum.ride().bounce_acc_rms_m_per_s2);
    }
    // Repeated, the bumps go on over the whole drive; held or flat (the last height is 0 m: the same
    // road) the body is still after the first 100 m.
    assert!(bounce[0] > 2.0 * bounce[1], "{bounce:?}");
    assert_eq!(bounce[1], bounce[2], "{bounce:?}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_road_in_millimetres_with_its_own_columns_runs_as_the_same_road_in_metres() {
    let d = dir("mm");
    write_metres(&d);
    // The same digits, in mm, with the columns in another order, another name and a third column the
    // map does not name; separated by ';'.
    let mut t = String::from("# measured in mm\nz_mm;note;station\n");
    for (x, z) in bumpy_profile() {
        t.push_str(&format!("{:.3};7;{x}\n", z * 1000.0));
    }
    std::fs::write(d.join("road_mm.csv"), t).unwrap();
    let m = format!("{HEAD}{ECE}road: {{csv: {{path: road_m.csv, past_end: repeat}}}}\n");
    let mm = format!(
        "{HEAD}{ECE}road:\n  csv:\n    path: road_mm.csv\n    separator: ';'\n    past_end: repeat\n    \
         columns: {{distance: {{name: station}}, height: {{name: z_mm, unit: mm}}}}\n"
    );
    let (a, b) = (
        run(&checked(&m, &d).unwrap()),
        run(&checked(&mm, &d).unwrap()),
    );
    let (ja, jb) = (
        serde_json::to_value(&a).unwrap(),
        serde_json::to_value(&b).unwrap(),
    );
    let ride = |j: &serde_json::Value| j["ride"].as_object().unwrap().clone();
    let (ra, rb) = (ride(&ja), ride(&jb));
    assert!(a.ride().bounce_acc_rms_m_per_s2 > 0.1);
    // Every ride metric the same to 1e-9 relative: a height read in mm and divided by 1000 is within
    // one rounding (1e-16 relative) of the same decimal read in metres, not always bit-equal.
    assert_eq!(ra.len(), rb.len());
    for (k, va) in &ra {
        let (Some(x), Some(y)) = (va.as_f64(), rb[k].as_f64()) else {
            assert_eq!(va, &rb[k], "ride.{k}");
            continue;
        };
        assert!(
            (x - y).abs() <= 1e-9 * x.abs().max(1e-12),
            "ride.{k}: {x} vs {y}"
        );
    }
    std::fs::remove_dir_all(&d).unwrap();
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_ashev"))
}

/// One located line, exit 2, nothing written.
fn refused_by_the_cli(d: &Path, tag: &str, road: &str) -> String {
    let file = d.join(format!("{tag}.yaml"));
    std::fs::write(
        &file,
        format!("version: 1\nname: s\nvehicle: {{base: small_car}}\ncycle: {{constant: {{speed_kmh: 40, duration_s: 2}}}}\n{road}"),
    )
    .unwrap();
    let out = bin()
        .args(["run", "-q", "--out"])
        .arg(d.join("out"))
        .arg(&file)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{tag}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{tag}: {err}");
    assert!(!d.join("out").exists(), "{tag}: nothing written");
    err
}

#[test]
fn a_missing_column_or_the_wrong_separator_is_one_located_line_exit_2_nothing_written() {
    let d = dir("bad");
    std::fs::write(
        d.join("semi.csv"),
        "# a comment\ndistance_m;height_m\n0;0\n100;0\n",
    )
    .unwrap();
    std::fs::write(d.join("other.csv"), "x,z\n0,0\n100,0\n").unwrap();
    let e = refused_by_the_cli(&d, "sep", "road: {csv: {path: semi.csv}}\n");
    assert!(
        e.contains("semi.csv: header: the header is one field that splits at ';' into 2 (distance_m, height_m): the file looks separated by ';', not ','; set `separator: ';'`"),
        "{e}"
    );
    let e = refused_by_the_cli(
        &d,
        "missing",
        "road: {csv: {path: other.csv, columns: {distance: {name: x}, height: {name: height, unit: mm}}}}\n",
    );
    assert!(
        e.contains(
            "other.csv: header: no column 'height' (columns.height.name); found columns: x, z"
        ),
        "{e}"
    );
    // A cycle CSV split at ';' is named so too (cycles have no separator option: the advice says so).
    std::fs::write(d.join("cycle.csv"), "time_s;speed_kmh\n0;0\n10;20\n").unwrap();
    let yaml = "version: 1\nvehicle: {base: small_car}\ncycle: {csv: {path: cycle.csv}}\npowertrain: {conventional: {}}\n";
    let e = checked(yaml, &d)
        .expect_err("a ';' cycle must be refused")
        .to_string();
    assert!(
        e.contains("cycle.csv: header: the header is one field that splits at ';' into 2 (time_s, speed_kmh): the file looks separated by ';', not ','; a cycle CSV is separated by ','"),
        "{e}"
    );
    // A map that gives neither a height nor both tracks is refused at its line.
    let e = refused_by_the_cli(
        &d,
        "map",
        "road: {csv: {path: other.csv, columns: {distance: {name: x}, left: {name: z}}}}\n",
    );
    assert!(
        e.contains("road.csv.columns.height: needs height (both tracks), or left and right"),
        "{e}"
    );
    assert!(e.contains("map.yaml:5:"), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}

/// `ashev road` names the class an ISO 8608 road of a scenario was made as, per track, and refuses a
/// profile too short to classify: one line, exit 2.
#[test]
fn ashev_road_classifies_a_scenarios_iso_road_and_refuses_a_short_csv() {
    let d = dir("classify");
    let file = d.join("iso.yaml");
    std::fs::write(
        &file,
        "version: 1\nvehicle: {base: small_car}\nroad: {iso8608: {class: D, seed: 7}}\ncycle: {constant: {speed_kmh: 40, duration_s: 2}}\n",
    )
    .unwrap();
    let out = bin().args(["road", "--json"]).arg(&file).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 2, "{v}");
    for r in rows {
        assert_eq!(r["class"], "D", "{r}");
        let g = r["g_d_n0_m3"].as_f64().unwrap();
        assert!((g / 1024e-6 - 1.0).abs() < 0.1, "{r}");
    }
    // 30 m sampled every 0.05 m: 601 points.
    std::fs::write(
        d.join("short.csv"),
        "distance_m,height_m\n0,0\n10,0.01\n30,0\n",
    )
    .unwrap();
    let out = bin().arg("road").arg(d.join("short.csv")).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("profile: needs at least 1024 points"), "{err}");
    std::fs::remove_dir_all(&d).unwrap();
}
