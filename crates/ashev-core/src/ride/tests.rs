use super::*;
use crate::ride::lqr;
use crate::vehicle::{RideParams, Vehicle};

fn params() -> RideParams {
    let v: Vehicle = serde_yaml::from_str(
        crate::resources::find(crate::resources::ResourceKind::Vehicle, "small_car")
            .unwrap()
            .text,
    )
    .unwrap();
    v.ride
}

/// The derivative written straight from the module docs, with divisions and running sums (the reference
/// for the model's derivative, which multiplies by reciprocals and sums corner pairs).
fn derivative_reference(m: &RideModel, x: &State, zr: &[f64; 4]) -> State {
    // The law's gains from the spec side: skyhook `a = C_sky`, groundhook `b = C_gnd`.
    let (a, b) = match &m.act.law {
        super::law::Law::Velocity(l) => (l.a, l.b),
        super::law::Law::Passive
        | super::law::Law::SemiActive(_)
        | super::law::Law::Lqr(_)
        | super::law::Law::StateFeedback(_) => (0.0, 0.0),
    };
    let mut d = State::zeros();
    for k in 0..N_DOF {
        d[k] = x[N_DOF + k];
    }
    for i in 0..4 {
        let zb = x[I_BOUNCE] - m.x_c[i] * x[I_PITCH] + m.y_c[i] * x[I_ROLL];
        let vb = x[I_BOUNCE_VEL] - m.x_c[i] * x[I_PITCH_VEL] + m.y_c[i] * x[I_ROLL_VEL];
        let rel_v = vb - x[I_WHEEL_VEL[i]];
        let f_act = -a * vb + b * x[I_WHEEL_VEL[i]];
        let f = -m.k_s[i] * (zb - x[I_WHEEL[i]]) - m.c_s[i] * rel_v + f_act;
        let n = (m.n_static[i] + m.k_t[i] * (zr[i] - x[I_WHEEL[i]])).max(0.0);
        d[I_BOUNCE_VEL] += f / m.m_s;
        d[I_PITCH_VEL] -= m.x_c[i] * f / m.i_y;
        d[I_ROLL_VEL] += m.y_c[i] * f / m.i_x;
        d[I_WHEEL_VEL[i]] = (n - m.n_static[i] - f) / m.m_u[i];
        d[I_DAMPER_J] += m.c_s[i] * rel_v * rel_v;
        d[I_ACT_NET_J] += f_act * rel_v;
        d[I_ACT_POS_J] += (f_act * rel_v).max(0.0);
        d[I_ACT_NEG_J] += (-f_act * rel_v).max(0.0);
    }
    d
}

/// A reproducible state with every entry moving, large enough to lift one tyre off.
fn busy_state(seed: u64) -> (State, [f64; 4]) {
    let mut u = seed;
    let mut next = move || {
        u = u
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (u >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut x = State::zeros();
    for i in 0..N_DOF {
        x[i] = 0.05 * next();
        x[N_DOF + i] = 0.8 * next();
    }
    x[I_WHEEL[FL]] = 0.1; // well above the road: the front-left tyre is off the ground
    let zr = std::array::from_fn(|_| 0.02 * next());
    (x, zr)
}

#[test]
fn derivative_and_rk4_step_equal_the_formulas_of_the_module_docs() {
    for spec in [SuspensionSpec::default(), SuspensionSpec::skyhook(2500.0)] {
        let m = RideModel::new(&params(), &spec);
        for seed in 0..50 {
            let (x, zr) = busy_state(seed);
            let (fast, corners) = m.derivative_and_corners(&x, &zr);
            let slow = derivative_reference(&m, &x, &zr);
            for i in 0..N_STATE {
                let tol = 1e-12 * (1.0 + slow[i].abs());
                assert!(
                    (fast[i] - slow[i]).abs() <= tol,
                    "entry {i}: {} vs {}",
                    fast[i],
                    slow[i]
                );
            }
            assert_eq!(
                corners[FL].tyre_force_n, 0.0,
                "seed {seed}: the lifted tyre carries nothing"
            );
            // The in-place RK4 step against the generic stepper on the reference derivative.
            let h = 1e-3;
            let zr_mid = zr.map(|z| 0.5 * z);
            let mut f = |t: f64, s: &State| {
                derivative_reference(&m, s, if t < 0.75 * h { &zr_mid } else { &zr })
            };
            let k1 = derivative_reference(&m, &x, &[0.0; 4]);
            let want = crate::numerics::rk4::step_with_k1(&mut f, 0.0, &x, &k1, h);
            let (mut got, mut k, mut c) = (x, k1, [CornerOutputs::default(); 4]);
            m.rk4_step(&mut got, &mut k, &mut c, h, &zr_mid, &zr);
            for i in 0..N_STATE {
                let tol = 1e-12 * (1.0 + want[i].abs());
                assert!(
                    (got[i] - want[i]).abs() <= tol,
                    "rk4 entry {i}: {} vs {}",
                    got[i],
                    want[i]
                );
            }
            let k_want = derivative_reference(&m, &want, &zr);
            assert!((k - k_want).amax() <= 1e-9 * (1.0 + k_want.amax()));
        }
    }
}

#[test]
fn pure_pitch_and_roll_move_the_corners_with_the_documented_signs() {
    let m = RideModel::new(&params(), &SuspensionSpec::default());
    let mut x = State::zeros();
    x[I_PITCH] = 0.01; // nose down
    let h = m.corner_body_heights_m(&x);
    assert!(h[FL] < 0.0 && h[FR] < 0.0, "front corners go down: {h:?}");
    assert!(h[RL] > 0.0 && h[RR] > 0.0, "rear corners go up: {h:?}");
    assert!((h[FL] + 1.12 * 0.01).abs() < 1e-15 && (h[RL] - 1.51 * 0.01).abs() < 1e-15);
    let mut x = State::zeros();
    x[I_ROLL] = 0.01; // left up
    let h = m.corner_body_heights_m(&x);
    assert!(h[FL] > 0.0 && h[RL] > 0.0, "left corners go up: {h:?}");
    assert!(h[FR] < 0.0 && h[RR] < 0.0, "right corners go down: {h:?}");
    assert!((h[FL] - 0.72 * 0.01).abs() < 1e-15);
}

#[test]
fn static_deflection_is_the_designs_lift_off_threshold() {
    let m = RideModel::new(&params(), &SuspensionSpec::default());
    let d = m.static_tyre_deflection_m();
    // docs/MODEL.md §3.3: about 23 mm front and 18 mm rear.
    assert!(
        (d[FL] - 0.023).abs() < 0.001 && (d[RL] - 0.018).abs() < 0.001,
        "{d:?}"
    );
}

#[test]
fn eigen_frequencies_are_in_the_designs_bands() {
    let m = RideModel::new(&params(), &SuspensionSpec::default());
    let modes = m.modes();
    assert_eq!(modes.len(), 7, "{modes:#?}");
    for kind in ["bounce", "pitch", "roll"] {
        let md = modes.iter().find(|md| md.kind == kind).unwrap();
        assert!((1.0..1.6).contains(&md.natural_hz), "{kind}: {md:?}");
    }
    let hops: Vec<_> = modes.iter().filter(|md| md.kind == "wheel hop").collect();
    assert_eq!(hops.len(), 4);
    for md in hops {
        assert!((10.0..12.5).contains(&md.natural_hz), "{md:?}");
    }
}

// ---- control laws, actuator, LQR ---------------------------------------------------------------------

fn with_control(yaml: &str) -> SuspensionSpec {
    serde_yaml::from_str(yaml).unwrap_or_else(|e| panic!("{yaml}: {e}"))
}

#[test]
fn groundhook_and_hybrid_derivatives_equal_the_formulas_of_the_module_docs() {
    for yaml in [
        "control: {groundhook: {c_gnd_n_s_per_m: 1800}}",
        "control: {hybrid: {c_sky_n_s_per_m: 2500, c_gnd_n_s_per_m: 1500, alpha: 0.3}}",
    ] {
        let m = RideModel::new(&params(), &with_control(yaml));
        for seed in 0..20 {
            let (x, zr) = busy_state(seed);
            let fast = m.derivative(&x, &zr);
            let slow = derivative_reference(&m, &x, &zr);
            for i in 0..N_STATE {
                assert!(
                    (fast[i] - slow[i]).abs() <= 1e-12 * (1.0 + slow[i].abs()),
                    "{yaml} entry {i}: {} vs {}",
                    fast[i],
                    slow[i]
                );
            }
        }
    }
    // Hybrid with alpha 0.3: F = 0.3 (-2500 v_b) + 0.7 (1500 v_w), from the spec's numbers.
    let m = RideModel::new(
        &params(),
        &with_control(
            "control: {hybrid: {c_sky_n_s_per_m: 2500, c_gnd_n_s_per_m: 1500, alpha: 0.3}}",
        ),
    );
    let (x, zr) = busy_state(3);
    let c = m.corner_outputs(&x, &zr);
    for (i, corner) in c.iter().enumerate() {
        let want = 0.3 * -2500.0 * corner.body_velocity_m_per_s + 0.7 * 1500.0 * x[I_WHEEL_VEL[i]];
        assert!((corner.actuator_force_n - want).abs() < 1e-9 * (1.0 + want.abs()));
    }
}

#[test]
fn the_semi_active_damper_never_supplies_energy_and_stays_in_its_band() {
    let m = RideModel::new(
        &params(),
        &with_control(
            "control: {semi_active: {law: skyhook, c_sky_n_s_per_m: 4000, c_min_n_s_per_m: 300, c_max_n_s_per_m: 3000}}",
        ),
    );
    for seed in 0..200 {
        let (x, zr) = busy_state(seed);
        let (d, corners) = m.derivative_and_corners(&x, &zr);
        for c in &corners {
            assert!(c.actuator_power_w <= 0.0, "seed {seed}: {c:?}");
            assert_eq!(c.actuator_electrical_power_w, 0.0);
        }
        // The damper's force is -c v_rel with c in [c_min, c_max], the nearest to the desired force.
        for (i, c) in corners.iter().enumerate() {
            let v_rel = c.body_velocity_m_per_s - x[I_WHEEL_VEL[i]];
            let desired = -4000.0 * c.body_velocity_m_per_s;
            let want_c = if v_rel == 0.0 {
                0.0
            } else {
                (-desired / v_rel).clamp(300.0, 3000.0)
            };
            assert!(
                (c.actuator_force_n - -want_c * v_rel).abs() <= 1e-9 * (1.0 + desired.abs()),
                "seed {seed} corner {i}: {} vs {}",
                c.actuator_force_n,
                -want_c * v_rel
            );
        }
        assert_eq!(d[I_ACT_POS_J], 0.0);
        assert_eq!(d[I_DAMPER_J], 0.0, "the passive damper is replaced");
    }
}

#[test]
fn the_lag_gives_the_first_order_step_response_of_its_bandwidth() {
    // The mechanical state frozen (the asked force constant): the lag's rows alone, stepped by RK4,
    // follow F(t) = F* (1 - e^{-t/τ}) with τ = 1 / (2π f_bw).
    let bw = 15.0;
    let spec = with_control(&format!(
        "control: {{skyhook: {{c_sky_n_s_per_m: 2500}}}}\nactuator: {{bandwidth_hz: {bw}}}"
    ));
    let m = RideModel::new(&params(), &spec);
    let mut x = State::zeros();
    x[I_BOUNCE_VEL] = 0.2; // every body corner moves up at 0.2 m/s: F* = -500 N at each corner
    let tau = 1.0 / (2.0 * std::f64::consts::PI * bw);
    let h = 1e-4;
    let mut f = |_t: f64, s: &State| {
        let mut y = x;
        y.fixed_rows_mut::<4>(I_ACT_FORCE[0])
            .copy_from(&s.fixed_rows::<4>(I_ACT_FORCE[0]));
        let d = m.derivative(&y, &[0.0; 4]);
        let mut only = State::zeros();
        only.fixed_rows_mut::<4>(I_ACT_FORCE[0])
            .copy_from(&d.fixed_rows::<4>(I_ACT_FORCE[0]));
        only
    };
    let mut s = x;
    let mut worst: f64 = 0.0;
    for n in 1..=((5.0 * tau / h) as usize) {
        s = crate::numerics::rk4::step(&mut f, 0.0, &s, h);
        let t = n as f64 * h;
        let want = -500.0 * (1.0 - (-t / tau).exp());
        for c in 0..4 {
            worst = worst.max((s[I_ACT_FORCE[c]] - want).abs());
        }
    }
    assert!(worst < 1e-9 * 500.0, "{worst}");
    // Delivered at the corners is the lag's state, not the asked force.
    let corners = m.corner_outputs(&s, &[0.0; 4]);
    assert!((corners[FL].actuator_force_asked_n + 500.0).abs() < 1e-9);
    assert_eq!(corners[FL].actuator_force_n, s[I_ACT_FORCE[FL]]);
}

#[test]
fn the_force_limit_and_the_copper_loss_follow_the_actuator_spec() {
    let spec = with_control(
        "control: {skyhook: {c_sky_n_s_per_m: 20000}}\nactuator: {force_max_n: 700, electromagnetic: {force_constant_n_per_a: 50, resistance_ohm: 0.5}}",
    );
    let m = RideModel::new(&params(), &spec);
    for seed in 0..50 {
        let (x, zr) = busy_state(seed);
        let (d, corners) = m.derivative_and_corners(&x, &zr);
        let mut cu = 0.0;
        for c in &corners {
            let want = c.actuator_force_asked_n.clamp(-700.0, 700.0);
            assert_eq!(c.actuator_force_n, want);
            let v_rel = c.actuator_power_w / c.actuator_force_n;
            let copper = (c.actuator_force_n / 50.0).powi(2) * 0.5;
            cu += copper;
            assert!(
                (c.actuator_electrical_power_w - (c.actuator_force_n * v_rel + copper)).abs()
                    < 1e-9 * (1.0 + copper)
            );
        }
        assert!((d[I_COPPER_J] - cu).abs() < 1e-9 * cu);
        // The electrical energy splits exactly into its parts: E+ - E- = W + E_cu.
        assert!(
            (d[I_ACT_POS_J] - d[I_ACT_NEG_J] - d[I_ACT_NET_J] - d[I_COPPER_J]).abs()
                < 1e-9 * (1.0 + d[I_ACT_POS_J].abs())
        );
    }
}

/// The energy rows of the ride state integrated for `n` steps of `h` (s) with the mechanical state
/// frozen at `x` (so every rate is constant), each step accounted by `acc`: the energies at the end and
/// what the last step left.
fn frozen_energies(
    m: &RideModel,
    acc: &ActuatorAccounting,
    x: &State,
    n: usize,
    h: f64,
) -> (ActuatorEnergy, ActuatorStep) {
    let zr = [0.0; 4];
    let (d, corners) = m.derivative_and_corners(x, &zr);
    let mut s = *x;
    let mut step = ActuatorStep::default();
    for _ in 0..n {
        for i in [
            I_DAMPER_J,
            I_ACT_NET_J,
            I_ACT_POS_J,
            I_ACT_NEG_J,
            I_COPPER_J,
        ] {
            s[i] += d[i] * h;
        }
        step = acc.step(&step, &d, &corners, h);
    }
    (acc.energy(&s), step)
}

/// Body moving up at 0.2 m/s, the front wheels up at 0.5 m/s, the rear wheels still: skyhook
/// `c_sky = 2500 N s/m` asks -500 N at every corner; `v_rel` is -0.3 m/s at the front, +0.2 m/s at the
/// rear.
fn frozen_motion() -> State {
    let mut x = State::zeros();
    x[I_BOUNCE_VEL] = 0.2;
    x[I_WHEEL_VEL[FL]] = 0.5;
    x[I_WHEEL_VEL[FR]] = 0.5;
    x
}

#[test]
fn the_accounting_of_a_constant_force_at_constant_velocity_is_the_hand_formula() {
    let (n, h) = (2000, 1e-3); // T = 2 s
    let close = |got: f64, want: f64, what: &str| {
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "{what}: {got} vs {want}"
        );
    };
    // Ideal actuator, η = 0.8, η_regen = 0.6, limited to 400 N: F = -400 N at every corner, so
    // P = 120 W at each front corner, -80 W at each rear one.
    let spec = with_control(
        "control: {skyhook: {c_sky_n_s_per_m: 2500}}\nactuator: {force_max_n: 400, ideal: {efficiency: 0.8}}\nregeneration: {efficiency: 0.6}",
    );
    let m = RideModel::new(&params(), &spec);
    let acc = ActuatorAccounting::new(&m, &spec);
    let (e, step) = frozen_energies(&m, &acc, &frozen_motion(), n, h);
    close(e.positive_electrical_energy_j, 240.0 * 2.0, "E_el+");
    close(e.supply_energy_j, 240.0 * 2.0 / 0.8, "supply");
    close(e.regenerated_energy_j, 0.6 * 160.0 * 2.0, "regenerated");
    close(e.net_work_j, (240.0 - 160.0) * 2.0, "net work");
    assert_eq!(e.copper_loss_j, 0.0);
    close(step.supply_power_w, 240.0 / 0.8, "supply power");
    close(step.regenerated_power_w, 0.6 * 160.0, "regenerated power");
    assert!(step.limited);
    close(step.limited_s, 2.0, "time limited");

    // Electromagnetic, k_F = 50 N/A, R = 0.5 Ω, no limit: F = -500 N, copper (500/50)² 0.5 = 50 W per
    // corner; P_el = 150 + 50 W at the front, -100 + 50 W at the rear; the supply delivers P_el+
    // (η = 1).
    let spec = with_control(
        "control: {skyhook: {c_sky_n_s_per_m: 2500}}\nactuator: {electromagnetic: {force_constant_n_per_a: 50, resistance_ohm: 0.5}}\nregeneration: {efficiency: 0.6}",
    );
    let m = RideModel::new(&params(), &spec);
    let acc = ActuatorAccounting::new(&m, &spec);
    let (e, step) = frozen_energies(&m, &acc, &frozen_motion(), n, h);
    close(e.supply_energy_j, 400.0 * 2.0, "supply");
    close(e.regenerated_energy_j, 0.6 * 100.0 * 2.0, "regenerated");
    close(e.copper_loss_j, 200.0 * 2.0, "copper");
    close(e.net_work_j, (300.0 - 200.0) * 2.0, "net work");
    close(step.supply_power_w, 400.0, "supply power");
    assert!(!step.limited);
    assert_eq!(step.limited_s, 0.0);
}

#[test]
fn a_force_at_its_limit_counts_as_limited() {
    // `|F| ≥ F_max` is limited (the documented "at or beyond"); just below is not.
    assert!(super::law::at_limit(-400.0, 400.0));
    assert!(super::law::at_limit(400.0, 400.0));
    assert!(!super::law::at_limit(399.999, 400.0));
    assert!(!super::law::at_limit(1e300, f64::INFINITY));
}

/// A fixture of tests/fixtures/lqr: the 4 x 14 gain and the closed-loop eigenvalues.
fn lqr_fixture(text: &str) -> (Vec<Vec<f64>>, Vec<(f64, f64)>) {
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split(',').map(|v| v.trim().parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 6);
    let eig = rows[4]
        .iter()
        .zip(&rows[5])
        .map(|(r, i)| (*r, *i))
        .collect();
    (rows[..4].to_vec(), eig)
}

#[test]
fn the_lqr_gain_and_its_closed_loop_match_scipy() {
    // Truth: tests/fixtures/lqr/make_fixture.py, an independent numpy model of the same car with
    // scipy.linalg.solve_continuous_are.
    for (weights, text) in [
        ("{}", include_str!("../../../../tests/fixtures/lqr/default.csv")),
        (
            "{bounce_acc: 10.0}",
            include_str!("../../../../tests/fixtures/lqr/as_laws.csv"),
        ),
        (
            "{bounce_acc: 0.5, pitch_acc: 2.0, roll_acc: 0.1, travel: 10.0, tyre_deflection: 1e5, force: 1e-6}",
            include_str!("../../../../tests/fixtures/lqr/soft.csv"),
        ),
    ] {
        let spec = with_control(&format!("control: {{lqr: {{weights: {weights}}}}}"));
        let m = RideModel::new(&params(), &spec);
        let k = m.lqr_gain().unwrap();
        let (want, eig_want) = lqr_fixture(text);
        let scale = want.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
        let mut err: f64 = 0.0;
        for (i, row) in want.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                err = err.max((k[(i, j)] - v).abs());
            }
        }
        assert!(err <= 1e-8 * scale, "{weights}: |K - K_scipy| = {err} of {scale}");
        // Closed-loop eigenvalues of the model's own linearisation against numpy's.
        let a = m.state_matrix();
        let mut eig: Vec<(f64, f64)> = nalgebra::Schur::new(a)
            .complex_eigenvalues()
            .iter()
            .map(|c| (c.re, c.im))
            .collect();
        eig.sort_by(|p, q| p.1.total_cmp(&q.1).then(p.0.total_cmp(&q.0)));
        let mut want_sorted = eig_want.clone();
        want_sorted.sort_by(|p, q| p.1.total_cmp(&q.1).then(p.0.total_cmp(&q.0)));
        for (g, w) in eig.iter().zip(&want_sorted) {
            let mag = (w.0 * w.0 + w.1 * w.1).sqrt();
            assert!(
                ((g.0 - w.0).powi(2) + (g.1 - w.1).powi(2)).sqrt() <= 1e-6 * mag,
                "{weights}: eigenvalue {g:?} vs {w:?}"
            );
            assert!(g.0 < 0.0, "stable");
        }
        // And the Riccati residual of the solver itself.
        let lqr::CostMatrices { a, b, q, r, s } = lqr::cost_matrices(&m, &LqrWeights::default());
        let x = lqr::solve_care(&a, &b, &q, &r, &s).unwrap();
        assert!(lqr::care_residual(&a, &b, &q, &r, &s, &x) < 1e-10);
    }
}

#[test]
fn an_lqr_whose_lagged_closed_loop_is_unstable_is_refused_at_build() {
    // The same weights with a 100 Hz actuator are stable, with a 10 Hz one not (the eigen-analysis of
    // the closed loop with the lag's states decides).
    let lqr = |bw: f64| {
        with_control(&format!(
            "control: {{lqr: {{weights: {{force: 1e-10}}}}}}\nactuator: {{bandwidth_hz: {bw}}}"
        ))
    };
    let ok = RideModel::build(&params(), &lqr(100.0), 9.81).unwrap();
    let eig = super::linear::dyn_eigenvalues(&ok.closed_loop_matrix()).unwrap();
    assert_eq!(eig.len(), N_MECH + 4);
    assert!(eig.iter().all(|l| l.re < 0.0));
    let spec = lqr(10.0);
    let e = RideModel::build(&params(), &spec, 9.81).unwrap_err();
    assert_eq!(e.field, "control.lqr");
    assert!(e.message.contains("not stable"), "{}", e.message);
}

/// `yaml` (a `suspension:` mapping) read as a [`SuspensionSpec`].
fn suspension(yaml: &str) -> SuspensionSpec {
    serde_yaml::from_str(yaml).unwrap()
}

#[test]
fn the_shorthand_is_the_skyhook_law_after_the_parse_and_is_written_back_as_written() {
    let short = suspension("{mode: skyhook, c_sky_n_s_per_m: 3000}");
    let long = suspension("{control: {skyhook: {c_sky_n_s_per_m: 3000}}}");
    let law = Some(ControlSpec::Skyhook(SkyhookSpec {
        c_sky_n_s_per_m: 3000.0,
    }));
    assert_eq!(short.control, law);
    assert_eq!(long.control, law);
    assert_eq!(short.shorthand, Shorthand::Skyhook);
    // One form, one model: both spellings step the same derivative, bit for bit.
    let (a, b) = (
        RideModel::new(&params(), &short),
        RideModel::new(&params(), &long),
    );
    for seed in 0..5 {
        let (x, zr) = busy_state(seed);
        assert_eq!(a.derivative(&x, &zr), b.derivative(&x, &zr));
    }
    // Written back in the file's own spelling (a sweep point and Python's `get` layer over it).
    let written = |s: &SuspensionSpec| serde_yaml::to_value(s).unwrap();
    let want = |y: &str| serde_yaml::from_str::<serde_yaml::Value>(y).unwrap();
    assert_eq!(
        written(&short),
        want("{mode: skyhook, c_sky_n_s_per_m: 3000.0, active_spring_scale: 0.75, actuator_efficiency: 1.0}")
    );
    assert_eq!(
        written(&long),
        want("{mode: passive, c_sky_n_s_per_m: 2500.0, active_spring_scale: 0.75, actuator_efficiency: 1.0, control: {skyhook: {c_sky_n_s_per_m: 3000.0}}}")
    );
    let passive = suspension("{c_sky_n_s_per_m: 1234}");
    assert_eq!(passive.control, None);
    assert_eq!(
        written(&passive).get("c_sky_n_s_per_m"),
        Some(&1234.0.into())
    );
    assert_eq!(suspension(&serde_yaml::to_string(&short).unwrap()), short);
    // The table labels of the two spellings (as the golden summaries have them).
    assert_eq!(short.describe(), "skyhook C_sky 3000 N s/m, springs x0.75");
    assert_eq!(long.describe(), "skyhook C_sky 3000 N s/m");
    assert_eq!(SuspensionSpec::skyhook(3000.0), short);
}

#[test]
fn the_shorthands_keys_are_refused_where_the_file_wrote_them() {
    let field = |yaml: &str| suspension(yaml).validate().unwrap_err().field;
    assert_eq!(
        field("{mode: skyhook, c_sky_n_s_per_m: -1}"),
        "c_sky_n_s_per_m"
    );
    // Read by no law, and still range-checked (as it always was).
    assert_eq!(field("{c_sky_n_s_per_m: 2e6}"), "c_sky_n_s_per_m");
    assert_eq!(
        field("{c_sky_n_s_per_m: -1, control: {lqr: {}}}"),
        "c_sky_n_s_per_m"
    );
    let twice = suspension("{mode: skyhook, control: {groundhook: {c_gnd_n_s_per_m: 1}}}");
    assert!(matches!(twice.shorthand, Shorthand::Twice { .. }));
    let e = twice.validate().unwrap_err();
    assert_eq!(e.field, "control");
    assert!(e.message.contains("a law is given twice"), "{}", e.message);
    assert!(suspension("{mode: passive, control: {lqr: {}}}")
        .validate()
        .is_ok());
}

#[test]
fn the_keys_a_suspension_does_not_read_and_the_law_key_that_replaces_one() {
    let long = suspension("{control: {skyhook: {c_sky_n_s_per_m: 3000}}}");
    assert_eq!(long.unused_fields(), ["mode", "c_sky_n_s_per_m"]);
    assert_eq!(
        long.law_key_for("c_sky_n_s_per_m").as_deref(),
        Some("control.skyhook.c_sky_n_s_per_m")
    );
    let short = suspension("{mode: skyhook}");
    assert!(short.unused_fields().is_empty());
    assert_eq!(short.law_key_for("c_sky_n_s_per_m"), None);
    let ground = suspension("{control: {groundhook: {c_gnd_n_s_per_m: 1}}}");
    assert_eq!(ground.law_key_for("c_sky_n_s_per_m"), None);
    let semi = suspension(
        "{control: {semi_active: {law: skyhook, c_sky_n_s_per_m: 1, c_min_n_s_per_m: 0, c_max_n_s_per_m: 10}}}",
    );
    assert_eq!(
        semi.unused_fields(),
        ["mode", "c_sky_n_s_per_m", "active_spring_scale"]
    );
    assert_eq!(
        semi.law_key_for("c_sky_n_s_per_m").as_deref(),
        Some("control.semi_active.c_sky_n_s_per_m")
    );
    assert_eq!(
        SuspensionSpec::default().unused_fields(),
        [
            "c_sky_n_s_per_m",
            "active_spring_scale",
            "actuator_efficiency",
            "actuator",
            "regeneration",
            "sampled",
            "control_period_s"
        ]
    );
}

#[test]
fn the_step_check_by_the_balanced_bound_decides_as_the_exact_eigen_analysis_does() {
    // For passive, skyhook (over a range of gains, with and without lag) and LQR cars: the balanced
    // Gershgorin bound is never below the exact largest |λ| (a Schur decomposition), is within a small
    // factor of it (so it decides the shipped steps), and the shortcut accepts exactly the steps the
    // exact limit accepts.
    let mut cases = vec![SuspensionSpec::default()];
    for c in [500.0, 2500.0, 6000.0, 40_000.0] {
        cases.push(with_control(&format!(
            "mode: skyhook\nc_sky_n_s_per_m: {c}"
        )));
        cases.push(with_control(&format!(
            "mode: skyhook\nc_sky_n_s_per_m: {c}\nactuator: {{bandwidth_hz: 30}}"
        )));
    }
    cases.push(with_control(
        "control: {lqr: {weights: {force: 1e-10}}}\nactuator: {bandwidth_hz: 100}",
    ));
    for spec in &cases {
        let m = RideModel::build(&params(), spec, 9.81).unwrap();
        let a = m.closed_loop_matrix();
        let exact = super::linear::dyn_eigenvalues(&a)
            .unwrap()
            .iter()
            .map(|l| l.norm())
            .fold(0.0, f64::max);
        let bound = super::linear::balanced_radius_bound(a);
        assert!(bound >= exact, "{spec:?}: bound {bound} < exact {exact}");
        assert!(
            bound <= 4.0 * exact,
            "{spec:?}: bound {bound} ≫ exact {exact}"
        );
        let limit = m.max_step_s();
        for dt in [
            limit * 0.5,
            limit * 0.999,
            limit,
            limit * 1.001,
            limit * 3.0,
        ] {
            assert_eq!(m.step_within_limit(dt), dt <= limit, "{spec:?} at dt {dt}");
        }
    }
}
