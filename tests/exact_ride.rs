//! The exact ride discretisation (`simulation.integrator: exact`, ride/exact.rs) against an independent
//! reference: classical RK4 at a tenth of the step (0.1 ms), on the shipped ride cases, both sampled at
//! the same 1 ms instants. Also its convergence, and the hand-over to RK4 where a force limit bites or
//! a tyre lifts off.

use ashev_core::cycle::DriveCycle;
use ashev_core::ride::{
    Carry, CornerOutputs, ExactStep, RideModel, State, StepKind, I_ACT_NEG_J, I_ACT_NET_J,
    I_ACT_POS_J, I_BOUNCE_VEL, I_DAMPER_J, I_PITCH_VEL, I_ROLL_VEL, I_WHEEL_VEL,
};
use ashev_core::road::Road;
use ashev_core::scenario::{self, Variant};
use std::path::Path;

/// Ride figures of a run sampled every `dt` (the figures the summary reports, computed here from the
/// samples so that they do not depend on the recorder).
#[derive(Debug, Clone, Copy)]
struct Figures {
    /// RMS bounce, pitch and roll accelerations.
    acc_rms: [f64; 3],
    /// Largest |suspension travel| over the corners, m.
    travel_max_m: f64,
    /// RMS of the tyre force's dynamic part over the corners, N.
    tyre_dyn_rms_n: f64,
    /// Damper energy, net actuator work, positive and negative electrical energy at the end, J.
    energy_j: [f64; 4],
}

/// The road under the four tyres of `v` at time `t`, m: the road itself, or (`hold_s`) the road as the
/// exact step sees it, the quadratic through its heights at the start, middle and end of each step of
/// `hold_s`.
struct Track {
    road: Road,
    cycle: DriveCycle,
    wheelbase_m: f64,
    hold_s: Option<f64>,
}

impl Track {
    fn new(v: &Variant, duration_s: f64) -> Self {
        let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
        let cycle = DriveCycle::build(&v.spec.cycle, &base).unwrap();
        let wheelbase_m = v.vehicle.wheelbase_m();
        let reach = cycle.distance_m(duration_s) + wheelbase_m + 10.0;
        let road = Road::build(v.spec.road.as_ref().unwrap(), reach, &base).unwrap();
        Self {
            road,
            cycle,
            wheelbase_m,
            hold_s: None,
        }
    }

    /// The same road held over steps of `h` (s) as the exact step holds it.
    fn held(mut self, h: f64) -> Self {
        self.hold_s = Some(h);
        self
    }

    fn at(&self, t: f64) -> [f64; 4] {
        let Some(h) = self.hold_s else {
            return self.sampled(t);
        };
        let t0 = (t / h - 1e-9).floor().max(0.0) * h;
        let (r0, rm, re) = (
            self.sampled(t0),
            self.sampled(t0 + 0.5 * h),
            self.sampled(t0 + h),
        );
        // Lagrange through s = 0, h/2, h.
        let s = (t - t0) / h;
        let (l0, lm, le) = (
            2.0 * (s - 0.5) * (s - 1.0),
            -4.0 * s * (s - 1.0),
            2.0 * s * (s - 0.5),
        );
        std::array::from_fn(|c| l0 * r0[c] + lm * rm[c] + le * re[c])
    }

    fn sampled(&self, t: f64) -> [f64; 4] {
        let x = self.cycle.distance_m(t);
        let [fl, fr] = self.road.heights_m(x);
        let [rl, rr] = self.road.heights_m(x - self.wheelbase_m);
        [fl, fr, rl, rr]
    }
}

/// Run `model` for `duration_s`, sampled every `dt`: with `exact` one exact step per sample (RK4 where
/// it hands over), else `sub` RK4 steps per sample. Returns the figures and the count of exact and RK4
/// steps.
fn run(
    model: &RideModel,
    track: &Track,
    duration_s: f64,
    dt: f64,
    sub: u32,
    exact: Option<&ExactStep>,
) -> (Figures, [u64; 2]) {
    let mut x = State::zeros();
    let mut road = track.at(0.0);
    let (mut k, mut corners) = model.derivative_and_corners(&x, &road);
    let n = (duration_s / dt).round() as u64;
    let h = dt / f64::from(sub);
    let statics = model.static_tyre_force_n();
    let mut sampled = Sampled::default();
    let mut counts = [0u64; 2];
    let mut carry = Carry::default();
    for i in 0..n {
        let t0 = i as f64 * dt;
        match exact {
            Some(e) => {
                let start = road;
                road = track.at(t0 + dt);
                let kind = model.exact_step(
                    e,
                    &mut carry,
                    &mut x,
                    &mut k,
                    &mut corners,
                    &start,
                    &track.at(t0 + 0.5 * dt),
                    &road,
                );
                counts[usize::from(kind == StepKind::Rk4)] += 1;
            }
            None => {
                for j in 0..sub {
                    let ts = t0 + f64::from(j) * h;
                    road = track.at(ts + h);
                    model.rk4_step(
                        &mut x,
                        &mut k,
                        &mut corners,
                        h,
                        &track.at(ts + 0.5 * h),
                        &road,
                    );
                }
                counts[1] += u64::from(sub);
            }
        }
        sampled.add(&k, &corners, &statics);
    }
    (sampled.figures(&x), counts)
}

/// The figures' running sums over the sampled steps.
#[derive(Default)]
struct Sampled {
    acc2: [f64; 3],
    travel: f64,
    tyre2: f64,
    n: u64,
}

impl Sampled {
    /// One sample: the derivative `k` (its velocity rows are the accelerations) and the corners.
    fn add(&mut self, k: &State, corners: &[CornerOutputs; 4], statics: &[f64; 4]) {
        for (a, idx) in self
            .acc2
            .iter_mut()
            .zip([I_BOUNCE_VEL, I_PITCH_VEL, I_ROLL_VEL])
        {
            *a += k[idx] * k[idx];
        }
        for (c, s) in corners.iter().zip(statics) {
            self.travel = self.travel.max(c.travel_m.abs());
            self.tyre2 += (c.tyre_force_n - s).powi(2);
        }
        self.n += 1;
    }

    /// The figures, with the energies of the final state `x`.
    fn figures(&self, x: &State) -> Figures {
        let nf = self.n as f64;
        Figures {
            acc_rms: self.acc2.map(|a| (a / nf).sqrt()),
            travel_max_m: self.travel,
            tyre_dyn_rms_n: (self.tyre2 / (4.0 * nf)).sqrt(),
            energy_j: [I_DAMPER_J, I_ACT_NET_J, I_ACT_POS_J, I_ACT_NEG_J].map(|i| x[i]),
        }
    }
}

/// Largest relative difference of the motion figures (relative to at least 1e-6 in their unit: the roll
/// of a road the same on both tracks is round-off), and of the energies (relative to the largest
/// energy, so a zero actuator energy of a passive variant compares as zero), of `a` against `b`.
fn differences(a: &Figures, b: &Figures) -> (f64, f64) {
    let rel = |p: f64, q: f64| (p - q).abs() / q.abs().max(1e-6);
    let mut motion =
        rel(a.travel_max_m, b.travel_max_m).max(rel(a.tyre_dyn_rms_n, b.tyre_dyn_rms_n));
    for i in 0..3 {
        motion = motion.max(rel(a.acc_rms[i], b.acc_rms[i]));
    }
    let scale = b.energy_j.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    let energy = (0..4)
        .map(|i| (a.energy_j[i] - b.energy_j[i]).abs() / scale)
        .fold(0.0, f64::max);
    (motion, energy)
}

/// The variant's ride model, built as its run builds it.
fn model_of(v: &Variant) -> RideModel {
    RideModel::build(
        &v.vehicle.ride,
        &v.spec.suspension,
        v.vehicle.road_load.gravity_m_per_s2,
    )
    .unwrap()
}

fn load(file: &str) -> Vec<Variant> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(file);
    scenario::load(path).unwrap().variants
}

/// Every shipped ride case the exact step covers in contact throughout (no lag, no copper loss, not the
/// semi-active damper: [`exact_agrees_with_fine_rk4_on_the_semi_active_cases`]), 10 s of
/// each (30 s of as_laws, whose ECE-15 cycle idles for its first 11 s), exact at 1 ms against RK4 at 0.1 ms, sampled at the same instants:
/// - on the road as the exact step holds it (so that only the integrators differ), the ride figures
///   agree within 1e-6 relative and the energies within 1e-5 of the largest;
/// - on the road itself (which RK4 at 0.1 ms reads ten times as often: a random road's 0.05 m grid
///   has a corner every 2.3 ms at 80 km/h), the exact step is within the same bounds or as close as
///   RK4 at 1 ms is (measured: random road 4e-5 for both).
#[test]
fn exact_agrees_with_fine_rk4_on_the_shipped_ride_cases() {
    let mut checked = 0;
    for (file, duration) in [
        ("ride_bump.yaml", 10.0),
        ("ride_random_80.yaml", 10.0),
        ("as_laws.yaml", 30.0),
    ] {
        for v in load(file) {
            let model = &model_of(&v);
            let Some(exact) = ExactStep::new(model, 1e-3) else {
                continue;
            };
            if v.name.contains("semi_active") {
                continue;
            }
            let track = Track::new(&v, duration);
            let (ex, counts) = run(model, &track, duration, 1e-3, 1, Some(&exact));
            let held = Track::new(&v, duration).held(1e-3);
            let (fine_held, _) = run(model, &held, duration, 1e-3, 10, None);
            let (motion, energy) = differences(&ex, &fine_held);
            let (fine, _) = run(model, &track, duration, 1e-3, 10, None);
            let (rk4, _) = run(model, &track, duration, 1e-3, 1, None);
            let (m_ex, e_ex) = differences(&ex, &fine);
            let (m_rk4, e_rk4) = differences(&rk4, &fine);
            eprintln!(
                "{file} {}: steps exact/RK4 {counts:?}; held road: motion {motion:.2e}, energy \
                 {energy:.2e}; road: exact {m_ex:.2e}/{e_ex:.2e}, RK4 1 ms {m_rk4:.2e}/{e_rk4:.2e}",
                v.name
            );
            assert_eq!(
                counts[1], 0,
                "{file} {}: tyres in contact, no limit",
                v.name
            );
            assert!(motion <= 1e-6, "{file} {}: motion {motion:e}", v.name);
            assert!(energy <= 1e-5, "{file} {}: energy {energy:e}", v.name);
            assert!(
                m_ex <= (1.1 * m_rk4).max(1e-6),
                "{file} {}: {m_ex:e}",
                v.name
            );
            assert!(
                e_ex <= (1.1 * e_rk4).max(1e-5),
                "{file} {}: {e_ex:e}",
                v.name
            );
            checked += 1;
        }
    }
    // ride_bump 2, ride_random_80 2, as_laws: passive, skyhook, groundhook, hybrid, lqr and their
    // conventional twins.
    assert_eq!(checked, 14);
}

/// Convergence: on the bump road (tyres in contact, passive) the exact step's error against RK4 at
/// 0.05 ms falls with the step: the damper energy's at least 8x per halving (the Hermite rule, fourth
/// order: 16x measured), the motion figures' monotonically (7.6x, then 3.5x towards a floor of
/// 1e-8 relative, measured).
#[test]
fn exact_converges_on_the_bump_road() {
    let v = &load("ride_bump.yaml")[0];
    let model = &model_of(v);
    let duration = 6.0;
    let track = Track::new(v, duration);
    let (fine, _) = run(model, &track, duration, 4e-3, 80, None);
    let errors: Vec<(f64, f64)> = [4e-3, 2e-3, 1e-3]
        .iter()
        .map(|&h| {
            // Sampled every 4 ms in every case: `h` divides 4 ms, the exact steps in between.
            let exact = ExactStep::new(model, h).unwrap();
            let (f, _) = run_sampled(model, &track, duration, h, 4e-3, &exact);
            let (m, e) = differences(&f, &fine);
            (m, e)
        })
        .collect();
    eprintln!("errors (motion, energy) at 4, 2, 1 ms: {errors:?}");
    for w in errors.windows(2) {
        assert!(w[1].0 < w[0].0, "{errors:?}");
        assert!(w[0].1 / w[1].1 >= 8.0, "{errors:?}");
    }
}

/// As [`run`] with exact steps of `h` sampled every `dt` (a multiple of `h`).
fn run_sampled(
    model: &RideModel,
    track: &Track,
    duration_s: f64,
    h: f64,
    dt: f64,
    exact: &ExactStep,
) -> (Figures, [u64; 2]) {
    let per = (dt / h).round() as u64;
    let mut x = State::zeros();
    let mut road = track.at(0.0);
    let (mut k, mut corners): (State, [CornerOutputs; 4]) = model.derivative_and_corners(&x, &road);
    let statics = model.static_tyre_force_n();
    let n = (duration_s / dt).round() as u64;
    let mut sampled = Sampled::default();
    let mut counts = [0u64; 2];
    let mut carry = Carry::default();
    for i in 0..n * per {
        let t0 = i as f64 * h;
        let start = road;
        road = track.at(t0 + h);
        let kind = model.exact_step(
            exact,
            &mut carry,
            &mut x,
            &mut k,
            &mut corners,
            &start,
            &track.at(t0 + 0.5 * h),
            &road,
        );
        counts[usize::from(kind == StepKind::Rk4)] += 1;
        if (i + 1) % per == 0 {
            sampled.add(&k, &corners, &statics);
        }
    }
    (sampled.figures(&x), counts)
}

/// A scenario text of ride_bump with `extra` added to the active variant's suspension and `road` for
/// its bumps.
fn bump_variant(extra: &str, height_m: f64, speed_kmh: f64) -> Variant {
    let text = format!(
        "version: 1\nname: handover\nvehicle: {{base: small_car}}\n\
         road: {{bumps: {{height_m: {height_m}, length_m: 2.0, spacing_m: 25.0, first_at_m: 10.0, tracks: both}}}}\n\
         cycle: {{constant: {{speed_kmh: {speed_kmh}, duration_s: 10.0}}}}\n\
         suspension: {{mode: skyhook, c_sky_n_s_per_m: 2500.0, active_spring_scale: 0.75{extra}}}\n"
    );
    let mut s = scenario::load_str(&text, Path::new("handover.yaml")).unwrap();
    s.variants.remove(0)
}

/// The hand-over: where a force limit bites or a tyre lifts off, RK4 takes the step; the run still
/// agrees with RK4 at 0.1 ms as closely as RK4 at 1 ms does (within 2x its error, plus 1e-9).
#[test]
fn exact_hands_over_to_rk4_at_a_force_limit_and_at_lift_off() {
    for (name, v) in [
        (
            "force limit",
            bump_variant(", actuator: {force_max_n: 400.0}", 0.05, 40.0),
        ),
        ("lift-off", bump_variant("", 0.12, 60.0)),
    ] {
        let model = &model_of(&v);
        let duration = 8.0;
        let track = Track::new(&v, duration);
        let exact = ExactStep::new(model, 1e-3).unwrap();
        let (fine, _) = run(model, &track, duration, 1e-3, 10, None);
        let (rk4, _) = run(model, &track, duration, 1e-3, 1, None);
        let (ex, counts) = run(model, &track, duration, 1e-3, 1, Some(&exact));
        let (m_rk4, e_rk4) = differences(&rk4, &fine);
        let (m_ex, e_ex) = differences(&ex, &fine);
        eprintln!(
            "{name}: steps exact/RK4 {counts:?}; error RK4 1 ms {m_rk4:.2e}/{e_rk4:.2e}, exact {m_ex:.2e}/{e_ex:.2e}"
        );
        assert!(counts[0] > 0 && counts[1] > 0, "{name}: {counts:?}");
        assert!(m_ex <= 2.0 * m_rk4 + 1e-9, "{name}: {m_ex:e} vs {m_rk4:e}");
        assert!(e_ex <= 2.0 * e_rk4 + 1e-9, "{name}: {e_ex:e} vs {e_rk4:e}");
    }
}

/// The semi-active variants of as_laws (`semi_active`, `conventional_semi_active`: skyhook 2500 N s/m
/// in [300, 5000] N s/m), 30 s, exact at 1 ms (RK4 on the steps where the clip is active) against RK4 at
/// 0.1 ms, sampled at the same instants, on the road as the exact step holds it: the ride figures
/// within 1e-6 relative, the energies (the damper's net work, its only one) within 1e-5 of the
/// largest (measured: 5.9e-7 and 4.1e-7); and within 1.1 times the error of RK4 at 1 ms throughout
/// (measured: the same, 5.9e-7 and 4.1e-7: the error is that of the RK4 steps across the clip's
/// kinks, which both runs take).
#[test]
fn exact_agrees_with_fine_rk4_on_the_semi_active_cases() {
    let mut checked = 0;
    for v in load("as_laws.yaml") {
        if !v.name.contains("semi_active") {
            continue;
        }
        let duration = 30.0;
        let model = &model_of(&v);
        let exact = ExactStep::new(model, 1e-3).unwrap();
        let held = Track::new(&v, duration).held(1e-3);
        let (ex, counts) = run(model, &held, duration, 1e-3, 1, Some(&exact));
        let (fine, _) = run(model, &held, duration, 1e-3, 10, None);
        let (rk4, _) = run(model, &held, duration, 1e-3, 1, None);
        let (motion, energy) = differences(&ex, &fine);
        let (m_rk4, e_rk4) = differences(&rk4, &fine);
        eprintln!(
            "{}: steps exact/RK4 {counts:?}; held road: exact {motion:.2e}/{energy:.2e}, RK4 1 ms \
             {m_rk4:.2e}/{e_rk4:.2e}; net work {:e} J",
            v.name, ex.energy_j[1]
        );
        assert!(counts[0] > 0 && counts[1] > 0, "{}: {counts:?}", v.name);
        assert!(ex.energy_j[1] < 0.0, "{}: the damper dissipates", v.name);
        assert_eq!([ex.energy_j[2], ex.energy_j[3]], [0.0; 2], "{}", v.name);
        assert!(motion <= 1e-6, "{}: motion {motion:e}", v.name);
        assert!(energy <= 1e-5, "{}: energy {energy:e}", v.name);
        assert!(motion <= 1.1 * m_rk4 + 1e-9, "{}: {motion:e}", v.name);
        assert!(energy <= 1.1 * e_rk4 + 1e-9, "{}: {energy:e}", v.name);
        checked += 1;
    }
    assert_eq!(checked, 2);
}

/// The semi-active hand-over step by step (as_laws `semi_active`, 30 s on its road): a step that starts
/// with the clip active at some corner is RK4's, and a step the exact discretisation took starts and
/// ends with the clip inactive at every corner, the clip judged here from the spec's band
/// `-[c_min, c_max] (ż_b - ż_w)` and the asked force; both kinds occur.
#[test]
fn exact_takes_no_step_where_the_semi_active_clip_is_active() {
    let v = load("as_laws.yaml")
        .into_iter()
        .find(|v| v.name == "semi_active")
        .unwrap();
    let (c_min, c_max) = match v.spec.suspension.law() {
        Some(ashev_core::ride::ControlSpec::SemiActive(sa)) => {
            (sa.c_min_n_s_per_m, sa.c_max_n_s_per_m)
        }
        other => panic!("{other:?}"),
    };
    let clipped = |x: &State, corners: &[CornerOutputs; 4]| {
        corners.iter().zip(I_WHEEL_VEL).any(|(c, iw)| {
            let v_rel = c.body_velocity_m_per_s - x[iw];
            let (a, b) = (-c_min * v_rel, -c_max * v_rel);
            let (lo, hi) = (a.min(b), a.max(b));
            c.actuator_force_asked_n < lo || c.actuator_force_asked_n > hi
        })
    };
    let model = &model_of(&v);
    let exact = ExactStep::new(model, 1e-3).unwrap();
    let (duration, dt) = (30.0, 1e-3);
    let track = Track::new(&v, duration);
    let mut x = State::zeros();
    let mut road = track.at(0.0);
    let (mut k, mut corners) = model.derivative_and_corners(&x, &road);
    let mut counts = [0u64; 2];
    let mut carry = Carry::default();
    let mut clipped_starts = 0;
    for i in 0..(duration / dt).round() as u64 {
        let t0 = i as f64 * dt;
        let start = road;
        road = track.at(t0 + dt);
        let clipped_start = clipped(&x, &corners);
        let kind = model.exact_step(
            &exact,
            &mut carry,
            &mut x,
            &mut k,
            &mut corners,
            &start,
            &track.at(t0 + 0.5 * dt),
            &road,
        );
        counts[usize::from(kind == StepKind::Rk4)] += 1;
        clipped_starts += u64::from(clipped_start);
        if clipped_start {
            assert_eq!(kind, StepKind::Rk4, "step {i}");
        }
        if kind == StepKind::Exact {
            assert!(!clipped(&x, &corners), "step {i}: ends clipped");
        }
    }
    eprintln!("semi_active: steps exact/RK4 {counts:?}, {clipped_starts} start clipped");
    assert!(counts[0] > 1000 && clipped_starts > 1000, "{counts:?}");
}

/// The variants the exact step does not cover run RK4 throughout: no exact step is built for them.
#[test]
fn exact_is_not_built_for_lag_or_copper_loss() {
    for v in load("as_laws.yaml") {
        let model = &model_of(&v);
        let uncovered = v.name.contains("limited") || v.name.contains("regen");
        assert_eq!(
            ExactStep::new(model, 1e-3).is_none(),
            uncovered,
            "{}",
            v.name
        );
    }
}

/// `simulation.integrator` from a scenario file: `exact` reaches the run loop (the summary agrees with
/// the RK4 run's within 1e-6 relative on the ride figures, but is not the same to the last bit, so the
/// exact step did run), and an unknown value is refused naming the field, its line and column and the
/// allowed values.
#[test]
fn the_integrator_is_read_from_the_scenario_and_checked() {
    use ashev_core::record::NullSink;
    use ashev_core::sim::Prepared;
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/ride_bump.yaml"),
    )
    .unwrap();
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let run = |integrator: &str| {
        let t = text.replace(
            "  output_decimation: 10\n",
            &format!("  output_decimation: 10\n  integrator: {integrator}\n"),
        );
        let s = scenario::load_str(&t, &base.join("ride_bump.yaml")).unwrap();
        let v = &s.variants[1];
        let p = Prepared::new(&s.name, v, &s.base_dir).unwrap();
        p.run(&mut NullSink).unwrap().ride.unwrap()
    };
    let (rk4, exact) = (run("rk4"), run("exact"));
    let pairs = [
        (rk4.bounce_acc_rms_m_per_s2, exact.bounce_acc_rms_m_per_s2),
        (rk4.pitch_acc_rms_rad_per_s2, exact.pitch_acc_rms_rad_per_s2),
        (rk4.iso2631_wk_rms_m_per_s2, exact.iso2631_wk_rms_m_per_s2),
    ];
    for (a, b) in pairs {
        assert!((a - b).abs() <= 1e-6 * a.abs(), "{a} vs {b}");
    }
    assert_ne!(rk4.bounce_acc_rms_m_per_s2, exact.bounce_acc_rms_m_per_s2);

    let bad = text.replace(
        "  output_decimation: 10\n",
        "  output_decimation: 10\n  integrator: magic\n",
    );
    let e = scenario::load_str(&bad, Path::new("bad.yaml"))
        .unwrap_err()
        .to_string();
    let line = 1 + bad
        .lines()
        .position(|l| l.contains("integrator: magic"))
        .unwrap();
    assert!(
        e.contains(&format!("bad.yaml:{line}:"))
            && e.contains("simulation.integrator")
            && e.contains("`rk4`"),
        "{e}"
    );
}

/// The carried slopes ([`Carry`]) are the ones the next step would compute: on as_laws `skyhook` and
/// `semi_active` (20 s, exact and RK4 steps mixed for the latter), stepping with the carry and with
/// nothing carried gives the same states to the bit.
#[test]
fn the_carry_changes_no_bit() {
    for name in ["skyhook", "semi_active"] {
        let v = load("as_laws.yaml")
            .into_iter()
            .find(|v| v.name == name)
            .unwrap();
        let model = &model_of(&v);
        let exact = ExactStep::new(model, 1e-3).unwrap();
        let (duration, dt) = (20.0, 1e-3);
        let track = Track::new(&v, duration);
        let start = model.derivative_and_corners(&State::zeros(), &track.at(0.0));
        let (mut a, mut b) = ((State::zeros(), start), (State::zeros(), start));
        let mut carry = Carry::default();
        let mut road = track.at(0.0);
        for i in 0..(duration / dt).round() as u64 {
            let t0 = i as f64 * dt;
            let (r0, rm) = (road, track.at(t0 + 0.5 * dt));
            road = track.at(t0 + dt);
            let (x, (k, c)) = &mut a;
            model.exact_step(&exact, &mut carry, x, k, c, &r0, &rm, &road);
            let (x, (k, c)) = &mut b;
            model.exact_step(&exact, &mut Carry::default(), x, k, c, &r0, &rm, &road);
            assert_eq!(a.0, b.0, "{name}: step {i}");
        }
    }
}
