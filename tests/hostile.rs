//! Issue 16: hostile and careless input (hangs, accepted nonsense, misleading messages), one test per
//! finding. Each input is built here; the expected figures are the limits the issue names.

use ashev_core::scenario;
use ashev_core::Error;
use std::path::{Path, PathBuf};
use std::time::Instant;

const HEAD: &str = "version: 1\nvehicle: {base: small_car}\n";

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ashev-hostile-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn refused(yaml: &str) -> String {
    scenario::load_str(yaml, Path::new("s.yaml"))
        .expect_err("must be refused")
        .to_string()
}

#[test]
fn deep_nesting_is_refused_before_it_is_parsed() {
    let yaml = format!(
        "{HEAD}description: {}{}\n",
        "[".repeat(100_000),
        "]".repeat(100_000)
    );
    assert!(yaml.len() > 200_000);
    let t = Instant::now();
    let e = refused(&yaml);
    // Not a timing assertion on the machine's speed: before the fix this took 94 s; the bound is 30x
    // looser than the 2 s so a loaded machine cannot fail it.
    assert!(t.elapsed().as_secs() < 60);
    assert!(
        e.starts_with("s.yaml:3:78: nested deeper than 64 mappings and lists"),
        "{e}"
    );
    // Block nesting, too.
    let mut block = String::from(HEAD);
    for i in 0..70 {
        block.push_str(&format!("{}k{i}:\n", " ".repeat(i)));
    }
    let e = refused(&block);
    assert!(e.contains("nested deeper than 64"), "{e}");
}

#[test]
fn many_bad_variants_are_located_from_one_parse() {
    let mut yaml = format!("{HEAD}road: {{flat: {{}}}}\ncycle: {{constant: {{speed_kmh: 40, duration_s: 1}}}}\nvariants:\n");
    for i in 0..2000 {
        yaml.push_str(&format!("  - name: v{i}\n    simulation: {{dt_s: -1}}\n"));
    }
    let t = Instant::now();
    // No variant is valid, so the file fails as a whole with the first variant's error, located.
    let e = refused(&yaml);
    assert!(t.elapsed().as_secs() < 60);
    assert!(
        e.starts_with("s.yaml:7:18: variants[0].simulation.dt_s: must be in (0, 1] s"),
        "{e}"
    );
}

#[test]
fn a_fifo_is_refused_at_once() {
    let d = dir("fifo");
    let fifo = d.join("s.yaml");
    let _ = std::fs::remove_file(&fifo);
    if !std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success())
    {
        return;
    }
    let e = scenario::load(&fifo).unwrap_err().to_string();
    assert!(e.contains("not a regular file"), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_tiny_step_without_a_road_is_refused_by_the_step_budget() {
    let e = refused(&format!(
        "{HEAD}cycle: {{builtin: ece15}}\npowertrain: {{conventional: {{}}}}\nsimulation: {{dt_s: 1.0e-300}}\n"
    ));
    assert!(
        e.starts_with("s.yaml:5:14: simulation.dt_s: the run would take 1.950e302 steps (195 s / 1e-300 s), more than the step budget of 200000000"),
        "{e}"
    );
    // Raised by the file, it passes.
    let ok = format!("{HEAD}cycle: {{builtin: ece15}}\npowertrain: {{conventional: {{}}}}\nsimulation: {{dt_s: 0.001, max_steps: 195000}}\n");
    assert!(scenario::load_str(&ok, Path::new("s.yaml")).is_ok());
    let over = ok.replace("195000", "194999");
    assert!(refused(&over).contains("step budget of 194999"));
}

#[test]
fn a_duration_shorter_than_the_step_is_refused() {
    let e = refused(&format!("{HEAD}road: {{flat: {{}}}}\ncycle: {{constant: {{speed_kmh: 40, duration_s: 1}}}}\nsimulation: {{duration_s: 0.0001}}\n"));
    assert!(
        e.starts_with("s.yaml:5:14: simulation.duration_s: must be at least one step"),
        "{e}"
    );
}

#[test]
fn a_road_csv_step_of_1000_m_is_out_of_range() {
    let d = dir("road");
    std::fs::write(
        d.join("step.csv"),
        "distance_m,height_m\n0,0\n10,0\n10.1,1000\n100,1000\n",
    )
    .unwrap();
    let yaml = format!("{HEAD}road: {{csv: {{path: step.csv}}}}\ncycle: {{constant: {{speed_kmh: 40, duration_s: 3}}}}\n");
    let e = scenario::load_str(&yaml, &d.join("s.yaml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains(":3:14: road.csv.path: "), "{e}");
    assert!(
        e.ends_with("step.csv: line 4, column height_m: must be in [-0.5, 0.5] m (as a bump's height or a sine's amplitude), got 1000"),
        "{e}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_cycle_csv_faster_than_300_kmh_is_out_of_range() {
    let d = dir("cycle");
    std::fs::write(d.join("c.csv"), "time_s,speed_kmh\n0,0\n10,301\n").unwrap();
    let yaml = format!("{HEAD}cycle: {{csv: {{path: c.csv}}}}\npowertrain: {{conventional: {{}}}}\n");
    let e = scenario::load_str(&yaml, &d.join("s.yaml"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("cycle.csv.path: "), "{e}");
    assert!(e.contains("line 3, column speed_kmh: must be at most 300 km/h"), "{e}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_byte_order_mark_is_not_a_second_document() {
    let yaml = format!("\u{feff}{HEAD}road: {{flat: {{}}}}\ncycle: {{constant: {{speed_kmh: 40, duration_s: 1}}}}\n");
    scenario::load_str(&yaml, Path::new("s.yaml")).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn a_duplicate_key_is_located_at_the_duplicate() {
    let e = refused(&format!("{HEAD}road: {{flat: {{}}}}\ncycle: {{constant: {{speed_kmh: 40, duration_s: 1}}}}\nsimulation:\n  dt_s: 0.001\n  dt_s: 0.002\n"));
    assert!(
        e.starts_with("s.yaml:7:3: simulation.dt_s: duplicate key"),
        "{e}"
    );
}

#[test]
fn an_empty_csv_path_names_the_field() {
    let e = refused(&format!(
        "{HEAD}road: {{csv: {{path: ''}}}}\ncycle: {{constant: {{speed_kmh: 40, duration_s: 1}}}}\n"
    ));
    assert!(e.starts_with("s.yaml:3:14: road.csv.path: "), "{e}");
    assert!(e.contains("the path is empty"), "{e}");
}

#[test]
fn a_variant_naming_a_missing_csv_fails_alone() {
    let yaml = format!("{HEAD}road: {{flat: {{}}}}\ncycle: {{constant: {{speed_kmh: 40, duration_s: 1}}}}\nvariants:\n  - name: good\n  - name: bad\n    road: {{csv: {{path: missing.csv}}}}\n");
    let (s, failed) = scenario::load_str_lenient(&yaml, Path::new("s.yaml")).unwrap();
    assert_eq!(s.variants.len(), 1);
    assert_eq!(failed.len(), 1);
    assert_eq!(failed[0].0, "bad");
    let e = failed[0].1.to_string();
    assert!(
        e.starts_with("s.yaml:8:18: variants[1].road.csv.path: missing.csv: "),
        "{e}"
    );
}

#[test]
fn the_t0_row_holds_the_initial_soc() {
    let s = scenario::load(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/pt_ece15_cold.yaml"),
    )
    .unwrap();
    let v = s
        .variants
        .iter()
        .find(|v| v.spec.powertrain.as_ref().is_some_and(|p| p.is_hev()));
    let Some(v) = v else { return };
    let p = ashev_core::sim::Prepared::new(&s.name, v, &s.base_dir).unwrap();
    let mut sink = ashev_core::record::MemorySink::default();
    p.run(&mut sink).unwrap();
    let soc = sink.names.iter().position(|n| n == "soc").unwrap();
    let soc_initial = match &v.spec.powertrain {
        Some(ashev_core::powertrain::PowertrainSpec::ParallelHev(h)) => h.soc_initial,
        _ => unreachable!(),
    };
    assert_eq!(sink.columns[soc][0], soc_initial);
}

#[test]
fn a_non_finite_value_is_a_divergence_not_a_result() {
    // The loop's check is unit-tested in sim/finite.rs; here the error's form the CLI prints.
    let e = Error::Diverged {
        t_s: 1.5,
        channel: "bounce_acc_m_per_s2".into(),
    };
    assert_eq!(
        e.to_string(),
        "simulation diverged at t = 1.5 s: bounce_acc_m_per_s2 is not finite"
    );
}
