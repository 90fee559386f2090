//! Issue 13: the `sweep:` section of a scenario. Expansion sizes and names against hand-counted
//! expectations (grid, zip, Latin hypercube), the Latin hypercube against its defining property (one
//! point in each stratum of every axis) and its seed, the sweep applied over what a variant sets itself,
//! and every refusal located at its file, line and column.

use ashev_core::scenario::{self, Scenario};
use ashev_core::Error;
use std::path::Path;

/// A ride-only bump scenario with two skyhook variants (one naming its own gain) and `sweep`.
fn doc(sweep: &str) -> String {
    format!(
        "version: 1
name: sw
vehicle: {{base: small_car}}
suspension: {{mode: skyhook}}
road: {{bumps: {{}}}}
cycle: {{constant: {{speed_kmh: 40, duration_s: 1}}}}
variants:
  - name: a
  - name: b
    suspension: {{c_sky_n_s_per_m: 1234}}
sweep:
{sweep}
"
    )
}

/// Load the sweep and build every run (what running it needs).
fn load(sweep: &str) -> Result<Scenario, Error> {
    let s = scenario::load_str(&doc(sweep), Path::new("sw.yaml"))?;
    ashev_core::sim::Prepared::all(&s)?;
    Ok(s)
}

/// (line, column, field, message) of a refusal.
fn refusal(sweep: &str) -> (usize, usize, String, String) {
    match load(sweep) {
        Err(Error::Scenario {
            path,
            line,
            column,
            field,
            message,
        }) => {
            assert_eq!(path, Path::new("sw.yaml"));
            (
                line.expect("a line"),
                column.expect("a column"),
                field,
                message,
            )
        }
        other => panic!("expected a located scenario error, got {other:?}"),
    }
}

fn names(s: &Scenario) -> Vec<&str> {
    s.variants.iter().map(|v| v.name.as_str()).collect()
}

#[test]
fn grid_is_the_product_point_major_with_names_from_the_values() {
    let s = load(
        "  axes:
    suspension.c_sky_n_s_per_m: [1000, 2000.5]
    suspension.active_spring_scale: {linspace: {start: 0.5, stop: 1.0, num: 3}}",
    )
    .unwrap();
    let sw = s.sweep.as_ref().unwrap();
    // 2 x 3 points, 2 variants at each: 12 runs.
    assert_eq!(sw.points.len(), 6);
    assert_eq!(s.variants.len(), 12);
    assert_eq!(
        sw.points
            .iter()
            .map(|p| p.name.as_str())
            .collect::<Vec<_>>(),
        [
            "c_sky_n_s_per_m_1000--active_spring_scale_0p5",
            "c_sky_n_s_per_m_1000--active_spring_scale_0p75",
            "c_sky_n_s_per_m_1000--active_spring_scale_1",
            "c_sky_n_s_per_m_2000p5--active_spring_scale_0p5",
            "c_sky_n_s_per_m_2000p5--active_spring_scale_0p75",
            "c_sky_n_s_per_m_2000p5--active_spring_scale_1",
        ]
    );
    assert_eq!(
        names(&s)[..3],
        [
            "a--c_sky_n_s_per_m_1000--active_spring_scale_0p5",
            "b--c_sky_n_s_per_m_1000--active_spring_scale_0p5",
            "a--c_sky_n_s_per_m_1000--active_spring_scale_0p75",
        ]
    );
    // The swept value is the last layer: variant b's own 1234 N s/m is replaced.
    for (v, run) in s.variants.iter().zip(&sw.runs) {
        let c = sw.points[run.point].values[0].as_f64().unwrap();
        assert_eq!(v.spec.suspension.c_sky_as_written(), c, "{}", v.name);
        let k = sw.points[run.point].values[1].as_f64().unwrap();
        assert_eq!(v.spec.suspension.active_spring_scale, k, "{}", v.name);
    }
    assert_eq!(
        sw.keys,
        [
            "suspension.c_sky_n_s_per_m",
            "suspension.active_spring_scale"
        ]
    );
    // Defaults: the headline metrics (Table 3's and the trust checks), fuel first, SOC last.
    assert_eq!(sw.metrics.len(), 18);
    assert_eq!(sw.metrics[0], "powertrain.fuel_l_per_100km");
    assert_eq!(sw.metrics[17], "powertrain.soc_end");
}

#[test]
fn zip_pairs_the_values_and_logspace_spans_the_values_given() {
    let s = load(
        "  combine: zip
  axes:
    suspension.c_sky_n_s_per_m: {logspace: {start: 100, stop: 10000, num: 3}}
    suspension.active_spring_scale: [0.5, 0.6, 0.7]
  metrics: [ride.bounce_acc_rms_m_per_s2]",
    )
    .unwrap();
    let sw = s.sweep.as_ref().unwrap();
    assert_eq!(sw.points.len(), 3);
    assert_eq!(s.variants.len(), 6);
    let c: Vec<f64> = sw
        .points
        .iter()
        .map(|p| p.values[0].as_f64().unwrap())
        .collect();
    assert_eq!(c[0], 100.0);
    assert!((c[1] - 1000.0).abs() < 1e-9, "{c:?}");
    assert_eq!(c[2], 10000.0);
    assert_eq!(
        sw.points[2].name,
        "c_sky_n_s_per_m_10000--active_spring_scale_0p7"
    );
    assert_eq!(sw.metrics, ["ride.bounce_acc_rms_m_per_s2"]);
}

#[test]
fn latin_hypercube_has_one_point_per_stratum_and_its_seed_reproduces_it() {
    let lhs = |seed: u64| {
        load(&format!(
            "  combine: {{latin_hypercube: {{n: 10, seed: {seed}}}}}
  axes:
    suspension.c_sky_n_s_per_m: {{range: [1000, 3000]}}
    suspension.active_spring_scale: {{range: [0.5, 1.0]}}"
        ))
        .unwrap()
        .sweep
        .unwrap()
    };
    let a = lhs(7);
    assert_eq!(a.points.len(), 10);
    for (axis, (lo, hi)) in [(1000.0, 3000.0), (0.5, 1.0)].into_iter().enumerate() {
        let mut strata: Vec<usize> = a
            .points
            .iter()
            .map(|p| {
                let x = p.values[axis].as_f64().unwrap();
                assert!(lo <= x && x < hi, "{x} outside [{lo}, {hi})");
                ((x - lo) / (hi - lo) * 10.0).floor() as usize
            })
            .collect();
        strata.sort();
        assert_eq!(strata, (0..10).collect::<Vec<_>>(), "axis {axis}");
    }
    assert_eq!(lhs(7), a, "the same seed gives the same sample");
    assert_ne!(lhs(8).points, a.points, "another seed another sample");
}

#[test]
fn a_file_without_variants_names_its_runs_by_the_point_alone() {
    let text = "version: 1
vehicle: {base: small_car}
suspension: {mode: skyhook}
road: {bumps: {}}
cycle: {constant: {speed_kmh: 40, duration_s: 1}}
sweep:
  axes:
    cycle.constant.speed_kmh: [20, 30]
";
    let s = scenario::load_str(text, Path::new("one.yaml")).unwrap();
    assert_eq!(names(&s), ["speed_kmh_20", "speed_kmh_30"]);
}

#[test]
fn bad_axes_are_refused_at_their_line_and_column() {
    // An unknown key: serde names it; reported at the axis.
    let (l, c, f, m) = refusal(
        "  axes:
    suspension.c_skyy: [1, 2]",
    );
    assert_eq!((l, c, f.as_str()), (13, 5, "sweep.axes.suspension.c_skyy"));
    assert!(m.contains("unknown field `c_skyy`"), "{m}");
    // An empty list.
    let (l, c, f, m) = refusal(
        "  axes:
    suspension.c_sky_n_s_per_m: {values: []}",
    );
    assert_eq!(
        (l, c, f.as_str()),
        (13, 34, "sweep.axes.suspension.c_sky_n_s_per_m.values")
    );
    assert!(m.contains("at least one value"), "{m}");
    // num < 1.
    let (l, _, f, m) = refusal(
        "  axes:
    suspension.c_sky_n_s_per_m: {linspace: {start: 1, stop: 2, num: 0}}",
    );
    assert_eq!(
        (l, f.as_str()),
        (13, "sweep.axes.suspension.c_sky_n_s_per_m.linspace")
    );
    assert!(
        m.contains("num must be an integer in [1, 100000], got 0"),
        "{m}"
    );
    // A value out of the key's range: the loader's own check, at the axis, naming the point.
    let (l, c, f, m) = refusal(
        "  axes:
    suspension.active_spring_scale: [0.5, 3.0]",
    );
    assert_eq!(
        (l, c, f.as_str()),
        (13, 5, "sweep.axes.suspension.active_spring_scale")
    );
    assert!(m.contains("point `active_spring_scale_3`"), "{m}");
    assert!(
        m.contains("suspension.active_spring_scale") && m.contains("(0, 2]"),
        "{m}"
    );
    // zip of unequal lengths.
    let (l, _, _, m) = refusal(
        "  combine: zip
  axes:
    suspension.c_sky_n_s_per_m: [1, 2]
    suspension.active_spring_scale: [0.5]",
    );
    assert_eq!(l, 15);
    assert!(m.contains("one length"), "{m}");
    // A Latin hypercube needs ranges; grid refuses them.
    let (_, _, _, m) = refusal(
        "  combine: {latin_hypercube: {n: 4, seed: 1}}
  axes:
    suspension.c_sky_n_s_per_m: [1, 2]",
    );
    assert!(m.contains("range"), "{m}");
    let (_, _, f, _) = refusal(
        "  axes:
    suspension.c_sky_n_s_per_m: {range: [1, 2]}",
    );
    assert_eq!(f, "sweep.axes.suspension.c_sky_n_s_per_m.range");
    // A metric that is no summary value.
    let (l, _, f, _) = refusal(
        "  axes:
    suspension.c_sky_n_s_per_m: [1]
  metrics: [fuel]",
    );
    assert_eq!((l, f.as_str()), (14, "sweep.metrics[0]"));
    // An unknown key of the section itself.
    let (l, _, f, _) = refusal(
        "  axes:
    suspension.c_sky_n_s_per_m: [1]
  combin: zip",
    );
    assert_eq!((l, f.as_str()), (14, "sweep.combin"));
}

#[test]
fn a_key_a_variant_does_not_use_is_reported_not_ignored() {
    // Variant p is passive: it has no actuator, so a gain sweep would silently repeat one run.
    let text = "version: 1
vehicle: {base: small_car}
road: {bumps: {}}
cycle: {constant: {speed_kmh: 40, duration_s: 1}}
variants:
  - name: p
  - name: s
    suspension: {mode: skyhook}
sweep:
  axes:
    suspension.c_sky_n_s_per_m: [1000, 2000]
";
    match scenario::load_str(text, Path::new("u.yaml")) {
        Err(Error::Scenario {
            line,
            column,
            field,
            message,
            ..
        }) => {
            assert_eq!((line, column), (Some(11), Some(5)));
            assert_eq!(field, "sweep.axes.suspension.c_sky_n_s_per_m");
            assert!(
                message.contains("variant `p` does not use") && message.contains("passive"),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
    // A powertrain key on a ride-only variant: the variant has no `powertrain.parallel_hev`.
    let text = "version: 1
vehicle: {base: small_car}
road: {bumps: {}}
cycle: {constant: {speed_kmh: 40, duration_s: 1}}
sweep:
  axes:
    powertrain.parallel_hev.soc_initial: [0.6, 0.7]
";
    match scenario::load_str(text, Path::new("u.yaml")) {
        Err(Error::Scenario {
            line,
            field,
            message,
            ..
        }) => {
            assert_eq!(line, Some(7));
            assert_eq!(field, "sweep.axes.powertrain.parallel_hev.soc_initial");
            assert!(
                message.contains("has no `powertrain.parallel_hev`"),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_shipped_sweeps_expand_to_the_hand_counted_runs() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let c = scenario::load(dir.join("csky_sweep.yaml")).unwrap();
    // 6 gains x 3 spring scales, 2 cars.
    assert_eq!(
        (c.sweep.as_ref().unwrap().points.len(), c.variants.len()),
        (18, 36)
    );
    let r = scenario::load(dir.join("road_class_sweep.yaml")).unwrap();
    // 5 classes x 3 speeds, 4 variants.
    assert_eq!(
        (r.sweep.as_ref().unwrap().points.len(), r.variants.len()),
        (15, 60)
    );
    assert_eq!(
        r.variants[0].name,
        "conventional_passive--class_A--speed_kmh_40"
    );
}

#[test]
fn variants_picks_the_declared_variants_a_sweep_runs() {
    let s = load(
        "  variants: [b]
  axes:
    suspension.c_sky_n_s_per_m: [1000, 2000, 3000]",
    )
    .unwrap();
    // 3 points x the one variant picked.
    assert_eq!(
        names(&s),
        [
            "b--c_sky_n_s_per_m_1000",
            "b--c_sky_n_s_per_m_2000",
            "b--c_sky_n_s_per_m_3000"
        ]
    );
    let (l, c, f, m) = refusal(
        "  variants: [a, nope]
  axes:
    suspension.c_sky_n_s_per_m: [1000]",
    );
    assert_eq!((l, c, f.as_str()), (12, 17, "sweep.variants[1]"));
    assert!(
        m.contains("no variant named `nope` (variants: a, b)"),
        "{m}"
    );
}
