//! Whole-run checks of the control laws, the actuator and regeneration (issue 12): energies against
//! second methods (the channels integrated at every step), the force limit at every step, the energy
//! audit with the regeneration terms, and the errors of the new keys.

use ashev_core::record::{MemorySink, Summary};
use ashev_core::scenario::{self, Scenario};
use ashev_core::sim::Prepared;
use std::path::Path;

const BASE: &str = "version: 1\nvehicle: {base: small_car}\n\
road: {bumps: {height_m: 0.05, length_m: 5.0, spacing_m: 25.0, first_at_m: 10.0, tracks: left}}\n\
cycle: {constant: {speed_kmh: 40, duration_s: 12}}\nsimulation: {dt_s: 0.001, output_decimation: 1}\n";

fn load_text(yaml: &str) -> Scenario {
    scenario::load_str(yaml, Path::new("inline.yaml")).unwrap_or_else(|e| panic!("{e}"))
}

fn run(s: &Scenario, variant: &str) -> (Summary, MemorySink) {
    let v = s.variants.iter().find(|v| v.name == variant).unwrap();
    let p = Prepared::new(&s.name, v, &s.base_dir).unwrap();
    let mut sink = MemorySink::default();
    let summary = p.run(&mut sink).unwrap();
    (summary, sink)
}

fn col<'a>(sink: &'a MemorySink, name: &str) -> &'a [f64] {
    sink.column(name)
        .unwrap_or_else(|| panic!("no channel {name}"))
}

/// Trapezoidal integral of `f(row)` over the rows (every step is a row here), J for W.
fn trapezoid(sink: &MemorySink, f: impl Fn(usize) -> f64) -> f64 {
    let t = col(sink, "time_s");
    (1..t.len())
        .map(|i| 0.5 * (f(i) + f(i - 1)) * (t[i] - t[i - 1]))
        .sum()
}

const CORNERS: [&str; 4] = ["fl", "fr", "rl", "rr"];

#[test]
fn the_booked_energies_equal_the_integrals_of_the_corner_channels() {
    let s = load_text(&format!(
        "{BASE}variants:\n  - name: em\n    suspension:\n      control: {{skyhook: {{c_sky_n_s_per_m: 3000}}}}\n      \
         actuator: {{force_max_n: 600, bandwidth_hz: 25, electromagnetic: {{force_constant_n_per_a: 60, resistance_ohm: 0.8}}}}\n      \
         regeneration: {{efficiency: 0.6}}\n"
    ));
    let (sum, sink) = run(&s, "em");
    let a = sum.active();
    let t_end = *col(&sink, "time_s").last().unwrap();
    // Mechanical work per corner: ∫ F v dt from the channel F v, summed, against the booked net work.
    let mut work = 0.0;
    let mut negative_work = 0.0;
    for c in CORNERS {
        let p = col(&sink, &format!("actuator_power_{c}_w"));
        let f = col(&sink, &format!("actuator_force_{c}_n"));
        // The channel is F times the relative velocity the channels give independently.
        let w = trapezoid(&sink, |i| p[i]);
        assert!(w.is_finite() && f.iter().any(|v| *v != 0.0));
        work += w;
        negative_work += trapezoid(&sink, |i| (-p[i]).max(0.0));
    }
    let booked = a.mean_power_w * t_end;
    assert!(
        (work - booked).abs() <= 1e-3 * booked.abs().max(1.0),
        "∫ Σ F v = {work} J, booked {booked} J"
    );
    // Electrical energy drawn: ∫ Σ max(P_el, 0) dt against energy_j (η = 1 for the electromagnetic actuator).
    let drawn: f64 = CORNERS
        .iter()
        .map(|c| {
            let p = col(&sink, &format!("actuator_electrical_power_{c}_w"));
            trapezoid(&sink, |i| p[i].max(0.0))
        })
        .sum();
    assert!(
        (drawn - a.energy_j).abs() <= 2e-3 * a.energy_j,
        "{drawn} vs {}",
        a.energy_j
    );
    // Regenerated ≤ η_regen × the negative mechanical work (the copper loss only lowers it), and > 0.
    assert!(a.regenerated_energy_j > 0.0);
    assert!(a.regenerated_energy_j <= 0.6 * negative_work * (1.0 + 1e-3));
    assert!((a.net_energy_j - (a.energy_j - a.regenerated_energy_j)).abs() < 1e-9 * a.energy_j);
    // Copper loss: ∫ Σ (F/k_F)² R dt from the delivered force channels.
    let copper: f64 = CORNERS
        .iter()
        .map(|c| {
            let f = col(&sink, &format!("actuator_force_{c}_n"));
            trapezoid(&sink, |i| (f[i] / 60.0).powi(2) * 0.8)
        })
        .sum();
    assert!((copper - a.copper_loss_j).abs() <= 1e-3 * a.copper_loss_j);
    // The regenerated power channel integrates to the booked energy.
    let p = col(&sink, "as_regenerated_power_w");
    let r = trapezoid(&sink, |i| p[i]);
    assert!((r - a.regenerated_energy_j).abs() <= 2e-3 * a.regenerated_energy_j);
}

#[test]
fn no_corner_ever_exceeds_its_force_limit_and_the_limited_time_is_counted() {
    let s = load_text(&format!(
        "{BASE}variants:\n  - name: lag\n    suspension:\n      control: {{lqr: {{}}}}\n      actuator: {{force_max_n: 400, bandwidth_hz: 30}}\n  \
         - name: direct\n    suspension:\n      control: {{skyhook: {{c_sky_n_s_per_m: 6000}}}}\n      actuator: {{force_max_n: 400}}\n"
    ));
    for v in ["lag", "direct"] {
        let (sum, sink) = run(&s, v);
        let mut limited_rows = 0usize;
        for i in 0..col(&sink, "time_s").len() {
            let mut any = false;
            for c in CORNERS {
                let f = col(&sink, &format!("actuator_force_{c}_n"))[i];
                let asked = col(&sink, &format!("actuator_force_asked_{c}_n"))[i];
                assert!(f.abs() <= 400.0 * (1.0 + 1e-12), "{v} row {i} {c}: {f} N");
                any |= asked.abs() >= 400.0;
            }
            if any && i > 0 {
                limited_rows += 1;
            }
        }
        let limited = sum.active().force_limited_s;
        assert!(
            limited > 0.0,
            "{v}: the law asks more than 400 N on these bumps"
        );
        assert!(
            (limited - limited_rows as f64 * 1e-3).abs() < 1e-9,
            "{v}: {limited} s vs {limited_rows} rows"
        );
    }
}

#[test]
fn the_semi_active_damper_draws_nothing_and_dissipates_at_every_step() {
    let s = load_text(&format!(
        "{BASE}variants:\n  - name: passive\n  - name: semi\n    suspension:\n      control:\n        \
         semi_active: {{law: hybrid, c_sky_n_s_per_m: 3000, c_gnd_n_s_per_m: 1000, alpha: 0.7, c_min_n_s_per_m: 200, c_max_n_s_per_m: 4000}}\n"
    ));
    let (semi, sink) = run(&s, "semi");
    for c in CORNERS {
        assert!(col(&sink, &format!("actuator_power_{c}_w"))
            .iter()
            .all(|p| *p <= 0.0));
        assert!(col(&sink, &format!("actuator_electrical_power_{c}_w"))
            .iter()
            .all(|p| *p == 0.0));
    }
    assert_eq!(semi.active().energy_j, 0.0);
    assert_eq!(semi.active().regenerated_energy_j, 0.0);
    assert!(semi.active().mean_power_w < 0.0, "it dissipates");
}

#[test]
fn the_audit_closes_with_regeneration_on_both_cars_and_the_conventional_car_loses_the_surplus() {
    let yaml = "version: 1\nvehicle: {base: small_car}\n\
road: {bumps: {height_m: 0.05, length_m: 5.0, spacing_m: 25.0, first_at_m: 10.0, tracks: both}}\n\
cycle: {builtin: ece15}\nsimulation: {dt_s: 0.001, duration_s: 120, powertrain_every_n_steps: 7}\n\
suspension:\n  control: {skyhook: {c_sky_n_s_per_m: 4000}}\n  actuator: {electromagnetic: {force_constant_n_per_a: 80, resistance_ohm: 0.5}}\n  regeneration: {efficiency: 0.8}\n\
variants:\n  - name: hev\n    powertrain: {parallel_hev: {thermal: {start: hot}}}\n  - name: conv\n    powertrain: {conventional: {thermal: {start: hot}, accessory_mech_power_w: 50}}\n";
    let s = load_text(yaml);
    for v in ["hev", "conv"] {
        let (sum, _) = run(&s, v);
        let a = sum.active();
        let au = &sum.pt().audit;
        assert!(a.regenerated_energy_j > 0.0 && au.fuel_energy_j > 0.0);
        // Handed over exactly across the multi-rate coupling (7 ride steps per powertrain step).
        assert!(
            (au.as_supply_j - a.energy_j).abs() < 1e-9 * a.energy_j,
            "{v}"
        );
        assert!(
            (au.as_regenerated_j - a.regenerated_energy_j).abs() < 1e-9 * a.energy_j,
            "{v}"
        );
        assert!((au.as_copper_loss_j - a.copper_loss_j).abs() < 1e-9 * a.energy_j);
        assert!(
            au.residual_j.abs() <= 1e-9 * au.fuel_energy_j,
            "{v}: residual {} of fuel {} (sources {})",
            au.residual_j,
            au.fuel_energy_j,
            au.sources_j
        );
        if v == "hev" {
            assert_eq!(au.as_regen_lost_j, 0.0);
        } else {
            // 50 W of accessories cannot take all of it: the rest is lost, never more than returned.
            assert!(au.as_regen_lost_j > 0.0 && au.as_regen_lost_j < au.as_regenerated_j);
        }
    }
}

/// The error of loading `suspension` (a YAML flow mapping) as the only variant's override.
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
fn every_new_key_is_refused_out_of_range_with_file_line_column_field_and_range() {
    // Line 8 of the text is the variant's `suspension:` line.
    for (susp, field, range) in [
        ("{control: {skyhook: {c_sky_n_s_per_m: -1}}}", "control.skyhook.c_sky_n_s_per_m", "[0, 1000000] N s/m"),
        ("{control: {groundhook: {c_gnd_n_s_per_m: 2e6}}}", "control.groundhook.c_gnd_n_s_per_m", "[0, 1000000] N s/m"),
        ("{control: {hybrid: {c_sky_n_s_per_m: 1, c_gnd_n_s_per_m: 1, alpha: 1.5}}}", "control.hybrid.alpha", "[0, 1]"),
        ("{control: {semi_active: {law: skyhook, c_sky_n_s_per_m: 1, c_min_n_s_per_m: -3, c_max_n_s_per_m: 10}}}", "control.semi_active.c_min_n_s_per_m", "[0, 100000] N s/m"),
        ("{control: {semi_active: {law: skyhook, c_sky_n_s_per_m: 1, c_min_n_s_per_m: 30, c_max_n_s_per_m: 10}}}", "control.semi_active.c_max_n_s_per_m", "[c_min_n_s_per_m = 30, 100000] N s/m"),
        ("{control: {lqr: {weights: {force: 0}}}}", "control.lqr.weights.force", "(0, 1000000] 1/N^2"),
        ("{control: {lqr: {weights: {travel: -1}}}}", "control.lqr.weights.travel", "[0, 1000000000000]"),
        ("{mode: skyhook, actuator: {force_max_n: 0}}", "actuator.force_max_n", "(0, 1000000] N"),
        ("{mode: skyhook, actuator: {bandwidth_hz: 2e4}}", "actuator.bandwidth_hz", "(0, 10000] Hz"),
        ("{mode: skyhook, actuator: {bandwidth_hz: 500}}", "actuator.bandwidth_hz", "(0, 159.155] Hz"),
        ("{mode: skyhook, actuator: {electromagnetic: {force_constant_n_per_a: 0, resistance_ohm: 1}}}", "actuator.electromagnetic.force_constant_n_per_a", "(0, 100000] N/A"),
        ("{mode: skyhook, actuator: {electromagnetic: {force_constant_n_per_a: 10, resistance_ohm: -1}}}", "actuator.electromagnetic.resistance_ohm", "[0, 1000] ohm"),
        ("{mode: skyhook, actuator: {ideal: {efficiency: 1.2}}}", "actuator.ideal.efficiency", "(0, 1]"),
        ("{mode: skyhook, regeneration: {efficiency: 2}}", "regeneration.efficiency", "[0, 1]"),
    ] {
        let e = error_of(susp);
        assert!(e.starts_with("inline.yaml:8:"), "{susp}: {e}");
        assert!(e.contains(&format!("variants[0].suspension.{field}")), "{susp}: {e}");
        assert!(e.contains(range), "{susp}: {e}");
    }
}

#[test]
fn a_law_given_twice_or_unknown_is_refused_naming_the_allowed_kinds() {
    let kinds = "skyhook, groundhook, hybrid, semi_active, lqr";
    let e = error_of("{control: {skyhook: {c_sky_n_s_per_m: 1}, lqr: {}}}");
    assert!(
        e.contains("exactly one law") && e.contains(kinds) && e.contains("got skyhook, lqr"),
        "{e}"
    );
    let e = error_of("{control: {sky_hook: {c_sky_n_s_per_m: 1}}}");
    assert!(
        e.contains("sky_hook") && e.contains("`lqr`") && e.contains("`semi_active`"),
        "{e}"
    );
    let e = error_of("{mode: skyhook, control: {lqr: {}}}");
    assert!(e.contains("given twice") && e.contains(kinds), "{e}");
    for susp in [
        "{actuator: {force_max_n: 100}}",
        "{regeneration: {efficiency: 0.5}}",
        "{control: {semi_active: {law: skyhook, c_sky_n_s_per_m: 1, c_min_n_s_per_m: 0, c_max_n_s_per_m: 10}}, regeneration: {efficiency: 0.5}}",
        "{control: {semi_active: {law: groundhook, c_sky_n_s_per_m: 1, c_min_n_s_per_m: 0, c_max_n_s_per_m: 10}}}",
        "{mode: skyhook, actuator: {ideal: {efficiency: 0.9}, electromagnetic: {force_constant_n_per_a: 1, resistance_ohm: 1}}}",
        "{mode: skyhook, actuator_efficiency: 0.8, actuator: {ideal: {efficiency: 0.9}}}",
    ] {
        let e = error_of(susp);
        assert!(e.starts_with("inline.yaml:"), "{susp}: {e}");
        assert!(e.contains("variants[0].suspension."), "{susp}: {e}");
    }
}

/// A sink that keeps only the largest |value| of the actuator force channels, over every step.
#[derive(Default)]
struct ForcePeak {
    columns: Vec<usize>,
    peak_n: f64,
}

impl ashev_core::record::Sink for ForcePeak {
    fn begin(&mut self, channels: &[&str]) -> ashev_core::error::Result<()> {
        self.columns = channels
            .iter()
            .enumerate()
            .filter(|(_, n)| n.starts_with("actuator_force_") && !n.contains("asked"))
            .map(|(i, _)| i)
            .collect();
        assert_eq!(self.columns.len(), 4);
        Ok(())
    }
    fn row(&mut self, values: &[f64]) -> ashev_core::error::Result<()> {
        for &i in &self.columns {
            self.peak_n = self.peak_n.max(values[i].abs());
        }
        Ok(())
    }
}

/// Acceptance 1-2 of issue 12 on the shipped study: every variant on both cars runs and reports the new
/// keys; the semi-active damper draws no supply energy and lowers bounce against passive; the LQR lowers
/// bounce; regeneration returns energy and lowers the net energy against skyhook; no variant exceeds its
/// force limit (checked at every step).
#[test]
fn the_shipped_as_laws_study_meets_the_issues_acceptance() {
    let s =
        scenario::load(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/as_laws.yaml"))
            .unwrap();
    assert_eq!(s.variants.len(), 16);
    let mut out = std::collections::HashMap::new();
    for v in &s.variants {
        let mut p = Prepared::new(&s.name, v, &s.base_dir).unwrap();
        p.set_decimation(1);
        let mut sink = ForcePeak::default();
        let sum = p.run(&mut sink).unwrap();
        let json = serde_json::to_value(&sum).unwrap();
        for key in [
            "regenerated_energy_j",
            "net_energy_j",
            "copper_loss_j",
            "force_limited_s",
        ] {
            assert!(
                json["active_suspension"][key].is_number(),
                "{}: {key}",
                v.name
            );
        }
        assert!(json["ride"]["tyre_force_rms_n"].is_number());
        let limit = v
            .spec
            .suspension
            .actuator
            .force_max_n
            .unwrap_or(f64::INFINITY);
        assert!(
            sink.peak_n <= limit * (1.0 + 1e-12),
            "{}: {} N",
            v.name,
            sink.peak_n
        );
        let au = &sum.pt().audit;
        assert!(au.residual_j.abs() <= 1e-9 * au.fuel_energy_j, "{}", v.name);
        out.insert(v.name.clone(), sum);
    }
    for car in ["", "conventional_"] {
        let get = |n: &str| &out[&format!("{car}{n}")];
        let bounce = |n: &str| get(n).ride().bounce_acc_rms_m_per_s2;
        assert!(get("semi_active").active().energy_j <= 1.0);
        assert!(bounce("semi_active") < bounce("passive"), "{car}");
        assert!(bounce("lqr") < bounce("passive"), "{car}");
        let (regen, sky) = (get("skyhook_regen").active(), get("skyhook").active());
        assert!(regen.regenerated_energy_j > 0.0);
        assert!(regen.net_energy_j < sky.net_energy_j, "{car}");
    }
}
