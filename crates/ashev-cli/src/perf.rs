//! `ashev perf FILE...`: the PNGV performance runs ([`ashev_core::performance`]) of every variant with a
//! powertrain, printed as a table and written to `OUT/<scenario>/<variant>.performance.json`: a file
//! beside the variant folders, never inside one, so that `ashev run` (which replaces a variant's folder
//! whole) and `ashev perf` into one `--out` keep each other's results.
//!
//! Every variant is evaluated before anything is written: a file that cannot be loaded, a scenario with
//! no powertrain in any variant, or a car that cannot move off stops the command (exit 2) with nothing
//! written. A variant without a powertrain beside others with one is skipped with a note.

use crate::files::{load_all, EXIT_BAD_INPUT, EXIT_RUN_FAILED};
use crate::stdout::say;
use ashev_core::output::write_file_atomic;
use ashev_core::performance::{self, Performance, PNGV};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// What a table cell shows for a figure the car never reaches.
const NOT_REACHED: &str = "not reached";

/// A table column: header, the figure, its PNGV verdict.
type Column = (
    &'static str,
    fn(&Performance) -> Option<f64>,
    fn(&Performance) -> bool,
);

/// Every column beside its accessor, so that header and value cannot drift.
const COLUMNS: [Column; 5] = [
    (
        "0-60 mph s",
        |p| p.accel_0_60mph_s,
        |p| p.pngv.accel_0_60mph,
    ),
    (
        "40-60 mph s",
        |p| p.accel_40_60mph_s,
        |p| p.pngv.accel_40_60mph,
    ),
    (
        "0-85 mph s",
        |p| p.accel_0_85mph_s,
        |p| p.pngv.accel_0_85mph,
    ),
    ("max km/h", |p| Some(p.max_speed_kmh), |p| p.pngv.max_speed),
    (
        "grade@55mph %",
        |p| p.grade_at_55mph_pct,
        |p| p.pngv.grade_at_55mph,
    ),
];

/// Where `ashev perf` writes a variant's performance: `OUT/<scenario>/<variant>.performance.json`.
fn performance_path(out: &Path, scenario: &str, variant: &str) -> PathBuf {
    out.join(scenario)
        .join(format!("{variant}.performance.json"))
}

/// Run `ashev perf`.
pub fn perf(files: &[PathBuf], out: &Path, quiet: bool) -> ExitCode {
    let scenarios = match load_all(files, None) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let mut done: Vec<(PathBuf, Performance)> = Vec::new();
    let mut ok = true;
    for s in &scenarios {
        let with_powertrain: Vec<usize> = (0..s.variants.len())
            .filter(|&i| s.variants[i].spec.powertrain.is_some())
            .collect();
        // No variant with a powertrain: the first one's error says why.
        let todo = if with_powertrain.is_empty() {
            vec![0]
        } else {
            with_powertrain
        };
        for (i, v) in s.variants.iter().enumerate() {
            if !todo.contains(&i) {
                if !quiet {
                    eprintln!(
                        "note: {} [{}]: no powertrain, no performance runs",
                        s.path.display(),
                        v.name
                    );
                }
                continue;
            }
            match performance::evaluate(s, i) {
                Ok(p) => done.push((performance_path(out, &s.name, &v.name), p)),
                Err(e) => {
                    eprintln!("error: variant `{}` of {}: {e}", v.name, s.path.display());
                    ok = false;
                }
            }
        }
    }
    if !ok {
        return ExitCode::from(EXIT_BAD_INPUT);
    }
    let mut failed = false;
    for (path, p) in &done {
        if let Err(e) = write_file_atomic(path, &p.to_json()) {
            eprintln!("error: {e}");
            failed = true;
        }
    }
    if !quiet {
        print_table(&done);
        say!(
            "performance written to {}/<scenario>/<variant>.performance.json",
            out.display()
        );
    }
    if failed {
        ExitCode::from(EXIT_RUN_FAILED)
    } else {
        ExitCode::SUCCESS
    }
}

/// One line per variant: each figure with its verdict, then all targets together.
fn print_table(done: &[(PathBuf, Performance)]) {
    let label_w = done
        .iter()
        .map(|(_, p)| p.scenario.len() + p.variant.len() + 3)
        .max()
        .unwrap_or(0)
        .max(18);
    let w = 20;
    let mut header = format!("{:<label_w$}", "scenario / variant");
    for (name, _, _) in &COLUMNS {
        header.push_str(&format!(" {name:>w$}"));
    }
    header.push_str(&format!(" {:>6}", "PNGV"));
    say!("{header}");
    say!("{}", "-".repeat(header.len()));
    for (_, p) in done {
        let mut line = format!("{:<label_w$}", format!("{} / {}", p.scenario, p.variant));
        for (_, value, pass) in &COLUMNS {
            let cell = match value(p) {
                Some(x) => format!("{x:.2} {}", verdict(pass(p))),
                None => format!("{NOT_REACHED} {}", verdict(false)),
            };
            line.push_str(&format!(" {cell:>w$}"));
        }
        line.push_str(&format!(" {:>6}", verdict(p.pngv.all)));
        say!("{line}");
    }
    say!(
        "PNGV targets: 0-60 mph <= {} s, 40-60 mph <= {} s, 0-85 mph <= {} s, max speed >= {} mph, \
         {} % at 55 mph (engine alone)",
        PNGV.accel_0_60mph_s,
        PNGV.accel_40_60mph_s,
        PNGV.accel_0_85mph_s,
        PNGV.max_speed_mph,
        PNGV.grade_at_55mph_pct
    );
}

fn verdict(pass: bool) -> &'static str {
    if pass {
        "pass"
    } else {
        "FAIL"
    }
}
