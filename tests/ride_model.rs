//! Physics checks of the ride model against independent truth: a closed-form linear solution (RK4 order),
//! the eigen-analysis of the model's own matrices (free response), and energy conservation.

use ashev_core::numerics::rk4;
use ashev_core::ride::{Mode, RideModel, State, SuspensionSpec, I_ACT_NET_J, I_DAMPER_J, N_MECH};
use ashev_core::vehicle::{RideParams, Vehicle};
use nalgebra::{Matrix4, Vector4};

fn car() -> RideParams {
    let v: Vehicle = serde_yaml::from_str(
        ashev_core::resources::find(ashev_core::resources::ResourceKind::Vehicle, "small_car")
            .unwrap()
            .text,
    )
    .unwrap();
    v.ride
}

fn skyhook() -> SuspensionSpec {
    SuspensionSpec::skyhook(2500.0)
}

/// Linear quarter car (body quarter mass over one front wheel): x = [z_s, z_u, ż_s, ż_u].
fn quarter_car_matrix() -> Matrix4<f64> {
    let p = car();
    let (ms, mu) = (p.sprung_mass_kg / 4.0, p.unsprung_mass_front_kg);
    let (ks, kt, c) = (
        p.spring_stiffness_front_n_per_m,
        p.tyre_stiffness_front_n_per_m,
        p.damper_front_n_s_per_m,
    );
    Matrix4::new(
        0.0,
        0.0,
        1.0,
        0.0, //
        0.0,
        0.0,
        0.0,
        1.0, //
        -ks / ms,
        ks / ms,
        -c / ms,
        c / ms, //
        ks / mu,
        -(ks + kt) / mu,
        c / mu,
        -c / mu,
    )
}

#[test]
fn rk4_is_fourth_order_on_a_linear_quarter_car() {
    let a = quarter_car_matrix();
    let x0 = Vector4::new(0.05, 0.0, 0.0, 0.3);
    let t_end = 1.0;
    // Closed form of the linear ODE: x(t) = exp(A t) x0.
    let exact = (a * t_end).exp() * x0;
    let err = |h: f64| {
        let n = (t_end / h).round() as usize;
        let mut f = |_t: f64, x: &Vector4<f64>| a * x;
        let mut x = x0;
        for i in 0..n {
            x = rk4::step(&mut f, i as f64 * h, &x, h);
        }
        (x - exact).norm()
    };
    let (e1, e2, e3) = (err(0.004), err(0.002), err(0.001));
    for (coarse, fine) in [(e1, e2), (e2, e3)] {
        let ratio = coarse / fine;
        assert!(
            (14.0..=18.0).contains(&ratio),
            "error ratio {ratio} (errors {e1:e}, {e2:e}, {e3:e})"
        );
    }
}

/// Damped frequency (Hz) and damping ratio measured from sampled free responses of one mode (Prony's
/// method): samples `y[n]` of a single damped mode obey `y[n+1] = a1 y[n] + a2 y[n-1]` exactly, with the
/// roots of `z² - a1 z - a2` equal to `exp(λ h)`. `a1`, `a2` are fitted by least squares over every
/// coordinate's record, so nothing of the eigen-analysis enters the measurement.
fn prony(records: &[Vec<f64>], h: f64) -> (f64, f64) {
    let (mut s11, mut s12, mut s22, mut r1, mut r2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for y in records {
        for n in 1..y.len() - 1 {
            let (u, v, w) = (y[n], y[n - 1], y[n + 1]);
            s11 += u * u;
            s12 += u * v;
            s22 += v * v;
            r1 += u * w;
            r2 += v * w;
        }
    }
    let det = s11 * s22 - s12 * s12;
    let a1 = (r1 * s22 - r2 * s12) / det;
    let a2 = (s11 * r2 - s12 * r1) / det;
    let disc = a1 * a1 + 4.0 * a2;
    assert!(
        disc < 0.0,
        "the measured response does not oscillate (a1 {a1}, a2 {a2})"
    );
    let (re, im) = (0.5 * a1, 0.5 * (-disc).sqrt());
    let sigma = (re * re + im * im).sqrt().ln() / h;
    let omega_d = im.atan2(re) / h;
    (
        omega_d / (2.0 * std::f64::consts::PI),
        -sigma / (sigma * sigma + omega_d * omega_d).sqrt(),
    )
}

fn check_free_response(model: &RideModel, mode: &Mode) {
    // Small amplitude (1 mm or 1 mrad at the dominant coordinate): the tyres stay on the ground, so the
    // nonlinear model is in its linear range.
    let amp = 0.001;
    let mut x = State::zeros();
    for j in 0..N_MECH {
        x[j] = amp * mode.initial_state[j];
    }
    let dt = 1e-4;
    // Sample at about 16 points per period of the body (1 Hz) or wheel (10 Hz) modes, for two body periods.
    let (every, t_end) = if mode.kind == "wheel hop" {
        (6, 0.3)
    } else {
        (60, 2.0)
    };
    let n = (t_end / dt) as usize;
    let flat = [0.0; 4];
    let mut f = |_t: f64, s: &State| model.derivative(s, &flat);
    let mut records = vec![Vec::new(); 7];
    for i in 0..=n {
        if i % every == 0 {
            for (j, r) in records.iter_mut().enumerate() {
                r.push(x[j]);
            }
        }
        x = rk4::step(&mut f, i as f64 * dt, &x, dt);
    }
    let (f_meas, zeta_meas) = prony(&records, every as f64 * dt);
    let f_rel = (f_meas - mode.damped_hz).abs() / mode.damped_hz;
    assert!(
        f_rel < 0.002,
        "{}: damped frequency measured {f_meas} Hz, eigen {} Hz",
        mode.kind,
        mode.damped_hz
    );
    assert!(
        (zeta_meas - mode.damping_ratio).abs() < 0.002,
        "{}: damping ratio measured {zeta_meas}, eigen {}",
        mode.kind,
        mode.damping_ratio
    );
}

/// A skyhook gain low enough that every body mode still oscillates (at the default 2500 N s/m pitch and
/// roll are over-damped, so there is no frequency to compare).
fn light_skyhook() -> SuspensionSpec {
    SuspensionSpec::skyhook(800.0)
}

#[test]
fn eigen_analysis_matches_the_simulated_free_response() {
    for spec in [SuspensionSpec::default(), light_skyhook()] {
        let model = RideModel::new(&car(), &spec);
        let modes = model.modes();
        assert_eq!(modes.len(), 7, "{modes:#?}");
        for kind in ["bounce", "pitch", "roll"] {
            let mode = modes
                .iter()
                .find(|m| m.kind == kind)
                .unwrap_or_else(|| panic!("no {kind} mode: {modes:#?}"));
            check_free_response(&model, mode);
        }
        let hops: Vec<_> = modes.iter().filter(|m| m.kind == "wheel hop").collect();
        assert_eq!(hops.len(), 4);
        for mode in hops {
            check_free_response(&model, mode);
        }
    }
}

#[test]
fn default_skyhook_over_damps_pitch_and_roll() {
    // Passive damper plus C_sky = 2500 N s/m is about critical for a ¾-spring corner (docs/MODEL.md §4.1): the
    // eigen-analysis then finds only bounce among the body modes, and it is nearly critically damped.
    let modes = RideModel::new(&car(), &skyhook()).modes();
    assert!(
        modes.iter().all(|m| m.kind != "pitch" && m.kind != "roll"),
        "{modes:#?}"
    );
    let bounce = modes.iter().find(|m| m.kind == "bounce").unwrap();
    assert!(bounce.damping_ratio > 0.9, "{bounce:?}");
}

#[test]
fn skyhook_damps_the_body_modes_harder_than_passive() {
    let passive = RideModel::new(&car(), &SuspensionSpec::default()).modes();
    let active = RideModel::new(&car(), &light_skyhook()).modes();
    for kind in ["bounce", "pitch", "roll"] {
        let zp = passive
            .iter()
            .find(|m| m.kind == kind)
            .unwrap()
            .damping_ratio;
        let za = active
            .iter()
            .find(|m| m.kind == kind)
            .unwrap()
            .damping_ratio;
        assert!(za > zp + 0.05, "{kind}: skyhook ζ {za} vs passive ζ {zp}");
    }
}

#[test]
fn passive_free_decay_conserves_energy() {
    let model = RideModel::new(&car(), &SuspensionSpec::default());
    let mut x = State::zeros();
    x[0] = 0.03; // bounce, m
    x[1] = 0.01; // pitch, rad
    x[2] = -0.008; // roll, rad
    x[3] = 0.004; // front-left wheel, m
    x[9] = 0.05; // roll rate, rad/s
    let e0 = model.mechanical_energy_j(&x);
    let flat = [0.0; 4];
    let mut f = |_t: f64, s: &State| model.derivative(s, &flat);
    let dt = 1e-3;
    for i in 0..5000 {
        x = rk4::step(&mut f, i as f64 * dt, &x, dt);
    }
    let e_end = model.mechanical_energy_j(&x);
    let dissipated = x[I_DAMPER_J];
    assert!(
        dissipated > 0.9 * e0,
        "most energy should be gone after 5 s: {dissipated} of {e0}"
    );
    let residual = (e0 - (e_end + dissipated)).abs() / e0;
    assert!(residual < 1e-6, "energy balance residual {residual:e}");
}

#[test]
fn active_free_decay_balances_actuator_work() {
    // With skyhook, E(T) = E(0) + W_actuator - E_damper: the actuators' net work closes the balance.
    let model = RideModel::new(&car(), &skyhook());
    let mut x = State::zeros();
    x[0] = 0.03;
    x[8] = 0.05;
    let e0 = model.mechanical_energy_j(&x);
    let flat = [0.0; 4];
    let mut f = |_t: f64, s: &State| model.derivative(s, &flat);
    for i in 0..3000 {
        x = rk4::step(&mut f, i as f64 * 1e-3, &x, 1e-3);
    }
    let residual = (e0 + x[I_ACT_NET_J] - x[I_DAMPER_J] - model.mechanical_energy_j(&x)).abs() / e0;
    assert!(
        x[I_ACT_NET_J] < 0.0,
        "skyhook absorbs energy in a free decay"
    );
    assert!(residual < 1e-6, "energy balance residual {residual:e}");
}

#[test]
fn rest_on_a_flat_road_is_an_exact_equilibrium() {
    for spec in [SuspensionSpec::default(), skyhook()] {
        let model = RideModel::new(&car(), &spec);
        let x = State::zeros();
        let d = model.derivative(&x, &[0.0; 4]);
        assert!(d.iter().all(|v| *v == 0.0), "{d:?}");
    }
}
