//! The test mass built from the parts (issue 27, docs/MODEL.md §2.5), against the rule written out here
//! from the files' own numbers:
//!
//! - the engine: ADVISOR's per-kW rule (1.8 + 0.8 + 0.6 kg per kW of peak power, FC_SI41_emis) and its
//!   exhaust system (15.3 kg at 144 kW, EX_SI_CC) both scale with the engine's peak power;
//! - the motor and controller with the motor's power; the pack as modules × 11 kg (ESS_PB25);
//! - the HEV is heavier than the conventional car by exactly its motor and pack;
//! - rolling-resistance energy is proportional to the test mass on the same trace; 0-60 mph slows with
//!   more modules; the ride's sprung mass is the test mass less four wheels, inertias scaled with it;
//! - `mass: {mode: fixed}` keeps the ride section's masses (the study's unified vehicle);
//! - bad input (a negative glider, a built-up mass with no glider) is one located refusal.

use ashev_core::performance::evaluate;
use ashev_core::record::NullSink;
use ashev_core::scenario::load_str;
use ashev_core::sim::Prepared;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// kg per kW of the engine's peak power: base engine, accessories, fuel system (FC_SI41_emis.m).
const ENGINE_KG_PER_KW: f64 = 1.8 + 0.8 + 0.6;
/// The exhaust system's masses at its reference engine (EX_SI_CC.m): 15.3 kg at 144 kW.
const EXHAUST_KG_PER_KW: f64 = (2.2 + 2.3 + 1.8 + 1.0 + 2.0 + 6.0) / 144.0;
/// One ESS_PB25 module, kg.
const MODULE_KG: f64 = 11.0;
/// The four wheels' unsprung masses of small_car (Table 1: 40 kg each), kg.
const UNSPRUNG_KG: f64 = 160.0;

const HEAD: &str = "version: 1\nname: mass\nvehicle: {base: small_car}\n\
    cycle: {builtin: ece15}\npowertrain:\n  conventional: {thermal: {start: hot}}\n";

/// The powertrain summary of each variant of `variants` (YAML list items) over HEAD.
fn run(variants: &str) -> Vec<(String, Value)> {
    let text = format!("{HEAD}variants:\n{variants}");
    let s = load_str(&text, &repo().join("scenarios/mass.yaml")).expect("a valid scenario");
    s.variants
        .iter()
        .map(|v| {
            let summary = Prepared::new(&s.name, v, &s.base_dir)
                .expect("builds")
                .run(&mut NullSink)
                .expect("runs");
            let json = serde_json::to_value(&summary).expect("serialises");
            (v.name.clone(), json["powertrain"].clone())
        })
        .collect()
}

fn f(v: &Value, path: &[&str]) -> f64 {
    let mut x = v;
    for k in path {
        x = &x[*k];
    }
    x.as_f64()
        .unwrap_or_else(|| panic!("{path:?} is a number in {v}"))
}

fn close(a: f64, b: f64, rel: f64, what: &str) {
    assert!(
        (a - b).abs() <= rel * a.abs().max(b.abs()),
        "{what}: {a} != {b}"
    );
}

#[test]
fn parts_add_up_and_scale_by_the_documented_rule() {
    let r = run("  - name: conv\n  - name: big\n    powertrain: {conventional: {engine_power_kw: 80}}\n\
         \x20 - name: hev\n    powertrain: {parallel_hev: {thermal: {start: hot}}}\n\
         \x20 - name: hev_motor\n    powertrain: {parallel_hev: {thermal: {start: hot}, motor_power_kw: 27}}\n\
         \x20 - name: hev_modules\n    powertrain: {parallel_hev: {thermal: {start: hot}, modules: 20}}\n\
         \x20 - name: fixed\n    vehicle: {mass: {mode: fixed}}\n");
    let [conv, big, hev, hev_motor, hev_modules, fixed] = [0, 1, 2, 3, 4, 5].map(|i| &r[i].1);
    let m = |v: &Value| f(v, &["mass", "test_mass_kg"]);
    let part = |v: &Value, p: &str| f(v, &["mass", "parts", p]);

    // The sum of the parts, the glider and cargo those of VEH_SMCAR.m.
    close(
        part(conv, "glider_kg"),
        2325.0 / 2.205 - 462.0,
        1e-12,
        "glider",
    );
    close(part(conv, "cargo_kg"), 136.0, 1e-12, "cargo");
    let parts: f64 = [
        "glider_kg",
        "engine_kg",
        "exhaust_kg",
        "gearbox_kg",
        "cargo_kg",
    ]
    .iter()
    .map(|p| part(conv, p))
    .sum();
    close(m(conv), parts, 1e-12, "test mass = sum of parts");
    close(
        f(conv, &["mass", "sprung_mass_kg"]),
        m(conv) - UNSPRUNG_KG,
        1e-12,
        "sprung = test mass less four wheels",
    );

    // Engine: 3.2 kg/kW and the exhaust's share of each kW of peak power.
    let (p0, p1) = (
        f(conv, &["engine_max_power_kw"]),
        f(big, &["engine_max_power_kw"]),
    );
    close(p1, 80.0, 1e-9, "scaled engine's power");
    close(
        part(conv, "engine_kg"),
        ENGINE_KG_PER_KW * p0,
        1e-9,
        "engine kg",
    );
    close(
        m(big) - m(conv),
        (ENGINE_KG_PER_KW + EXHAUST_KG_PER_KW) * (p1 - p0),
        1e-9,
        "mass added by 80 kW of engine",
    );

    // HEV: heavier by exactly its motor and its 14-module pack.
    close(part(hev, "battery_kg"), 14.0 * MODULE_KG, 1e-12, "pack");
    close(
        m(hev) - m(conv),
        part(hev, "motor_kg") + 14.0 * MODULE_KG,
        1e-9,
        "HEV - conventional",
    );
    // The motor's mass scales with its power (13.5 kW by default).
    close(
        part(hev_motor, "motor_kg") / part(hev, "motor_kg"),
        27.0 / 13.5,
        1e-9,
        "motor kg ratio",
    );
    close(
        m(hev_motor) - m(hev),
        part(hev, "motor_kg"),
        1e-9,
        "doubling the motor adds its mass once more",
    );
    close(
        m(hev_modules) - m(hev),
        6.0 * MODULE_KG,
        1e-9,
        "six more modules",
    );

    // Fixed: Table 1's masses, whatever the parts.
    close(m(fixed), 1375.9 + UNSPRUNG_KG, 1e-12, "fixed mass");
    assert_eq!(fixed["mass"]["mode"], "fixed");
    assert_eq!(conv["mass"]["mode"], "built_up");

    // Rolling resistance m g c_rr ∫v dt on the same trace: proportional to the mass.
    for (v, name) in [(big, "big"), (fixed, "fixed")] {
        assert_eq!(f(v, &["trace_miss_s"]), 0.0, "{name} follows the trace");
        close(
            f(v, &["audit", "rolling_j"]) / f(conv, &["audit", "rolling_j"]),
            m(v) / m(conv),
            1e-9,
            &format!("rolling energy of {name} / conv"),
        );
    }
    for (v, name) in [(hev_motor, "hev_motor"), (hev_modules, "hev_modules")] {
        close(
            f(v, &["audit", "rolling_j"]) / f(hev, &["audit", "rolling_j"]),
            m(v) / m(hev),
            1e-9,
            &format!("rolling energy of {name} / hev"),
        );
    }
}

#[test]
fn more_modules_slow_the_hev_from_0_to_60_mph() {
    let t060 = |modules: u32, mode: &str| {
        let text = format!(
            "version: 1\nname: perf\nvehicle: {{base: small_car, mass: {{mode: {mode}}}}}\n\
             cycle: {{builtin: udds}}\npowertrain:\n  parallel_hev: {{modules: {modules}}}\n"
        );
        let s = load_str(&text, &repo().join("scenarios/perf.yaml")).expect("valid");
        evaluate(&s, 0)
            .expect("performance")
            .accel_0_60mph_s
            .expect("reaches 60 mph")
    };
    let built: Vec<f64> = [14, 28, 42].map(|n| t060(n, "built_up")).to_vec();
    assert!(
        built[0] < built[1] && built[1] < built[2],
        "0-60 mph with 14, 28, 42 modules: {built:?}"
    );
    // The unified vehicle carries no pack: a larger pack at the same mass is no slower.
    let fixed: Vec<f64> = [14, 42].map(|n| t060(n, "fixed")).to_vec();
    assert!(fixed[1] <= fixed[0], "fixed mass: {fixed:?}");
}

#[test]
fn the_ride_follows_the_test_mass() {
    // Sprung mass and inertias at the built-up mass: radii of gyration kept.
    let text = "version: 1\nname: ride\nvehicle: {base: small_car}\nroad: {bumps: {}}\n\
         cycle: {constant: {speed_kmh: 30, duration_s: 1}}\npowertrain:\n  parallel_hev: {}\n\
         variants:\n  - name: built\n  - name: fixed\n    vehicle: {mass: {mode: fixed}}\n";
    let s = load_str(text, &repo().join("scenarios/ride.yaml")).expect("valid");
    let modes: Vec<f64> = s
        .variants
        .iter()
        .map(|v| {
            let m = ashev_core::sim::modes::modes(v, &s.base_dir)
                .expect("modes")
                .expect("a ride model");
            let bounce = m.iter().find(|m| m.kind == "bounce");
            bounce.expect("a bounce mode").natural_hz
        })
        .collect();
    // The built-up HEV (about 1148 kg) is lighter than Table 1's 1535.9 kg: its body bounces faster.
    assert!(modes[0] > modes[1], "bounce Hz built, fixed: {modes:?}");

    let v = &s.variants[0].vehicle;
    let at = v.with_test_mass(1200.0).expect("a valid mass");
    close(at.total_mass_kg(), 1200.0, 1e-12, "total");
    let ratio = (1200.0 - UNSPRUNG_KG) / v.ride.sprung_mass_kg;
    close(
        at.ride.pitch_inertia_kg_m2,
        v.ride.pitch_inertia_kg_m2 * ratio,
        1e-12,
        "pitch inertia",
    );
    close(
        at.ride.roll_inertia_kg_m2,
        v.ride.roll_inertia_kg_m2 * ratio,
        1e-12,
        "roll inertia",
    );
    assert_eq!(at.ride.cg_to_front_axle_m, v.ride.cg_to_front_axle_m);
    assert!(v.with_test_mass(150.0).is_err(), "below the sprung floor");
}

#[test]
fn bad_mass_sections_are_refused_at_their_line() {
    let dir = std::env::temp_dir().join(format!("ashev_mass_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let car = std::fs::read_to_string(repo().join("maps/vehicles/small_car.yaml")).unwrap();
    for (from, to, field) in [
        (
            "glider_kg: 592.4217687074829",
            "glider_kg: -592.0",
            "mass.glider_kg",
        ),
        ("  glider_kg: 592.4217687074829\n", "", "mass.glider_kg"),
        ("cargo_kg: 136.0", "cargo_kg: -1.0", "mass.cargo_kg"),
    ] {
        assert!(car.contains(from), "small_car has {from}");
        std::fs::write(dir.join("car.yaml"), car.replace(from, to)).unwrap();
        let text = "version: 1\nvehicle: {base: car.yaml}\ncycle: {builtin: ece15}\n\
                    powertrain: {conventional: {}}\n";
        let e = load_str(text, &dir.join("s.yaml")).expect_err("refused");
        let msg = e.to_string();
        assert!(msg.contains(field), "{msg}");
        assert!(
            msg.contains("car.yaml:"),
            "located in the vehicle file: {msg}"
        );
    }
    // In the scenario: an override located at its own line.
    let text = "version: 1\nvehicle:\n  base: small_car\n  mass: {mode: fixed, cargo_kg: -5}\n\
                cycle: {builtin: ece15}\n";
    let msg = load_str(text, &dir.join("s.yaml"))
        .expect_err("refused")
        .to_string();
    assert!(msg.contains("s.yaml:4:"), "{msg}");
    assert!(msg.contains("cargo_kg"), "{msg}");
    std::fs::remove_dir_all(&dir).ok();
}
