//! The regression net of the results: every variant of every shipped scenario is run and its summary is
//! compared, number by number, with the golden summary recorded in `tests/golden/<scenario>/<variant>.json`
//! (relative 1e-12). The goldens were recorded from the code before the re-layout of the core; a change
//! meant to move a result re-records them with `tests/golden/update.sh` in a commit that says what moved,
//! by how much and why.
//!
//! A shipped sweep (a scenario with `sweep:`) is guarded by its `sweep.csv` as `ashev run` writes it
//! (`tests/golden/<scenario>/sweep.csv`): the header, every row's variant and point, the swept values
//! and every metric (relative 1e-12); its runs are run on two threads (the csky and road-class sweeps,
//! 96 runs, take about 15 s in the test profile on two cores).

use ashev_core::batch;
use ashev_core::output::{metric_values, sweep_header};
use ashev_core::record::NullSink;
use ashev_core::scenario;
use ashev_core::sim::Prepared;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Relative tolerance of every number of a summary.
const REL: f64 = 1e-12;

/// Audit fields that are small differences of the audit's large sums (see [`compare`]).
const NET_OF_SUMS: [&str; 2] = ["residual_j", "battery_chemical_out_j"];

/// Compares `got` with `want` at `path`, pushing one line per difference.
fn compare(path: &str, got: &Value, want: &Value, scale: f64, diffs: &mut Vec<String>) {
    match (got, want) {
        (Value::Object(g), Value::Object(w)) => {
            let mut keys: Vec<&String> = g.keys().chain(w.keys()).collect();
            keys.sort();
            keys.dedup();
            // An audit's residual, and the battery's chemical energy out (terminal energy plus losses,
            // near zero on a balanced run: 1.4 J of 41 kJ terms on bumpy_ece's balanced hev_active), are
            // differences of sums of the size of its sources: they are compared against that size, not
            // against themselves.
            let scale = w.get("sources_j").and_then(Value::as_f64).unwrap_or(scale);
            for k in keys {
                let p = format!("{path}.{k}");
                match (g.get(k), w.get(k)) {
                    (Some(a), Some(b)) if NET_OF_SUMS.contains(&k.as_str()) => {
                        let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
                        if (a - b).abs() > REL * scale {
                            diffs.push(format!("{p}: {a} != golden {b} (scale {scale})"));
                        }
                    }
                    (Some(a), Some(b)) => compare(&p, a, b, scale, diffs),
                    (Some(_), None) => diffs.push(format!("{p}: not in the golden summary")),
                    (None, _) => diffs.push(format!("{p}: missing")),
                }
            }
        }
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            if (a - b).abs() > REL * a.abs().max(b.abs()) {
                diffs.push(format!("{path}: {a} != golden {b}"));
            }
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                compare(&format!("{path}[{i}]"), x, y, scale, diffs);
            }
        }
        (a, b) if a == b => {}
        (a, b) => diffs.push(format!("{path}: {a} != golden {b}")),
    }
}

#[test]
fn every_shipped_scenario_reproduces_its_golden_summaries() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(repo().join("scenarios"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    let mut compared = 0;
    let mut diffs = Vec::new();
    for file in files {
        let s = scenario::load(&file).unwrap_or_else(|e| panic!("{e}"));
        if s.sweep.is_some() {
            compared += compare_sweep(&s, &mut diffs);
            continue;
        }
        for v in &s.variants {
            let golden = repo().join(format!("tests/golden/{}/{}.json", s.name, v.name));
            let text = std::fs::read_to_string(&golden)
                .unwrap_or_else(|e| panic!("{}: {e}", golden.display()));
            let want: Value = serde_json::from_str(&text).unwrap();
            let summary = Prepared::new(&s.name, v, &s.base_dir)
                .unwrap()
                .run(&mut NullSink)
                .unwrap();
            let got = serde_json::to_value(&summary).unwrap();
            compare(
                &format!("{}/{}", s.name, v.name),
                &got,
                &want,
                0.0,
                &mut diffs,
            );
            compared += 1;
        }
    }
    assert!(compared >= 16, "only {compared} variants compared");
    assert!(
        diffs.is_empty(),
        "{} differences:\n{}",
        diffs.len(),
        diffs.join("\n")
    );
}

/// Run every run of the sweep of `s` and compare it with the golden `sweep.csv`; the number of runs.
fn compare_sweep(s: &scenario::Scenario, diffs: &mut Vec<String>) -> usize {
    let sweep = s.sweep.as_ref().unwrap();
    let golden = repo().join(format!("tests/golden/{}/sweep.csv", s.name));
    let mut r =
        csv::Reader::from_path(&golden).unwrap_or_else(|e| panic!("{}: {e}", golden.display()));
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header, sweep_header(sweep), "{}: header", golden.display());
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    assert_eq!(
        rows.len(),
        sweep.runs.len(),
        "{}: one row per run",
        golden.display()
    );
    let summaries = batch::map(&s.variants, 2, |v| {
        Prepared::new(&s.name, v, &s.base_dir)
            .unwrap()
            .run(&mut NullSink)
            .unwrap()
    });
    let n_keys = sweep.keys.len();
    for ((run, row), summary) in sweep.runs.iter().zip(&rows).zip(summaries) {
        let summary = summary.expect("the run finished");
        let point = &sweep.points[run.point];
        let at = format!("{}/{}--{}", s.name, run.variant, point.name);
        assert_eq!(
            (&row[0], &row[1]),
            (run.variant.as_str(), point.name.as_str()),
            "{at}"
        );
        for (i, v) in point.values.iter().enumerate() {
            let want = &row[2 + i];
            let same = match v {
                serde_yaml::Value::String(t) => t == want,
                other => other.as_f64() == want.parse::<f64>().ok(),
            };
            if !same {
                diffs.push(format!("{at}: {} = {v:?} != golden {want}", sweep.keys[i]));
            }
        }
        for (j, (m, got)) in sweep
            .metrics
            .iter()
            .zip(metric_values(&summary, &sweep.metrics))
            .enumerate()
        {
            let want = &row[2 + n_keys + j];
            let want = (!want.is_empty()).then(|| want.parse::<f64>().unwrap());
            let close = match (got, want) {
                (Some(a), Some(b)) => (a - b).abs() <= REL * a.abs().max(b.abs()),
                (None, None) => true,
                _ => false,
            };
            if !close {
                diffs.push(format!("{at}: {m} = {got:?} != golden {want:?}"));
            }
        }
        if !row[row.len() - 1].is_empty() {
            diffs.push(format!(
                "{at}: the golden row records an error: {}",
                &row[row.len() - 1]
            ));
        }
    }
    sweep.runs.len()
}
