//! Issues 13 and 30: the zero-ΔSOC search (`simulation.soc_balance`, docs/MODEL.md §11). Checked against its
//! definition: the balanced run's |SOC_end - SOC_start| is within the tolerance, it started at the SOC
//! the report names, in at most `max_runs` runs; a case with no balance in the SOC range is an error
//! naming the last ΔSOC, and the setting on a car without a battery is refused at its line. With the
//! balance, the study's HEV pays fuel for its active suspension on both disturbances (finding 3).

use ashev_core::record::NullSink;
use ashev_core::scenario;
use ashev_core::sim::Prepared;
use ashev_core::{BalanceEnd, Error};
use std::path::{Path, PathBuf};

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name)
}

/// Also issue 13's acceptance 2 (the paper's finding 3 on the HEV, compared fairly): on both study
/// disturbances the balanced fuel with the active suspension is above the passive car's. The sign is
/// the claim checked, not a recorded value.
#[test]
fn every_shipped_balanced_hev_run_ends_where_it_started_and_the_as_costs_fuel() {
    let mut balanced = 0;
    for file in ["bumpy_ece.yaml", "random_80.yaml"] {
        let s = scenario::load(shipped(file)).unwrap();
        let mut fuel = std::collections::BTreeMap::new();
        for v in &s.variants {
            let Some(spec) = v.spec.simulation.soc_balance else {
                continue;
            };
            let sm = Prepared::new(&s.name, v, &s.base_dir)
                .unwrap()
                .run(&mut NullSink)
                .unwrap();
            let p = sm.pt();
            let b = p.soc_balance.expect("a balanced run reports its iteration");
            let (s0, s1) = (p.soc_start.unwrap(), p.soc_end.unwrap());
            assert!(
                (s1 - s0).abs() <= spec.tolerance,
                "{}: ΔSOC {}",
                v.name,
                s1 - s0
            );
            assert_eq!(b.delta_soc, s1 - s0, "{}", v.name);
            assert_eq!(b.soc_initial, s0, "{}", v.name);
            assert!(
                b.runs >= 1 && b.runs <= spec.max_runs,
                "{}: {} runs",
                v.name,
                b.runs
            );
            assert_eq!(b.tolerance, spec.tolerance);
            assert!(spec.tolerance <= 0.001, "{}: {spec:?}", v.name);
            fuel.insert(v.name.clone(), p.fuel_l_per_100km);
            balanced += 1;
        }
        let (passive, active) = (fuel["hev_passive"], fuel["hev_active"]);
        assert!(
            active > passive,
            "{file}: balanced fuel {passive} L/100 km passive, {active} active"
        );
    }
    assert_eq!(
        balanced, 4,
        "the two HEV variants of bumpy_ece and of random_80"
    );
}

#[test]
fn a_case_without_a_balance_is_an_error_naming_the_band_ends() {
    // With fixed electric-drive thresholds (`soc_feedback: false`) the fuzzy strategy charges the
    // battery at a constant 80 km/h from every initial SOC up to the range's end (the engine never stops
    // at this request and the rule base commands more than it): there is no zero-ΔSOC start, so the
    // search must fail, not report a run, and say so with ΔSOC at both ends of the allowed band.
    let text = std::fs::read_to_string(shipped("random_80.yaml"))
        .unwrap()
        .replace(
            "      parallel_hev:\n        thermal: {start: hot}\n",
            "      parallel_hev:\n        thermal: {start: hot}\n        strategy: {fuzzy: {soc_feedback: false}}\n",
        );
    assert!(text.contains("soc_feedback: false"));
    let mut s = scenario::load_str(&text, &shipped("random_80.yaml")).unwrap();
    let v = s
        .variants
        .iter_mut()
        .find(|v| v.name == "hev_passive")
        .unwrap();
    v.spec.simulation.soc_balance = Some(scenario::SocBalanceSpec {
        tolerance: 0.001,
        max_runs: 8,
        ..Default::default()
    });
    let v = v.clone();
    match Prepared::new(&s.name, &v, &s.base_dir)
        .unwrap()
        .run(&mut NullSink)
    {
        Err(Error::NotBalanced {
            runs,
            tolerance,
            ended: BalanceEnd::NoSignChange { knob, low, high },
        }) => {
            assert!(runs <= 8, "{runs}");
            assert_eq!(tolerance, 0.001);
            assert_eq!(knob, "SOC_start");
            assert_eq!((low[0], high[0]), (0.05, 0.95));
            assert!(
                low[1] > tolerance && high[1] > tolerance,
                "{low:?} {high:?}"
            );
        }
        other => panic!("expected NotBalanced with the band's ends, got {other:?}"),
    }
}

#[test]
fn soc_balance_on_a_car_without_a_battery_is_refused_at_its_line() {
    let text = "version: 1
vehicle: {base: small_car}
cycle: {builtin: ece15}
powertrain: {conventional: {}}
simulation:
  soc_balance: {tolerance: 0.001}
";
    match scenario::load_str(text, Path::new("c.yaml")) {
        Err(Error::Scenario {
            line,
            field,
            message,
            ..
        }) => {
            assert_eq!(line, Some(6));
            assert_eq!(field, "simulation.soc_balance");
            assert!(message.contains("no battery"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    let bad = text
        .replace(
            "powertrain: {conventional: {}}",
            "powertrain: {parallel_hev: {}}",
        )
        .replace("tolerance: 0.001", "tolerance: 0.001, max_runs: 1");
    match scenario::load_str(&bad, Path::new("c.yaml")) {
        Err(Error::Scenario { field, message, .. }) => {
            assert_eq!(field, "simulation.soc_balance.max_runs");
            assert!(message.contains("[2, 50]"), "{message}");
        }
        other => panic!("{other:?}"),
    }
}

/// Every HEV variant of the shipped (non-sweep) scenarios, with the balance switched on at the default
/// tolerance and run limit, converges (a case without a balance is reported, see above).
#[test]
fn every_shipped_hev_case_balances_within_max_runs_or_is_reported() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    let mut balanced = 0;
    for file in files {
        let s = scenario::load(&file).unwrap();
        if s.sweep.is_some() {
            continue;
        }
        for v in &s.variants {
            if !v.spec.powertrain.as_ref().is_some_and(|p| p.is_hev()) {
                continue;
            }
            let mut v = v.clone();
            // The default run limit is enough from each case's own start.
            let spec = scenario::SocBalanceSpec::default();
            v.spec.simulation.soc_balance = Some(spec);
            let r = Prepared::new(&s.name, &v, &s.base_dir)
                .unwrap()
                .run(&mut NullSink);
            match r {
                Ok(sm) => {
                    let p = sm.pt();
                    let d = p.soc_end.unwrap() - p.soc_start.unwrap();
                    assert!(d.abs() <= spec.tolerance, "{}/{}: ΔSOC {d}", s.name, v.name);
                    balanced += 1;
                }
                other => panic!("{}/{}: {other:?}", s.name, v.name),
            }
        }
    }
    assert_eq!(
        balanced, 14,
        "bumpy_ece x2, random_80 x2, pt_ece15_cold, pt_udds_hot, as_laws x8 (its HEV variants)"
    );
}

/// The search runs after the first replay the ride's hand-overs instead of simulating the ride again
/// (the coupling is one way: the ride does not depend on the SOC). The balanced summary, taken from such
/// a replayed run (the sink keeps no rows, so it is not run again), equals a live run of the same
/// variant started at the SOC the balance found, to the last bit: every ride, AS and powertrain number.
#[test]
fn a_replayed_balance_run_is_the_live_run_from_the_same_soc() {
    let s = scenario::load(shipped("bumpy_ece.yaml")).unwrap();
    let v = s.variants.iter().find(|v| v.name == "hev_active").unwrap();
    let balanced = Prepared::new(&s.name, v, &s.base_dir)
        .unwrap()
        .run(&mut NullSink)
        .unwrap();
    let b = balanced.pt().soc_balance.unwrap();
    assert!(
        b.runs >= 2,
        "the result must come from a replayed run: {} runs",
        b.runs
    );
    let mut live = v.clone();
    live.spec.simulation.soc_balance = None;
    match &mut live.spec.powertrain {
        Some(ashev_core::powertrain::PowertrainSpec::ParallelHev(h)) => {
            h.soc_initial = b.soc_initial
        }
        other => panic!("{other:?}"),
    }
    let live = Prepared::new(&s.name, &live, &s.base_dir)
        .unwrap()
        .run(&mut NullSink)
        .unwrap();
    let mut balanced = serde_json::to_value(&balanced).unwrap();
    balanced["powertrain"]
        .as_object_mut()
        .unwrap()
        .remove("soc_balance");
    let live = serde_json::to_value(&live).unwrap();
    assert!(live["ride"]["bounce_acc_rms_m_per_s2"].as_f64().unwrap() > 0.0);
    assert_eq!(balanced, live);
}

/// `on_jump` takes `error` or `nearest`; anything else is refused at its line and column, naming both.
#[test]
fn an_unknown_on_jump_is_refused_at_its_place() {
    let text = "version: 1
vehicle: {base: small_car}
cycle: {builtin: ece15}
powertrain: {parallel_hev: {}}
simulation:
  soc_balance: {tolerance: 0.001, on_jump: closest}
";
    match scenario::load_str(text, Path::new("j.yaml")) {
        Err(Error::Scenario {
            line,
            column,
            field,
            message,
            ..
        }) => {
            assert_eq!((line, column), (Some(6), Some(35)));
            assert_eq!(field, "simulation.soc_balance.on_jump");
            assert!(
                message.contains("`error`") && message.contains("`nearest`"),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
    let ok = text.replace("closest", "nearest");
    let s = scenario::load_str(&ok, Path::new("j.yaml")).unwrap();
    assert_eq!(
        s.variants[0].spec.simulation.soc_balance.unwrap().on_jump,
        scenario::OnJump::Nearest
    );
}
