//! One test per bug found and fixed (first found by the Python suite).

use ashev_core::scenario;
use ashev_core::sim::Prepared;
use ashev_core::Error;
use std::path::Path;

/// The refusal of loading `yaml` and building its variants (what a run needs).
fn error_of(yaml: &str, dir: &Path) -> Error {
    scenario::load_str(yaml, &dir.join("s.yaml"))
        .and_then(|s| Prepared::all(&s).map(|_| ()))
        .expect_err("must be refused")
}

#[test]
fn a_huge_spring_rate_is_refused_instead_of_hanging_the_eigen_analysis() {
    let yaml = "version: 1\nvehicle:\n  base: small_car\n  ride: {spring_stiffness_front_n_per_m: 1.0e308}\n\
                road: {flat: {}}\ncycle: {builtin: ece15}\n";
    let e = error_of(yaml, Path::new(".")).to_string();
    assert!(
        e.contains("vehicle.ride.spring_stiffness_front_n_per_m") && e.contains("got 1e308"),
        "{e}"
    );
}

#[test]
fn an_unknown_key_in_a_road_kind_is_named_once() {
    let yaml = "version: 1\nvehicle: {base: small_car}\nroad: {bumps: {heigth_m: 1}}\ncycle: {builtin: ece15}\n";
    let e = error_of(yaml, Path::new(".")).to_string();
    assert!(e.contains(": road.bumps.heigth_m: unknown field"), "{e}");
}

#[test]
fn a_bad_value_from_a_vehicle_file_is_reported_in_that_file() {
    let dir = std::env::temp_dir().join(format!("ashev-regress-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let car =
        ashev_core::resources::find(ashev_core::resources::ResourceKind::Vehicle, "small_car")
            .unwrap()
            .text
            .replace("track_width_m: 1.44", "track_width_m: -1.44");
    std::fs::write(dir.join("car.yaml"), &car).unwrap();
    let yaml = "version: 1\nvehicle:\n  base: car.yaml\n  ride: {sprung_mass_kg: 1300}\nroad: {flat: {}}\ncycle: {builtin: ece15}\n";
    let e = error_of(yaml, &dir);
    match &e {
        Error::Scenario {
            path, line, field, ..
        } => {
            assert!(path.ends_with("car.yaml"), "{e}");
            assert_eq!(field, "ride.track_width_m");
            let want = car
                .lines()
                .position(|l| l.contains("track_width_m"))
                .unwrap()
                + 1;
            assert_eq!(*line, Some(want), "{e}");
        }
        other => panic!("{other}"),
    }
    // A value the scenario overrides is still reported in the scenario.
    let yaml = yaml.replace("1300", "-1");
    let e = error_of(&yaml, &dir).to_string();
    assert!(
        e.contains("s.yaml:4:") && e.contains("vehicle.ride.sprung_mass_kg"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_step_the_wk_filter_cannot_take_is_refused_at_load_not_at_run_time() {
    // 4.2 ms passes the wheel-hop check (4.4 ms) but not the Wk filter's 4 ms limit.
    let yaml = "version: 1\nvehicle: {base: small_car}\nroad: {flat: {}}\ncycle: {builtin: ece15}\nsimulation: {dt_s: 0.0042}\n";
    let e = error_of(yaml, Path::new(".")).to_string();
    assert!(e.contains("simulation.dt_s"), "{e}");
}

#[test]
fn a_run_longer_than_its_cycle_is_refused() {
    let yaml = "version: 1\nvehicle: {base: small_car}\nroad: {flat: {}}\ncycle: {constant: {speed_kmh: 80, duration_s: 10}}\n\
                simulation: {duration_s: 20}\n";
    // Refused when the variant is loaded (issue 16), at the line and column of the key.
    let e = error_of(yaml, Path::new("")).to_string();
    assert!(
        e.starts_with("s.yaml:5:14: simulation.duration_s: must be in (0, 10]"),
        "{e}"
    );
}

#[test]
fn powertrain_every_n_steps_zero_is_refused() {
    let yaml =
        "version: 1\nvehicle: {base: small_car}\nroad: {flat: {}}\ncycle: {builtin: ece15}\n\
                simulation: {powertrain_every_n_steps: 0}\n";
    let e = error_of(yaml, Path::new(".")).to_string();
    assert!(
        e.contains("simulation.powertrain_every_n_steps") && e.contains("[1, 100000]"),
        "{e}"
    );
}

/// A drive-cycle CSV row after a comment line was reported at the comment's line: the csv crate's
/// record position is where it started looking, before the comments it skipped. Roads and cycles now
/// share one reader that takes the line of the record itself.
#[test]
fn a_bad_cycle_row_after_a_comment_names_its_own_line() {
    use ashev_core::cycle::{CycleKind, CycleSpec, DriveCycle};
    let dir = std::env::temp_dir().join(format!("ashev-regression-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("c.csv"),
        "time_s,speed_kmh\n0,0\n# a comment\n\n5,fast\n",
    )
    .unwrap();
    let spec = CycleSpec {
        kind: CycleKind::Csv {
            path: "c.csv".into(),
        },
        repeat: 1,
    };
    match DriveCycle::build(&spec, &dir) {
        Err(Error::Data { field, message, .. }) => {
            assert_eq!(field, "line 5, column speed_kmh");
            assert!(message.contains("fast"), "{message}");
        }
        other => panic!("expected a data error, got {other:?}"),
    }
    std::fs::remove_dir_all(dir).ok();
}
