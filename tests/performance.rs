//! Vehicle performance (issue 14, docs/MODEL.md §12): the full-load runs against independent truth.
//!
//! - Maximum speed and gradeability against hand calculations written out here from the map and
//!   vehicle files themselves (read as plain YAML, not through the core's loaders), solved by bisection.
//! - The hand calculations read the vehicle file's ride masses, so the scenarios here pin `mass: {mode: fixed}`.
//! - 0-60 mph moves the right way with mass, motor power and engine power; the HEV is no slower than
//!   the conventional car.
//! - `ashev perf`: the shipped powertrain scenario gives finite figures or `null` and the flags; bad
//!   input (no powertrain, a car that cannot move off) exits 2 naming file, line, column and field.

use ashev_core::performance::{evaluate, Performance};
use ashev_core::scenario::load_str;
use serde_yaml::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn yaml(rel: &str) -> Value {
    let text = std::fs::read_to_string(repo().join(rel)).expect("a shipped file");
    serde_yaml::from_str(&text).expect("YAML")
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is a number"))
}

fn nums(v: &Value, key: &str) -> Vec<f64> {
    v[key]
        .as_sequence()
        .unwrap_or_else(|| panic!("{key} is a list"))
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

/// Linear interpolation in a table, the edge value outside (as the map files say their curves are read).
fn interp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    if x <= xs[0] {
        return ys[0];
    }
    for i in 1..xs.len() {
        if x <= xs[i] {
            let f = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
            return ys[i - 1] + f * (ys[i] - ys[i - 1]);
        }
    }
    ys[ys.len() - 1]
}

/// The conventional car as the hand calculation sees it: the files' numbers.
struct Hand {
    mass_kg: f64,
    g: f64,
    c_rr: f64,
    half_rho_cda: f64,
    r: f64,
    ratios: Vec<f64>,
    eta: f64,
    w_axis: Vec<f64>,
    t_max: Vec<f64>,
    /// ADVISOR ACC_CONV, the conventional car's default (docs/MODEL.md §7.8).
    accessory_w: f64,
}

impl Hand {
    fn from_files() -> Hand {
        let veh = yaml("maps/vehicles/small_car.yaml");
        let (ride, road) = (&veh["ride"], &veh["road_load"]);
        let eng = yaml("maps/engines/fc_si41_emis.yaml");
        let gb = yaml("maps/gearboxes/tx_5spd.yaml");
        Hand {
            mass_kg: num(ride, "sprung_mass_kg")
                + 2.0 * num(ride, "unsprung_mass_front_kg")
                + 2.0 * num(ride, "unsprung_mass_rear_kg"),
            g: num(road, "gravity_m_per_s2"),
            c_rr: num(road, "rolling_resistance_coefficient"),
            half_rho_cda: 0.5
                * num(road, "air_density_kg_per_m3")
                * num(road, "drag_coefficient")
                * num(road, "frontal_area_m2"),
            r: num(road, "wheel_radius_m"),
            ratios: nums(&gb, "ratios"),
            eta: num(&gb, "efficiency"),
            w_axis: nums(&eng, "speed_rad_per_s"),
            t_max: nums(&eng, "torque_max_n_m"),
            accessory_w: 700.0,
        }
    }

    /// Engine speed in gear `ratio` at `v`.
    fn omega(&self, ratio: f64, v: f64) -> f64 {
        ratio * v / self.r
    }

    /// Engine power at wide-open throttle less the accessories, through the gearbox: W at the wheels.
    fn wheel_power_w(&self, ratio: f64, v: f64) -> f64 {
        let w = self.omega(ratio, v);
        self.eta * (w * interp(&self.w_axis, &self.t_max, w) - self.accessory_w)
    }

    fn road_power_w(&self, v: f64) -> f64 {
        self.half_rho_cda * v * v * v + self.mass_kg * self.g * self.c_rr * v
    }
}

/// Bisection for the root of `f` in `[lo, hi]`, `f(lo) > 0 > f(hi)`.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    assert!(f(lo) > 0.0 && f(hi) < 0.0, "no sign change in [{lo}, {hi}]");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn perf_of(text: &str) -> Vec<Performance> {
    let s = load_str(text, &repo().join("scenarios/perf_test.yaml")).expect("a valid scenario");
    (0..s.variants.len())
        .map(|i| evaluate(&s, i).expect("performance"))
        .collect()
}

fn scenario(powertrain: &str) -> String {
    format!(
        "version: 1\nname: perf_test\nvehicle: {{base: small_car, mass: {{mode: fixed}}}}\ncycle: {{builtin: udds}}\npowertrain:\n  {powertrain}\n"
    )
}

const MPH: f64 = 1.609344 / 3.6;

/// Maximum speed: where the road-load power equals the engine's largest power through the best gear
/// (its wide-open-throttle curve at the speed the gear gives, less the 700 W accessories) times the
/// gearbox efficiency; per gear the root below the engine's top speed, the best gear's.
#[test]
fn max_speed_matches_the_hand_calculation() {
    let h = Hand::from_files();
    let w_top = *h.w_axis.last().unwrap();
    let best = h
        .ratios
        .iter()
        .map(|&ratio| {
            let v_limit = w_top * h.r / ratio;
            let excess = |v: f64| h.wheel_power_w(ratio, v) - h.road_power_w(v);
            if excess(v_limit) >= 0.0 {
                v_limit
            } else if excess(0.5 * v_limit) > 0.0 {
                bisect(excess, 0.5 * v_limit, v_limit)
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max);
    // By hand, for the record: 4th gear (3.77), v ≈ 43.1 m/s, engine at ≈ 577 rad/s and 70.8 N·m:
    // 0.95 (40.8 kW − 0.7 kW) = 38.1 kW = 32.3 kW aero + 5.8 kW rolling.
    assert!(
        (best * 3.6 - 155.3).abs() < 0.5,
        "hand calculation {best} m/s"
    );
    let p = &perf_of(&scenario("conventional: {}"))[0];
    let rel = (p.max_speed_kmh / (best * 3.6) - 1.0).abs();
    assert!(
        rel < 0.01,
        "max speed {} km/h vs hand {} km/h",
        p.max_speed_kmh,
        best * 3.6
    );
    assert!(p.pngv.max_speed);
}

/// Gradeability at 55 mph, engine alone: the force balance
/// `(T_wot(ω) − P_acc/ω) G η / r = ½ρC_dA v² + m g (c_rr cos θ + sin θ)` solved for θ by bisection in
/// the best gear, against the reported grade and gear.
#[test]
fn gradeability_matches_the_force_balance() {
    let h = Hand::from_files();
    let v = 55.0 * MPH;
    let w_top = *h.w_axis.last().unwrap();
    let (theta, gear) = h
        .ratios
        .iter()
        .enumerate()
        .filter(|(_, &ratio)| h.omega(ratio, v) <= w_top)
        .map(|(i, &ratio)| {
            let w = h.omega(ratio, v);
            let force = (interp(&h.w_axis, &h.t_max, w) - h.accessory_w / w) * ratio * h.eta / h.r;
            let excess = |th: f64| {
                force
                    - h.half_rho_cda * v * v
                    - h.mass_kg * h.g * (h.c_rr * f64::cos(th) + f64::sin(th))
            };
            (bisect(excess, 0.0, 0.5), i + 1)
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap();
    let grade = 100.0 * theta.tan();
    let p = &perf_of(&scenario("conventional: {}"))[0];
    let got = p.grade_at_55mph_pct.expect("the engine holds 55 mph");
    assert!(
        (got / grade - 1.0).abs() < 0.01,
        "grade {got} % vs force balance {grade} %"
    );
    assert_eq!(p.grade_at_55mph_gear, Some(gear as u32));
}

fn t060(text: &str) -> f64 {
    perf_of(text)[0]
        .accel_0_60mph_s
        .expect("the car reaches 60 mph")
}

/// 0-60 mph: slower with more mass, faster with more engine power and more motor power (strictly, at
/// each step of each series).
#[test]
fn zero_to_sixty_is_monotone_in_mass_and_power() {
    let strictly = |xs: &[f64], rising: bool, what: &str| {
        for w in xs.windows(2) {
            assert!(
                if rising { w[1] > w[0] } else { w[1] < w[0] },
                "{what}: {xs:?}"
            );
        }
    };
    let mass: Vec<f64> = [1000.0, 1375.9, 1800.0]
        .iter()
        .map(|m| {
            t060(&format!(
                "version: 1\nname: perf_test\nvehicle: {{base: small_car, mass: {{mode: fixed}}, ride: {{sprung_mass_kg: {m}}}}}\n\
                 cycle: {{builtin: udds}}\npowertrain:\n  parallel_hev: {{}}\n"
            ))
        })
        .collect();
    strictly(
        &mass,
        true,
        "0-60 mph against sprung mass 1000, 1375.9, 1800 kg",
    );
    let engine: Vec<f64> = [30.0, 41.0, 60.0]
        .iter()
        .map(|kw| {
            t060(&scenario(&format!(
                "conventional: {{engine_power_kw: {kw}}}"
            )))
        })
        .collect();
    strictly(
        &engine,
        false,
        "0-60 mph against engine power 30, 41, 60 kW",
    );
    let motor: Vec<f64> = [5.0, 13.5, 25.0]
        .iter()
        .map(|kw| {
            t060(&scenario(&format!(
                "parallel_hev: {{motor_power_kw: {kw}}}"
            )))
        })
        .collect();
    strictly(&motor, false, "0-60 mph against motor power 5, 13.5, 25 kW");
}

/// The HEV has the conventional car's engine and gearbox plus a motor: it is no slower anywhere.
#[test]
fn hev_is_no_slower_than_the_conventional_car() {
    let text = std::fs::read_to_string(repo().join("scenarios/pt_udds_hot.yaml")).unwrap();
    let p = perf_of(&text);
    let (conv, hev) = (&p[0], &p[1]);
    assert_eq!(
        (conv.powertrain.as_str(), hev.powertrain.as_str()),
        ("conventional", "parallel_hev")
    );
    for (what, c, h) in [
        ("0-60", conv.accel_0_60mph_s, hev.accel_0_60mph_s),
        ("40-60", conv.accel_40_60mph_s, hev.accel_40_60mph_s),
        ("0-85", conv.accel_0_85mph_s, hev.accel_0_85mph_s),
    ] {
        let (c, h) = (c.expect(what), h.expect(what));
        assert!(h <= c, "{what} mph: HEV {h} s, conventional {c} s");
    }
    assert!(hev.max_speed_kmh >= conv.max_speed_kmh);
}

fn ashev(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_ashev"))
        .args(args)
        .current_dir(repo())
        .output()
        .expect("ashev runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ashev_perf_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Acceptance 1: both cars of the shipped powertrain scenario, printed and written, each figure a
/// finite number or `null` (not reached), and the flags.
#[test]
fn perf_cli_writes_both_cars() {
    let out = temp_dir("cli");
    let o = ashev(&[
        "perf",
        "scenarios/pt_udds_hot.yaml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    for variant in ["conventional", "hev"] {
        assert!(
            stdout.contains(&format!("pt_udds_hot / {variant}")),
            "{stdout}"
        );
        let path = out
            .join("pt_udds_hot")
            .join(format!("{variant}.performance.json"));
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        for key in [
            "accel_0_60mph_s",
            "accel_40_60mph_s",
            "accel_0_85mph_s",
            "max_speed_kmh",
            "grade_at_55mph_pct",
        ] {
            let v = &j[key];
            assert!(
                v.is_null() || v.as_f64().is_some_and(|x| x.is_finite() && x > 0.0),
                "{variant}: {key} = {v}"
            );
        }
        let flags = j["pngv"].as_object().unwrap();
        for key in [
            "accel_0_60mph",
            "accel_40_60mph",
            "accel_0_85mph",
            "max_speed",
            "grade_at_55mph",
            "all",
        ] {
            assert!(flags[key].is_boolean(), "{variant}: pngv.{key}");
        }
        let all = flags
            .iter()
            .filter(|(k, _)| *k != "all")
            .all(|(_, v)| v == true);
        assert_eq!(flags["all"], all);
    }
    std::fs::remove_dir_all(&out).ok();
}

/// Bad input exits 2 with the file, line, column and field, and nothing is written.
#[test]
fn perf_cli_refuses_bad_input() {
    let out = temp_dir("bad");
    let o = ashev(&[
        "perf",
        "scenarios/ride_bump.yaml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("ride_bump.yaml") && err.contains("need a powertrain"),
        "{err}"
    );
    let weak = out.join("weak.yaml");
    std::fs::write(
        &weak,
        "version: 1\nname: weak\nvehicle: {base: small_car, mass: {mode: fixed}}\ncycle: {builtin: udds}\nvariants:\n  - name: ok\n    \
         powertrain: {conventional: {}}\n  - name: weak\n    powertrain: {conventional: {engine_power_kw: 1}}\n",
    )
    .unwrap();
    let o = ashev(&[
        "perf",
        weak.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("weak.yaml:9:5")
            && err.contains("variants[1].powertrain")
            && err.contains("cannot move off"),
        "{err}"
    );
    assert!(
        !out.join("weak").exists(),
        "nothing is written for bad input"
    );
    std::fs::remove_dir_all(&out).ok();
}

/// A motor too small to generate the HEV's 700 W of electrical accessories at 55 mph gives no
/// "engine alone" grade (the battery would pay for them); a 1 W motor reported 6.16 %, better than the
/// conventional car. The shipped motor carries them and has its grade.
#[test]
fn a_motor_that_cannot_carry_the_accessories_has_no_engine_alone_grade() {
    let grade = |pt: &str| perf_of(&scenario(pt))[0].grade_at_55mph_pct;
    assert_eq!(grade("parallel_hev: {motor_power_kw: 0.001}"), None);
    let hev = grade("parallel_hev: {}").expect("the shipped HEV holds a grade");
    let conv = grade("conventional: {}").expect("the conventional car holds a grade");
    assert!(
        hev > 0.0 && conv > 0.0,
        "HEV {hev} %, conventional {conv} %"
    );
}
