//! Issue 30: the bracketed zero-ΔSOC search (docs/MODEL.md §11) from any start. Checked against its
//! definition: from every start in {0.3, ..., 0.8} each shipped HEV case ends with |SOC_end - SOC_start|
//! within the tolerance; the balanced fuels of a sweep of starts differ only by the residual ΔSOC each
//! leaves (they lie on one straight line in ΔSOC, fitted here, whose value at ΔSOC = 0 is the balanced
//! fuel); every run of the search counts against the step budget, and progress counts all of them.

use ashev_core::powertrain::PowertrainSpec;
use ashev_core::record::NullSink;
use ashev_core::scenario::{self, Variant};
use ashev_core::sim::Prepared;
use ashev_core::{BalanceEnd, Error};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

const STARTS: [f64; 6] = [0.3, 0.4, 0.5, 0.6, 0.7, 0.8];

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(name)
}

/// `variant` of `file` with the balance on (its own settings, else the defaults) from `start`.
fn from_start(file: &str, variant: &str, start: f64, max_runs: u32) -> (Variant, String, PathBuf) {
    let s = scenario::load(shipped(file)).unwrap();
    let mut v = s
        .variants
        .iter()
        .find(|v| v.name == variant)
        .unwrap()
        .clone();
    let mut b = v.spec.simulation.soc_balance.unwrap_or_default();
    b.max_runs = max_runs;
    v.spec.simulation.soc_balance = Some(b);
    match &mut v.spec.powertrain {
        Some(PowertrainSpec::ParallelHev(h)) => h.soc_initial = start,
        other => panic!("{other:?}"),
    }
    (v, s.name, s.base_dir)
}

/// (runs, ΔSOC, balanced fuel L/100 km) of the balanced run, or the error.
fn balance(file: &str, variant: &str, start: f64, max_runs: u32) -> (u32, f64, f64) {
    let (v, name, dir) = from_start(file, variant, start, max_runs);
    let sm = Prepared::new(&name, &v, &dir)
        .unwrap()
        .run(&mut NullSink)
        .unwrap_or_else(|e| panic!("{file}/{variant} from {start}: {e}"));
    let p = sm.pt();
    let b = p.soc_balance.unwrap();
    let tol = v.spec.simulation.soc_balance.unwrap().tolerance;
    let d = p.soc_end.unwrap() - p.soc_start.unwrap();
    assert!(d.abs() <= tol, "{file}/{variant} from {start}: ΔSOC {d}");
    assert_eq!(b.soc_initial, p.soc_start.unwrap());
    (b.runs, d, p.fuel_l_per_100km)
}

/// The powertrain-only cases at their own step (the ride does not change the search: the later runs
/// replay it). Runs measured on this search: pt_udds_hot 2 to 5, pt_ece15_cold 7 to 10 (its ΔSOC falls
/// with a slope of about -0.13 on one side of the root and -1.8 on the other, which regula falsi meets
/// by bisection steps).
#[test]
fn the_powertrain_cases_balance_from_every_start() {
    for (file, most) in [("pt_udds_hot.yaml", 8), ("pt_ece15_cold.yaml", 12)] {
        for start in STARTS {
            let (runs, _, _) = balance(file, "hev", start, 16);
            assert!(runs <= most, "{file} from {start}: {runs} runs");
        }
    }
}

/// The study's coupled cases (tolerance 1e-6) from both ends of the starts and the middle; measured
/// 9 to 15 runs from the six starts.
#[test]
fn the_study_cases_balance_from_far_starts() {
    for file in ["bumpy_ece.yaml", "random_80.yaml"] {
        for start in [0.3, 0.5, 0.8] {
            let (runs, _, _) = balance(file, "hev_active", start, 20);
            assert!(runs <= 16, "{file} from {start}: {runs} runs");
        }
    }
}

/// A sweep of `soc_initial` under the balance: the balanced fuel is one value, up to the residual ΔSOC
/// each run is allowed. Fuel against residual is a straight line (least squares here): every point
/// within 1e-4 L/100 km of it, and its slope times twice the tolerance bounds the fuels' spread.
#[test]
fn a_sweep_of_the_initial_soc_gives_one_balanced_fuel() {
    let pts: Vec<(f64, f64)> = STARTS
        .iter()
        .map(|&s| {
            let (_, d, fuel) = balance("pt_udds_hot.yaml", "hev", s, 16);
            (d, fuel)
        })
        .collect();
    let n = pts.len() as f64;
    let (md, mf) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sdd: f64 = pts.iter().map(|p| (p.0 - md).powi(2)).sum();
    let sdf: f64 = pts.iter().map(|p| (p.0 - md) * (p.1 - mf)).sum();
    let slope = sdf / sdd;
    let at_zero = mf - slope * md;
    for &(d, fuel) in &pts {
        let r = fuel - (at_zero + slope * d);
        assert!(r.abs() < 1e-4, "ΔSOC {d}: fuel {fuel}, {r} off the line");
    }
    let spread = pts.iter().map(|p| p.1).fold(f64::MIN, f64::max)
        - pts.iter().map(|p| p.1).fold(f64::MAX, f64::min);
    assert!(slope > 0.0, "a run ending higher burnt more: {slope}");
    assert!(spread <= slope * 2.0 * 0.001 + 1e-4, "{spread} {slope}");
}

/// The step budget holds all runs of a balance: with room for three runs the search stops after three
/// and says the budget set the limit; progress counts every run's steps, up to `progress_steps`.
#[test]
fn the_balance_runs_count_against_the_step_budget_and_in_progress() {
    let (mut v, name, dir) = from_start("pt_udds_hot.yaml", "hev", 0.3, 16);
    let steps = Prepared::new(&name, &v, &dir).unwrap().steps();
    v.spec.simulation.max_steps = Some(3 * steps);
    let p = Prepared::new(&name, &v, &dir).unwrap();
    assert_eq!(
        p.progress_steps(),
        3 * steps,
        "the budget holds the streamed run too"
    );
    match p.run(&mut NullSink) {
        Err(Error::NotBalanced {
            runs,
            ended: BalanceEnd::OutOfRuns { limit, .. },
            ..
        }) => {
            assert_eq!(runs, 3);
            assert!(limit.contains("simulation.max_steps"), "{limit}");
        }
        other => panic!("from 0.3 the search needs more than 3 runs: {other:?}"),
    }
    v.spec.simulation.max_steps = None;
    let p = Prepared::new(&name, &v, &dir).unwrap();
    assert_eq!(p.progress_steps(), 17 * steps);
    let counter = AtomicU64::new(0);
    let sm = p.run_observed(&mut NullSink, Some(&counter)).unwrap();
    assert!(sm.pt().soc_balance.unwrap().runs > 1);
    assert_eq!(counter.load(Ordering::Relaxed), p.progress_steps());
}
