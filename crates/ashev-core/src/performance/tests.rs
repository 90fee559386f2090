//! The performance room's own checks; the cases against hand calculations are in `tests/performance.rs`.

use super::full_load::FullLoad;
use super::*;
use crate::scenario::load_str;
use std::path::Path;

fn scenario(powertrain: &str) -> Scenario {
    let text = format!(
        "version: 1\nname: perf\nvehicle: {{base: small_car}}\ncycle: {{constant: {{speed_kmh: 10, duration_s: 1}}}}\n{powertrain}"
    );
    load_str(&text, Path::new("perf.yaml")).expect("a valid scenario")
}

/// The verdicts follow the figures: a time not reached fails, the limits are inclusive.
#[test]
fn judge_is_inclusive_and_fails_what_is_not_reached() {
    let mut p = evaluate(&scenario("powertrain: {conventional: {}}\n"), 0).unwrap();
    p.accel_0_60mph_s = Some(PNGV.accel_0_60mph_s);
    p.accel_40_60mph_s = Some(PNGV.accel_40_60mph_s);
    p.accel_0_85mph_s = Some(PNGV.accel_0_85mph_s);
    p.max_speed_kmh = PNGV.max_speed_mph * KMH_PER_MPH;
    p.grade_at_55mph_pct = Some(PNGV.grade_at_55mph_pct);
    assert!(p.judge().all);
    p.accel_0_85mph_s = None;
    let j = p.judge();
    assert!(!j.accel_0_85mph && !j.all && j.accel_0_60mph);
}

/// On the level at the maximum speed the best gear's force equals the road force; just above it no
/// gear's force reaches it (the search's own consistency).
#[test]
fn max_speed_is_where_force_meets_road_load() {
    let s = scenario("powertrain: {conventional: {}}\n");
    let pt = Powertrain::new(
        s.variants[0].spec.powertrain.as_ref().unwrap(),
        &s.variants[0].vehicle,
        Path::new("."),
    )
    .unwrap();
    let car = FullLoad::new(pt);
    let v = runs::max_speed_m_per_s(&car);
    let best = (0..car.gear_count())
        .filter(|&g| !car.over_speed(g, v))
        .map(|g| car.all_sources(g, v).tractive_n)
        .fold(0.0, f64::max);
    let road = car.road_force_n(v, 0.0);
    assert!(
        (best - road).abs() < 1e-3 * road,
        "force {best} N vs road {road} N at {v} m/s"
    );
    let above = v * 1.001;
    assert!((0..car.gear_count())
        .filter(|&g| !car.over_speed(g, above))
        .all(|g| car.all_sources(g, above).tractive_n < car.road_force_n(above, 0.0)));
}

/// The HEV's generator torque for the accessories returns their power, by the motor map's own power.
#[test]
fn generating_torque_returns_the_accessory_power() {
    let s = scenario("powertrain: {parallel_hev: {}}\n");
    let pt = Powertrain::new(
        s.variants[0].spec.powertrain.as_ref().unwrap(),
        &s.variants[0].vehicle,
        Path::new("."),
    )
    .unwrap();
    let e = pt.electric().unwrap();
    let w_in = 300.0;
    let t = full_load::generating_torque_n_m(e, w_in, 700.0).unwrap();
    assert!(t > 0.0);
    let p = e.motor_power_w(w_in, -t);
    assert!((p + 700.0).abs() < 1e-6 * 700.0, "motor power {p} W");
    // More than the mechanical power it takes would create energy.
    assert!(t * w_in > 700.0);
}

/// Without a powertrain: an input error naming the field.
#[test]
fn no_powertrain_is_an_input_error() {
    let e = evaluate(&scenario("road: {flat: {}}\n"), 0).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, Error::Scenario { .. }), "{msg}");
    assert!(
        msg.contains("powertrain") && msg.contains("need a powertrain"),
        "{msg}"
    );
}
