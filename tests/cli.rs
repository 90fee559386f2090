//! The `ashev` command as a user meets it: results written, and bad input refused with a one-line error
//! that names the file, the field (with line and column) and the allowed range, with nothing written.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn ashev(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ashev"))
        .args(args)
        .output()
        .expect("run ashev")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ashev-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const GOOD: &str = "version: 1
vehicle:
  base: small_car
road:
  bumps: {height_m: 0.05}
cycle:
  constant: {speed_kmh: 30, duration_s: 2}
simulation:
  dt_s: 0.001
";

/// Runs `ashev run` on `yaml` and checks it is refused: exit 2, one line on stderr holding every one of
/// `needles`, no output folder.
fn refused(name: &str, yaml: &str, needles: &[&str]) {
    let dir = scratch(name);
    let file = dir.join("scenario.yaml");
    std::fs::write(&file, yaml).unwrap();
    let out = dir.join("out");
    let o = ashev(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{name}: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{name}: not one line: {err}"
    );
    assert!(
        err.contains(file.to_str().unwrap()),
        "{name}: file not named: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "{name}: `{n}` missing from: {err}");
    }
    assert!(!err.contains("panicked"), "{name}: {err}");
    assert!(!out.exists(), "{name}: output folder created");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unknown_key_is_refused_with_its_line_and_column() {
    let yaml = GOOD.replace("  dt_s: 0.001\n", "  dt_s: 0.001\n  dtt_s: 0.002\n");
    refused(
        "unknown",
        &yaml,
        &[":10:3:", "simulation.dtt_s", "unknown field", "dt_s"],
    );
}

#[test]
fn a_negative_mass_is_refused_with_the_allowed_range() {
    let yaml = GOOD.replace(
        "  base: small_car\n",
        "  base: small_car\n  ride:\n    sprung_mass_kg: -1200\n",
    );
    refused(
        "mass",
        &yaml,
        &[
            ":5:5:",
            "vehicle.ride.sprung_mass_kg",
            "[50, 100000] kg",
            "-1200",
        ],
    );
}

#[test]
fn zero_and_non_finite_steps_are_refused() {
    refused(
        "dt0",
        &GOOD.replace("dt_s: 0.001", "dt_s: 0"),
        &[":9:3:", "simulation.dt_s", "(0, 1] s"],
    );
    refused(
        "dtnan",
        &GOOD.replace("dt_s: 0.001", "dt_s: .nan"),
        &["simulation.dt_s", "(0, 1] s", "NaN"],
    );
    refused(
        "dtinf",
        &GOOD.replace("dt_s: 0.001", "dt_s: .inf"),
        &["simulation.dt_s", "(0, 1] s"],
    );
}

#[test]
fn a_step_too_large_for_the_wheel_hop_mode_is_refused() {
    refused(
        "dtbig",
        &GOOD.replace("dt_s: 0.001", "dt_s: 0.01"),
        &[":9:3:", "simulation.dt_s", "wheel-hop", "Hz"],
    );
}

#[test]
fn a_bad_variant_is_reported_and_the_others_still_run() {
    let dir = scratch("variant");
    let file = dir.join("scenario.yaml");
    let yaml = format!(
        "{GOOD}variants:\n  - name: a\n  - name: b\n    suspension: {{c_sky_n_s_per_m: -3}}\n"
    );
    std::fs::write(&file, yaml).unwrap();
    let out = dir.join("out");
    let o = ashev(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--formats",
        "none",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    for n in [
        "variant `b`",
        ":13:",
        "variants[1].suspension.c_sky_n_s_per_m",
        "[0, 1000000] N s/m",
        "1 of 2",
    ] {
        assert!(err.contains(n), "`{n}` missing from: {err}");
    }
    assert!(
        out.join("scenario/a/summary.json").is_file(),
        "the good variant is written"
    );
    assert!(!out.join("scenario/b").exists(), "the bad variant is not");
    // `validate` is strict: the whole file is refused.
    let o = ashev(&["validate", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn summaries_are_byte_identical_for_any_thread_count_and_variant_order() {
    let dir = scratch("determinism");
    let scenario = repo().join("scenarios/bumpy_ece.yaml");
    let text = std::fs::read_to_string(&scenario).unwrap();
    // The same file with its variants in reverse order (each variant is 3-4 lines after `variants:`).
    let (head, tail) = text.split_once("variants:\n").unwrap();
    let mut blocks: Vec<String> = Vec::new();
    for line in tail.lines() {
        if line.starts_with("  - ") {
            blocks.push(String::new());
        }
        let b = blocks.last_mut().unwrap();
        b.push_str(line);
        b.push('\n');
    }
    blocks.reverse();
    let reversed = dir.join("bumpy_ece.yaml");
    std::fs::write(&reversed, format!("{head}variants:\n{}", blocks.concat())).unwrap();
    let mut runs = Vec::new();
    for (file, threads) in [(&scenario, "1"), (&scenario, "2"), (&reversed, "2")] {
        let out = dir.join(format!("out-{threads}-{}", runs.len()));
        let o = ashev(&[
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--threads",
            threads,
            "-q",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        runs.push(out);
    }
    for variant in [
        "conventional_passive",
        "conventional_active",
        "hev_passive",
        "hev_active",
    ] {
        let read = |d: &PathBuf, f: &str| {
            std::fs::read(d.join("bumpy_ece").join(variant).join(f)).unwrap()
        };
        let first = read(&runs[0], "summary.json");
        for r in &runs[1..] {
            assert!(
                first == read(r, "summary.json"),
                "{variant}: summary differs in {}",
                r.display()
            );
            assert!(
                read(&runs[0], "channels.csv") == read(r, "channels.csv"),
                "{variant}: channels differ"
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_missing_file_is_refused() {
    let dir = scratch("missing");
    let out = dir.join("out");
    let missing = dir.join("nope.yaml");
    let o = ashev(&[
        "run",
        missing.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("nope.yaml"), "{err}");
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn run_writes_summary_and_channels_with_units() {
    let dir = scratch("run");
    let out = dir.join("out");
    let scenario = repo().join("scenarios/ride_bump.yaml");
    let o = ashev(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The Table-3 block: the scenario, then its variants as columns (issue 17).
    let header = stdout.lines().next().unwrap_or_default();
    assert!(
        header.starts_with("ride_bump") && header.contains("passive") && header.contains("active"),
        "{stdout}"
    );
    for variant in ["passive", "active"] {
        let d = out.join("ride_bump").join(variant);
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap())
                .unwrap();
        for key in [
            "ride.bounce_acc_rms_m_per_s2",
            "ride.pitch_acc_rms_rad_per_s2",
            "ride.roll_acc_rms_rad_per_s2",
            "ride.iso2631_wk_rms_m_per_s2",
            "ride.tyre_contact_loss_s",
            "active_suspension.energy_j",
            "active_suspension.mean_power_w",
            "active_suspension.mean_positive_power_w",
            "active_suspension.peak_power_w",
        ] {
            let (section, field) = key.split_once('.').unwrap();
            assert!(
                summary[section][field].is_number(),
                "{variant}: {key} missing"
            );
        }
        let csv = std::fs::read_to_string(d.join("channels.csv")).unwrap();
        let header = csv.lines().next().unwrap();
        assert!(header.starts_with("time_s,speed_m_per_s,"), "{header}");
        // 30 s at 1 ms, every 10th step, plus t = 0.
        assert_eq!(csv.lines().count(), 1 + 3001);
    }
    // Nothing but the two finished folders and the scenario's comparison (its order and baseline, for
    // the report): no staging leftovers.
    let mut entries: Vec<String> = std::fs::read_dir(out.join("ride_bump"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    entries.sort();
    assert_eq!(entries, ["active", "comparison.json", "passive"]);
    // validate and list work too.
    assert!(ashev(&["validate", scenario.to_str().unwrap()])
        .status
        .success());
    let list = String::from_utf8_lossy(&ashev(&["list"]).stdout).to_string();
    assert!(
        list.contains("ece15") && list.contains("small_car"),
        "{list}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_same_scenario_twice_is_refused_before_anything_runs() {
    let dir = scratch("twice");
    let file = dir.join("scenario.yaml");
    std::fs::write(&file, GOOD).unwrap();
    let out = dir.join("out");
    let f = file.to_str().unwrap();
    let o = ashev(&["run", f, f, "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("given twice"), "{err}");
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 13, acceptance 1: both shipped sweeps write their sweep.csv with every point (hand-counted:
/// 18 points x 2 variants, 15 points x 4 variants), and `--formats none` writes no per-run folders.
#[test]
fn the_shipped_sweeps_write_sweep_csv_with_every_point() {
    let dir = scratch("sweeps");
    let o = ashev(&[
        "run",
        repo().join("scenarios/csky_sweep.yaml").to_str().unwrap(),
        repo()
            .join("scenarios/road_class_sweep.yaml")
            .to_str()
            .unwrap(),
        "--formats",
        "none",
        "--out",
        dir.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for (name, runs, first) in [
        (
            "csky_sweep",
            36,
            "conventional_active,c_sky_n_s_per_m_500--active_spring_scale_0p5,500,0.5,",
        ),
        (
            "road_class_sweep",
            60,
            "conventional_passive,class_A--speed_kmh_40,A,40,",
        ),
    ] {
        let text = std::fs::read_to_string(dir.join(name).join("sweep.csv")).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 1 + runs, "{name}");
        assert!(lines[1].starts_with(first), "{name}: {}", lines[1]);
        // No run failed (the error column is empty) and no per-run folder was written.
        assert!(lines[1..].iter().all(|l| l.ends_with(',')), "{name}");
        let entries: Vec<_> = std::fs::read_dir(dir.join(name)).unwrap().collect();
        assert_eq!(entries.len(), 1, "{name}: only sweep.csv");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A bad axis stops the run before anything is written, exit 2, located.
#[test]
fn a_bad_sweep_axis_is_refused_before_anything_runs() {
    let yaml = format!(
        "{GOOD}suspension: {{mode: skyhook}}\nsweep:\n  axes:\n    suspension.c_sky_n_s_per_m: {{linspace: {{start: 1, stop: 2, num: 0}}}}\n"
    );
    refused(
        "bad-sweep",
        &yaml,
        &[
            "scenario.yaml:13:",
            "sweep.axes.suspension.c_sky_n_s_per_m.linspace",
            "num must be an integer in [1, 100000], got 0",
        ],
    );
}

/// GOOD with a passive and an active variant, and `compare_yaml` after them.
fn compared(compare_yaml: &str) -> String {
    format!(
        "{GOOD}variants:\n  - name: passive\n  - name: active\n    suspension: {{mode: skyhook}}\n{compare_yaml}"
    )
}

#[test]
fn a_comparison_naming_an_unknown_variant_is_refused_at_its_line() {
    refused(
        "compare-baseline",
        &compared("compare:\n  baseline: nope\n"),
        &[
            ":15:",
            "compare.baseline",
            "`nope` is not a variant",
            "passive, active",
        ],
    );
    refused(
        "compare-pair",
        &compared("compare:\n  pairs: {active: nope}\n"),
        &[":15:", "compare.pairs.active", "`nope` is not a variant"],
    );
    refused(
        "compare-key",
        &compared("compare:\n  base: passive\n"),
        &["compare", "baseline"],
    );
}

#[test]
fn the_table_follows_the_declared_baseline_and_csv_and_json_name_metrics_by_summary_path() {
    let dir = scratch("table-forms");
    // The shipped bump (passive, active; 30 s), the active variant declared the baseline.
    let shipped = std::fs::read_to_string(repo().join("scenarios/ride_bump.yaml")).unwrap();
    let file = dir.join("s.yaml");
    std::fs::write(&file, format!("{shipped}compare:\n  baseline: active\n")).unwrap();
    let out = dir.join("out");
    let run = |form: &str| {
        let o = ashev(&[
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--formats",
            "none",
            "--table",
            form,
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (csv, err) = run("csv");
    assert!(err.contains("results written"), "{err}");
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("scenario,metric,label,variant,value,reference,delta_pct")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let bounce: Vec<&Vec<&str>> = rows
        .iter()
        .filter(|r| r[1] == "ride.bounce_acc_rms_m_per_s2")
        .collect();
    // The file's variant order; passive measured against the declared baseline, which has no Δ %.
    assert_eq!(bounce.len(), 2);
    assert_eq!((bounce[0][3], bounce[0][5]), ("passive", "active"));
    assert_eq!(
        (bounce[1][3], bounce[1][5], bounce[1][6]),
        ("active", "", "")
    );
    assert_eq!(bounce[0][2], "bounce acc RMS");
    let (p, a): (f64, f64) = (bounce[0][4].parse().unwrap(), bounce[1][4].parse().unwrap());
    let d: f64 = bounce[0][6].parse().unwrap();
    assert!((d - 100.0 * (p - a) / a.abs()).abs() < 1e-9, "{d}");
    // The AS energy as the summary holds it (J), not in the table's kJ.
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("ride_bump/active/summary.json")).unwrap(),
    )
    .unwrap();
    let energy = rows
        .iter()
        .find(|r| r[1] == "active_suspension.energy_j" && r[3] == "active")
        .unwrap();
    assert_eq!(
        energy[4].parse::<f64>().unwrap(),
        summary["active_suspension"]["energy_j"].as_f64().unwrap()
    );

    let (json, _) = run("json");
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(doc[0]["variants"], serde_json::json!(["passive", "active"]));
    assert_eq!(doc[0]["references"], serde_json::json!(["active", null]));
    let metrics = doc[0]["metrics"].as_array().unwrap();
    assert!(metrics
        .iter()
        .any(|m| m["metric"] == "ride.iso2631_wk_rms_m_per_s2" && m["label"] == "ISO 2631 Wk RMS"));

    // Markdown is a table only: the "results written" line goes to standard error.
    let (md, err) = run("markdown");
    assert!(!md.contains("results written"), "{md}");
    assert!(err.contains("results written"), "{err}");
    assert!(
        md.starts_with("| ride_bump | passive | Δ % | active |"),
        "{md}"
    );
    assert!(md.contains("Δ %: against active"), "{md}");
    std::fs::remove_dir_all(&dir).unwrap();
}
