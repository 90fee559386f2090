//! Checks run on every shipped scenario file: it loads, every variant runs, the powertrain's energy audit
//! closes, and the active suspension's energy crosses the ride/powertrain coupling unchanged (checked
//! against the state integral and, independently, against the integrated power channels).

use ashev_core::record::{NullSink, Summary};
use ashev_core::scenario::{self, Scenario};
use ashev_core::sim::Prepared;
use std::path::{Path, PathBuf};

fn scenario_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    assert!(files.len() >= 6, "{files:?}");
    files
}

fn run(s: &Scenario, variant: &str, edit: impl Fn(&mut ashev_core::scenario::Variant)) -> Summary {
    let mut v = s
        .variants
        .iter()
        .find(|v| v.name == variant)
        .unwrap()
        .clone();
    edit(&mut v);
    Prepared::new(&s.name, &v, &s.base_dir)
        .unwrap()
        .run(&mut NullSink)
        .unwrap()
}

#[test]
fn every_shipped_variant_runs_and_its_energy_audit_closes() {
    for file in scenario_files() {
        let s = scenario::load(&file).unwrap_or_else(|e| panic!("{e}"));
        for v in &s.variants {
            let summary = run(&s, &v.name, |_| {});
            let label = format!("{} / {}", s.name, v.name);
            if let Some(pt) = &summary.powertrain {
                let a = &pt.audit;
                assert!(a.fuel_energy_j > 0.0, "{label}: no fuel");
                assert!(
                    a.residual_j.abs() < 1e-6 * a.fuel_energy_j,
                    "{label}: audit residual {} J of fuel energy {} J",
                    a.residual_j,
                    a.fuel_energy_j
                );
                // The AS energy the powertrain supplied is what the actuators drew (issue: no energy lost
                // or created at the coupling).
                let drawn = summary
                    .active_suspension
                    .as_ref()
                    .map_or(0.0, |a| a.energy_j);
                assert!(
                    (pt.as_supply_energy_j - drawn).abs() <= 1e-9 * drawn.max(1.0),
                    "{label}: powertrain supplied {} J, actuators drew {drawn} J",
                    pt.as_supply_energy_j
                );
            }
        }
    }
}

#[test]
fn multi_rate_coupling_keeps_the_energy_and_the_fuel() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/bumpy_ece.yaml");
    let s = scenario::load(file).unwrap();
    for variant in ["conventional_active", "hev_active"] {
        let fine = run(&s, variant, |_| {});
        let coarse = run(&s, variant, |v| {
            v.spec.simulation.powertrain_every_n_steps = 10
        });
        assert_eq!(coarse.run.powertrain_dt_s, 10.0 * fine.run.powertrain_dt_s);
        for sm in [&fine, &coarse] {
            let drawn = sm.active().energy_j;
            assert!(drawn > 0.0);
            assert!(
                (sm.pt().as_supply_energy_j - drawn).abs() <= 1e-9 * drawn,
                "{variant}"
            );
        }
        // The ride does not depend on the powertrain step at all.
        assert_eq!(fine.ride, coarse.ride);
        let (f1, f10) = (fine.pt().fuel_g, coarse.pt().fuel_g);
        assert!(
            (f10 - f1).abs() < 0.005 * f1,
            "{variant}: fuel {f1} g at n = 1, {f10} g at n = 10"
        );
    }
}

#[test]
fn the_as_energy_the_powertrain_received_is_the_integral_of_the_ride_supply_power() {
    // A second method for the coupling: integrate the ride's instantaneous supply power channel (every
    // step written) by the trapezoid rule, and the powertrain's per-step AS power channel (held over each
    // powertrain step) by its steps, and compare both with the energy the powertrain reports.
    use ashev_core::record::MemorySink;
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/bumpy_ece.yaml");
    let s = scenario::load(file).unwrap();
    for (variant, every) in [
        ("conventional_active", 1),
        ("hev_active", 1),
        ("hev_active", 10),
    ] {
        let mut v = s
            .variants
            .iter()
            .find(|v| v.name == variant)
            .unwrap()
            .clone();
        v.spec.simulation.powertrain_every_n_steps = every;
        let mut p = Prepared::new(&s.name, &v, &s.base_dir).unwrap();
        p.set_decimation(1);
        let mut sink = MemorySink::default();
        let summary = p.run(&mut sink).unwrap();
        let t = sink.column("time_s").unwrap();
        let ride_w = sink.column("as_supply_power_w").unwrap();
        let pt_w = sink.column("as_power_w").unwrap();
        let trapezoid: f64 = (1..t.len())
            .map(|i| 0.5 * (ride_w[i] + ride_w[i - 1]) * (t[i] - t[i - 1]))
            .sum();
        // Row i holds the powertrain step that ended at or before t[i]: with one row per ride step, the
        // step covering (t[i-1], t[i]] is the one reported at the next powertrain step's end.
        let held: f64 = (1..t.len())
            .map(|i| {
                let end = i.div_ceil(every as usize) * every as usize;
                pt_w[end.min(t.len() - 1)] * (t[i] - t[i - 1])
            })
            .sum();
        let got = summary.pt().as_supply_energy_j;
        assert!(got > 1000.0, "{variant}: {got} J");
        assert!(
            (trapezoid - got).abs() < 1e-5 * got,
            "{variant} n={every}: trapezoid of the supply power {trapezoid} J, powertrain received {got} J"
        );
        assert!(
            (held - got).abs() < 1e-9 * got,
            "{variant} n={every}: powertrain AS power channel integrates to {held} J, summary {got} J"
        );
    }
}
