//! Issue 32: accepted nonsense, refused at load by bounds that follow from the physics. Each input is
//! one of the campaign's reproducers, built here; each refusal names the file, line, field and range.

use ashev_core::scenario;
use ashev_core::sim::Prepared;
use std::path::Path;

const HEAD: &str = "version: 1\nname: h\nvehicle: {base: small_car}\n\
    road: {bumps: {height_m: 0.05, length_m: 5.0, spacing_m: 25.0, first_at_m: 25.0}}\n\
    cycle: {builtin: ece15}\nsimulation: {dt_s: 0.001, duration_s: 2.0}\n";

/// The scenario's first refusal, at load or when built.
fn refusal(yaml: &str) -> Option<String> {
    let s = match scenario::load_str(yaml, Path::new("s.yaml")) {
        Ok(s) => s,
        Err(e) => return Some(e.to_string()),
    };
    Prepared::all(&s).err().map(|e| e.to_string())
}

#[test]
fn an_electromagnetic_actuator_whose_copper_loss_is_unbounded_is_refused() {
    // k_F 1e-3 N/A with R 1 kΩ (each in its own range) made 2.2e14 J of copper loss in 2 s; k_F 1e-300
    // with R 1 Ω overflowed R / k_F² and diverged at t = 0. Both are refused by the coefficient's bound,
    // at the resistance's line, with the largest resistance the force constant allows.
    let em = |k: &str, r: &str| {
        format!(
            "{HEAD}suspension:\n  mode: skyhook\n  actuator:\n    electromagnetic: \
             {{force_constant_n_per_a: {k}, resistance_ohm: {r}}}\n"
        )
    };
    let e = refusal(&em("1e-3", "1000")).expect("refused");
    assert!(
        e.starts_with("s.yaml:10:")
            && e.contains("suspension.actuator.electromagnetic.resistance_ohm")
            && e.contains("R / k_F² = 1.000e9 W/N² must be at most 0.1 W/N²")
            && e.contains("R must be at most 1.000e-7 ohm"),
        "{e}"
    );
    let e = refusal(&em("1e-300", "1")).expect("refused");
    assert!(
        e.contains("R / k_F² = inf W/N² must be at most 0.1 W/N²"),
        "{e}"
    );
    // The shipped actuator (100 N/A, 1 ohm: 1e-4 W/N²) and a lossless coil pass.
    assert_eq!(refusal(&em("100", "1")), None);
    assert_eq!(refusal(&em("1e-300", "0")), None);
}

#[test]
fn a_sweep_metric_that_summary_json_does_not_hold_is_refused_with_the_sections_values() {
    // A metric with a known section but no such key gave an empty sweep.csv column.
    let sweep = |metric: &str| {
        format!(
            "{HEAD}suspension: {{mode: skyhook}}\nsweep:\n  axes:\n    suspension.c_sky_n_s_per_m: \
             [1000, 2000]\n  metrics: [ride.bounce_acc_rms_m_per_s2, {metric}]\n"
        )
    };
    let e = refusal(&sweep("ride.bounce_rms")).expect("refused");
    assert!(
        e.starts_with("s.yaml:11:43: sweep.metrics[1]:")
            && e.contains("`ride.bounce_rms` is not a summary value: summary.json has no such key")
            && e.contains("bounce_acc_rms_m_per_s2"),
        "{e}"
    );
    assert_eq!(refusal(&sweep("powertrain.audit.fuel_energy_j")), None);
}

#[test]
fn the_summary_paths_hold_every_value_of_every_golden_summary() {
    // The paths come from the summary types' schema; the goldens are what runs wrote.
    let known = ashev_core::record::summary_paths();
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/golden");
    let mut seen = 0;
    for scenario in std::fs::read_dir(golden).unwrap().flatten() {
        let Ok(files) = std::fs::read_dir(scenario.path()) else {
            continue;
        };
        for f in files
            .flatten()
            .filter(|f| f.path().extension() == Some("json".as_ref()))
        {
            let v: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(f.path()).unwrap()).unwrap();
            let mut stack = vec![(String::new(), &v)];
            while let Some((p, node)) = stack.pop() {
                match node.as_object() {
                    Some(o) => stack.extend(o.iter().map(|(k, c)| {
                        (
                            if p.is_empty() {
                                k.clone()
                            } else {
                                format!("{p}.{k}")
                            },
                            c,
                        )
                    })),
                    None => {
                        assert!(
                            known.contains(&p),
                            "{}: {p} not in the summary paths",
                            f.path().display()
                        );
                        seen += 1;
                    }
                }
            }
        }
    }
    assert!(seen > 1000, "{seen} values");
}
