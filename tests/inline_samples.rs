//! Cycles and roads written in the scenario as samples (`cycle: {samples: ...}`, `road: {samples:
//! ...}`, what Python sets from numpy arrays): the same run as the same samples from a CSV file (the
//! second method), and every bad sample refused at its line and column, as a CSV's bad cell is.

use ashev_core::record::{MemorySink, Summary};
use ashev_core::scenario::{self, Scenario};
use ashev_core::sim::Prepared;
use ashev_core::Error;
use std::path::{Path, PathBuf};

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ashev-samples-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn load(yaml: &str, d: &Path) -> Scenario {
    scenario::load_str(yaml, &d.join("s.yaml")).unwrap_or_else(|e| panic!("{e}"))
}

fn run(s: &Scenario) -> Summary {
    let v = &s.variants[0];
    let p = Prepared::new(&s.name, v, &s.base_dir).unwrap();
    p.run(&mut MemorySink::default()).unwrap()
}

/// The summary's numbers (without `run`, which names the cycle and the road as given).
fn numbers(s: &Summary) -> String {
    let mut v = serde_json::to_value(s).unwrap();
    v.as_object_mut().unwrap().remove("run");
    v.to_string()
}

fn yaml_list(v: &[String]) -> String {
    format!("[{}]", v.join(", "))
}

/// The built-in UDDS (a CSV of time_s and speed_mph in maps/cycles) written into the scenario as
/// samples runs as the built-in does, to the last bit; the car is the conventional one (fuel, the
/// engine's states, the emissions all depend on every sample).
#[test]
fn a_cycle_written_as_samples_runs_as_the_same_cycle_from_its_csv() {
    let csv = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/cycles/udds.csv"),
    )
    .unwrap();
    let mut rows = csv
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    let header: Vec<&str> = rows.next().unwrap().split(',').map(str::trim).collect();
    let cols: Vec<Vec<String>> = rows
        .map(|l| l.split(',').map(|c| c.trim().to_string()).collect())
        .collect();
    let at = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let speed_col = header.iter().position(|h| h.starts_with("speed_")).unwrap();
    let t: Vec<String> = cols.iter().map(|r| r[at("time_s")].clone()).collect();
    let v: Vec<String> = cols.iter().map(|r| r[speed_col].clone()).collect();
    assert!(t.len() > 1000, "{}", t.len());
    let d = dir("cycle");
    let tail = "powertrain: {conventional: {}}\nsimulation: {dt_s: 1.0}\n";
    let builtin = load(
        &format!("version: 1\nvehicle: {{base: small_car}}\ncycle: {{builtin: udds}}\n{tail}"),
        &d,
    );
    let inline = load(
        &format!(
            "version: 1\nvehicle: {{base: small_car}}\ncycle:\n  samples:\n    time_s: {}\n    {}: {}\n{tail}",
            yaml_list(&t),
            header[speed_col],
            yaml_list(&v)
        ),
        &d,
    );
    let (a, b) = (run(&builtin), run(&inline));
    assert!(a.powertrain.is_some());
    assert_eq!(numbers(&a), numbers(&b));
    std::fs::remove_dir_all(&d).unwrap();
}

/// A road written as points runs as the same points from a road CSV, for one profile on both tracks
/// and for a left and a right one.
#[test]
fn a_road_written_as_samples_runs_as_the_same_road_from_a_csv() {
    let d = dir("road");
    let x: Vec<f64> = (0..200).map(|i| i as f64 * 0.5).collect();
    let left: Vec<f64> = x.iter().map(|x| 0.02 * (x * 0.7).sin().powi(2)).collect();
    let right: Vec<f64> = x.iter().map(|x| 0.015 * (x * 0.3).sin().powi(2)).collect();
    let s = |v: &[f64]| v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>();
    let head = "version: 1\nvehicle: {base: small_car}\ncycle: {constant: {speed_kmh: 40, duration_s: 8}}\nsuspension: {mode: skyhook}\n";
    let mut one = String::from("distance_m,height_m\n");
    let mut two = String::from("distance_m,left_m,right_m\n");
    for i in 0..x.len() {
        one.push_str(&format!("{:?},{:?}\n", x[i], left[i]));
        two.push_str(&format!("{:?},{:?},{:?}\n", x[i], left[i], right[i]));
    }
    std::fs::write(d.join("one.csv"), one).unwrap();
    std::fs::write(d.join("two.csv"), two).unwrap();
    let cases = [
        (
            "one.csv",
            format!(
                "distance_m: {}, height_m: {}",
                yaml_list(&s(&x)),
                yaml_list(&s(&left))
            ),
        ),
        (
            "two.csv",
            format!(
                "distance_m: {}, left_m: {}, right_m: {}",
                yaml_list(&s(&x)),
                yaml_list(&s(&left)),
                yaml_list(&s(&right))
            ),
        ),
    ];
    for (file, samples) in cases {
        let from_csv = load(&format!("{head}road: {{csv: {{path: {file}}}}}\n"), &d);
        let inline = load(&format!("{head}road: {{samples: {{{samples}}}}}\n"), &d);
        let (a, b) = (run(&from_csv), run(&inline));
        assert!(a.ride().bounce_acc_rms_m_per_s2 > 0.0, "{file}");
        assert_eq!(numbers(&a), numbers(&b), "{file}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

/// Every bad sample is refused when the file is loaded, at its line and column, naming the sample
/// and the allowed range (the CSV reader's bounds: 300 km/h, 0.5 m, ...).
#[test]
fn bad_samples_are_refused_at_their_line() {
    let head = "version: 1\nvehicle: {base: small_car}\n";
    let ride = "suspension: {mode: passive}\ncycle: {constant: {speed_kmh: 40, duration_s: 5}}\n";
    let cases = [
        (
            format!("{head}cycle:\n  samples:\n    time_s: [0, 10, 20]\n    speed_kmh: [0, 400, 0]\n"),
            (6, "cycle.samples.speed_kmh[1]", "at most 300 km/h"),
        ),
        (
            format!("{head}cycle:\n  samples:\n    time_s: [0, 10, 10]\n    speed_kmh: [0, 40, 0]\n"),
            (5, "cycle.samples.time_s[2]", "strictly increasing"),
        ),
        (
            format!("{head}cycle:\n  samples:\n    time_s: [1, 10]\n    speed_kmh: [0, 40]\n"),
            (5, "cycle.samples.time_s[0]", "first sample must be at 0 s"),
        ),
        (
            format!("{head}cycle:\n  samples:\n    time_s: [0, 10, 20]\n    speed_kmh: [0, 40]\n"),
            (6, "cycle.samples.speed_kmh", "as many samples as time_s (3), got 2"),
        ),
        (
            format!("{head}cycle:\n  samples:\n    time_s: [0, 10]\n    speed_kmh: [0, 4]\n    speed_mph: [0, 4]\n"),
            (6, "cycle.samples.speed_kmh", "exactly one of speed_kmh, speed_m_per_s, speed_mph"),
        ),
        (
            format!("{head}{ride}road:\n  samples:\n    distance_m: [0, 5, 10]\n    height_m: [0, 2.0, 0]\n"),
            (8, "road.samples.height_m[1]", "must be in [-0.5, 0.5] m"),
        ),
        (
            format!("{head}{ride}road:\n  samples:\n    distance_m: [0, 5, 4]\n    height_m: [0, 0.1, 0]\n"),
            (7, "road.samples.distance_m[2]", "strictly increasing"),
        ),
        (
            format!("{head}{ride}road:\n  samples:\n    distance_m: [0, 5]\n    left_m: [0, 0.1]\n"),
            (6, "road.samples.height_m", "needs height_m (both tracks), or left_m and right_m"),
        ),
    ];
    for (yaml, (line, field, hint)) in cases {
        // A cycle alone simulates nothing: the conventional car, after the lines counted.
        let yaml = format!("{yaml}powertrain: {{conventional: {{}}}}\n");
        let built = scenario::load_str(&yaml, Path::new("s.yaml"))
            .and_then(|s| Prepared::all(&s).map(|_| ()));
        match built {
            Err(Error::Scenario {
                line: l,
                field: f,
                message,
                ..
            }) => {
                assert_eq!((l, f.as_str()), (Some(line), field), "{message}\n{yaml}");
                assert!(message.contains(hint), "{message}");
            }
            other => panic!("{yaml}: {other:?}"),
        }
    }
}
