//! Whole-run checks on shipped and purpose-built scenarios: equilibrium at rest, tyre lift-off, the
//! active suspension's effect, and determinism.

use ashev_core::record::{MemorySink, NullSink, Summary, BASE_CHANNELS, RIDE_CHANNELS};
use ashev_core::scenario::{self, Scenario};
use ashev_core::sim::Prepared;
use std::path::{Path, PathBuf};

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name)
}

fn load_text(yaml: &str) -> Scenario {
    scenario::load_str(yaml, Path::new("inline.yaml")).unwrap_or_else(|e| panic!("{e}"))
}

fn run_variant(s: &Scenario, variant: &str) -> (Summary, MemorySink) {
    let v = s.variants.iter().find(|v| v.name == variant).unwrap();
    let p = Prepared::new(&s.name, v, &s.base_dir).unwrap();
    let mut sink = MemorySink::default();
    let summary = p.run(&mut sink).unwrap();
    (summary, sink)
}

fn column<'a>(sink: &'a MemorySink, name: &str) -> &'a [f64] {
    sink.column(name)
        .unwrap_or_else(|| panic!("no channel {name}"))
}

#[test]
fn a_car_at_rest_on_a_flat_road_stays_exactly_at_rest() {
    let s = load_text(
        "version: 1\nvehicle: {base: small_car}\nroad: {flat: {}}\ncycle: {constant: {speed_kmh: 0, duration_s: 5}}\n\
         variants:\n  - {name: passive}\n  - {name: active, suspension: {mode: skyhook}}\n",
    );
    for variant in ["passive", "active"] {
        let (summary, sink) = run_variant(&s, variant);
        let ride = RIDE_CHANNELS.iter().map(|(name, _)| name);
        for name in BASE_CHANNELS
            .iter()
            .map(|(name, _)| name)
            .chain(ride)
            .filter(|c| **c != "time_s" && !c.starts_with("tyre_force"))
        {
            assert!(
                column(&sink, name).iter().all(|v| *v == 0.0),
                "{variant}: {name} moved"
            );
        }
        assert_eq!(summary.ride().bounce_acc_rms_m_per_s2, 0.0);
        assert_eq!(summary.active().energy_j, 0.0);
        assert_eq!(summary.ride().tyre_contact_loss_s, 0.0);
    }
}

#[test]
fn a_big_bump_lifts_a_wheel_and_the_tyre_force_never_goes_negative() {
    // 12 cm over 1 m at 50 km/h: the wheel is thrown off the road (static deflection is ~2 cm).
    let s = load_text(
        "version: 1\nvehicle: {base: small_car}\n\
         road: {bumps: {height_m: 0.12, length_m: 1.0, first_at_m: 10.0, count: 1, tracks: left}}\n\
         cycle: {constant: {speed_kmh: 50, duration_s: 3}}\nsimulation: {output_decimation: 1}\n",
    );
    let (summary, sink) = run_variant(&s, "base");
    assert!(
        summary.ride().tyre_contact_loss_s > 0.01,
        "contact loss {}",
        summary.ride().tyre_contact_loss_s
    );
    assert_eq!(summary.ride().tyre_force_min_n, 0.0);
    for c in [
        "tyre_force_fl_n",
        "tyre_force_fr_n",
        "tyre_force_rl_n",
        "tyre_force_rr_n",
    ] {
        assert!(column(&sink, c).iter().all(|v| *v >= 0.0), "{c} negative");
    }
    // The lift-off time in the summary is what the channels show (every step is output here).
    let dt = summary.run.dt_s;
    let fl = column(&sink, "tyre_force_fl_n");
    let rl = column(&sink, "tyre_force_rl_n");
    let off = fl
        .iter()
        .zip(rl)
        .skip(1)
        .filter(|(a, b)| **a <= 0.0 || **b <= 0.0)
        .count() as f64
        * dt;
    assert!((off - summary.ride().tyre_contact_loss_s).abs() < 1e-9);

    // A small bump keeps every tyre on the road.
    let s = load_text(
        "version: 1\nvehicle: {base: small_car}\n\
         road: {bumps: {height_m: 0.01, length_m: 5.0, first_at_m: 10.0, count: 1}}\n\
         cycle: {constant: {speed_kmh: 50, duration_s: 3}}\n",
    );
    let (summary, _) = run_variant(&s, "base");
    assert_eq!(summary.ride().tyre_contact_loss_s, 0.0);
    assert!(summary.ride().tyre_force_min_n > 0.0);
}

#[test]
fn skyhook_lowers_bounce_and_pitch_on_the_shipped_bump_road() {
    let s = scenario::load(shipped("ride_bump.yaml")).unwrap();
    let (passive, _) = run_variant(&s, "passive");
    let (active, _) = run_variant(&s, "active");
    // Same road and speed in both variants.
    assert_eq!(passive.run.road, active.run.road);
    assert_eq!(passive.run.distance_m, active.run.distance_m);
    assert!(
        active.ride().bounce_acc_rms_m_per_s2 < 0.8 * passive.ride().bounce_acc_rms_m_per_s2,
        "bounce: active {} vs passive {}",
        active.ride().bounce_acc_rms_m_per_s2,
        passive.ride().bounce_acc_rms_m_per_s2
    );
    assert!(
        active.ride().pitch_acc_rms_rad_per_s2 < 0.8 * passive.ride().pitch_acc_rms_rad_per_s2,
        "pitch: active {} vs passive {}",
        active.ride().pitch_acc_rms_rad_per_s2,
        passive.ride().pitch_acc_rms_rad_per_s2
    );
    // The actuators draw power, and the passive car has none.
    let a = active.active();
    assert!(
        a.energy_j > 0.0
            && a.mean_positive_power_w > 0.0
            && a.peak_power_w > a.mean_positive_power_w
    );
    assert!(
        (a.energy_j - a.mean_positive_power_w * active.run.duration_s).abs() < 1e-6 * a.energy_j
    );
    assert_eq!(passive.active().energy_j, 0.0);
}

#[test]
fn the_shipped_scenarios_load_and_runs_are_deterministic() {
    for f in ["ride_bump.yaml", "ride_random_80.yaml"] {
        let s = scenario::load(shipped(f)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(s.variants.len(), 2, "{f}");
    }
    let s = scenario::load(shipped("ride_bump.yaml")).unwrap();
    let v = &s.variants[1];
    let p = Prepared::new(&s.name, v, &s.base_dir).unwrap();
    let a = ashev_core::output::summary_json(&p.run(&mut NullSink).unwrap());
    let b = ashev_core::output::summary_json(&p.run(&mut NullSink).unwrap());
    assert_eq!(a, b);
    assert!(!a.contains("null") && !a.contains("NaN"), "{a}");
}

#[test]
fn the_channels_end_with_the_last_step_whatever_the_decimation() {
    // 1.234 s at 1 ms is 1234 steps: decimation 100 writes steps 0, 100, ..., 1200 and then the last one.
    let s = load_text(
        "version: 1\nvehicle: {base: small_car}\nroad: {bumps: {}}\n\
         cycle: {constant: {speed_kmh: 30, duration_s: 1.234}}\nsimulation: {output_decimation: 100}\n",
    );
    let (summary, sink) = run_variant(&s, "base");
    let t = column(&sink, "time_s");
    assert_eq!(t.len(), 14, "rows {t:?}");
    assert!((t[12] - 1.2).abs() < 1e-12);
    assert!(
        (t[13] - summary.run.duration_s).abs() < 1e-12,
        "last row at {}",
        t[13]
    );
}

/// A Rust user makes a runnable variant without YAML: the `ride_bump` scenario's passive variant built
/// by hand gives the same summary, number for number, as the one loaded from scenarios/ride_bump.yaml.
#[test]
fn a_scenario_built_in_rust_runs_as_the_same_scenario_loaded_from_yaml() {
    use ashev_core::cycle::CycleSpec;
    use ashev_core::ride::SuspensionSpec;
    use ashev_core::road::{BumpTracks, BumpsSpec, RoadSpec};
    use ashev_core::scenario::{ScenarioBuilder, SimulationSpec, VehicleSelection};

    let built = ScenarioBuilder::new("ride_bump", VehicleSelection::new("small_car"))
        .description("Repeated 1-cos road humps at 40 km/h, passive vs skyhook")
        .road(RoadSpec::Bumps(BumpsSpec {
            height_m: 0.05,
            length_m: 5.0,
            spacing_m: 25.0,
            first_at_m: 25.0,
            count: None,
            tracks: BumpTracks::Both,
        }))
        .cycle(CycleSpec::constant(40.0, 30.0))
        .suspension(SuspensionSpec::default())
        .simulation(SimulationSpec {
            dt_s: 0.001,
            output_decimation: 10,
            ..SimulationSpec::default()
        })
        .variant("passive")
        .build()
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(built.name, "ride_bump");
    assert_eq!(built.variants.len(), 1);
    let loaded = scenario::load(shipped("ride_bump.yaml")).unwrap();
    let (from_rust, _) = run_variant(&built, "passive");
    let (from_yaml, _) = run_variant(&loaded, "passive");
    assert_eq!(from_rust, from_yaml);
}

/// The builder goes through the loader's checks (and its variant through the build's): a bad value is a
/// scenario error naming its field.
#[test]
fn a_scenario_built_in_rust_is_checked_as_a_loaded_one() {
    use ashev_core::cycle::CycleSpec;
    use ashev_core::road::{BumpsSpec, RoadSpec};
    use ashev_core::scenario::{ScenarioBuilder, SimulationSpec, VehicleSelection};
    use ashev_core::Error;

    let bad_dt = ScenarioBuilder::new("demo", VehicleSelection::new("small_car"))
        .road(RoadSpec::Bumps(BumpsSpec::default()))
        .cycle(CycleSpec::constant(40.0, 2.0))
        .simulation(SimulationSpec {
            dt_s: 0.05,
            ..SimulationSpec::default()
        })
        .build()
        .and_then(|s| Prepared::all(&s).map(|_| s));
    match bad_dt {
        Err(Error::Scenario {
            field,
            message,
            line,
            ..
        }) => {
            assert_eq!(field, "simulation.dt_s");
            assert!(message.contains("wheel-hop"), "{message}");
            assert_eq!(line, None);
        }
        other => panic!("expected a scenario error, got {other:?}"),
    }
    let no_car = ScenarioBuilder::new("demo", VehicleSelection::new("no_such_car"))
        .road(RoadSpec::Flat)
        .build();
    assert!(
        matches!(&no_car, Err(Error::Scenario { field, .. }) if field == "vehicle.base"),
        "{no_car:?}"
    );
    let neither = ScenarioBuilder::new("demo", VehicleSelection::new("small_car")).build();
    assert!(
        matches!(&neither, Err(Error::Scenario { field, .. }) if field == "road"),
        "{neither:?}"
    );
}
