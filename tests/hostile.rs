//! Issue 16: hostile and careless input (hangs, accepted nonsense, misleading messages), one test per
//! finding. Each input is built here; the expected figures are the limits the issue names.

use ashev_core::scenario;
use ashev_core::sim::Prepared;
use ashev_core::Error;
use std::path::{Path, PathBuf};
use std::time::Instant;

const HEAD: &str = "version: 1\nvehicle: {base: small_car}\n";

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ashev-hostile-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Load and build (what a run needs, nothing run): the scenario, or the first refusal of its load or
/// of a variant's build.
fn checked(yaml: &str, path: &Path) -> Result<scenario::Scenario, Error> {
    let s = scenario::load_str(yaml, path)?;
    Prepared::all(&s)?;
    Ok(s)
}

/// Every variant refused, at load or when built: (name, error).
fn failures(yaml: &str, path: &Path) -> Vec<(String, Error)> {
    let (s, mut failed) = scenario::load_str_lenient(yaml, path).unwrap();
    for v in &s.variants {
        if let Err(e) = Prepared::new(&s.name, v, &s.base_dir) {
            failed.push((v.name.clone(), e));
        }
    }
    failed
}

fn refused(yaml: &str) -> String {
    checked(yaml, Path::new("s.yaml"))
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
    assert!(checked(&ok, Path::new("s.yaml")).is_ok());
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
    let e = checked(&yaml, &d.join("s.yaml")).unwrap_err().to_string();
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
    let yaml =
        format!("{HEAD}cycle: {{csv: {{path: c.csv}}}}\npowertrain: {{conventional: {{}}}}\n");
    let e = checked(&yaml, &d.join("s.yaml")).unwrap_err().to_string();
    assert!(
        e.contains("line 3, column speed_kmh: must be at most 300 km/h"),
        "{e}"
    );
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
    let failed = failures(&yaml, Path::new("s.yaml"));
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
    let p = Prepared::new(&s.name, v, &s.base_dir).unwrap();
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

/// A ride-only run that diverges stops as `Diverged` naming the time and the ride state, and writes no
/// summary (before, a ride-only run was not checked: a 1e300 road step gave `null` in summary.json
/// with exit 0). The scenario layer refuses every input that could do this (road magnitudes, and a step
/// that does not resolve the fastest mode), and `Prepared` checks the road again, so the model is edited
/// after the checks, as a library caller can: front dampers of 1e9 N s/m put a real mode at about
/// -2.5e7 1/s, far outside RK4's stability region at 1 ms, and the state grows until it overflows.
#[test]
fn a_ride_only_divergence_is_diverged_not_a_result() {
    let s = scenario::load(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/ride_bump.yaml"),
    )
    .unwrap();
    let v = &s.variants[0];
    assert!(v.spec.powertrain.is_none(), "ride_bump is ride only");
    let mut ride = v.vehicle.ride.clone();
    ride.damper_front_n_s_per_m = 1.0e9;
    let g = v.vehicle.road_load.gravity_m_per_s2;
    let model = ashev_core::ride::RideModel::build(&ride, &v.spec.suspension, g).unwrap();
    assert!(model.max_step_s() < 1e-6, "{}", model.max_step_s());
    let p = Prepared::new(&s.name, v, &s.base_dir)
        .unwrap()
        .with_ride_model(model);
    let mut sink = ashev_core::record::MemorySink::default();
    match p.run(&mut sink) {
        Err(e @ Error::Diverged { .. }) => {
            let Error::Diverged { t_s, ref channel } = e else {
                unreachable!()
            };
            // The first hump starts at 25 m, reached at 2.25 s at 40 km/h; from its first disturbance
            // the state grows by orders of magnitude per step.
            assert!((2.25..=2.5).contains(&t_s), "{t_s}");
            assert!(
                channel.starts_with("body_")
                    || channel.starts_with("wheel_")
                    || channel.starts_with("the rate of "),
                "{channel}"
            );
            assert!(
                e.to_string().starts_with("simulation diverged at t = 2."),
                "{e}"
            );
        }
        other => panic!("{other:?}"),
    }
}

// ---- messages (issue 16, item 5) ------------------------------------------------------------------

const FLAT: &str = "road: {flat: {}}\ncycle: {constant: {speed_kmh: 40, duration_s: 1}}\n";

#[test]
fn a_wrong_type_where_a_name_belongs_lists_the_names() {
    let e = refused(&format!("{HEAD}{FLAT}suspension: {{mode: 1}}\n"));
    assert_eq!(
        e,
        "s.yaml:5:14: suspension.mode: invalid type: integer `1`, expected `passive` or `skyhook`"
    );
}

#[test]
fn no_rust_type_names_in_messages() {
    let e = refused(&format!(
        "{HEAD}road: 5\ncycle: {{constant: {{speed_kmh: 40, duration_s: 1}}}}\n"
    ));
    assert!(
        e.ends_with("road: invalid type: integer `5`, expected a mapping (key: value)"),
        "{e}"
    );
    let e = refused(&format!(
        "{HEAD}{FLAT}simulation: {{output_decimation: 99999999999999999999999999999}}\n"
    ));
    assert!(
        e.ends_with("simulation.output_decimation: the integer 99999999999999999999999999999 is out of range (integers up to 2^64 - 1 are read)"),
        "{e}"
    );
    let e = refused(&format!("{HEAD}{FLAT}simulation: {{dt_s: 1e400}}\n"));
    assert!(
        e.ends_with("simulation.dt_s: the number 1e400 is out of range (a number must be at most 1.8e308 in magnitude)"),
        "{e}"
    );
    for bad in ["Value::Tagged", "struct Raw", "u128", "f64"] {
        assert!(!e.contains(bad));
    }
}

#[test]
fn a_scenario_name_with_a_dot_is_the_scenarios_name_not_a_variants() {
    let e = refused(&format!(
        "{HEAD}name: a.b\n{FLAT}variants:\n  - name: one\n"
    ));
    assert!(
        e.starts_with("s.yaml:3:1: name: must be letters, digits, '_' or '-', at most 255 of them (a name becomes a folder name), got `a.b`"),
        "{e}"
    );
}

#[test]
fn a_step_limit_set_by_the_control_law_is_not_called_wheel_hop() {
    let e = refused(&format!(
        "{HEAD}road: {{bumps: {{}}}}\ncycle: {{constant: {{speed_kmh: 40, duration_s: 1}}}}\nsuspension: {{control: {{lqr: {{weights: {{force: 1e-12}}}}}}}}\n"
    ));
    assert!(
        e.contains("to resolve a mode of the suspension's control law at"),
        "{e}"
    );
    assert!(e.contains("(the passive car's wheel hop is at"), "{e}");
}

// ---- generated documents (proptest) ---------------------------------------------------------------

/// An unknown map or rule base is refused when the file is loaded, at its line and column and naming
/// the field and the built-ins (it was found only when the variant was built, with no location).
#[test]
fn an_unknown_map_or_rule_base_is_refused_at_its_line() {
    let d = dir("names");
    let cases = [
        (
            "powertrain:\n  conventional:\n    engine: fc_nope\n",
            (6, "powertrain.conventional.engine", "fc_si41_emis"),
        ),
        (
            "powertrain:\n  parallel_hev:\n    motor: mc_nope\n",
            (6, "powertrain.parallel_hev.motor", "mc_ac75"),
        ),
        (
            "powertrain:\n  parallel_hev:\n    strategy: {fuzzy: {rule_base: nope}}\n",
            (
                6,
                "powertrain.parallel_hev.strategy.fuzzy.rule_base",
                "fuzzy_efficiency",
            ),
        ),
        (
            "powertrain:\n  conventional:\n    gearbox: ./missing.yaml\n",
            (6, "powertrain.conventional.gearbox", "no gearbox file"),
        ),
    ];
    for (tail, (line, field, hint)) in cases {
        let yaml = format!("{HEAD}cycle: {{builtin: ece15}}\n{tail}");
        match scenario::load_str(&yaml, &d.join("s.yaml")) {
            Err(Error::Scenario {
                line: l,
                field: f,
                message,
                ..
            }) => {
                assert_eq!((l, f.as_str()), (Some(line), field), "{message}");
                assert!(message.contains(hint), "{message}");
            }
            other => panic!("{tail}: {other:?}"),
        }
    }
    // A map file beside the scenario is found (and its contents are the builder's to check).
    std::fs::write(d.join("my_engine.yaml"), "not read at load\n").unwrap();
    let yaml = format!(
        "{HEAD}cycle: {{builtin: ece15}}\npowertrain: {{conventional: {{engine: my_engine.yaml}}}}\n"
    );
    assert!(scenario::load_str(&yaml, &d.join("s.yaml")).is_ok());
    std::fs::remove_dir_all(&d).unwrap();
}

/// A shift schedule that does not fit its gearbox is refused when the variant is built, at the upshift
/// speeds' line and naming the gearbox (before issue 16 it was found with no location).
#[test]
fn a_shift_schedule_that_does_not_fit_the_gearbox_is_refused_at_its_line() {
    let yaml = format!(
        "{HEAD}cycle: {{builtin: ece15}}\npowertrain:\n  conventional:\n    shift:\n      upshift_kmh: [20, 40]\n"
    );
    match checked(&yaml, Path::new("s.yaml")) {
        Err(Error::Scenario {
            line,
            column,
            field,
            message,
            ..
        }) => {
            assert_eq!(
                (line, column, field.as_str()),
                (
                    Some(7),
                    Some(7),
                    "powertrain.conventional.shift.upshift_kmh"
                ),
                "{message}"
            );
            // The built-in small car's gearbox has five gears: four upshift speeds.
            assert!(
                message.contains("5-speed gearbox (4), got 2") && message.contains("gearbox"),
                "{message}"
            );
        }
        other => panic!("{other:?}"),
    }
}

use proptest::prelude::*;

/// Every refusal names where: a file with a line, or a field.
fn names_a_place(e: &Error) -> bool {
    match e {
        Error::Scenario { line, field, .. } => line.is_some() || !field.is_empty(),
        Error::Data { file, field, .. } => !file.is_empty() && !field.is_empty(),
        Error::Io { path, .. } => !path.as_os_str().is_empty(),
        _ => true,
    }
}

fn shipped() -> Vec<(String, String)> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut out: Vec<(String, String)> = std::fs::read_dir(&d)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .map(|p| {
            let t = std::fs::read_to_string(&p).unwrap();
            (p.display().to_string(), t)
        })
        .collect();
    out.sort();
    out
}

/// One mutation of a document's text, chosen by `kind` at the place `at` (a fraction of its length).
fn mutate(text: &str, kind: u8, at: f64, extreme: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let i = ((lines.len() as f64 * at) as usize).min(lines.len().saturating_sub(1));
    let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    match kind % 5 {
        // Delete a line (a key with it).
        0 => {
            out.remove(i);
        }
        // Truncate the text.
        1 => {
            let cut = (text.len() as f64 * at) as usize;
            let cut = (0..=cut)
                .rev()
                .find(|c| text.is_char_boundary(*c))
                .unwrap_or(0);
            return text[..cut].to_string();
        }
        // Replace the line's first number by an extreme one.
        2 => {
            let l = &out[i];
            if let Some(s) = l.find(|c: char| c.is_ascii_digit()) {
                let e = l[s..]
                    .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == '-'))
                    .map_or(l.len(), |e| s + e);
                out[i] = format!("{}{extreme}{}", &l[..s], &l[e..]);
            }
        }
        // Swap a value's type: a list, a mapping, a string.
        3 => {
            if let Some((k, _)) = out[i].split_once(": ") {
                out[i] = format!("{k}: {extreme}");
            }
        }
        // Nest deeply.
        _ => {
            let depth = 50 + (at * 200.0) as usize;
            out.insert(
                i,
                format!("deep: {}{}", "[".repeat(depth), "]".repeat(depth)),
            );
        }
    }
    out.join("\n") + "\n"
}

const EXTREMES: &[&str] = &[
    "1e308",
    "-1e308",
    "1e400",
    "0",
    "-1",
    ".nan",
    ".inf",
    "99999999999999999999999",
    "[1, 2]",
    "{a: 1}",
    "''",
    "~",
    "yes",
    "-0.0",
    "1e-300",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, failure_persistence: None, ..ProptestConfig::default() })]

    /// Mutated shipped scenarios: never a panic; every refusal names a place.
    #[test]
    fn mutated_shipped_scenarios_are_refused_with_a_place_or_accepted(
        which in 0usize..9, kind in 0u8..5, at in 0.0f64..1.0, x in 0usize..EXTREMES.len()
    ) {
        let files = shipped();
        let (path, text) = &files[which % files.len()];
        let doc = mutate(text, kind, at, EXTREMES[x]);
        match scenario::load_str_lenient(&doc, Path::new(path)) {
            Err(e) => prop_assert!(names_a_place(&e), "{e}"),
            Ok((s, failed)) => {
                for (_, e) in failed {
                    prop_assert!(names_a_place(&e), "{e}");
                }
                for v in &s.variants {
                    if let Err(e) = Prepared::new(&s.name, v, &s.base_dir) {
                        prop_assert!(names_a_place(&e), "{e}");
                    }
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, failure_persistence: None, ..ProptestConfig::default() })]

    /// Valid documents with random in-range values: accepted, and the run is finite or `Diverged`.
    #[test]
    fn random_in_range_scenarios_run_finite_or_diverge(
        road in 0u8..3, h in 0.001f64..0.5, len in 0.2f64..20.0, speed in 1.0f64..300.0,
        dt in 1e-4f64..1e-3, mode in 0u8..2, c_sky in 0.0f64..2e4, duration in 0.01f64..0.5,
    ) {
        let road = match road {
            0 => "{flat: {}}".to_string(),
            1 => format!("{{bumps: {{height_m: {h}, length_m: {len}, spacing_m: {}, first_at_m: 1}}}}", len * 2.0),
            _ => format!("{{sine: {{amplitude_m: {h}, wavelength_m: {len}}}}}"),
        };
        let mode = ["passive", "skyhook"][mode as usize];
        let yaml = format!(
            "{HEAD}road: {road}\ncycle: {{constant: {{speed_kmh: {speed}, duration_s: 1}}}}\n\
             suspension: {{mode: {mode}, c_sky_n_s_per_m: {c_sky}}}\nsimulation: {{dt_s: {dt}, duration_s: {duration}}}\n"
        );
        let s = scenario::load_str(&yaml, Path::new("s.yaml")).unwrap();
        let p = match Prepared::new(&s.name, &s.variants[0], &s.base_dir) {
            Ok(p) => p,
            // A step too large for the model is refused by a check naming it, not run.
            Err(e) => {
                prop_assert!(names_a_place(&e) && e.to_string().contains("simulation.dt_s"), "{e}");
                return Ok(());
            }
        };
        let mut sink = ashev_core::record::MemorySink::default();
        match p.run(&mut sink) {
            Ok(summary) => {
                let json = ashev_core::output::summary_json(&summary);
                prop_assert!(!json.contains("null"), "{json}");
                for c in &sink.columns {
                    prop_assert!(c.iter().all(|v| v.is_finite()));
                }
            }
            Err(e) => prop_assert!(matches!(e, Error::Diverged { .. }), "{e}"),
        }
    }
}

#[test]
fn a_csv_that_is_another_file_is_not_echoed() {
    let d = dir("link");
    std::fs::write(
        d.join("secret.txt"),
        "root:x:0:0:root:/root:/bin/bash\nmore\n",
    )
    .unwrap();
    let _ = std::fs::remove_file(d.join("road.csv"));
    std::os::unix::fs::symlink(d.join("secret.txt"), d.join("road.csv")).unwrap();
    let yaml = format!("{HEAD}road: {{csv: {{path: road.csv}}}}\ncycle: {{constant: {{speed_kmh: 40, duration_s: 1}}}}\n");
    let e = checked(&yaml, &d.join("s.yaml")).unwrap_err().to_string();
    assert!(!e.contains("root:x"), "{e}");
    assert!(
        e.contains(
            "road.csv: header: unknown column (a field that is not a column name; not shown)"
        ),
        "{e}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn deep_nesting_in_a_vehicle_or_map_file_is_refused_too() {
    let d = dir("deepfile");
    let deep = format!("a: {}{}\n", "[".repeat(100_000), "]".repeat(100_000));
    std::fs::write(d.join("car.yaml"), &deep).unwrap();
    let e = scenario::load_str(
        "version: 1\nvehicle: {base: car.yaml}\nroad: {flat: {}}\ncycle: {constant: {speed_kmh: 40, duration_s: 1}}\n",
        &d.join("s.yaml"),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("car.yaml:1:68: nested deeper than 64"), "{e}");
    let e = match ashev_core::map_file::parse::<ashev_core::fuzzy::FuzzySystem>(&deep, "rb.yaml") {
        Err(e) => e.to_string(),
        Ok(_) => panic!("a deep rule base must be refused"),
    };
    assert!(
        e.starts_with("rb.yaml: line 1, column 68: nested deeper than 64"),
        "{e}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn a_step_limit_caused_by_a_variants_override_is_reported_at_the_override() {
    let yaml = format!(
        "{HEAD}road: {{bumps: {{}}}}\ncycle: {{constant: {{speed_kmh: 40, duration_s: 1}}}}\nvariants:\n  - name: passive\n  - name: lqr\n    suspension: {{control: {{lqr: {{weights: {{force: 1e-12}}}}}}}}\n"
    );
    let failed = failures(&yaml, Path::new("s.yaml"));
    assert_eq!(failed.len(), 1);
    let e = failed[0].1.to_string();
    assert!(
        e.starts_with("s.yaml:8:5: variants[1].suspension: with this variant's `suspension`, simulation.dt_s must be in (0, "),
        "{e}"
    );
}

/// A tag serde_yaml would drop without a word (`!custom 1` reads as 1) is refused where it is written;
/// YAML's core tags mean what the untagged value would and are read.
#[test]
fn an_unknown_yaml_tag_is_refused_at_its_line() {
    let e = refused(&format!("{HEAD}description: !custom text\n"));
    assert!(
        e.contains("s.yaml:") && e.contains("the tag `!custom` has no meaning here"),
        "{e}"
    );
    let line = HEAD.lines().count() + 1;
    assert!(e.contains(&format!("s.yaml:{line}:")), "{e}");
    let ok = format!(
        "{HEAD}description: !!str text\nroad: {{flat: {{}}}}\n\
         cycle: {{constant: {{speed_kmh: !!float 40, duration_s: 1}}}}\n"
    );
    checked(&ok, Path::new("s.yaml")).expect("core tags are read");
}

/// A sweep over a key that is not a setting ran identical points; an indexed key failed with a
/// message about the road. Both are refused at the axis, saying why.
#[test]
fn a_sweep_over_a_non_setting_or_an_indexed_key_is_refused_at_its_axis() {
    let base = format!(
        "{HEAD}road: {{bumps: {{height_m: [0.05, 0.04, 0.03]}}}}\n\
         cycle: {{constant: {{speed_kmh: 40, duration_s: 1}}}}\n"
    );
    let e = refused(&format!("{base}sweep:\n  axes:\n    description: [a, b]\n"));
    assert!(
        e.contains("sweep.axes.description") && e.contains("is not a setting of a run"),
        "{e}"
    );
    let e = refused(&format!(
        "{base}sweep:\n  axes:\n    road.bumps.height_m[2]: [0.01, 0.02]\n"
    ));
    assert!(e.contains("indexed keys cannot be swept"), "{e}");
    assert!(!e.contains("road:"), "{e}");
}

/// A name longer than a file name passed `validate` and failed in `run`, echoing a 3 MiB name twice.
/// It is refused at load now, and the message shows its start and length only.
#[test]
fn a_name_longer_than_a_file_name_is_refused_at_load_and_not_echoed() {
    let long = "n".repeat(3 << 20);
    let tail = "road: {flat: {}}\ncycle: {constant: {speed_kmh: 40, duration_s: 1}}\n";
    let e = refused(&format!("{HEAD}name: {long}\n{tail}"));
    assert!(e.contains("at most 255"), "{}", &e[..e.len().min(300)]);
    assert!(e.len() < 400, "the message is {} bytes", e.len());
    let e = refused(&format!("{HEAD}{tail}variants:\n  - name: {long}\n"));
    assert!(
        e.contains("at most 255") && e.len() < 400,
        "{}",
        &e[..e.len().min(300)]
    );
    // A sweep whose run names grow past the limit is refused at its axes.
    let v = "v".repeat(250);
    let e = refused(&format!(
        "{HEAD}{tail}suspension: {{mode: skyhook}}\nvariants:\n  - name: {v}\n\
         sweep:\n  axes:\n    suspension.c_sky_n_s_per_m: [1000, 2000]\n"
    ));
    assert!(e.contains("longer than a file name"), "{e}");
}

/// Values each in a wide range yet meaningless for a road vehicle were accepted: a 5-nanogram body
/// (every PNGV target passed, an 11 111 % grade) and a drag coefficient of a million. Refused at
/// load with the field and its range.
#[test]
fn a_nanogram_car_and_a_drag_coefficient_of_a_million_are_refused() {
    let tail = "road: {flat: {}}\ncycle: {constant: {speed_kmh: 40, duration_s: 1}}\n";
    let e = refused(&format!(
        "version: 1\nvehicle:\n  base: small_car\n  ride: {{sprung_mass_kg: 5.0e-12}}\n{tail}"
    ));
    assert!(
        e.contains("vehicle.ride.sprung_mass_kg") && e.contains("[50, 100000] kg"),
        "{e}"
    );
    let e = refused(&format!(
        "version: 1\nvehicle:\n  base: small_car\n  road_load: {{drag_coefficient: 1.0e6}}\n{tail}"
    ));
    assert!(
        e.contains("vehicle.road_load.drag_coefficient") && e.contains("[0, 2]"),
        "{e}"
    );
}

/// A sine road shorter in wavelength than the step can resolve ran an aliased road; refused at load
/// with the shortest wavelength the cycle's top speed and the step allow.
#[test]
fn a_sine_the_step_cannot_resolve_is_refused() {
    let yaml = format!(
        "{HEAD}road: {{sine: {{amplitude_m: 0.01, wavelength_m: 1.0e-300}}}}\n\
         cycle: {{constant: {{speed_kmh: 40, duration_s: 1}}}}\n"
    );
    let s = scenario::load_str(&yaml, Path::new("s.yaml")).unwrap();
    let Err(e) = Prepared::new(&s.name, &s.variants[0], &s.base_dir) else {
        panic!("an aliased sine must be refused");
    };
    let e = e.to_string();
    // 40 km/h at the default step of 1 ms: 0.01111 m per step, ten steps per wave.
    assert!(
        e.contains("s.yaml:3:")
            && e.contains("road.sine.wavelength_m: must be at least 0.1111 m")
            && e.contains("got 1e-300"),
        "{e}"
    );
}
