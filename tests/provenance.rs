//! Every result says what made it (issue 31): each variant folder holds `scenario.yaml` (that variant as a
//! scenario file of its own, which `ashev run` turns back into the same `summary.json`, byte for byte) and
//! `provenance.json` (version, git commit, platform); `ashev perf` and `ashev run` into one `--out` keep
//! each other's files.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn ashev_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ashev"))
        .current_dir(cwd)
        .args(args)
        .output()
        .expect("run ashev")
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ashev-prov-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ok(o: &Output) {
    assert!(
        o.status.success(),
        "exit {:?}\n{}",
        o.status.code(),
        String::from_utf8_lossy(&o.stderr)
    );
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The variant folders under `out` (`OUT/<scenario>/<variant>/`), sorted.
fn variant_dirs(out: &Path) -> Vec<PathBuf> {
    let mut dirs = Vec::new();
    for s in std::fs::read_dir(out).unwrap().flatten() {
        if !s.path().is_dir() {
            continue;
        }
        for v in std::fs::read_dir(s.path()).unwrap().flatten() {
            if v.path().is_dir() && v.path().join("summary.json").is_file() {
                dirs.push(v.path());
            }
        }
    }
    dirs.sort();
    dirs
}

/// Runs each folder's `scenario.yaml` from an unrelated working directory into a second output and
/// checks the summary comes back byte for byte, in the same `<scenario>/<variant>/` place.
fn reruns_byte_for_byte(first: &Path, name: &str) {
    let dirs = variant_dirs(first);
    assert!(!dirs.is_empty(), "no results in {}", first.display());
    for dir in dirs {
        let again = scratch(&format!("{name}-again"));
        let elsewhere = scratch(&format!("{name}-cwd"));
        let file = dir.join("scenario.yaml");
        let o = ashev_in(
            &elsewhere,
            &[
                "run",
                file.to_str().unwrap(),
                "--out",
                again.to_str().unwrap(),
                "--formats",
                "none",
                "--quiet",
            ],
        );
        ok(&o);
        let rel = dir.strip_prefix(first).unwrap();
        assert_eq!(
            read(&again.join(rel).join("summary.json")),
            read(&dir.join("summary.json")),
            "{}: the summary of scenario.yaml differs",
            rel.display()
        );
        let _ = std::fs::remove_dir_all(&again);
        let _ = std::fs::remove_dir_all(&elsewhere);
    }
}

/// Shipped scenarios with a road, a conventional car, an HEV balanced to zero ΔSOC (bumpy_ece) and
/// several variants: every folder's scenario.yaml reproduces its summary.
#[test]
fn scenario_yaml_reproduces_the_summary_of_shipped_runs() {
    let out = scratch("shipped");
    let o = ashev_in(
        &repo(),
        &[
            "run",
            "scenarios/ride_bump.yaml",
            "scenarios/pt_udds_hot.yaml",
            "builtin:bumpy_ece",
            "--out",
            out.to_str().unwrap(),
            "--formats",
            "none",
            "--quiet",
        ],
    );
    ok(&o);
    assert_eq!(variant_dirs(&out).len(), 2 + 2 + 4);
    reruns_byte_for_byte(&out, "shipped");
    let _ = std::fs::remove_dir_all(&out);
}

/// A sweep point (its variant named after the point) and data files named relative to the scenario: the
/// point's scenario.yaml runs from anywhere and gives the same summary.
#[test]
fn scenario_yaml_of_a_sweep_point_with_relative_files_reruns() {
    let dir = scratch("relative");
    std::fs::create_dir_all(dir.join("data")).unwrap();
    std::fs::copy(
        repo().join("maps/vehicles/small_car.yaml"),
        dir.join("data/car.yaml"),
    )
    .unwrap();
    std::fs::write(
        dir.join("sweep.yaml"),
        "version: 1\nname: rel\nvehicle: {base: data/car.yaml}\nroad: {bumps: {height_m: 0.03}}\n\
         cycle: {constant: {speed_kmh: 30, duration_s: 3}}\nsuspension: {mode: skyhook}\n\
         sweep:\n  axes:\n    suspension.c_sky_n_s_per_m: [1000, 3000]\n",
    )
    .unwrap();
    let out = scratch("relative-out");
    let o = ashev_in(
        &dir,
        &[
            "run",
            "sweep.yaml",
            "--out",
            out.to_str().unwrap(),
            "--formats",
            "csv",
            "--quiet",
        ],
    );
    ok(&o);
    assert_eq!(variant_dirs(&out).len(), 2);
    let yaml = read(&variant_dirs(&out)[0].join("scenario.yaml"));
    let car = dir.join("data/car.yaml");
    assert!(
        yaml.contains(&format!("base: {}", car.display())),
        "the vehicle file is named by its absolute path:\n{yaml}"
    );
    reruns_byte_for_byte(&out, "relative");
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&dir);
}

/// provenance.json: the package version, the commit `git rev-parse HEAD` gives for this checkout (or
/// "unknown" where the sources are not a git checkout) and the platform.
#[test]
fn provenance_json_names_version_commit_and_platform() {
    let out = scratch("provenance");
    ok(&ashev_in(
        &repo(),
        &[
            "run",
            "builtin:ride_bump",
            "--out",
            out.to_str().unwrap(),
            "--formats",
            "none",
            "--quiet",
        ],
    ));
    let p: serde_json::Value =
        serde_json::from_str(&read(&out.join("ride_bump/active/provenance.json"))).unwrap();
    assert_eq!(p["ashev_version"], env!("CARGO_PKG_VERSION"));
    let head = Command::new("git")
        .args(["rev-parse", "HEAD"])
        .current_dir(repo())
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    let expected = head.unwrap_or_else(|| "unknown".to_string());
    assert_eq!(p["git_commit"], expected.as_str());
    assert_eq!(p["platform"]["os"], std::env::consts::OS);
    assert_eq!(p["platform"]["arch"], std::env::consts::ARCH);
    let _ = std::fs::remove_dir_all(&out);
}

/// `ashev perf` then `ashev run` into one `--out`, and the other way round: both results stay.
#[test]
fn perf_and_run_into_one_out_keep_each_other() {
    for order in [["perf", "run"], ["run", "perf"]] {
        let out = scratch(&format!("{}-{}", order[0], order[1]));
        for cmd in order {
            ok(&ashev_in(
                &repo(),
                &[
                    cmd,
                    "scenarios/pt_udds_hot.yaml",
                    "--out",
                    out.to_str().unwrap(),
                    "--quiet",
                ],
            ));
        }
        for variant in ["conventional", "hev"] {
            let perf = out.join(format!("pt_udds_hot/{variant}.performance.json"));
            let j: serde_json::Value = serde_json::from_str(&read(&perf)).unwrap();
            assert!(
                j["pngv"]["all"].is_boolean(),
                "{order:?}: {}",
                perf.display()
            );
            let run = out.join(format!("pt_udds_hot/{variant}"));
            for f in ["summary.json", "scenario.yaml", "provenance.json"] {
                assert!(run.join(f).is_file(), "{order:?}: {variant}/{f} is missing");
            }
        }
        let _ = std::fs::remove_dir_all(&out);
    }
}
