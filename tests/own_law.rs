//! Your own control law (issue 28): a `state_feedback` gain from the file, every built-in law run
//! sampled (zero-order hold over a control period), and a law written outside the core
//! ([`ExternalLaw`]) called once per period. Each checked against a second formulation of the same law:
//! the built-in skyhook (acceptance 1), the built-in sampled skyhook (acceptance 2's core half).

use ashev_core::error::Error;
use ashev_core::record::{MemorySink, Summary};
use ashev_core::ride::{CornerForces, ExternalLaw, N_NAMED, STATE_NAMES};
use ashev_core::scenario::{self, Scenario};
use ashev_core::sim::{modes, Observer, Prepared};
use std::path::Path;

const BASE: &str = "version: 1\nvehicle: {base: small_car}\n\
road: {bumps: {height_m: 0.05, length_m: 5.0, spacing_m: 25.0, first_at_m: 10.0, tracks: left}}\n\
cycle: {constant: {speed_kmh: 40, duration_s: 6}}\nsimulation: {dt_s: 0.001, output_decimation: 1}\n";

const C_SKY: f64 = 2500.0;

fn load_text(yaml: &str) -> Scenario {
    scenario::load_str(yaml, Path::new("inline.yaml")).unwrap_or_else(|e| panic!("{e}"))
}

/// One variant per `(name, suspension)` over [`BASE`].
fn scenario_of(variants: &[(&str, String)]) -> Scenario {
    let mut y = format!("{BASE}variants:\n");
    for (name, susp) in variants {
        y.push_str(&format!("  - name: {name}\n    suspension: {susp}\n"));
    }
    load_text(&y)
}

fn prepared(s: &Scenario, variant: &str) -> Prepared {
    let v = s.variants.iter().find(|v| v.name == variant).unwrap();
    Prepared::new(&s.name, v, &s.base_dir).unwrap_or_else(|e| panic!("{e}"))
}

fn run(s: &Scenario, variant: &str) -> (Summary, MemorySink) {
    let mut sink = MemorySink::default();
    let summary = prepared(s, variant).run(&mut sink).unwrap();
    (summary, sink)
}

/// Every channel of `a` equal to `b`'s within `tol` relative to the channel's scale (its largest
/// magnitude, at least 1e-9 of a unit).
fn assert_runs_equal(a: &MemorySink, b: &MemorySink, tol: f64) {
    assert_eq!(a.names, b.names);
    for (i, name) in a.names.iter().enumerate() {
        let (x, y) = (&a.columns[i], &b.columns[i]);
        assert_eq!(x.len(), y.len());
        let scale = x.iter().fold(1e-9_f64, |m, v| m.max(v.abs()));
        let worst = x
            .iter()
            .zip(y)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(worst <= tol * scale, "{name}: {worst} > {tol} × {scale}");
    }
}

/// The skyhook gain as a `state_feedback` gain over the body-corner velocities: `F_i = -C ż_b,i`.
fn skyhook_as_state_feedback(extra: &str) -> String {
    let row = |i: usize| {
        let mut r = [0.0; 4];
        r[i] = -C_SKY;
        format!("[{}, {}, {}, {}]", r[0], r[1], r[2], r[3])
    };
    format!(
        "{{control: {{state_feedback: {{states: [body_vel_fl_m_per_s, body_vel_fr_m_per_s, body_vel_rl_m_per_s, body_vel_rr_m_per_s], gain: [{}, {}, {}, {}]}}}}{extra}}}",
        row(0),
        row(1),
        row(2),
        row(3)
    )
}

#[test]
fn a_state_feedback_gain_equal_to_skyhooks_gives_skyhooks_results_to_1e_12() {
    // Ideal actuator (the prefix step), and a limited, lagged electromagnetic one (the full state).
    let actuator = ", actuator: {force_max_n: 400, bandwidth_hz: 25, electromagnetic: {force_constant_n_per_a: 60, resistance_ohm: 0.8}}";
    let s = scenario_of(&[
        (
            "sky",
            format!("{{control: {{skyhook: {{c_sky_n_s_per_m: {C_SKY}}}}}}}"),
        ),
        ("sf", skyhook_as_state_feedback("")),
        (
            "sky_act",
            format!("{{control: {{skyhook: {{c_sky_n_s_per_m: {C_SKY}}}}}{actuator}}}"),
        ),
        ("sf_act", skyhook_as_state_feedback(actuator)),
    ]);
    for (a, b) in [("sky", "sf"), ("sky_act", "sf_act")] {
        let ((sa, ra), (sb, rb)) = (run(&s, a), run(&s, b));
        assert_runs_equal(&ra, &rb, 1e-12);
        let (ea, eb) = (sa.active().energy_j, sb.active().energy_j);
        assert!(
            ea > 1.0 && (ea - eb).abs() <= 1e-12 * ea,
            "{a}: {ea} vs {eb}"
        );
        let (wa, wb) = (
            sa.ride.as_ref().unwrap().iso2631_wk_rms_m_per_s2,
            sb.ride.as_ref().unwrap().iso2631_wk_rms_m_per_s2,
        );
        assert!((wa - wb).abs() <= 1e-12 * wa, "{a}: {wa} vs {wb}");
    }
    // The linear tools see the same law: the same modes.
    let (m_sky, m_sf) = (
        modes::modes(&s.variants[0], &s.base_dir).unwrap().unwrap(),
        modes::modes(&s.variants[1], &s.base_dir).unwrap().unwrap(),
    );
    assert_eq!(m_sky.len(), m_sf.len());
    for (p, q) in m_sky.iter().zip(&m_sf) {
        assert_eq!(p.kind, q.kind);
        assert!((p.natural_hz - q.natural_hz).abs() <= 1e-12 * p.natural_hz);
        assert!((p.damping_ratio - q.damping_ratio).abs() <= 1e-10);
    }
}

#[test]
fn a_tyre_deflection_gain_reads_the_road_under_the_wheel() {
    // F_i = g (z_r,i - z_w,i): a spring on the tyre deflection, against the same spring written as a
    // gain on the wheel height alone, which differs exactly by g z_r,i (the left track's bumps).
    let g = 2000.0;
    let rows = |states: &str, v: f64| {
        format!(
            "{{control: {{state_feedback: {{states: [{states}], gain: [[{v}, 0, 0, 0], [0, {v}, 0, 0], [0, 0, {v}, 0], [0, 0, 0, {v}]]}}}}}}"
        )
    };
    let s = scenario_of(&[(
        "tyre",
        rows(
            "tyre_deflection_fl_m, tyre_deflection_fr_m, tyre_deflection_rl_m, tyre_deflection_rr_m",
            g,
        ),
    )]);
    let (_, r) = run(&s, "tyre");
    let model = prepared(&s, "tyre").model().unwrap().clone();
    // z_r - z_w from the tyre force channel: (N - N_static) / k_t, k_t = N_static / static deflection.
    let (n_s, d_s) = (
        model.static_tyre_force_n()[0],
        model.static_tyre_deflection_m()[0],
    );
    let asked = r.column("actuator_force_asked_fl_n").unwrap();
    let road = r.column("road_fl_m").unwrap();
    let tyre = r.column("tyre_force_fl_n").unwrap();
    let mut on_bump = 0;
    for i in 0..asked.len() {
        assert!(tyre[i] > 0.0, "row {i}: in contact");
        let want = g * (tyre[i] - n_s) * d_s / n_s;
        assert!(
            (asked[i] - want).abs() <= 1e-9 * (1.0 + want.abs()),
            "row {i}: {} vs {want}",
            asked[i]
        );
        on_bump += usize::from(road[i] > 0.01);
    }
    assert!(on_bump > 100, "the run crosses a bump");
}

#[test]
fn a_sampled_law_holds_its_force_over_the_period_and_tends_to_the_continuous_law() {
    let s = scenario_of(&[
        (
            "cont",
            format!("{{control: {{skyhook: {{c_sky_n_s_per_m: {C_SKY}}}}}}}"),
        ),
        (
            "step",
            format!("{{sampled: true, control: {{skyhook: {{c_sky_n_s_per_m: {C_SKY}}}}}}}"),
        ),
        (
            "p10",
            format!(
                "{{control_period_s: 0.01, control: {{skyhook: {{c_sky_n_s_per_m: {C_SKY}}}}}}}"
            ),
        ),
    ]);
    let (sc, _) = run(&s, "cont");
    let (ss, _) = run(&s, "step");
    let (_, r10) = run(&s, "p10");
    // Held: the asked force changes only at the start of a 10-step period.
    let asked = r10.column("actuator_force_asked_fl_n").unwrap();
    let changes: Vec<usize> = (1..asked.len())
        .filter(|&i| asked[i] != asked[i - 1])
        .collect();
    assert!(changes.len() > 100);
    assert!(changes.iter().all(|&i| (i - 1) % 10 == 0), "{changes:?}");
    // A 1 ms hold (the step) is close to the continuous law: within 2 % of its comfort and energy.
    let (wc, ws) = (
        sc.ride.as_ref().unwrap().iso2631_wk_rms_m_per_s2,
        ss.ride.as_ref().unwrap().iso2631_wk_rms_m_per_s2,
    );
    assert!((wc - ws).abs() < 0.02 * wc, "{wc} vs {ws}");
    let (ec, es) = (sc.active().energy_j, ss.active().energy_j);
    assert!((ec - es).abs() < 0.02 * ec, "{ec} vs {es}");
}

/// Skyhook written outside the core, from the named states: `F_i = -C ż_b,i`.
struct OutsideSkyhook {
    calls: usize,
    at: [usize; 4],
}

impl OutsideSkyhook {
    fn new() -> Self {
        let at = std::array::from_fn(|c| {
            let name = format!("body_vel_{}_m_per_s", ["fl", "fr", "rl", "rr"][c]);
            STATE_NAMES.iter().position(|n| *n == name).unwrap()
        });
        Self { calls: 0, at }
    }
}

impl ExternalLaw for OutsideSkyhook {
    fn forces(
        &mut self,
        _t_s: f64,
        states: &[f64; N_NAMED],
        _road_m: &[f64; 4],
    ) -> Result<CornerForces, String> {
        self.calls += 1;
        Ok(self.at.map(|i| -C_SKY * states[i]))
    }
}

fn run_outside(p: &Prepared, law: &mut dyn ExternalLaw) -> Result<MemorySink, Error> {
    let mut sink = MemorySink::default();
    let observer = Observer {
        steps: None,
        cancel: None,
    };
    p.run_with_law(&mut sink, observer, law).map(|_| sink)
}

#[test]
fn a_law_written_outside_equals_the_built_in_sampled_law_and_is_called_once_per_period() {
    let s = scenario_of(&[
        (
            "sampled",
            format!(
                "{{control_period_s: 0.002, control: {{skyhook: {{c_sky_n_s_per_m: {C_SKY}}}}}}}"
            ),
        ),
        (
            "host",
            // The law given here replaces this one; its actuator and springs stay.
            "{control_period_s: 0.002, control: {groundhook: {c_gnd_n_s_per_m: 1}}}".to_string(),
        ),
    ]);
    let (_, built_in) = run(&s, "sampled");
    let p = prepared(&s, "host");
    let mut law = OutsideSkyhook::new();
    let outside = run_outside(&p, &mut law).unwrap();
    assert_runs_equal(&built_in, &outside, 1e-12);
    assert_eq!(law.calls as u64, p.steps() / 2);
}

struct Failing {
    after_calls: usize,
    nan: bool,
}

impl ExternalLaw for Failing {
    fn forces(
        &mut self,
        _t_s: f64,
        _states: &[f64; N_NAMED],
        _road_m: &[f64; 4],
    ) -> Result<CornerForces, String> {
        if self.after_calls == 0 {
            return match self.nan {
                true => Ok([0.0, f64::NAN, 0.0, 0.0]),
                false => Err("my law gave up".to_string()),
            };
        }
        self.after_calls -= 1;
        Ok([0.0; 4])
    }
}

#[test]
fn a_law_that_fails_or_returns_nan_stops_the_run_with_the_time_and_its_message() {
    let s = scenario_of(&[("host", "{mode: skyhook}".to_string())]);
    let p = prepared(&s, "host");
    for nan in [false, true] {
        let mut law = Failing {
            after_calls: 100,
            nan,
        };
        match run_outside(&p, &mut law) {
            Err(Error::Law { t_s, message }) => {
                // The 101st call, at the start of step 101 (dt 1 ms).
                assert!((t_s - 0.1).abs() < 1e-12, "{t_s}");
                assert!(
                    message.contains(if nan {
                        "not finite at corner fr"
                    } else {
                        "my law gave up"
                    }),
                    "{message}"
                );
            }
            other => panic!("{other:?}"),
        }
    }
    // A passive variant has no actuator to hold a force on: refused before the run.
    let s = scenario_of(&[("passive", "{mode: passive}".to_string())]);
    let mut law = OutsideSkyhook::new();
    let e = run_outside(&prepared(&s, "passive"), &mut law).unwrap_err();
    assert!(matches!(e, Error::Argument { .. }), "{e}");
    assert_eq!(law.calls, 0);
}

/// The error of loading and building `suspension` as the only variant's override.
fn error_of(suspension: &str) -> String {
    let yaml = format!("{BASE}variants:\n  - name: v\n    suspension: {suspension}\n");
    let built = scenario::load_str(&yaml, Path::new("inline.yaml"))
        .and_then(|s| Prepared::all(&s).map(|_| ()));
    match built {
        Ok(_) => panic!("{suspension}: loaded"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_bad_gain_or_state_name_or_period_is_one_located_line() {
    for (susp, field, what) in [
        ("{control: {state_feedback: {states: [body_bounce_m], gain: [[1], [1], [1]]}}}", "control.state_feedback.gain", "must have 4 rows"),
        ("{control: {state_feedback: {states: [body_bounce_m], gain: [[1], [1, 2], [1], [1]]}}}", "control.state_feedback.gain[1]", "one entry per state (1"),
        ("{control: {state_feedback: {states: [body_bounce_m, body_height_m], gain: [[1, 1], [1, 1], [1, 1], [1, 1]]}}}", "control.state_feedback.states[1]", "unknown state `body_height_m`; allowed: body_bounce_m"),
        ("{control: {state_feedback: {states: [body_bounce_m, body_bounce_m], gain: [[1, 1], [1, 1], [1, 1], [1, 1]]}}}", "control.state_feedback.states[1]", "given twice"),
        ("{control: {state_feedback: {states: [body_bounce_m], gain: [[.nan], [1], [1], [1]]}}}", "control.state_feedback.gain[0][0]", "[-1000000000, 1000000000]"),
        ("{control: {state_feedback: {states: [body_bounce_vel_m_per_s], gain: [[3000], [3000], [3000], [3000]]}}}", "control.state_feedback.gain", "the closed loop is not stable"),
        ("{mode: skyhook, control_period_s: 0.0015}", "control_period_s", "whole multiple of simulation.dt_s"),
        ("{mode: skyhook, control_period_s: 0}", "control_period_s", "(0, 1] s"),
        ("{sampled: true}", "sampled", "no actuator"),
    ] {
        let e = error_of(susp);
        assert!(e.starts_with("inline.yaml:8:"), "{susp}: {e}");
        assert!(e.contains(&format!("variants[0].suspension.{field}")), "{susp}: {e}");
        assert!(e.contains(what), "{susp}: {e}");
        assert_eq!(e.lines().count(), 1, "{e}");
    }
}
