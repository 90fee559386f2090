use super::*;
use crate::resources::{self, ResourceKind};
use serde::Deserialize;
use std::path::PathBuf;

/// The built-in cycles as `(name, description)`.
fn builtin_cycles() -> Vec<(&'static str, String)> {
    resources::of_kind(ResourceKind::Cycle)
        .map(|r| (r.name, r.description()))
        .collect()
}

const KMH: f64 = 1.0 / 3.6;

fn builtin(name: &str) -> DriveCycle {
    DriveCycle::build(&CycleSpec::builtin(name), Path::new(".")).unwrap()
}

fn kmh_at(c: &DriveCycle, t: f64) -> f64 {
    c.speed_m_per_s(t) * 3.6
}

/// A unique scratch file for a test (no tempfile dev-dependency).
fn scratch(name: &str, text: &str) -> (PathBuf, PathBuf) {
    let dir = std::env::temp_dir().join(format!("ashev_cycle_{}_{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(format!("{name}.csv"));
    std::fs::write(&file, text).unwrap();
    (dir, file)
}

fn csv_spec(file: &str) -> CycleSpec {
    CycleSpec {
        kind: CycleKind::Csv { path: file.into() },
        repeat: 1,
    }
}

// ---- built-ins ----------------------------------------------------------------------------------

#[test]
fn every_builtin_parses_and_is_listed() {
    assert_eq!(builtin_cycles().len(), 6);
    for (name, desc) in builtin_cycles() {
        assert!(!desc.is_empty());
        let spec = CycleSpec::builtin(name);
        spec.validate().unwrap();
        let c = builtin(name);
        assert_eq!(c.time_s().len(), c.speed_samples_m_per_s().len());
        assert_eq!(c.time_s()[0], 0.0);
        assert_eq!(c.speed_samples_m_per_s()[0], 0.0, "{name} starts at rest");
        assert_eq!(
            *c.speed_samples_m_per_s().last().unwrap(),
            0.0,
            "{name} ends at rest"
        );
        // all built-ins are sampled at 1 s
        for (i, t) in c.time_s().iter().enumerate() {
            assert_eq!(*t, i as f64, "{name}");
        }
        assert_eq!(c.name(), spec.describe());
    }
}

/// Official R83 breakpoints (t s, km/h), typed from the regulation's segment table (UN ECE R83).
const R83: [(f64, f64); 26] = [
    (0., 0.),
    (11., 0.),
    (15., 15.),
    (23., 15.),
    (25., 10.),
    (28., 0.),
    (49., 0.),
    (54., 15.),
    (56., 15.),
    (61., 32.),
    (85., 32.),
    (93., 10.),
    (96., 0.),
    (117., 0.),
    (122., 15.),
    (124., 15.),
    (133., 35.),
    (135., 35.),
    (143., 50.),
    (155., 50.),
    (163., 35.),
    (176., 35.),
    (178., 35.),
    (185., 10.),
    (188., 0.),
    (195., 0.),
];

#[test]
fn ece15_matches_r83_breakpoints() {
    let c = builtin("ece15");
    assert_eq!(c.name(), "ECE-15");
    assert_eq!(c.duration_s(), 195.0);
    assert_eq!(c.time_s().len(), 196);
    // README: distance 1.0183 km
    assert!(
        (c.total_distance_m() - 1018.3).abs() <= 0.5,
        "{}",
        c.total_distance_m()
    );
    // exact value from the breakpoints: 3666 km/h·s = 3666/3.6 m
    assert!((c.total_distance_m() - 3666.0 / 3.6).abs() < 1e-9);
    assert!((c.max_speed_m_per_s() * 3.6 - 50.0).abs() < 1e-12);
    for (t, v) in R83 {
        assert!(
            (kmh_at(&c, t) - v).abs() < 1e-9,
            "t = {t}: {} != {v}",
            kmh_at(&c, t)
        );
    }
    assert!((kmh_at(&c, 61.0) - 32.0).abs() < 1e-12);
    assert!((kmh_at(&c, 143.0) - 50.0).abs() < 1e-12);
    // between breakpoints: linear, e.g. halfway through the 35 -> 10 km/h ramp (178 -> 185 s)
    assert!((kmh_at(&c, 181.5) - 22.5).abs() < 1e-9);
    // 25 -> 28 s, 10 -> 0 km/h: at 26 s 20/3 km/h (not the 4-decimal 6.6667)
    assert!((kmh_at(&c, 26.0) - 20.0 / 3.0).abs() < 1e-12);
    // the whole polyline agrees with the breakpoints at every 0.25 s
    for k in 0..=(195 * 4) {
        let t = k as f64 * 0.25;
        let j = R83
            .iter()
            .rposition(|(tb, _)| *tb <= t)
            .unwrap()
            .min(R83.len() - 2);
        let ((t0, v0), (t1, v1)) = (R83[j], R83[j + 1]);
        let expect = v0 + (v1 - v0) * (t - t0) / (t1 - t0);
        assert!((kmh_at(&c, t) - expect).abs() < 1e-9, "t = {t}");
    }
}

#[test]
fn ece15_acceleration_is_forward_looking() {
    let c = builtin("ece15");
    let a = 15.0 * KMH / 4.0; // 0 -> 15 km/h in 11..15 s
    assert_eq!(c.accel_m_per_s2(10.999), 0.0);
    assert!((c.accel_m_per_s2(11.0) - a).abs() < 1e-12);
    assert!((c.accel_m_per_s2(14.5) - a).abs() < 1e-12);
    assert_eq!(c.accel_m_per_s2(15.0), 0.0); // the cruise that starts at 15 s
    assert!((c.accel_m_per_s2(23.0) - (-5.0 * KMH / 2.0)).abs() < 1e-12);
    assert_eq!(c.accel_m_per_s2(195.0), 0.0);
    assert_eq!(c.accel_m_per_s2(-1.0), 0.0);
    assert!(c.accel_m_per_s2(f64::NAN).is_nan());
    assert!(c.speed_m_per_s(f64::NAN).is_nan());
    assert!(c.distance_m(f64::NAN).is_nan());
    assert_eq!(c.speed_m_per_s(f64::INFINITY), 0.0);
    assert_eq!(c.distance_m(f64::INFINITY), c.total_distance_m());
    assert_eq!(c.distance_m(f64::NEG_INFINITY), 0.0);
}

/// `(t_s, speed_mph)` literals copied from a reference yaml, checked against the built-in cycle.
fn check_mph_samples(name: &str, samples: &[(f64, f64)]) {
    let c = builtin(name);
    for &(t, mph) in samples {
        let expect_kmh = mph * 1.609344;
        assert!(
            (kmh_at(&c, t) - expect_kmh).abs() < 1e-9,
            "{name} t = {t}: {} km/h, expected {expect_kmh}",
            kmh_at(&c, t)
        );
    }
}

#[test]
fn advisor_samples_match_reference_yaml() {
    // reference/advisor/cyc_udds.yaml, data.speed_mph (and speed_kmh to 3 decimals)
    check_mph_samples(
        "udds",
        &[
            (20.0, 0.0),
            (21.0, 3.0),
            (22.0, 5.9),
            (50.0, 22.6),
            (100.0, 30.3),
            (200.0, 42.1),
            (240.0, 56.7),
            (300.0, 49.1),
            (1000.0, 23.5),
        ],
    );
    let udds = builtin("udds");
    assert!((kmh_at(&udds, 21.0) - 4.828).abs() < 5e-4); // yaml speed_kmh 4.828
    assert!((kmh_at(&udds, 240.0) - 91.25).abs() < 5e-4); // yaml max_speed_kmh 91.25
                                                          // between samples: linear, 21.5 s halfway between 3.0 and 5.9 mph
    assert!((kmh_at(&udds, 21.5) - 4.45 * 1.609344).abs() < 1e-9);
    // reference/advisor/cyc_hwfet.yaml
    check_mph_samples(
        "hwfet",
        &[
            (12.0, 25.8),
            (21.0, 33.5),
            (22.0, 34.1),
            (50.0, 38.6),
            (100.0, 48.5),
            (200.0, 43.4),
            (300.0, 33.4),
            (422.0, 59.9),
        ],
    );
    // reference/advisor/cyc_ece.yaml
    check_mph_samples(
        "ece15_advisor",
        &[
            (11.0, 0.0),
            (12.0, 2.361206),
            (21.0, 9.32055),
            (50.0, 1.677699),
            (143.0, 31.0685),
        ],
    );
    // reference/advisor/cyc_eudc.yaml
    check_mph_samples(
        "eudc",
        &[
            (21.0, 1.86411),
            (22.0, 3.72822),
            (50.0, 32.994747),
            (100.0, 43.4959),
            (200.0, 42.563845),
            (300.0, 62.137),
            (336.0, 74.5644),
        ],
    );
    // reference/advisor/cyc_nedc.yaml
    check_mph_samples(
        "nedc",
        &[
            (12.0, 2.361206),
            (21.0, 9.32055),
            (50.0, 1.677699),
            (1000.0, 43.4959),
            (1120.0, 74.5644),
        ],
    );
}

#[test]
fn advisor_durations_and_distances_match_yaml_summaries() {
    // (name, samples, duration_s, distance_km_trapezoid, max_speed_kmh) from the `summary` block of
    // reference/advisor/cyc_{ece,eudc,nedc,udds,hwfet}.yaml. The summaries' distances were computed from
    // the 3-decimal km/h column and rounded to 0.1 m, so allow 0.1 m (HWFET from mph: 16506.5497 m).
    let cases = [
        ("ece15_advisor", 196, 195.0, 0.9941, 50.0),
        ("eudc", 401, 400.0, 6.9549, 120.0),
        ("nedc", 1185, 1184.0, 10.9314, 120.0),
        ("udds", 1370, 1369.0, 11.9902, 91.25),
        ("hwfet", 766, 765.0, 16.5066, 96.4),
    ];
    for (name, n, dur, km, vmax) in cases {
        let c = builtin(name);
        assert_eq!(c.time_s().len(), n, "{name}");
        assert_eq!(c.duration_s(), dur, "{name}");
        assert!(
            (c.total_distance_m() - km * 1000.0).abs() <= 0.1,
            "{name}: {} m vs {km} km",
            c.total_distance_m()
        );
        assert!((c.max_speed_m_per_s() * 3.6 - vmax).abs() < 5e-4, "{name}");
    }
}

#[test]
fn nedc_is_four_ece_advisor_plus_eudc() {
    let ece = builtin("ece15_advisor");
    let eudc = builtin("eudc");
    let nedc = builtin("nedc");
    // ADVISOR keeps both end samples of each part: one extra second at each of the 4 joints
    assert_eq!(
        nedc.duration_s(),
        4.0 * ece.duration_s() + eudc.duration_s() + 4.0
    );
    let d = 4.0 * ece.total_distance_m() + eudc.total_distance_m();
    assert!((nedc.total_distance_m() - d).abs() < 1e-6);
    // and sample by sample
    let mut expect = Vec::new();
    for _ in 0..4 {
        expect.extend_from_slice(ece.speed_samples_m_per_s());
    }
    expect.extend_from_slice(eudc.speed_samples_m_per_s());
    assert_eq!(nedc.speed_samples_m_per_s(), expect.as_slice());
}

// ---- distance -----------------------------------------------------------------------------------

#[test]
fn distance_is_exact_integral_of_speed() {
    for (name, _) in builtin_cycles() {
        let c = builtin(name);
        // midpoint rule at 1 ms; exact except near the kinks (error O(dt²) per kink)
        let dt = 1e-3;
        let steps = (c.duration_s() / dt).round() as usize;
        let mut x = 0.0;
        let mut worst: f64 = 0.0;
        for k in 0..steps {
            let t = k as f64 * dt;
            x += c.speed_m_per_s(t + 0.5 * dt) * dt;
            if (k + 1) % 500 == 0 {
                worst = worst.max((x - c.distance_m((k + 1) as f64 * dt)).abs());
            }
        }
        assert!(worst < 1e-6, "{name}: worst {worst} m");
        assert!((x - c.total_distance_m()).abs() < 1e-6, "{name}");
        // at samples, the trapezoid sums
        let (t, v) = (c.time_s(), c.speed_samples_m_per_s());
        let mut s = 0.0;
        for i in 1..t.len() {
            s += 0.5 * (v[i - 1] + v[i]) * (t[i] - t[i - 1]);
            assert!((c.distance_m(t[i]) - s).abs() < 1e-9, "{name} at {}", t[i]);
        }
    }
}

#[test]
fn cursor_queries_give_the_searched_values() {
    let c = builtin("udds");
    let mut fwd = Cursor::default();
    let mut jumpy = Cursor::default();
    let end = c.duration_s();
    let mut times: Vec<f64> = (0..=(end as usize * 7 + 20))
        .map(|k| k as f64 / 7.0 - 1.0)
        .collect();
    times.extend(c.time_s().iter().copied());
    times.extend([f64::NAN, end, end + 1e-9, -0.0]);
    for &t in &times {
        assert_eq!(
            c.distance_m_from(t, &mut fwd).to_bits(),
            c.distance_m(t).to_bits(),
            "{t}"
        );
        assert_eq!(
            c.speed_m_per_s_from(t, &mut fwd).to_bits(),
            c.speed_m_per_s(t).to_bits()
        );
    }
    for &t in times.iter().rev().step_by(3) {
        assert_eq!(
            c.distance_m_from(t, &mut jumpy).to_bits(),
            c.distance_m(t).to_bits()
        );
    }
}

#[test]
fn distance_on_single_ramps_is_closed_form() {
    // 0 -> 5 m/s in 10 s: a = 0.5, x = a t² / 2
    let c = DriveCycle::from_samples("ramp", vec![0.0, 10.0], vec![0.0, 5.0]).unwrap();
    for k in 0..=100 {
        let t = k as f64 * 0.1;
        assert!((c.distance_m(t) - 0.25 * t * t).abs() < 1e-12, "t = {t}");
        assert!((c.speed_m_per_s(t) - 0.5 * t).abs() < 1e-12);
    }
    assert_eq!(c.total_distance_m(), 25.0);
    assert_eq!(c.distance_m(11.0), 25.0);
    assert_eq!(c.speed_m_per_s(10.0), 5.0);
    assert_eq!(c.speed_m_per_s(10.0001), 0.0);
    // 2 -> 6 m/s between 3 s and 7 s after a 3 s cruise at 2 m/s
    let c = DriveCycle::from_samples("r2", vec![0.0, 3.0, 7.0], vec![2.0, 2.0, 6.0]).unwrap();
    for k in 0..=70 {
        let t = k as f64 * 0.1;
        let expect = if t <= 3.0 {
            2.0 * t
        } else {
            6.0 + 2.0 * (t - 3.0) + 0.5 * (t - 3.0).powi(2)
        };
        assert!((c.distance_m(t) - expect).abs() < 1e-12, "t = {t}");
    }
    assert!((c.accel_m_per_s2(3.0) - 1.0).abs() < 1e-15);
    assert_eq!(c.accel_m_per_s2(2.999), 0.0);
}

#[test]
fn from_samples_rejects_bad_samples() {
    let e = DriveCycle::from_samples("x", vec![0.0], vec![0.0]).unwrap_err();
    assert_eq!(e.field, "time_s");
    let e = DriveCycle::from_samples("x", vec![0.0, 1.0], vec![0.0]).unwrap_err();
    assert_eq!(e.field, "speed_m_per_s");
    let e = DriveCycle::from_samples("x", vec![1.0, 2.0], vec![0.0, 0.0]).unwrap_err();
    assert_eq!(e.field, "time_s[0]");
    let e = DriveCycle::from_samples("x", vec![0.0, 2.0, 2.0], vec![0.0; 3]).unwrap_err();
    assert_eq!(e.field, "time_s[2]");
    let e = DriveCycle::from_samples("x", vec![0.0, f64::NAN], vec![0.0; 2]).unwrap_err();
    assert_eq!(e.field, "time_s[1]");
    let e = DriveCycle::from_samples("x", vec![0.0, 1.0], vec![0.0, -1.0]).unwrap_err();
    assert_eq!(e.field, "speed_m_per_s[1]");
    let e = DriveCycle::from_samples("x", vec![0.0, 1.0], vec![f64::INFINITY, 0.0]).unwrap_err();
    assert_eq!(e.field, "speed_m_per_s[0]");
    let e = DriveCycle::from_samples("x", vec![0.0, 1e-300], vec![0.0, 1e300]).unwrap_err();
    assert_eq!(e.field, "speed_m_per_s[1]");
}

// ---- repeat and constant ------------------------------------------------------------------------

#[test]
fn repeat_scales_duration_and_distance() {
    let one = builtin("ece15");
    let spec = CycleSpec {
        repeat: 10,
        ..CycleSpec::builtin("ece15")
    };
    let ten = DriveCycle::build(&spec, Path::new(".")).unwrap();
    assert_eq!(ten.name(), "ECE-15 × 10");
    assert_eq!(ten.duration_s(), 1950.0);
    assert_eq!(ten.time_s().len(), 195 * 10 + 1);
    assert!((ten.total_distance_m() - 10.0 * one.total_distance_m()).abs() < 1e-9);
    for t in [0.0, 26.0, 61.0, 143.0, 181.5] {
        for k in 0..10 {
            let tk = t + 195.0 * k as f64;
            assert!((ten.speed_m_per_s(tk) - one.speed_m_per_s(t)).abs() < 1e-12);
            let d = k as f64 * one.total_distance_m() + one.distance_m(t);
            assert!((ten.distance_m(tk) - d).abs() < 1e-9);
        }
    }
}

#[test]
fn constant_cycle_has_analytic_values() {
    let spec = CycleSpec::constant(80.0, 195.0);
    assert_eq!(spec.describe(), "constant 80 km/h for 195 s");
    let c = DriveCycle::build(&spec, Path::new(".")).unwrap();
    let v = 80.0 / 3.6;
    assert_eq!(c.duration_s(), 195.0);
    assert!((c.total_distance_m() - v * 195.0).abs() < 1e-9);
    for t in [0.0, 0.001, 97.5, 194.999, 195.0] {
        assert!((c.speed_m_per_s(t) - v).abs() < 1e-12, "t = {t}");
        assert!((c.distance_m(t) - v * t).abs() < 1e-9);
        assert_eq!(c.accel_m_per_s2(t.min(194.9)), 0.0);
    }
    assert_eq!(c.speed_m_per_s(195.1), 0.0);
    assert_eq!(c.speed_m_per_s(-0.1), 0.0);
    assert_eq!(c.distance_m(500.0), c.total_distance_m());
    // repeated: same speed throughout, distance scales
    let spec = CycleSpec {
        repeat: 3,
        ..CycleSpec::constant(80.0, 195.0)
    };
    let c3 = DriveCycle::build(&spec, Path::new(".")).unwrap();
    assert_eq!(c3.duration_s(), 585.0);
    assert!((c3.distance_m(400.0) - v * 400.0).abs() < 1e-9);
    assert!((c3.speed_m_per_s(390.0) - v).abs() < 1e-12);
    // standstill is allowed
    let c0 = DriveCycle::build(&CycleSpec::constant(0.0, 10.0), Path::new(".")).unwrap();
    assert_eq!(c0.total_distance_m(), 0.0);
}

#[test]
fn repeat_needs_matching_end_speeds() {
    let (dir, _) = scratch("ramp_up", "time_s,speed_kmh\n0,0\n10,36\n");
    let spec = CycleSpec {
        repeat: 2,
        ..csv_spec("ramp_up.csv")
    };
    match DriveCycle::build(&spec, &dir) {
        Err(Error::Data { field, message, .. }) => {
            assert_eq!(field, "repeat");
            assert!(message.contains("36"), "{message}");
        }
        other => panic!("expected Error::Data, got {other:?}"),
    }
    // once is fine
    let c = DriveCycle::build(&csv_spec("ramp_up.csv"), &dir).unwrap();
    assert!((c.total_distance_m() - 50.0).abs() < 1e-12);
    std::fs::remove_dir_all(dir).ok();
}

// ---- validation ---------------------------------------------------------------------------------

#[test]
fn validate_names_field_and_allowed_values() {
    let e = CycleSpec::builtin("ece").validate().unwrap_err();
    assert_eq!(e.field, "builtin");
    for (name, _) in builtin_cycles() {
        assert!(e.message.contains(name), "{}", e.message);
    }
    assert!(e.message.contains("`ece`"));
    let e = CycleSpec::constant(-1.0, 10.0).validate().unwrap_err();
    assert_eq!(e.field, "constant.speed_kmh");
    let e = CycleSpec::constant(f64::NAN, 10.0).validate().unwrap_err();
    assert_eq!(e.field, "constant.speed_kmh");
    let e = CycleSpec::constant(50.0, 0.0).validate().unwrap_err();
    assert_eq!(e.field, "constant.duration_s");
    let e = CycleSpec {
        repeat: 0,
        ..CycleSpec::default()
    }
    .validate()
    .unwrap_err();
    assert_eq!(e.field, "repeat");
    let e = CycleSpec {
        repeat: MAX_REPEAT + 1,
        ..CycleSpec::default()
    }
    .validate()
    .unwrap_err();
    assert_eq!(e.field, "repeat");
    let e = csv_spec("").validate().unwrap_err();
    assert_eq!(e.field, "csv.path");
    // build re-validates instead of panicking; a spec that skipped the loader is API misuse
    assert!(matches!(
        DriveCycle::build(&CycleSpec::builtin("nope"), Path::new(".")),
        Err(Error::Argument { name, .. }) if name == "cycle.builtin"
    ));
}

// ---- YAML ---------------------------------------------------------------------------------------

fn parse(yaml: &str) -> std::result::Result<CycleSpec, serde_yaml::Error> {
    serde_yaml::from_str(yaml)
}

#[test]
fn yaml_each_kind_parses() {
    assert_eq!(
        parse("builtin: ece15").unwrap(),
        CycleSpec::builtin("ece15")
    );
    assert_eq!(
        parse("{builtin: udds, repeat: 10}").unwrap(),
        CycleSpec {
            repeat: 10,
            ..CycleSpec::builtin("udds")
        }
    );
    assert_eq!(
        parse("constant: {speed_kmh: 80, duration_s: 195}").unwrap(),
        CycleSpec::constant(80.0, 195.0)
    );
    assert_eq!(
        parse("csv:\n  path: my_cycle.csv\nrepeat: 2\n").unwrap(),
        CycleSpec {
            kind: CycleKind::Csv {
                path: "my_cycle.csv".into()
            },
            repeat: 2
        }
    );
    // nested in a scenario-like mapping
    #[derive(Deserialize)]
    struct S {
        cycle: CycleSpec,
    }
    let s: S = serde_yaml::from_str("cycle: {builtin: hwfet}").unwrap();
    assert_eq!(s.cycle, CycleSpec::builtin("hwfet"));
}

#[test]
fn yaml_round_trip() {
    let specs = [
        CycleSpec::builtin("ece15"),
        CycleSpec {
            repeat: 10,
            ..CycleSpec::builtin("nedc")
        },
        CycleSpec::constant(80.0, 195.0),
        CycleSpec::constant(12.5, 0.25),
        CycleSpec {
            kind: CycleKind::Csv {
                path: "dir/c.csv".into(),
            },
            repeat: 3,
        },
    ];
    for s in specs {
        let text = serde_yaml::to_string(&s).unwrap();
        assert_eq!(parse(&text).unwrap(), s, "{text}");
    }
    assert_eq!(
        serde_yaml::to_string(&CycleSpec::builtin("ece15")).unwrap(),
        "builtin: ece15\n"
    );
}

#[test]
fn yaml_rejects_unknown_keys_and_wrong_kind_counts() {
    let e = parse("{builtin: ece15, speed: 3}").unwrap_err().to_string();
    assert!(e.contains("speed"), "{e}");
    let e = parse("constant: {speed_kmh: 80, duration_s: 195, grade: 1}")
        .unwrap_err()
        .to_string();
    assert!(e.contains("grade"), "{e}");
    assert!(parse("constant: {speed_kmh: 80}").is_err());
    let e = parse("{builtin: ece15, constant: {speed_kmh: 80, duration_s: 195}}")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("exactly one") && e.contains("got builtin, constant"),
        "{e}"
    );
    let e = parse("repeat: 3").unwrap_err().to_string();
    assert!(e.contains("exactly one") && e.contains("got none"), "{e}");
    assert!(parse("{builtin: ece15, repeat: -1}").is_err());
    assert!(parse("ece15").is_err());
    // an unknown name parses (the shape is fine) but validate() rejects it
    let s = parse("builtin: ece").unwrap();
    let e = s.validate().unwrap_err();
    assert_eq!(e.field, "builtin");
    assert!(
        e.message
            .contains("ece15, ece15_advisor, eudc, nedc, udds, hwfet"),
        "{}",
        e.message
    );
}

// ---- CSV ----------------------------------------------------------------------------------------

#[test]
fn csv_cycles_in_each_unit() {
    let (dir, _) = scratch(
        "units_kmh",
        "# my cycle\n# km/h\ntime_s,speed_kmh\n0,0\n10, 36\n\n20,36\n# trailing comment\n30,0\n",
    );
    let c = DriveCycle::build(&csv_spec("units_kmh.csv"), &dir).unwrap();
    assert_eq!(c.time_s(), &[0.0, 10.0, 20.0, 30.0]);
    assert!((c.speed_m_per_s(15.0) - 10.0).abs() < 1e-12);
    assert!((c.total_distance_m() - 200.0).abs() < 1e-12);
    assert_eq!(c.name(), "CSV units_kmh.csv");
    std::fs::write(
        dir.join("ms.csv"),
        "speed_m_per_s,time_s,grade\n0,0,1\n10,10,2\n",
    )
    .unwrap();
    let c = DriveCycle::build(&csv_spec("ms.csv"), &dir).unwrap();
    assert!((c.speed_m_per_s(10.0) - 10.0).abs() < 1e-12);
    std::fs::write(dir.join("mph.csv"), "time_s,speed_mph\n0,0\n1,56.7\n").unwrap();
    // absolute path: base_dir ignored
    let c = DriveCycle::build(
        &csv_spec(dir.join("mph.csv").to_str().unwrap()),
        Path::new("/nonexistent"),
    )
    .unwrap();
    assert!((c.speed_m_per_s(1.0) * 3.6 - 56.7 * 1.609344).abs() < 1e-12);
    std::fs::remove_dir_all(dir).ok();
}

fn data_error(dir: &Path, file: &str, text: &str) -> (String, String, String) {
    std::fs::write(dir.join(file), text).unwrap();
    match DriveCycle::build(&csv_spec(file), dir) {
        Err(Error::Data {
            file,
            field,
            message,
        }) => (file, field, message),
        other => panic!("expected Error::Data for {text:?}, got {other:?}"),
    }
}

#[test]
fn csv_with_decreasing_time_names_the_row() {
    let (dir, _) = scratch("dec", "x");
    let (file, field, message) = data_error(
        &dir,
        "dec.csv",
        "# comment\ntime_s,speed_kmh\n0,0\n1,5\n3,10\n2,10\n4,0\n",
    );
    assert!(file.ends_with("dec.csv"), "{file}");
    assert_eq!(field, "line 6, column time_s");
    assert!(
        message.contains("strictly increasing") && message.contains("2 s follows 3 s"),
        "{message}"
    );
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn csv_errors_name_line_and_column() {
    let (dir, _) = scratch("errs", "x");
    let (_, field, message) = data_error(&dir, "a.csv", "time_s,speed_kmh\n0,0\n1,fast\n");
    assert_eq!(field, "line 3, column speed_kmh");
    assert!(message.contains("fast"));
    let (_, field, _) = data_error(&dir, "b.csv", "time_s,speed_kmh\n0,0\n1,-2\n");
    assert_eq!(field, "line 3, column speed_kmh");
    let (_, field, _) = data_error(&dir, "c.csv", "time_s,speed_kmh\n0,0\n1,inf\n");
    assert_eq!(field, "line 3, column speed_kmh");
    let (_, field, message) = data_error(&dir, "d.csv", "time_s,speed_kph\n0,0\n1,2\n");
    assert_eq!(field, "header");
    assert!(
        message.contains("speed_kmh") && message.contains("speed_m_per_s"),
        "{message}"
    );
    let (_, field, _) = data_error(&dir, "e.csv", "t,speed_kmh\n0,0\n1,2\n");
    assert_eq!(field, "header");
    let (_, field, _) = data_error(
        &dir,
        "f.csv",
        "time_s,speed_kmh,speed_m_per_s\n0,0,0\n1,2,3\n",
    );
    assert_eq!(field, "header");
    let (_, field, _) = data_error(&dir, "g.csv", "time_s,speed_kmh\n1,0\n2,2\n");
    assert_eq!(field, "line 2, column time_s");
    let (_, field, _) = data_error(&dir, "h.csv", "time_s,speed_kmh\n0,0\n");
    assert_eq!(field, "rows");
    let (_, field, _) = data_error(&dir, "i.csv", "time_s,speed_kmh\n0,0\n1,2,3\n");
    assert_eq!(field, "line 3");
    let (_, field, _) = data_error(&dir, "j.csv", "");
    assert_eq!(field, "header");
    // missing file
    match DriveCycle::build(&csv_spec("missing.csv"), &dir) {
        Err(Error::Io { path, .. }) => assert!(path.ends_with("missing.csv")),
        other => panic!("expected Error::Io, got {other:?}"),
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn every_kind_name_is_a_key_of_the_yaml_form() {
    for kind in CYCLE_KINDS {
        let e = parse(&format!("{kind}: ~")).unwrap_err().to_string();
        assert!(!e.contains("unknown field"), "{kind}: {e}");
    }
    assert!(parse("hills: ~")
        .unwrap_err()
        .to_string()
        .contains("unknown field"));
}
