//! ECMS tests against independent truth: the optimiser against a brute-force minimum of an analytic cost
//! on a finer grid, the two ends of the equivalence factor on a whole cycle, energy conservation, and bad
//! input.

use std::path::Path;

use super::*;
use crate::cycle::{CycleSpec, DriveCycle};
use crate::powertrain::strategy::{
    EcmsSpec, EcmsStrategy, EnergyManager, SplitCost, SplitPowers, SplitRequest,
};
use crate::vehicle::Vehicle;

/// An analytic split cost: fuel power `a + b (T − T0)²` with the engine on (0 off), battery chemical
/// power `c (T_req − T)` (the motor makes up the difference, losslessly), no shortage unless the engine
/// is off and the request exceeds `motor_max`.
struct Quadratic {
    t_req: f64,
    t0: f64,
    motor_max: f64,
}

impl Quadratic {
    fn fuel(&self, t: f64) -> f64 {
        800.0 + 40.0 * (t - self.t0).powi(2)
    }
}

impl SplitCost for Quadratic {
    fn powers(&self, on: bool, t: f64) -> SplitPowers {
        let (t_e, fuel) = if on { (t, self.fuel(t)) } else { (0.0, 0.0) };
        let t_m = (self.t_req - t_e).min(self.motor_max);
        SplitPowers {
            fuel_w: fuel,
            battery_chemical_w: 100.0 * t_m,
            shaft_shortage_n_m: (self.t_req - t_e - t_m).max(0.0),
            engine_torque_n_m: t_e,
            motor_torque_n_m: t_m,
        }
    }
}

fn request(t_req: f64, t_max: f64) -> SplitRequest {
    SplitRequest {
        dt_s: 0.1,
        shaft_speed_rad_per_s: 200.0,
        shaft_torque_request_n_m: t_req,
        soc: 0.65,
        engine_torque_max_n_m: t_max,
        motor_torque_max_n_m: 40.0,
        motor_torque_min_n_m: -40.0,
        vehicle_speed_m_per_s: 10.0,
        engine_was_on: true,
    }
}

fn ecms(s: f64, n: u32) -> EcmsStrategy {
    EcmsStrategy::new(&EcmsSpec {
        equivalence_factor: s,
        torque_candidates: n,
        ..EcmsSpec::default()
    })
}

#[test]
fn the_chosen_split_is_the_brute_force_minimum_of_the_cost() {
    // Truth: the analytic cost J(T) = 800 + 40 (T − T0)² + s·100 (T_req − T) has its minimum at
    // T* = T0 + 100 s / 80 (inside [0, T_max] here); on a grid of spacing h the best grid point is within
    // h/2 of T*, and a brute force over a 10× finer grid finds a cost no lower than ECMS's by more than
    // 40 (h/2)² (the curvature bound).
    let t_max = 100.0;
    for (s, t0, t_req) in [(2.5, 30.0, 50.0), (0.5, 60.0, 20.0), (4.0, 10.0, 80.0)] {
        let cost = Quadratic {
            t_req,
            t0,
            motor_max: 1e9,
        };
        let d = ecms(s, 41).decide_costed(&request(t_req, t_max), &cost);
        assert!(d.engine_on, "s {s}");
        let j = |t: f64| cost.fuel(t) + s * 100.0 * (t_req - t);
        let h = t_max / 40.0;
        let t_star = (t0 + 100.0 * s / 80.0).clamp(0.0, t_max);
        assert!(
            (d.engine_torque_n_m - t_star).abs() <= 0.5 * h + 1e-9,
            "s {s}: {} vs {t_star}",
            d.engine_torque_n_m
        );
        let fine_min = (0..=400)
            .map(|i| j(t_max * f64::from(i) / 400.0))
            .fold(f64::INFINITY, f64::min);
        let chosen = j(d.engine_torque_n_m);
        assert!(chosen >= fine_min - 1e-9);
        assert!(chosen - fine_min <= 40.0 * (0.5 * h).powi(2) + 1e-9);
        // Engine off costs s·100·T_req (no shortage): not cheaper than the engine-on choice.
        assert!(s * 100.0 * t_req >= chosen, "s {s}");
    }
}

#[test]
fn engine_off_wins_when_cheapest_and_shortage_is_avoided_first() {
    // Small s: the battery is nearly free, so the engine stays off when the motor can cover the request …
    let cost = Quadratic {
        t_req: 30.0,
        t0: 50.0,
        motor_max: 40.0,
    };
    let d = ecms(0.01, 41).decide_costed(&request(30.0, 100.0), &cost);
    assert!(!d.engine_on);
    // … but not when the motor alone would miss the request (engine off leaves 20 N·m undelivered).
    let cost = Quadratic {
        t_req: 60.0,
        t0: 50.0,
        motor_max: 40.0,
    };
    let d = ecms(0.01, 41).decide_costed(&request(60.0, 100.0), &cost);
    assert!(d.engine_on && d.engine_torque_n_m >= 20.0 - 1e-9);
}

fn vehicle() -> Vehicle {
    serde_yaml::from_str(
        crate::resources::find(crate::resources::ResourceKind::Vehicle, "small_car")
            .unwrap()
            .text,
    )
    .unwrap()
}

fn run_ece15(yaml: &str) -> PowertrainSummary {
    let spec: PowertrainSpec = serde_yaml::from_str(yaml).unwrap();
    let mut pt = Powertrain::new(&spec, &vehicle(), Path::new(".")).unwrap();
    let cycle = DriveCycle::build(&CycleSpec::builtin("ece15"), Path::new(".")).unwrap();
    let dt = 0.1;
    let n = (cycle.duration_s() / dt).round() as u64;
    for k in 0..n {
        let (t0, t1) = (k as f64 * dt, ((k + 1) as f64 * dt).min(cycle.duration_s()));
        pt.step(
            t1 - t0,
            cycle.speed_m_per_s(t0),
            cycle.speed_m_per_s(t1),
            AsLoad::drawn(200.0 * (t1 - t0)),
        )
        .unwrap();
    }
    pt.summary()
}

fn ecms_yaml(s: f64) -> String {
    format!("parallel_hev: {{thermal: {{start: cold}}, strategy: {{ecms: {{equivalence_factor: {s}}}}}}}")
}

#[test]
fn a_dear_battery_is_charged_a_free_one_drained_and_energy_is_conserved() {
    // Truth: conservation (the audit books each term from its own quantity) and the two ends of s: at
    // s = 10 a joule from the battery costs more than the fuel to make it, so the engine charges; at
    // s = 0.01 the battery is nearly free, so the motor drives whenever it can and the SOC falls.
    let dear = run_ece15(&ecms_yaml(10.0));
    let free = run_ece15(&ecms_yaml(0.01));
    let fuzzy = run_ece15("parallel_hev: {thermal: {start: cold}}");
    let soc = |s: &PowertrainSummary| (s.soc_start.unwrap(), s.soc_end.unwrap());
    let (d0, d1) = soc(&dear);
    let (f0, f1) = soc(&free);
    assert!(d1 > d0 + 0.01, "{d0} -> {d1}");
    assert!(f1 < f0 - 0.01, "{f0} -> {f1}");
    assert!(free.fuel_g < dear.fuel_g);
    for s in [&dear, &free] {
        let a = &s.audit;
        // Relative to all the energy put in: with a free battery the light built-up car may burn no
        // fuel at all on ECE-15.
        assert!(
            a.residual_j.abs() < 1e-6 * a.sources_j,
            "residual {} of {}",
            a.residual_j,
            a.sources_j
        );
        // Limits respected: the battery stayed inside (0, 1) and the trace was met.
        let (_, end) = soc(s);
        assert!(end > 0.0 && end < 1.0);
        // Trace kept as well as the fuzzy manager keeps it (both miss a little in the lags of engine and
        // motor, of the order of a kJ over the cycle).
        assert!(
            a.shortage_j < 2.0 * fuzzy.audit.shortage_j + 1.0,
            "shortage {} against the fuzzy manager's {}",
            a.shortage_j,
            fuzzy.audit.shortage_j
        );
    }
}

#[test]
fn an_equivalence_factor_out_of_range_is_refused_naming_the_field() {
    for bad in [0.0, -1.0, 10.5, f64::NAN] {
        let spec = EcmsSpec {
            equivalence_factor: bad,
            ..EcmsSpec::default()
        };
        let e = crate::powertrain::strategy::StrategySpec::Ecms(spec)
            .validate()
            .unwrap_err();
        assert_eq!(e.field, "ecms.equivalence_factor", "{bad}");
    }
    assert!(
        crate::powertrain::strategy::StrategySpec::Ecms(EcmsSpec::default())
            .validate()
            .is_ok()
    );
}

/// Wraps ECMS and keeps its last decision (shared with the test through the `Arc`).
#[derive(Debug, Clone)]
struct Recorder {
    inner: EcmsStrategy,
    last: std::sync::Arc<std::sync::Mutex<Option<crate::powertrain::strategy::SplitDecision>>>,
}

impl EnergyManager for Recorder {
    fn decide(&mut self, r: &SplitRequest) -> crate::powertrain::strategy::SplitDecision {
        self.inner.decide(r)
    }
    fn decide_costed(
        &mut self,
        r: &SplitRequest,
        cost: &dyn SplitCost,
    ) -> crate::powertrain::strategy::SplitDecision {
        let d = self.inner.decide_costed(r, cost);
        *self.last.lock().unwrap() = Some(d);
        d
    }
    fn name(&self) -> &'static str {
        "recorder"
    }
    fn clone_box(&self) -> Box<dyn EnergyManager> {
        Box::new(self.clone())
    }
}

/// One HEV step at shaft speed `w` (engaged, steady) asked for `t_req` with `as_w` on the bus, decided
/// by ECMS with factor `s`; returns the decision, the test's own cost of an engine torque at the shaft
/// (None: engine off; infinite for a split that misses the request), the motor limits and the engine's
/// full torque.
#[allow(clippy::type_complexity)]
fn one_step(
    s: f64,
    w: f64,
    t_req: f64,
    as_w: f64,
) -> (
    crate::powertrain::strategy::SplitDecision,
    Box<dyn Fn(Option<f64>) -> f64>,
    (f64, f64),
    f64,
) {
    let spec: PowertrainSpec = serde_yaml::from_str(&format!(
        "parallel_hev: {{thermal: {{start: hot}}, strategy: {{ecms: {{equivalence_factor: {s}}}}}}}"
    ))
    .unwrap();
    let mut pt = Powertrain::new(&spec, &vehicle(), Path::new(".")).unwrap();
    let last = std::sync::Arc::new(std::sync::Mutex::new(None));
    let Kind::Hev(h) = &mut pt.kind else {
        panic!("not an HEV")
    };
    h.manager = Box::new(Recorder {
        inner: ecms(s, 41),
        last: last.clone(),
    });
    let input = crate::powertrain::shaft::ShaftInput {
        dt_s: 0.1,
        vehicle_speed_m_per_s: 15.0,
        standstill: false,
        shaft_speed_rad_per_s: w,
        shaft_speed_start_rad_per_s: w,
        shaft_speed_end_rad_per_s: w,
        shaft_accel_rad_per_s2: 0.0,
        torque_request_n_m: t_req,
        as_power_w: as_w,
    };
    assert!(w > pt.engine.idle_speed_rad_per_s());
    let e = &h.electric;
    let (m_max, m_min) = e.motor_limits_at_shaft(w, e.accessory_elec_power_w() + as_w, 0.1);
    let t_e_max = pt.engine.torque_max_n_m(w);
    // The test's own cost from the component maps: engine fuel map × LHV (crank torque = shaft torque, no
    // mechanical accessories, steady), motor electrical-power map at k·ω, k⁻¹·T_m, the R-int battery.
    let map = pt.engine.map().clone();
    let motor = e.motor().clone();
    let pack = e.pack().clone();
    let (k, soc, temp, eta_c) = (
        e.coupler_ratio(),
        e.soc(),
        e.temperature_c(),
        e.coulombic_efficiency(),
    );
    let bus_other = e.accessory_elec_power_w() + as_w;
    let cost = move |t_e: Option<f64>| {
        let (t_shaft, fuel_w) = match t_e {
            None => (0.0, 0.0),
            Some(t) => {
                let t = t.max(t_req - m_max).min(t_req - m_min);
                let fuel = if t <= 0.0 {
                    0.0
                } else {
                    map.fuel_g_per_s(w, t)
                };
                (t, fuel * map.fuel_lower_heating_value_j_per_g())
            }
        };
        let t_m = (t_req - t_shaft).clamp(m_min, m_max);
        if t_req - t_shaft - t_m > 1e-9 {
            return f64::INFINITY; // misses the request: never preferred while a split meets it
        }
        let p = motor.electrical_power_w(k * w, t_m / k) + bus_other;
        let voc = pack.voc_v(soc, temp);
        let r = if p >= 0.0 {
            pack.resistance_discharge_ohm(soc, temp)
        } else {
            pack.resistance_charge_ohm(soc, temp)
        };
        let i = (voc - (voc * voc - 4.0 * r * p).sqrt()) / (2.0 * r);
        let chem = voc * i * if i < 0.0 { eta_c } else { 1.0 };
        fuel_w + s * chem
    };
    hev::split(&mut pt.engine, h, 0.0, 0.0, &input);
    let d = last.lock().unwrap().expect("ECMS decided");
    (d, Box::new(cost), (m_max, m_min), t_e_max)
}

#[test]
fn on_one_step_the_choice_is_the_brute_force_minimum_of_the_cost_from_the_maps() {
    // Truth: the test's own evaluation of J = P_fuel + s·P_batt from the engine's fuel map, the motor's
    // power map and the R-int pack. ECMS's answer is the least of the test's J over ECMS's own candidate
    // set, and a 10× finer grid finds nothing lower than 1 % of J below it.
    let mut interior = 0;
    for (s, t_req) in [(2.5, 40.0), (3.0, 70.0), (1.0, 20.0), (4.0, 40.0)] {
        let (d, cost, _, t_e_max) = one_step(s, 250.0, t_req, 150.0);
        if d.engine_on && d.engine_torque_n_m > 0.0 && d.engine_torque_n_m < t_e_max {
            interior += 1;
        }
        let chosen = cost(d.engine_on.then_some(d.engine_torque_n_m));
        let grid = |n: u32| {
            (0..n)
                .map(|i| cost(Some(t_e_max * f64::from(i) / f64::from(n - 1))))
                .fold(cost(None), f64::min)
        };
        let coarse = grid(41);
        let fine = grid(401);
        assert!(
            (chosen - coarse).abs() <= 1e-9 * coarse.abs().max(1.0),
            "s {s} T_req {t_req}: chosen {chosen} vs brute force {coarse}"
        );
        assert!(fine <= coarse + 1e-9);
        assert!(
            coarse - fine <= 0.01 * coarse.abs(),
            "s {s}: {coarse} vs finer {fine}"
        );
    }
    // Not only the engine-off corner: some cases choose a part-load engine torque.
    assert!(interior >= 2, "{interior}");
}

#[test]
fn with_a_free_battery_the_motor_gives_all_it_can_and_with_a_dear_one_it_charges() {
    // s → 0: the engine makes only what the motor cannot (its torque clamps to T_req − motor max).
    let (d, _, (m_max, _), _) = one_step(1e-6, 250.0, 100.0, 150.0);
    assert!(d.engine_on, "the motor alone cannot give 100 N·m");
    assert!(m_max < 100.0);
    assert!(d.engine_torque_n_m <= 100.0 - m_max + 1e-9);
    // s large: the engine makes more than the request, and the motor generates (within its limit).
    let (d, _, (_, m_min), _) = one_step(10.0, 250.0, 20.0, 150.0);
    assert!(d.engine_on && d.engine_torque_n_m > 20.0, "{d:?}");
    assert!(m_min < 0.0);
}
