//! Whole-powertrain tests against independent truth: energy closure, battery charge counting, cold vs hot
//! start, HEV vs conventional, trace miss, the engine lag, and bad input.

use std::path::Path;

use super::*;
use crate::cycle::{CycleSpec, DriveCycle};
use crate::vehicle::Vehicle;

/// Drive a whole cycle at step `dt_s` (> 0; the last step is shortened to end on the cycle's end) with no
/// AS load and return the summary: the powertrain-only drive loop of these tests (the library's one drive
/// loop is the simulation's, which also couples the ride).
fn run_cycle(pt: &mut Powertrain, cycle: &DriveCycle, dt_s: f64) -> Result<PowertrainSummary> {
    assert!(dt_s.is_finite() && dt_s > 0.0, "dt_s = {dt_s}");
    let duration = cycle.duration_s();
    let n = ((duration / dt_s) - 1e-9).ceil().max(0.0) as u64;
    for k in 0..n {
        let t0 = k as f64 * dt_s;
        let t1 = ((k + 1) as f64 * dt_s).min(duration);
        if t1 <= t0 {
            continue;
        }
        pt.step(
            t1 - t0,
            cycle.speed_m_per_s(t0),
            cycle.speed_m_per_s(t1),
            AsLoad::default(),
        )?;
    }
    Ok(pt.summary())
}

/// The study's unified small car: its ride section's masses (`mass.mode: fixed`), which the closed
/// forms below are written with.
fn vehicle() -> Vehicle {
    let mut v: Vehicle = serde_yaml::from_str(
        crate::resources::find(crate::resources::ResourceKind::Vehicle, "small_car")
            .unwrap()
            .text,
    )
    .unwrap();
    v.mass.as_mut().expect("small_car has a mass section").mode = crate::vehicle::MassMode::Fixed;
    v
}

fn cycle(name: &str) -> DriveCycle {
    DriveCycle::build(&CycleSpec::builtin(name), Path::new(".")).unwrap()
}

fn spec(yaml: &str) -> PowertrainSpec {
    serde_yaml::from_str(yaml).unwrap()
}

fn run(yaml: &str, cycle_name: &str, dt: f64) -> PowertrainSummary {
    let mut pt = Powertrain::new(&spec(yaml), &vehicle(), Path::new(".")).unwrap();
    run_cycle(&mut pt, &cycle(cycle_name), dt).unwrap()
}

const CONV_COLD: &str = "conventional: {thermal: {start: cold}}";
const CONV_HOT: &str = "conventional: {thermal: {start: hot}}";
const HEV_COLD: &str = "parallel_hev: {thermal: {start: cold}}";
const HEV_HOT: &str = "parallel_hev: {thermal: {start: hot}}";
const HEV_BASELINE_COLD: &str = "parallel_hev: {thermal: {start: cold}, strategy: {baseline: {}}}";
const HEV_BASELINE_HOT: &str = "parallel_hev: {thermal: {start: hot}, strategy: {baseline: {}}}";

/// Prints the figures of docs/VALIDATION.md (and checks nothing):
/// `cargo test -p ashev-core --lib powertrain::tests::validation_figures -- --nocapture`.
#[test]
#[ignore = "a report, not a check: run with --ignored --nocapture"]
fn validation_figures() {
    println!(
        "| vehicle | cycle | start | dt s | L/100km | SOC-corr. L/100km | HC | CO | NOx | engine-out HC | \
         engine-out CO | engine-out NOx | light-off s | SOC end | shortage kJ | engine deficit kJ | \
         trace miss s |"
    );
    for (name, yaml) in [
        ("conventional", CONV_COLD),
        ("conventional", CONV_HOT),
        // The tables of docs/VALIDATION.md before its fuzzy-strategy section are the baseline strategy's.
        ("HEV", HEV_BASELINE_COLD),
        ("HEV", HEV_BASELINE_HOT),
    ] {
        for c in ["ece15", "udds", "hwfet"] {
            for dt in [1.0, 0.01] {
                let s = run(yaml, c, dt);
                println!(
                    "| {name} | {c} | {} | {dt} | {:.2} | {:.2} | {:.3} | {:.3} | {:.3} | {:.3} | {:.2} | \
                     {:.3} | {} | {} | {:.1} | {:.1} | {:.0} |",
                    if yaml.contains("cold") { "cold" } else { "hot" },
                    s.fuel_l_per_100km,
                    s.fuel_l_per_100km_soc_corrected,
                    s.hc_g_per_km,
                    s.co_g_per_km,
                    s.nox_g_per_km,
                    s.engine_out_hc_g_per_km,
                    s.engine_out_co_g_per_km,
                    s.engine_out_nox_g_per_km,
                    s.catalyst_light_off_s
                        .map_or("never".to_string(), |t| format!("{t:.0}")),
                    s.soc_end.map_or("-".to_string(), |x| format!("{x:.4}")),
                    s.shortage_energy_j / 1000.0,
                    s.engine_deficit_energy_j / 1000.0,
                    s.trace_miss_s,
                );
            }
        }
    }
    for yaml in [CONV_COLD, HEV_COLD] {
        let s = run(yaml, "ece15", 1.0);
        println!("{}", serde_json::to_string_pretty(&s).unwrap());
    }
}

fn powertrain(yaml: &str) -> Powertrain {
    Powertrain::new(&spec(yaml), &vehicle(), Path::new(".")).unwrap()
}

fn constant_cycle(kmh: f64, duration_s: f64) -> DriveCycle {
    let v = kmh / 3.6;
    DriveCycle::from_samples("constant", vec![0.0, duration_s], vec![v, v]).unwrap()
}

#[test]
fn energy_audit_closes_for_both_cars_at_coarse_and_fine_steps() {
    // Truth: conservation. Each term is booked from its own quantity (aero from ∫½ρC_dA v³ dt, battery
    // from V_oc I, motor from its map, KE from the end states...), so the sum closing is a real check.
    for yaml in [CONV_COLD, CONV_HOT, HEV_COLD, HEV_HOT] {
        for c in ["ece15", "udds"] {
            if (c == "ece15") != yaml.contains("cold") {
                continue; // ECE-15 cold and UDDS hot, as the issue asks
            }
            let mut fuel = Vec::new();
            for dt in [1.0, 0.01] {
                let s = run(yaml, c, dt);
                let a = &s.audit;
                assert!(
                    a.residual_j.abs() < 1e-6 * a.fuel_energy_j,
                    "{yaml} {c} dt {dt}: residual {} of {}",
                    a.residual_j,
                    a.fuel_energy_j
                );
                for (name, v) in [
                    ("engine_losses", a.engine_losses_j),
                    ("gearbox", a.gearbox_losses_j),
                    ("clutch", a.clutch_slip_losses_j),
                    ("friction", a.friction_braking_j),
                    ("surplus", a.surplus_j),
                    ("shortage", a.shortage_j),
                    ("motor_losses", a.motor_losses_j),
                    ("battery_losses", a.battery_losses_j),
                ] {
                    assert!(v >= -1e-6, "{yaml} {c} dt {dt}: {name} = {v}");
                }
                // The cycle ends at rest with the engine idling (conventional) or off (HEV).
                assert!(
                    a.kinetic_energy_change_j.abs() < 1e-6,
                    "{}",
                    a.kinetic_energy_change_j
                );
                // Road terms are the cycle's, whatever the car.
                assert!(a.aero_j > 0.0 && a.rolling_j > 0.0);
                if yaml.contains("hev") {
                    assert!(a.accessories_elec_j > 0.0 && a.accessories_mech_j == 0.0);
                    assert!(a.motor_losses_j > 0.0 && a.battery_losses_j > 0.0);
                } else {
                    assert!(a.accessories_mech_j > 0.0 && a.battery_chemical_out_j == 0.0);
                }
                fuel.push(s.fuel_g);
            }
            // The two step sizes agree on fuel to a few per cent.
            let rel = (fuel[0] - fuel[1]).abs() / fuel[1];
            assert!(rel < 0.03, "{yaml} {c}: fuel {fuel:?}");
        }
    }
}

#[test]
fn battery_charge_through_the_terminals_is_the_soc_change_and_voltage_stays_in_limits() {
    // Truth: ΔSOC = −Σ I_eff dt / Q with I_eff = I discharging, η_c I charging (ESS_PB25: 25 A·h, 0.9),
    // summed from the current channel; voltage within 14 × [9.5, 16.5] V.
    for (c, dt) in [("udds", 1.0), ("ece15", 0.01)] {
        let mut pt = powertrain(HEV_HOT);
        let cyc = cycle(c);
        let names = pt.channel_names();
        let i_col = names
            .iter()
            .position(|n| *n == "battery_current_a")
            .unwrap();
        let v_col = names
            .iter()
            .position(|n| *n == "battery_voltage_v")
            .unwrap();
        let mut row = Vec::with_capacity(names.len());
        let mut charge_a_s = 0.0;
        let n = (cyc.duration_s() / dt).round() as usize;
        for k in 0..n {
            let t0 = k as f64 * dt;
            let s = pt
                .step(
                    dt,
                    cyc.speed_m_per_s(t0),
                    cyc.speed_m_per_s(t0 + dt),
                    AsLoad::default(),
                )
                .unwrap();
            row.clear();
            pt.channel_values(&s, &mut row);
            assert_eq!(row.len(), names.len());
            let i = row[i_col];
            charge_a_s += if i < 0.0 { 0.9 * i } else { i } * dt;
            let v = row[v_col];
            assert!(
                (133.0 - 1e-9..=231.0 + 1e-9).contains(&v),
                "{c} t {t0}: {v} V"
            );
        }
        let sum = pt.summary();
        let d_soc = sum.soc_start.unwrap() - sum.soc_end.unwrap();
        assert!(
            (d_soc - charge_a_s / (25.0 * 3600.0)).abs() < 1e-12,
            "{c}: {d_soc} vs {}",
            charge_a_s / 90_000.0
        );
        assert!(sum.battery_voltage_min_v.unwrap() >= 133.0 - 1e-9);
        assert!(sum.battery_voltage_max_v.unwrap() <= 231.0 + 1e-9);
        assert_eq!(sum.battery_limited_time_s, 0.0);
        // Charge-sustaining: the SOC stays near its start.
        assert!(d_soc.abs() < 0.03, "{c}: ΔSOC {d_soc}");
    }
}

#[test]
fn constant_speed_cruise_wheel_power_and_road_terms_are_the_closed_form() {
    // Truth: P = ½ρC_dA v³ + m g c_rr v at 80 km/h for 100 s; the start at speed is a speed jump worth
    // the kinetic energy of car, wheels, shaft and engine.
    let v: f64 = 80.0 / 3.6;
    let p = 0.5 * 1.2 * 0.335 * 2.0 * v.powi(3) + 1535.9 * 9.81 * 0.009 * v;
    for yaml in [CONV_HOT, HEV_HOT] {
        let mut pt = powertrain(yaml);
        let s = pt.step(1.0, v, v, AsLoad::default()).unwrap();
        assert!((s.wheel_power_w - p).abs() < 1e-9 * p);
        let sum = run_cycle(&mut pt, &constant_cycle(80.0, 99.0), 1.0).unwrap();
        let a = sum.audit;
        let aero = 0.5 * 1.2 * 0.335 * 2.0 * v.powi(3) * 100.0;
        let rolling = 1535.9 * 9.81 * 0.009 * v * 100.0;
        assert!((a.aero_j - aero).abs() < 1e-6 * aero);
        assert!((a.rolling_j - rolling).abs() < 1e-6 * rolling);
        assert!(a.residual_j.abs() < 1e-6 * a.fuel_energy_j);
        let m_eff = 1535.9 + 4.0 * 3.26391 / (0.282 * 0.282);
        assert!(a.speed_jump_energy_j > 0.5 * m_eff * v * v);
        assert!((a.speed_jump_energy_j - a.kinetic_energy_change_j).abs() < 1e-6);
        assert_eq!(sum.trace_miss_s, 0.0);
        assert!((sum.distance_km - v * 100.0 / 1000.0).abs() < 1e-9);
    }
}

#[test]
fn a_constant_acceleration_takes_the_effective_mass_times_the_speed_gain() {
    // Truth: over a launch 0 → 10 m/s in 10 s the wheels take ½ m_eff v² + aero + rolling; the car's
    // translational part alone would miss the wheels' 4 J_w / r² ≈ 164 kg.
    let mut pt = powertrain(CONV_HOT);
    let c = DriveCycle::from_samples("ramp", vec![0.0, 10.0], vec![0.0, 10.0]).unwrap();
    let mut work = 0.0;
    for k in 0..1000 {
        let t0 = k as f64 * 0.01;
        let s = pt
            .step(
                0.01,
                c.speed_m_per_s(t0),
                c.speed_m_per_s(t0 + 0.01),
                AsLoad::default(),
            )
            .unwrap();
        work += s.wheel_power_w * 0.01;
    }
    let m_eff = 1535.9 + 4.0 * 3.26391 / (0.282 * 0.282);
    let k = 0.5 * 1.2 * 0.335 * 2.0;
    let aero = k * 1e4 / 4.0; // ∫ k t³ dt over 10 s
    let rolling = 1535.9 * 9.81 * 0.009 * 50.0;
    let want = 0.5 * m_eff * 100.0 + aero + rolling;
    assert!((work - want).abs() < 1e-6 * want, "{work} vs {want}");
}

#[test]
fn cold_start_emits_more_tailpipe_hc_and_co_with_equal_engine_out() {
    // Truth: the data has no cold-start engine maps (ADVISOR fc_cold = 0), so engine-out is the same;
    // only the catalyst's conversion differs. The cold catalyst lights off inside ECE-15.
    for (cold, hot) in [(CONV_COLD, CONV_HOT), (HEV_COLD, HEV_HOT)] {
        let c = run(cold, "ece15", 1.0);
        let h = run(hot, "ece15", 1.0);
        assert!(
            c.hc_g_per_km > 1.5 * h.hc_g_per_km,
            "{} vs {}",
            c.hc_g_per_km,
            h.hc_g_per_km
        );
        assert!(
            c.co_g_per_km > 1.5 * h.co_g_per_km,
            "{} vs {}",
            c.co_g_per_km,
            h.co_g_per_km
        );
        assert!(c.nox_g_per_km > h.nox_g_per_km);
        assert_eq!(c.engine_out_hc_g_per_km, h.engine_out_hc_g_per_km);
        assert_eq!(c.engine_out_co_g_per_km, h.engine_out_co_g_per_km);
        assert_eq!(c.engine_out_nox_g_per_km, h.engine_out_nox_g_per_km);
        assert_eq!(c.fuel_g, h.fuel_g);
        let t = c
            .catalyst_light_off_s
            .expect("cold catalyst lights off on ECE-15");
        assert!(t > 5.0 && t < 195.0, "{t}");
        assert!(h.catalyst_light_off_s.unwrap_or(0.0) < 1e-9);
        // Tailpipe below engine-out, always.
        assert!(c.hc_g_per_km < c.engine_out_hc_g_per_km);
        assert!(h.co_g_per_km < 0.2 * h.engine_out_co_g_per_km);
    }
}

#[test]
fn hev_soc_corrected_fuel_is_below_the_conventional_on_ece15() {
    // Engine off at standstill (ECE-15 stands still ~30 % of the time), regeneration instead of friction
    // braking, and a more loaded engine; the SOC returns to the band.
    for (conv, hev) in [(CONV_COLD, HEV_COLD), (CONV_HOT, HEV_HOT)] {
        let c = run(conv, "ece15", 1.0);
        let h = run(hev, "ece15", 1.0);
        assert!(
            h.fuel_l_per_100km_soc_corrected < 0.9 * c.fuel_l_per_100km_soc_corrected,
            "{} vs {}",
            h.fuel_l_per_100km_soc_corrected,
            c.fuel_l_per_100km_soc_corrected
        );
        assert_eq!(c.fuel_l_per_100km_soc_corrected, c.fuel_l_per_100km);
        assert!(h.engine_on_time_s < 0.8 * c.engine_on_time_s);
        assert!(h.audit.friction_braking_j < 0.2 * c.audit.friction_braking_j);
        let (s0, s1) = (h.soc_start.unwrap(), h.soc_end.unwrap());
        assert!((0.6..=0.7).contains(&s1), "{s0} → {s1}");
    }
}

#[test]
fn a_10_kw_engine_misses_the_hwfet_trace_and_the_41_kw_engine_does_not() {
    let weak = run(
        "conventional: {engine_power_kw: 10, thermal: {start: hot}}",
        "hwfet",
        1.0,
    );
    assert!(weak.trace_miss_s > 300.0, "{}", weak.trace_miss_s);
    assert!(weak.trace_speed_error_max_m_per_s > 5.0);
    assert!(weak.shortage_energy_j > 1e6);
    let weak_fine = run(
        "conventional: {engine_power_kw: 10, thermal: {start: hot}}",
        "hwfet",
        0.1,
    );
    assert!((weak_fine.trace_miss_s - weak.trace_miss_s).abs() < 0.05 * weak.trace_miss_s);
    for yaml in [CONV_HOT, HEV_HOT] {
        let s = run(yaml, "hwfet", 1.0);
        assert_eq!(s.trace_miss_s, 0.0, "{yaml}");
        assert!(s.trace_speed_error_max_m_per_s < 2.0 / 3.6);
    }
}

#[test]
fn a_step_in_load_gives_the_exact_first_order_response_and_shortage() {
    // Truth: the idling conventional engine (clutch open) meets its accessories; at t = 2 s the AS adds
    // P = 2 kW: torque T(t) = T_i + (P/ω)(1 − e^{−t/τ}), shortage ∫(P/ω)e^{−t/τ} ω dt = P τ (1 − e^{−5/τ})
    // over the next 5 s, the same at dt = 1 ms and dt = 1 s; then the same as a surplus when it stops.
    let (p, tau, w) = (2000.0, 0.2, 84.0);
    for dt in [1e-3, 1.0] {
        let steps = |t: f64| (t / dt).round() as usize;
        let mut with = powertrain(CONV_HOT);
        let mut without = powertrain(CONV_HOT);
        let mut torque_err: f64 = 0.0;
        for k in 0..steps(10.0) {
            let t0 = k as f64 * dt;
            let on = (2.0 - 1e-9..7.0 - 1e-9).contains(&t0);
            let e = if on { p * dt } else { 0.0 };
            let a = with.step(dt, 0.0, 0.0, AsLoad::drawn(e)).unwrap();
            let b = without.step(dt, 0.0, 0.0, AsLoad::default()).unwrap();
            if on {
                // Exact step mean of the added torque.
                let (s0, s1) = (t0 - 2.0, t0 - 2.0 + dt);
                let mean = p / w * (1.0 - tau / dt * ((-s0 / tau).exp() - (-s1 / tau).exp()));
                torque_err =
                    torque_err.max((a.engine.torque_n_m - b.engine.torque_n_m - mean).abs());
                assert!(
                    (a.engine.demand_n_m - b.engine.demand_n_m - p / w).abs() < 1e-9,
                    "AS torque is P/ω_idle"
                );
            }
        }
        assert!(torque_err < 1e-9, "dt {dt}: {torque_err}");
        let (sa, sb) = (with.summary(), without.summary());
        let want = p * tau * (1.0 - (-5.0f64 / tau).exp());
        let got = sa.shortage_energy_j - sb.shortage_energy_j;
        assert!((got - want).abs() < 1e-6 * want, "dt {dt}: {got} vs {want}");
        assert!((sa.audit.shortage_j - sb.audit.shortage_j - want).abs() < 1e-6 * want);
        let surplus = sa.audit.surplus_j - sb.audit.surplus_j;
        let want_surplus = want * (1.0 - (-3.0f64 / tau).exp());
        assert!(
            (surplus - want_surplus).abs() < 1e-6 * want,
            "dt {dt}: {surplus}"
        );
        assert!((sa.audit.as_supply_j - p * 5.0).abs() < 1e-6);
        assert!(sa.audit.residual_j.abs() < 1e-6 * sa.audit.fuel_energy_j);
    }
}

#[test]
fn the_as_load_is_engine_torque_in_the_conventional_car_and_bus_power_in_the_hev() {
    let v = 60.0 / 3.6;
    let mut a = powertrain(CONV_HOT);
    let mut b = powertrain(CONV_HOT);
    let (mut sa, mut sb) = (PowertrainStep::default(), PowertrainStep::default());
    for _ in 0..20 {
        sa = a.step(1.0, v, v, AsLoad::drawn(500.0)).unwrap();
        sb = b.step(1.0, v, v, AsLoad::default()).unwrap();
    }
    assert_eq!(sa.gear, sb.gear);
    let extra = sa.engine.demand_n_m - sb.engine.demand_n_m;
    assert!((extra - 500.0 / sa.engine.speed_rad_per_s).abs() < 1e-9);
    assert!(sa.engine.fuel_g_per_s > sb.engine.fuel_g_per_s);

    let mut h = powertrain(HEV_HOT);
    let mut g = powertrain(HEV_HOT);
    for _ in 0..20 {
        sa = h.step(1.0, v, v, AsLoad::drawn(500.0)).unwrap();
        sb = g.step(1.0, v, v, AsLoad::default()).unwrap();
    }
    assert!((sa.bus_power_w - sa.motor_power_w - 700.0 - 500.0).abs() < 1e-9);
    assert!((sb.bus_power_w - sb.motor_power_w - 700.0).abs() < 1e-9);
    // Regenerated AS energy is accepted by the HEV and flows onto the bus.
    let r = h.step(1.0, v, v, AsLoad::drawn(-300.0)).unwrap();
    assert!((r.bus_power_w - r.motor_power_w - 400.0).abs() < 1e-9);
    let sum = h.summary();
    assert!((sum.audit.as_supply_j - (500.0 * 20.0 - 300.0)).abs() < 1e-9);
    assert!(sum.audit.residual_j.abs() < 1e-6 * sum.audit.fuel_energy_j);
}

#[test]
fn hev_engine_is_off_at_standstill_and_regenerates_when_braking() {
    let mut pt = powertrain(HEV_HOT);
    let s = pt.step(1.0, 0.0, 0.0, AsLoad::default()).unwrap();
    assert!(!s.engine.on && s.engine.fuel_g_per_s == 0.0);
    assert!(
        s.battery.current_a > 0.0,
        "accessories drain the battery at a standstill"
    );
    let mut regen = false;
    let mut v = 15.0;
    for _ in 0..10 {
        let s = pt.step(1.0, v, v - 1.0, AsLoad::default()).unwrap();
        v -= 1.0;
        regen |= s.motor_power_w < 0.0 && !s.engine.on;
    }
    assert!(regen);
    // Clones run on independently.
    let mut twin = pt.clone();
    let a = pt.step(1.0, v, v, AsLoad::default()).unwrap();
    let b = twin.step(1.0, v, v, AsLoad::default()).unwrap();
    assert_eq!(a, b);
}

#[test]
fn channel_names_and_values_line_up() {
    for yaml in [CONV_HOT, HEV_HOT] {
        let mut pt = powertrain(yaml);
        let names = pt.channel_names();
        let s = pt.step(1.0, 0.0, 1.0, AsLoad::default()).unwrap();
        let mut out = Vec::new();
        pt.channel_values(&s, &mut out);
        assert_eq!(out.len(), names.len());
        assert!(out.iter().all(|v| v.is_finite()));
        let mut seen = std::collections::HashSet::new();
        assert!(names.iter().all(|n| seen.insert(*n)), "unique names");
        for n in [
            "engine_speed_rad_per_s",
            "fuel_g_per_s",
            "catalyst_temp_c",
            "shortage_power_w",
        ] {
            assert!(names.contains(&n), "{n}");
        }
        assert_eq!(names.contains(&"soc"), pt.is_hev());
    }
}

#[test]
fn bad_input_is_refused_naming_the_field() {
    let v = vehicle();
    let here = Path::new(".");
    let bad = spec("parallel_hev: {soc_initial: 2}");
    match Powertrain::new(&bad, &v, here).unwrap_err() {
        Error::Data { field, message, .. } => {
            assert_eq!(field, "parallel_hev.soc_initial");
            assert!(message.contains("[0.05, 0.95]"), "{message}");
        }
        e => panic!("{e}"),
    }
    let e = Powertrain::new(&spec("conventional: {engine: fc_si99}"), &v, here).unwrap_err();
    assert!(e.to_string().contains("fc_si41_emis"), "{e}");
    let e = Powertrain::new(
        &spec("conventional: {gearbox: tx_5spd, shift: {upshift_kmh: [20, 40]}}"),
        &v,
        here,
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("conventional.shift.upshift_kmh"),
        "{e}"
    );
    let mut broken = v.clone();
    broken.road_load.wheel_radius_m = 0.0;
    let e = Powertrain::new(&spec(CONV_HOT), &broken, here).unwrap_err();
    assert!(
        e.to_string().contains("vehicle.road_load.wheel_radius_m"),
        "{e}"
    );

    let mut pt = powertrain(CONV_HOT);
    for (dt, v0, v1, e, field) in [
        (0.0, 0.0, 0.0, 0.0, "dt_s"),
        (f64::NAN, 0.0, 0.0, 0.0, "dt_s"),
        (1.0, -1.0, 0.0, 0.0, "v0_m_per_s"),
        (1.0, 0.0, f64::INFINITY, 0.0, "v1_m_per_s"),
        (1.0, 0.0, 0.0, -5.0, "as_load.supply_energy_j"),
        (1.0, 0.0, 0.0, f64::NAN, "as_load.supply_energy_j"),
    ] {
        match pt.step(dt, v0, v1, AsLoad::drawn(e)).unwrap_err() {
            Error::Argument { name, .. } => assert_eq!(name, field),
            other => panic!("{other}"),
        }
    }
    let err = pt.step(1.0, 0.0, 0.0, AsLoad::drawn(-5.0)).unwrap_err();
    assert!(err.to_string().contains("only the HEV"), "{err}");
    match pt.step(0.0, 0.0, 0.0, AsLoad::default()).unwrap_err() {
        Error::Argument {
            name,
            value,
            allowed,
        } => {
            assert_eq!((name.as_str(), value.as_str()), ("dt_s", "0"));
            assert!(allowed.contains("(0, inf) s"), "{allowed}");
        }
        other => panic!("{other}"),
    }
}

// ---- The fuzzy HEV strategy (docs/MODEL.md §8.6) ----

fn repeated(name: &str, n: u32) -> DriveCycle {
    let spec: CycleSpec =
        serde_yaml::from_str(&format!("{{builtin: {name}, repeat: {n}}}")).unwrap();
    DriveCycle::build(&spec, Path::new(".")).unwrap()
}

/// SOC extremes over a run at dt = 1 s, the engine starts, and the summary.
fn soc_run(yaml: &str, c: &DriveCycle) -> (f64, f64, u32, PowertrainSummary) {
    let mut pt = powertrain(yaml);
    let n = c.duration_s().round() as usize;
    let (mut lo, mut hi, mut starts, mut was_on) = (f64::INFINITY, f64::NEG_INFINITY, 0, false);
    for k in 0..n {
        let t0 = k as f64;
        let s = pt
            .step(
                1.0,
                c.speed_m_per_s(t0),
                c.speed_m_per_s(t0 + 1.0),
                AsLoad::default(),
            )
            .unwrap();
        lo = lo.min(s.soc);
        hi = hi.max(s.soc);
        starts += u32::from(s.engine.on && !was_on);
        was_on = s.engine.on;
    }
    (lo, hi, starts, pt.summary())
}

#[test]
fn the_default_hev_strategy_is_fuzzy_and_the_baseline_stays_selectable() {
    let PowertrainSpec::ParallelHev(h) = spec(HEV_COLD) else {
        panic!()
    };
    assert!(matches!(h.strategy, StrategySpec::Fuzzy(_)));
    assert!(spec(HEV_COLD).describe().contains("fuzzy fuzzy_efficiency"));
    let f = run(HEV_COLD, "ece15", 1.0);
    let b = run(HEV_BASELINE_COLD, "ece15", 1.0);
    assert_ne!(f.fuel_g, b.fuel_g);
    // The fuzzy controller loads the engine nearer its best efficiency.
    assert!(f.engine_mean_efficiency > b.engine_mean_efficiency + 0.03);
    for rb in ["fuzzy_fuel", "fuzzy_emissions"] {
        let s = run(
            &format!("parallel_hev: {{strategy: {{fuzzy: {{rule_base: {rb}}}}}}}"),
            "ece15",
            1.0,
        );
        assert!(s.fuel_g > 0.0 && s.fuel_g != f.fuel_g, "{rb}");
    }
}

#[test]
fn fuzzy_hev_sustains_charge_over_10_ece15_and_nedc() {
    // Acceptance: the SOC stays inside its 0.6-0.7 band at every step and ends within 2 % of its start
    // (|ΔSOC| ≤ 0.013 from 0.65); the summary carries the ΔSOC-corrected fuel.
    for yaml in [HEV_COLD, HEV_HOT] {
        for (name, c) in [
            ("10 × ece15", repeated("ece15", 10)),
            ("nedc", cycle("nedc")),
        ] {
            let (lo, hi, starts, s) = soc_run(yaml, &c);
            let (s0, s1) = (s.soc_start.unwrap(), s.soc_end.unwrap());
            assert!(lo >= 0.6 && hi <= 0.7, "{yaml} {name}: SOC in [{lo}, {hi}]");
            assert!((s1 - s0).abs() <= 0.02 * s0, "{yaml} {name}: {s0} → {s1}");
            // The correction is the fuel worth of the SOC change: negative when the SOC rose.
            let corr = s.fuel_l_per_100km_soc_corrected - s.fuel_l_per_100km;
            assert!(
                corr.is_finite() && corr * (s1 - s0) <= 0.0,
                "{name}: {corr}"
            );
            assert!(s.shortage_energy_j < 1e4, "{name}: {}", s.shortage_energy_j);
            assert!(s.audit.residual_j.abs() < 1e-6 * s.audit.fuel_energy_j);
            // Not chattering: fewer engine starts than a few per standstill-to-standstill trip.
            assert!(starts < 80, "{name}: {starts} starts");
        }
    }
}

#[test]
fn a_scenario_naming_a_broken_user_rule_base_is_refused_naming_file_and_field() {
    let dir = std::env::temp_dir().join(format!("ashev_fuzzy_rules_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good =
        crate::map_file::builtin(crate::resources::ResourceKind::RuleBase, "fuzzy_efficiency")
            .unwrap();
    // A user copy of a shipped rule base runs.
    std::fs::write(dir.join("mine.yaml"), good).unwrap();
    // Set index out of range (12 of 11 output sets).
    let out_of_range = good.replacen("  - [ 7,  6,  6,  5,", "  - [12,  6,  6,  5,", 1);
    assert_ne!(out_of_range, good);
    std::fs::write(dir.join("index.yaml"), out_of_range).unwrap();
    // Input sets that leave (5, 6) of the SOC universe uncovered: S5 ends at 5, S6 starts at 6... (S5
    // shrunk to [3.5, 4.5, 5], S6 moved to [6, 6.5, 7]).
    let gap = good
        .replacen(
            "{name: \"S5\", shape: triangle, points: [4.0, 5.0, 6.0]}",
            "{name: \"S5\", shape: triangle, points: [3.5, 4.5, 5.0]}",
            1,
        )
        .replacen(
            "{name: \"S6\", shape: triangle, points: [5.0, 6.0, 7.0]}",
            "{name: \"S6\", shape: triangle, points: [6.0, 6.5, 7.0]}",
            1,
        );
    assert_ne!(gap, good);
    std::fs::write(dir.join("gap.yaml"), gap).unwrap();
    // A malformed table: a row with 10 entries.
    let short_row = good.replacen("  - [ 7,  6,  6,  5,  5,", "  - [ 6,  6,  5,  5,", 1);
    assert_ne!(short_row, good);
    std::fs::write(dir.join("table.yaml"), short_row).unwrap();

    let scenario_text = |rules: &str| {
        format!(
            "version: 1\nname: fz\nvehicle: {{base: small_car}}\ncycle: {{builtin: ece15}}\n\
             powertrain:\n  parallel_hev:\n    strategy: {{fuzzy: {{rule_base: {rules}}}}}\n"
        )
    };
    let prepare = |rules: &str| -> crate::error::Result<()> {
        let s = crate::scenario::load_str(&scenario_text(rules), &dir.join("fz.yaml"))?;
        for v in &s.variants {
            crate::sim::Prepared::new(&s.name, v, &s.base_dir)?;
        }
        Ok(())
    };
    prepare("mine.yaml").unwrap();
    for (file, field_part, words) in [
        ("index.yaml", "rules[0][0]", "12"),
        ("gap.yaml", "inputs[1]", "cover"),
        ("table.yaml", "rules[0]", "11"),
    ] {
        match prepare(file).unwrap_err() {
            Error::Data {
                file: f,
                field,
                message,
            } => {
                assert!(f.ends_with(file), "{f}");
                assert!(field.starts_with(field_part), "{file}: field {field}");
                assert!(message.contains(words), "{file}: {message}");
                assert!(
                    message.contains("parallel_hev.strategy.fuzzy.rule_base"),
                    "{message}"
                );
            }
            e => panic!("{file}: {e}"),
        }
    }
    // A missing file names its path.
    let e = prepare("missing.yaml").unwrap_err();
    assert!(e.to_string().contains("missing.yaml"), "{e}");
    // A range error in the strategy is refused by the scenario loader with its path.
    let e = crate::scenario::load_str(
        &scenario_text("fuzzy_fuel, soc_low: 0.9"),
        &dir.join("fz.yaml"),
    )
    .unwrap_err();
    assert!(e.to_string().contains("fuzzy.soc_high"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Prints the fuzzy-strategy figures of docs/VALIDATION.md (and checks nothing):
/// `cargo test -p ashev-core --lib powertrain::tests::validation_fuzzy_figures -- --nocapture`.
#[test]
#[ignore = "a report, not a check: run with --ignored --nocapture"]
fn validation_fuzzy_figures() {
    println!("| car / strategy | cycle | start | L/100km | SOC-corr. L/100km | SOC end | engine on s | engine eff. | HC | CO | NOx | shortage kJ | trace miss s |");
    let cars = [
        ("conventional", "conventional: {thermal: {start: START}}"),
        ("HEV baseline", "parallel_hev: {thermal: {start: START}, strategy: {baseline: {}}}"),
        ("HEV fuzzy_efficiency", "parallel_hev: {thermal: {start: START}}"),
        ("HEV fuzzy_fuel", "parallel_hev: {thermal: {start: START}, strategy: {fuzzy: {rule_base: fuzzy_fuel}}}"),
        ("HEV fuzzy_emissions", "parallel_hev: {thermal: {start: START}, strategy: {fuzzy: {rule_base: fuzzy_emissions}}}"),
        (
            "HEV fuzzy_emissions, line weights fuel 1 + NOx 1",
            "parallel_hev: {thermal: {start: START}, strategy: {fuzzy: {rule_base: fuzzy_emissions, \
             optimal_line: {weights: {fuel: 1, nox: 1}}}}}",
        ),
    ];
    for (c, start) in [
        ("ece15", "cold"),
        ("ece15", "hot"),
        ("udds", "hot"),
        ("udds", "cold"),
    ] {
        for (name, yaml) in cars {
            let s = run(&yaml.replace("START", start), c, 1.0);
            println!(
                "| {name} | {c} | {start} | {:.2} | {:.2} | {} | {:.0} | {:.3} | {:.3} | {:.3} | {:.3} | {:.1} | {:.0} |",
                s.fuel_l_per_100km,
                s.fuel_l_per_100km_soc_corrected,
                s.soc_end.map_or("-".to_string(), |x| format!("{x:.4}")),
                s.engine_on_time_s,
                s.engine_mean_efficiency,
                s.hc_g_per_km,
                s.co_g_per_km,
                s.nox_g_per_km,
                s.shortage_energy_j / 1000.0,
                s.trace_miss_s,
            );
        }
    }
    println!();
    println!("| controller | cycle | SOC min | SOC max | SOC end | engine starts | L/100km | SOC-corr. L/100km |");
    let fz = |extra: &str| {
        format!("parallel_hev: {{thermal: {{start: hot}}, strategy: {{fuzzy: {{{extra}}}}}}}")
    };
    let variants = [
        (
            "rule base alone (no electric driving)",
            fz("engine_on_torque_fraction: 0, engine_off_torque_fraction: 0"),
        ),
        (
            "fixed thresholds (soc_feedback: false)",
            fz("soc_feedback: false"),
        ),
        ("default fuzzy_efficiency", fz("")),
        ("fuzzy_fuel", fz("rule_base: fuzzy_fuel")),
        ("fuzzy_emissions", fz("rule_base: fuzzy_emissions")),
        (
            "baseline",
            "parallel_hev: {thermal: {start: hot}, strategy: {baseline: {}}}".to_string(),
        ),
    ];
    for (name, yaml) in &variants {
        for (cn, c) in [
            ("10 × ece15", repeated("ece15", 10)),
            ("nedc", cycle("nedc")),
            ("udds", cycle("udds")),
        ] {
            let (lo, hi, starts, s) = soc_run(yaml, &c);
            println!(
                "| {name} | {cn} | {lo:.4} | {hi:.4} | {:.4} | {starts} | {:.2} | {:.2} |",
                s.soc_end.unwrap(),
                s.fuel_l_per_100km,
                s.fuel_l_per_100km_soc_corrected
            );
        }
    }
}

mod roadload_tests {
    use crate::powertrain::roadload::*;
    use crate::vehicle::Vehicle;

    fn small_car() -> RoadLoad {
        let v: Vehicle = serde_yaml::from_str(
            crate::resources::find(crate::resources::ResourceKind::Vehicle, "small_car")
                .unwrap()
                .text,
        )
        .unwrap();
        RoadLoad::of(&v)
    }

    #[test]
    fn constant_speed_cruise_is_the_closed_form() {
        // Truth: P = ½ ρ C_d A v³ + m g c_rr v with the Table 1 / VEH_SMCAR numbers.
        let r = small_car();
        for kmh in [15.0, 50.0, 90.0, 120.0] {
            let v = kmh / 3.6;
            let want = 0.5 * 1.2 * 0.335 * 2.0 * v * v * v + 1535.9 * 9.81 * 0.009 * v;
            for dt in [1e-3, 1.0] {
                let d = r.over_step(dt, v, v);
                assert!((d.power_w - want).abs() < 1e-9 * want, "{kmh} km/h");
                assert_eq!(d.translational_j, 0.0);
            }
            assert!((r.cruise_power_w(v) - want).abs() < 1e-9 * want);
        }
        // 90 km/h: 6281.25 W aero (0.402 kg/m × 25³) + 3390.12 W rolling (1535.9 × 9.81 × 0.009 × 25).
        assert!((r.cruise_power_w(25.0) - 9671.37).abs() < 0.01);
    }

    #[test]
    fn acceleration_work_uses_the_effective_mass_and_exact_integrals() {
        // Truth: m_eff = m + 4 J_w / r², and the aero integral by composite Simpson over the linear speed.
        let r = small_car();
        let m_eff = 1535.9 + 4.0 * 3.26391 / (0.282 * 0.282);
        assert!((r.effective_mass_kg() - m_eff).abs() < 1e-9);
        let (dt, v0, v1) = (2.0, 3.0, 8.0);
        let d = r.over_step(dt, v0, v1);
        let n = 2000;
        let h = dt / n as f64;
        let v = |t: f64| v0 + (v1 - v0) * t / dt;
        let f = |t: f64| 0.5 * 1.2 * 0.335 * 2.0 * v(t).powi(3);
        let mut simpson = f(0.0) + f(dt);
        for i in 1..n {
            simpson += if i % 2 == 1 { 4.0 } else { 2.0 } * f(i as f64 * h);
        }
        simpson *= h / 3.0;
        assert!((d.aero_j - simpson).abs() < 1e-9 * simpson);
        let work = d.power_w * dt;
        let want = 0.5 * m_eff * (v1 * v1 - v0 * v0) + simpson + 1535.9 * 9.81 * 0.009 * 5.5 * dt;
        assert!((work - want).abs() < 1e-6 * want);
        assert!((d.distance_m - 11.0).abs() < 1e-12);
    }

    #[test]
    fn coast_down_needs_no_wheel_power() {
        // Truth: m_eff dv/dt = −(a v² + b) has v(t) = √(b/a) tan(atan(v0 √(a/b)) − √(ab) t / m_eff).
        // Driven backward along that speed, the wheel power is zero to the discretisation error.
        let r = small_car();
        let (a, b) = (r.half_rho_cda_kg_per_m, 1535.9 * 9.81 * 0.009);
        let m = r.effective_mass_kg();
        let v = |t: f64| {
            (b / a).sqrt() * ((25.0 * (a / b).sqrt()).atan() - (a * b).sqrt() * t / m).tan()
        };
        let dt = 0.01;
        let mut worst: f64 = 0.0;
        for k in 0..3000 {
            let t = k as f64 * dt;
            let d = r.over_step(dt, v(t), v(t + dt));
            worst = worst.max(d.power_w.abs() / r.cruise_power_w(d.speed_mean_m_per_s));
        }
        // Cruise power is ~10 kW at 25 m/s; the linear-speed error is O(dt²).
        assert!(worst < 1e-4, "{worst}");
        // Without the wheels' inertia the same speed trace would need power: the wheels' share is real.
        let d = r.over_step(dt, v(0.0), v(dt));
        let wheel_share = 0.5 * 4.0 * 3.26391 / (0.282 * 0.282) * (v(dt).powi(2) - 25.0 * 25.0);
        assert!((d.wheel_rotation_j - wheel_share).abs() < 1e-9);
        let without_wheels = d.power_w - d.wheel_rotation_j / dt;
        assert!(
            without_wheels / r.cruise_power_w(25.0) > 0.05,
            "{without_wheels}"
        );
    }
}

mod trace_tests {
    use crate::powertrain::trace::*;

    #[test]
    fn missing_force_integrates_and_spare_force_recovers() {
        let mut t = TraceEstimator::new(1000.0, 0.5);
        // 1 kN missing at 10 m/s (10 kW) for 1 s: 1 m/s behind.
        t.step(1.0, 10.0, 10_000.0, 0.0);
        assert!((t.error_m_per_s() - 1.0).abs() < 1e-12);
        assert_eq!(t.miss_time_s(), 1.0);
        // 5 kW spare at 10 m/s: 0.5 m/s² back.
        t.step(1.0, 10.0, 0.0, 5000.0);
        assert!((t.error_m_per_s() - 0.5).abs() < 1e-12);
        t.step(1.0, 10.0, 0.0, 5000.0);
        assert_eq!(t.error_m_per_s(), 0.0);
        assert_eq!(t.worst_m_per_s(), 1.0);
        t.step(1.0, 10.0, 10_000.0, 0.0);
        t.step(1.0, 0.0, 0.0, 0.0);
        assert_eq!(t.error_m_per_s(), 0.0);
    }
}

mod audit_tests {
    use crate::powertrain::audit::*;

    #[test]
    fn residual_is_sources_minus_sinks() {
        let a = EnergyAudit {
            fuel_energy_j: 100.0,
            battery_chemical_out_j: -10.0,
            shortage_j: 1.0,
            speed_jump_energy_j: 2.0,
            engine_losses_j: 70.0,
            aero_j: 5.0,
            friction_braking_j: 3.0,
            kinetic_energy_change_j: 4.0,
            ..EnergyAudit::default()
        }
        .close();
        assert_eq!(a.sources_j, 93.0);
        assert_eq!(a.sinks_j, 82.0);
        assert_eq!(a.residual_j, 11.0);
    }

    #[test]
    fn soc_correction_is_zero_without_a_soc_change_and_uses_the_fallbacks() {
        assert_eq!(soc_correction_fuel_g(0.0, 0.3, 0.8, 42600.0), 0.0);
        let g = soc_correction_fuel_g(1e6, 0.25, 0.8, 42600.0);
        assert!((g - 1e6 / (0.2 * 42600.0)).abs() < 1e-9);
        assert_eq!(
            soc_correction_fuel_g(-1e6, f64::NAN, 0.0, 42600.0),
            -1e6 / (0.25 * 0.8 * 42600.0)
        );
    }
}

mod spec_tests {
    use crate::powertrain::engine::thermal::StartCondition;
    use crate::powertrain::spec::*;

    fn parse(text: &str) -> Result<PowertrainSpec, serde_yaml::Error> {
        serde_yaml::from_str(text)
    }

    #[test]
    fn empty_mappings_are_the_studys_cars() {
        let c = parse("conventional: {}").unwrap();
        assert_eq!(c, PowertrainSpec::Conventional(ConventionalSpec::default()));
        c.validate().unwrap();
        assert_eq!(parse("conventional:").unwrap(), c);
        let h = parse("parallel_hev: {}").unwrap();
        assert_eq!(h, PowertrainSpec::ParallelHev(HevSpec::default()));
        assert_eq!(parse("parallel_hev: ~").unwrap(), h);
        h.validate().unwrap();
        let PowertrainSpec::ParallelHev(h) = h else {
            unreachable!()
        };
        assert_eq!(h.modules, 14);
        assert_eq!(h.motor_power_kw, 13.5);
        assert_eq!(h.soc_initial, 0.65);
        assert_eq!(h.accessory_elec_power_w, 700.0);
        assert_eq!(h.torque_coupler_ratio, 1.7368);
    }

    #[test]
    fn values_are_read_and_round_trip() {
        let s = parse(
            "conventional: {engine: fc_si41_emis, engine_power_kw: 10, thermal: {start: hot}, \
             shift: {upshift_kmh: [20, 35, 60, 80], hysteresis_kmh: 3}}",
        )
        .unwrap();
        s.validate().unwrap();
        let PowertrainSpec::Conventional(c) = &s else {
            panic!()
        };
        assert_eq!(c.engine_side.engine_power_kw, Some(10.0));
        assert_eq!(c.engine_side.thermal.start, StartCondition::Hot);
        assert_eq!(c.engine_side.shift.hysteresis_kmh, 3.0);
        let back: PowertrainSpec =
            serde_yaml::from_str(&serde_yaml::to_string(&s).unwrap()).unwrap();
        assert_eq!(s, back);
        let h = parse("parallel_hev: {strategy: {baseline: {soc_low: 0.5}}}").unwrap();
        let back: PowertrainSpec =
            serde_yaml::from_str(&serde_yaml::to_string(&h).unwrap()).unwrap();
        assert_eq!(h, back);
        assert!(h.describe().contains("parallel HEV"), "{}", h.describe());
        assert!(s.describe().contains("scaled to 10 kW"), "{}", s.describe());
    }

    #[test]
    fn shape_errors_name_the_key() {
        let e = parse("conventional: {}\nparallel_hev: {}").unwrap_err();
        assert!(e.to_string().contains("exactly one"), "{e}");
        let e = parse("{}").unwrap_err();
        assert!(e.to_string().contains("got none"), "{e}");
        let e = parse("series_hev: {}").unwrap_err();
        assert!(e.to_string().contains("series_hev"), "{e}");
        // The cars are read through their flat file forms, named as the cars in messages.
        let e = parse("conventional: 5").unwrap_err();
        assert!(
            e.to_string().contains("expected struct ConventionalSpec"),
            "{e}"
        );
        let e = parse("parallel_hev: [1]").unwrap_err();
        assert!(e.to_string().contains("expected struct HevSpec"), "{e}");
        let e = parse("parallel_hev: {motor_kw: 3}").unwrap_err();
        assert!(
            e.to_string()
                .contains("`accessory_elec_power_w`, `trace_tolerance_kmh`, `motor`"),
            "{e}"
        );
        let e = parse("conventional: {idle_rpm: 800}").unwrap_err();
        assert!(e.to_string().contains("idle_rpm"), "{e}");
        let e = parse("conventional: {thermal: {start: lukewarm}}").unwrap_err();
        assert!(e.to_string().contains("lukewarm"), "{e}");
        let e = parse("parallel_hev: {modules: -3}").unwrap_err();
        assert!(e.to_string().contains("modules"), "{e}");
    }

    #[test]
    fn out_of_range_values_are_refused_with_their_path() {
        let cases = [
            (
                "conventional: {idle_speed_rad_per_s: -1}",
                "conventional.idle_speed_rad_per_s",
                "(0, 300]",
            ),
            (
                "conventional: {engine_time_constant_s: 20}",
                "conventional.engine_time_constant_s",
                "[0, 10]",
            ),
            (
                "conventional: {engine_power_kw: 0}",
                "conventional.engine_power_kw",
                "(0, 1000]",
            ),
            (
                "conventional: {accessory_mech_power_w: .nan}",
                "conventional.accessory_mech_power_w",
                "[0, 20000]",
            ),
            (
                "conventional: {thermal: {ambient_c: 90}}",
                "conventional.thermal.ambient_c",
                "[-40, 50]",
            ),
            (
                "conventional: {shift: {upshift_kmh: [24, 20, 64, 75]}}",
                "conventional.shift.upshift_kmh[1]",
                "strictly increasing",
            ),
            (
                "conventional: {shift: {hysteresis_kmh: 30}}",
                "conventional.shift.hysteresis_kmh",
                "below the first upshift",
            ),
            ("conventional: {engine: ''}", "conventional.engine", "empty"),
            (
                "parallel_hev: {soc_initial: 1.5}",
                "parallel_hev.soc_initial",
                "[0.05, 0.95]",
            ),
            (
                "parallel_hev: {modules: 0}",
                "parallel_hev.modules",
                "[1, 1000]",
            ),
            (
                "parallel_hev: {motor_power_kw: -13.5}",
                "parallel_hev.motor_power_kw",
                "(0, 1000]",
            ),
            (
                "parallel_hev: {torque_coupler_ratio: 0}",
                "parallel_hev.torque_coupler_ratio",
                "(0, 20]",
            ),
            (
                "parallel_hev: {strategy: {baseline: {soc_low: 0.8, soc_high: 0.7}}}",
                "parallel_hev.strategy.baseline.soc_high",
                "above soc_low",
            ),
            (
                "parallel_hev: {strategy: {baseline: {min_torque_fraction: 2}}}",
                "parallel_hev.strategy.baseline.min_torque_fraction",
                "[0, 1]",
            ),
        ];
        for (text, field, msg) in cases {
            let e = parse(text)
                .unwrap_or_else(|e| panic!("{text}: {e}"))
                .validate()
                .unwrap_err();
            assert_eq!(e.field, field, "{text}");
            assert!(e.message.contains(msg), "{text}: {}", e.message);
        }
    }

    #[test]
    fn shift_speeds_must_match_the_gear_count() {
        let s = ShiftSpec::default();
        assert_eq!(s.upshift_for(5).unwrap(), DEFAULT_UPSHIFT_KMH.to_vec());
        assert_eq!(s.upshift_for(4).unwrap_err().field, "upshift_kmh");
        let s = ShiftSpec {
            upshift_kmh: Some(vec![20.0, 40.0]),
            hysteresis_kmh: 2.0,
            kickdown: true,
        };
        assert_eq!(s.upshift_for(3).unwrap(), vec![20.0, 40.0]);
        let e = s.upshift_for(5).unwrap_err();
        assert!(e.message.contains("got 2"), "{}", e.message);
    }
}

mod driveline_tests {
    use crate::powertrain::driveline::*;

    #[test]
    fn shifts_follow_the_speed_table_with_hysteresis() {
        let mut s = ShiftSchedule::new(&[24.0, 40.0, 64.0, 75.0], 5.0, true);
        let kmh = |v: f64| v / 3.6;
        let any = |_: usize| Some(1e9);
        assert_eq!(s.select(kmh(10.0), 0.0, any), 0);
        assert_eq!(s.select(kmh(23.9), 0.0, any), 0);
        assert_eq!(s.select(kmh(24.0), 0.0, any), 1);
        // Back to 22 km/h: still second (downshift below 19 km/h).
        assert_eq!(s.select(kmh(22.0), 0.0, any), 1);
        assert_eq!(s.select(kmh(18.9), 0.0, any), 0);
        // Skipping gears in one step.
        assert_eq!(s.select(kmh(80.0), 0.0, any), 4);
        assert_eq!(s.select(kmh(71.0), 0.0, any), 4);
        assert_eq!(s.select(kmh(69.0), 0.0, any), 3);
        assert_eq!(s.select(kmh(30.0), 0.0, any), 1);
        assert_eq!(s.select(0.0, 0.0, any), 0);
    }

    #[test]
    fn kickdown_takes_a_lower_gear_under_full_load_and_releases_with_hysteresis() {
        let mut s = ShiftSchedule::new(&[24.0, 40.0, 64.0, 75.0], 5.0, true);
        let v = 70.0 / 3.6; // scheduled: 4th (index 3)
                            // Capacity rises in lower gears (faster engine); first gear over-speeds.
        let cap = |g: usize| [None, Some(32e3), Some(30e3), Some(22e3), Some(17e3)][g];
        assert_eq!(s.select(v, 10e3, cap), 3);
        assert_eq!(s.select(v, 25e3, cap), 2);
        // More than any gear can give: the one that gives most, never the over-speeding one.
        assert_eq!(s.select(v, 40e3, cap), 1);
        // Demand falls: back up one gear per step once below 85 % of the next gear's capacity.
        assert_eq!(s.select(v, 27e3, cap), 1);
        assert_eq!(s.select(v, 25e3, cap), 2);
        assert_eq!(s.select(v, 18e3, cap), 3);
        assert_eq!(s.scheduled_gear_index(), 3);
        let mut off = ShiftSchedule::new(&[24.0, 40.0, 64.0, 75.0], 5.0, false);
        off.select(v, 0.0, cap);
        assert_eq!(off.select(v, 40e3, cap), 3);
    }

    #[test]
    fn gearbox_flow_is_reversible_and_lossy() {
        let eta = 0.95;
        let t = input_torque_for(1000.0, 100.0, eta);
        assert!((output_power(t * 100.0, eta) - 1000.0).abs() < 1e-9);
        let t = input_torque_for(-1000.0, 100.0, eta);
        assert!((t * 100.0 - -950.0).abs() < 1e-9);
        assert!((output_power(t * 100.0, eta) - -1000.0).abs() < 1e-9);
        assert_eq!(input_torque_for(500.0, 0.0, eta), 0.0);
    }

    #[test]
    fn clutch_modes() {
        assert_eq!(ClutchMode::select(100.0, 84.0, -5.0), ClutchMode::Engaged);
        assert_eq!(ClutchMode::select(50.0, 84.0, 5.0), ClutchMode::Slipping);
        assert_eq!(ClutchMode::select(50.0, 84.0, 0.0), ClutchMode::Open);
        assert_eq!(ClutchMode::select(0.0, 84.0, 0.0), ClutchMode::Open);
    }
}

mod gearbox_tests {
    use crate::map_file::{builtin, parse};
    use crate::powertrain::gearbox::*;
    use crate::resources::ResourceKind;
    use std::path::Path;

    fn tx() -> Gearbox {
        crate::map_file::load::<crate::powertrain::gearbox::Gearbox>("tx_5spd", Path::new("."))
            .unwrap()
    }

    fn raw_tx() -> RawGearbox {
        serde_yaml::from_str(builtin(ResourceKind::Gearbox, "tx_5spd").unwrap()).unwrap()
    }

    #[test]
    fn ratios_are_advisors_overall_ratios() {
        // Truth: reference/advisor/tx_5spd.yaml, gb_ratio = [13.45 7.57 5.01 3.77 3.77*3.77/5.01];
        // docs/MODEL.md §7.3 keeps the 5th unrounded (2.84 is its rounding).
        let g = tx();
        assert_eq!(g.gear_count(), 5);
        assert_eq!(&g.ratios()[..4], &[13.45, 7.57, 5.01, 3.77]);
        assert!((g.ratios()[4] - 3.77 * 3.77 / 5.01).abs() < 1e-15);
        assert!((g.ratios()[4] - 2.84).abs() < 0.005);
        assert_eq!(g.efficiency(), 0.95);
        assert_eq!(g.inertia_kg_m2(), 0.0);
        assert!((g.mass_kg() - 113.8322).abs() < 1e-4); // tx_mass_kg
    }

    #[test]
    fn bad_input_is_refused_naming_the_field() {
        let mut raw = raw_tx();
        raw.ratios.swap(1, 2);
        let e = Gearbox::new(raw).unwrap_err();
        assert_eq!(e.field, "ratios[2]");
        assert!(e.message.contains("strictly decreasing"));

        let mut raw = raw_tx();
        raw.ratios[4] = 3.77;
        assert_eq!(Gearbox::new(raw).unwrap_err().field, "ratios[4]");

        let mut raw = raw_tx();
        raw.ratios[4] = -2.84;
        assert_eq!(Gearbox::new(raw).unwrap_err().field, "ratios[4]");

        let mut raw = raw_tx();
        raw.ratios.clear();
        assert_eq!(Gearbox::new(raw).unwrap_err().field, "ratios");

        let mut raw = raw_tx();
        raw.efficiency = 0.0;
        assert_eq!(Gearbox::new(raw).unwrap_err().field, "efficiency");

        let mut raw = raw_tx();
        raw.efficiency = f64::NAN;
        assert_eq!(Gearbox::new(raw).unwrap_err().field, "efficiency");
    }

    #[test]
    fn unknown_key_is_refused() {
        let text = builtin(ResourceKind::Gearbox, "tx_5spd").unwrap().replace(
            "efficiency: 0.95",
            "efficiency: 0.95\nfinal_drive_ratio: 3.9",
        );
        let e = parse::<Gearbox>(&text, "g.yaml").unwrap_err();
        assert!(e.to_string().contains("final_drive_ratio"), "{e}");
    }

    #[test]
    fn serde_round_trip() {
        let g = tx();
        let back: Gearbox = serde_yaml::from_str(&serde_yaml::to_string(&g).unwrap()).unwrap();
        assert_eq!(g, back);
    }
}
