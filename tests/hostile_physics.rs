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
