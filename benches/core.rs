//! Criterion benchmarks of the core's hot paths, on seeded inputs and the shipped scenarios.
//!
//! ```sh
//! cargo build --release -p ashev-cli        # for the `ashev run` benchmarks (process level)
//! cargo bench -p ashev-core --bench core     # all; add a filter, e.g. `-- scenario/`
//! ```
//!
//! Figures, machine and how they grow: docs/PERFORMANCE.md. Every input is fixed (seeded roads, shipped
//! scenarios, a golden-ratio sequence for the lookups), so runs are comparable.

use ashev_core::cycle::{CycleSpec, DriveCycle};
use ashev_core::fuzzy::FuzzySystem;
use ashev_core::numerics::rk4;
use ashev_core::numerics::table::{Extrapolation, Table1, Table2};
use ashev_core::output::{CsvSink, McapSink, TeeSink};
use ashev_core::powertrain::{AsLoad, Powertrain};
use ashev_core::record::{NullSink, Sink};
use ashev_core::ride::{Carry, CornerOutputs, ExactStep, RideModel, State, SuspensionSpec};
use ashev_core::scenario::{self, Integrator, Scenario};
use ashev_core::sim::Prepared;
use ashev_core::vehicle::Vehicle;
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn load(name: &str) -> Scenario {
    scenario::load(repo().join("scenarios").join(name)).unwrap()
}

fn prepared(file: &str, variant: &str, every_n: Option<u32>) -> Prepared {
    prepared_with(file, variant, every_n, Integrator::Rk4)
}

/// As [`prepared`] with the ride stepped by `integrator`.
fn prepared_with(
    file: &str,
    variant: &str,
    every_n: Option<u32>,
    integrator: Integrator,
) -> Prepared {
    let s = load(file);
    let mut v = s
        .variants
        .iter()
        .find(|v| v.name == variant)
        .unwrap()
        .clone();
    if let Some(n) = every_n {
        v.spec.simulation.powertrain_every_n_steps = n;
    }
    // One run each: the shipped HEV variants' zero-ΔSOC iteration (issue 13) would make it several.
    v.spec.simulation.soc_balance = None;
    v.spec.simulation.integrator = integrator;
    Prepared::new(&s.name, &v, &s.base_dir).unwrap()
}

/// The golden-ratio sequence in [0, 1): evenly spread, deterministic query points.
fn golden(q: &mut f64) -> f64 {
    *q = (*q + 0.618_033_988_749_895) % 1.0;
    *q
}

fn tables(c: &mut Criterion) {
    // An engine-map-sized grid (9 speeds x 12 torques) and a 1-D curve of 12 points.
    let x: Vec<f64> = (0..9).map(|i| 100.0 + 60.0 * i as f64).collect();
    let y: Vec<f64> = (0..12).map(|j| 5.0 * j as f64).collect();
    let z = x
        .iter()
        .map(|xi| y.iter().map(|yj| xi * 0.01 + yj * yj * 0.001).collect())
        .collect();
    let t2 = Table2::new(x.clone(), y.clone(), z, Extrapolation::Clamp).unwrap();
    let t1 = Table1::new(
        y.clone(),
        y.iter().map(|v| v.sin()).collect(),
        Extrapolation::Clamp,
    )
    .unwrap();
    let mut g = c.benchmark_group("table");
    let mut q = 0.0;
    g.bench_function("table2_eval", |b| {
        b.iter(|| {
            let u = golden(&mut q);
            black_box(t2.eval(black_box(100.0 + 480.0 * u), black_box(55.0 * u)))
        })
    });
    g.bench_function("table1_eval", |b| {
        b.iter(|| black_box(t1.eval(black_box(55.0 * golden(&mut q)))))
    });
    g.finish();
}

fn ride_step(c: &mut Criterion) {
    let v: Vehicle = serde_yaml::from_str(
        ashev_core::resources::find(ashev_core::resources::ResourceKind::Vehicle, "small_car")
            .unwrap()
            .text,
    )
    .unwrap();
    let spec = SuspensionSpec::skyhook(2500.0);
    let model = RideModel::new(&v.ride, &spec);
    let road = [0.01, -0.005, 0.002, 0.0];
    let mut x = State::zeros();
    x[0] = 0.01;
    let mut g = c.benchmark_group("ride");
    // The step the simulation takes: RideModel::rk4_step (rk4::step_with_k1 on the model's derivative,
    // the end derivative and corner outputs included).
    g.bench_function("ride_rk4_step", |b| {
        let mut k = model.derivative(&x, &road);
        let mut corners = [CornerOutputs::default(); 4];
        b.iter(|| {
            model.rk4_step(&mut x, &mut k, &mut corners, 1e-3, black_box(&road), &road);
            black_box(&corners);
        })
    });
    // The exact step in contact (ride/exact.rs: Φ x + P r, the middle state for Simpson's rule, the end
    // derivative and corner outputs), on the same model and road.
    let exact = ExactStep::new(&model, 1e-3).unwrap();
    g.bench_function("ride_step_exact", |b| {
        let mut k = model.derivative(&x, &road);
        let mut corners = model.corner_outputs(&x, &road);
        let mut carry = Carry::default();
        b.iter(|| {
            model.exact_step(
                &exact,
                &mut carry,
                &mut x,
                &mut k,
                &mut corners,
                &road,
                black_box(&road),
                &road,
            );
            black_box(&corners);
        })
    });
    // rk4::step on the same model (four derivatives, no corner outputs), for comparison.
    g.bench_function("ride_rk4_step_generic", |b| {
        b.iter(|| {
            let mut f = |_t: f64, s: &State| model.derivative(s, &road);
            x = rk4::step(&mut f, 0.0, black_box(&x), 1e-3);
            black_box(&x);
        })
    });
    g.bench_function("ride_derivative", |b| {
        b.iter(|| black_box(model.derivative(black_box(&x), black_box(&road))))
    });
    g.finish();
}

/// One ride step (`RideModel::rk4_step`, as the simulation takes it) per control law of
/// scenarios/as_laws.yaml, on the same state and road: issue 12's acceptance compares each with skyhook.
fn ride_law_step(c: &mut Criterion) {
    let s = load("as_laws.yaml");
    let mut g = c.benchmark_group("ride_law");
    for name in [
        "passive",
        "skyhook",
        "groundhook",
        "hybrid",
        "semi_active",
        "lqr",
        "skyhook_limited",
    ] {
        let v = s.variants.iter().find(|v| v.name == name).unwrap();
        let model = ashev_core::ride::RideModel::build(
            &v.vehicle.ride,
            &v.spec.suspension,
            v.vehicle.road_load.gravity_m_per_s2,
        )
        .unwrap();
        let road = [0.01, -0.005, 0.002, 0.0];
        let mut x = State::zeros();
        x[0] = 0.01;
        let mut k = model.derivative(&x, &road);
        let mut corners = [CornerOutputs::default(); 4];
        g.bench_function(format!("rk4_step_{name}"), |b| {
            b.iter(|| {
                model.rk4_step(&mut x, &mut k, &mut corners, 1e-3, black_box(&road), &road);
                black_box(&corners);
            })
        });
    }
    g.finish();
}

fn fuzzy(c: &mut Criterion) {
    let f = FuzzySystem::builtin("fuzzy_efficiency").unwrap();
    let (u0, u1) = (f.inputs()[0].universe(), f.inputs()[1].universe());
    let mut q = 0.0;
    c.bench_function("fuzzy/fuzzy_efficiency_eval2", |b| {
        b.iter(|| {
            let a = u0[0] + (u0[1] - u0[0]) * golden(&mut q);
            let d = u1[0] + (u1[1] - u1[0]) * golden(&mut q);
            black_box(f.eval2(black_box(a), black_box(d)))
        })
    });
}

/// One powertrain step at 1 ms, walking along UDDS (hot start, no AS load), for both vehicles.
fn powertrain_step(c: &mut Criterion) {
    let s = load("pt_udds_hot.yaml");
    let cycle = DriveCycle::build(&CycleSpec::builtin("udds"), &s.base_dir).unwrap();
    let dt = 1e-3;
    let n = (cycle.duration_s() / dt) as u64;
    let mut g = c.benchmark_group("powertrain");
    for v in &s.variants {
        let pt0 =
            Powertrain::new(v.spec.powertrain.as_ref().unwrap(), &v.vehicle, &s.base_dir).unwrap();
        let mut pt = pt0.clone();
        let mut k = 0u64;
        g.bench_function(format!("step_1ms_{}", v.name), |b| {
            b.iter(|| {
                if k == n {
                    pt = pt0.clone();
                    k = 0;
                }
                let (t0, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
                k += 1;
                black_box(
                    pt.step(
                        dt,
                        cycle.speed_m_per_s(t0),
                        cycle.speed_m_per_s(t1),
                        AsLoad::default(),
                    )
                    .unwrap(),
                )
            })
        });
    }
    g.finish();
}

/// Whole runs: the coupled bumpy_ece HEV-active variant at 1 ms (no output, CSV + MCAP output, multi-rate
/// n = 10) and the powertrain-only UDDS runs at 1 s.
fn scenarios(c: &mut Criterion) {
    let mut g = c.benchmark_group("scenario");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(8));
    let hev = prepared("bumpy_ece.yaml", "hev_active", None);
    g.bench_function("bumpy_ece_hev_active_195s_1ms", |b| {
        b.iter(|| black_box(hev.run(&mut NullSink).unwrap()))
    });
    let out = std::env::temp_dir().join(format!("ashev-bench-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    g.bench_function("bumpy_ece_hev_active_195s_1ms_csv_mcap_100hz", |b| {
        b.iter(|| {
            let mut csv = CsvSink::create(out.join("channels.csv")).unwrap();
            let mut mcap = McapSink::create(out.join("channels.mcap")).unwrap();
            let sinks: Vec<&mut dyn Sink> = vec![&mut csv, &mut mcap];
            let s = hev.run(&mut TeeSink(sinks)).unwrap();
            // finish() syncs to disk: not part of the simulation's cost.
            drop((csv, mcap));
            black_box(s)
        })
    });
    let hev10 = prepared("bumpy_ece.yaml", "hev_active", Some(10));
    g.bench_function("bumpy_ece_hev_active_195s_1ms_pt_every_10", |b| {
        b.iter(|| black_box(hev10.run(&mut NullSink).unwrap()))
    });
    // The same with the exact ride step (issue 18's targets 2 and 3).
    for n in [1, 10] {
        let p = prepared_with("bumpy_ece.yaml", "hev_active", Some(n), Integrator::Exact);
        g.bench_function(
            format!("bumpy_ece_hev_active_195s_1ms_pt_every_{n}_exact"),
            |b| b.iter(|| black_box(p.run(&mut NullSink).unwrap())),
        );
        g.bench_function(
            format!("bumpy_ece_hev_active_195s_1ms_pt_every_{n}_exact_csv_mcap_100hz"),
            |b| {
                b.iter(|| {
                    let mut csv = CsvSink::create(out.join("channels.csv")).unwrap();
                    let mut mcap = McapSink::create(out.join("channels.mcap")).unwrap();
                    let sinks: Vec<&mut dyn Sink> = vec![&mut csv, &mut mcap];
                    let s = p.run(&mut TeeSink(sinks)).unwrap();
                    drop((csv, mcap));
                    black_box(s)
                })
            },
        );
    }
    for integrator in [Integrator::Rk4, Integrator::Exact] {
        let ride_only = {
            let s = load("bumpy_ece.yaml");
            let mut v = s.variants[1].clone();
            v.spec.powertrain = None;
            v.spec.simulation.integrator = integrator;
            Prepared::new(&s.name, &v, &s.base_dir).unwrap()
        };
        let suffix = match integrator {
            Integrator::Rk4 => "",
            Integrator::Exact => "_exact",
        };
        g.bench_function(
            format!("bumpy_ece_ride_only_active_195s_1ms{suffix}"),
            |b| b.iter(|| black_box(ride_only.run(&mut NullSink).unwrap())),
        );
    }
    g.sample_size(50);
    g.measurement_time(Duration::from_secs(3));
    for v in ["conventional", "hev"] {
        let p = prepared("pt_udds_hot.yaml", v, None);
        g.bench_function(format!("pt_udds_hot_{v}_1s"), |b| {
            b.iter(|| black_box(p.run(&mut NullSink).unwrap()))
        });
    }
    // What one `ashev.run` of it costs in the core (issue 13): the scenario text checked, the variant
    // prepared (built-in maps, rule base and cycle shared once parsed), the run.
    let file = repo().join("scenarios/pt_udds_hot.yaml");
    let text = std::fs::read_to_string(&file).unwrap();
    g.bench_function("pt_udds_hot_hev_1s_load_prepare_run", |b| {
        b.iter(|| {
            let s = scenario::load_str(&text, &file).unwrap();
            let v = &s.variants[1];
            let p = Prepared::new(&s.name, v, &s.base_dir).unwrap();
            black_box(p.run(&mut NullSink).unwrap())
        })
    });
    g.finish();
    std::fs::remove_dir_all(&out).ok();
}

/// `ashev run` as a process (its own thread pool): 10 variants on all cores, and the 8 study variants on
/// 1 and 2 threads. Needs the release binary (`cargo build --release -p ashev-cli`, or `ASHEV_BIN`);
/// skipped without it.
fn cli_runs(c: &mut Criterion) {
    let bin = std::env::var_os("ASHEV_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo().join("target/release/ashev"));
    if !bin.exists() {
        eprintln!(
            "cli benchmarks skipped: no {} (build ashev-cli --release)",
            bin.display()
        );
        return;
    }
    let sc = |f: &str| repo().join("scenarios").join(f);
    let out = std::env::temp_dir().join(format!("ashev-bench-cli-{}", std::process::id()));
    let run = |files: &[PathBuf], threads: Option<u32>| {
        let mut cmd = Command::new(&bin);
        cmd.arg("run").args(files).arg("--out").arg(&out);
        cmd.args(["--formats", "none", "--quiet"]);
        if let Some(t) = threads {
            cmd.arg("--threads").arg(t.to_string());
        }
        let st = cmd.status().unwrap();
        assert!(st.success(), "ashev run failed: {st}");
    };
    let study = [sc("bumpy_ece.yaml"), sc("random_80.yaml")];
    let ten = [
        sc("bumpy_ece.yaml"),
        sc("random_80.yaml"),
        sc("pt_udds_hot.yaml"),
    ];
    let mut g = c.benchmark_group("cli");
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(15));
    g.bench_function("run_10_variants_all_cores", |b| b.iter(|| run(&ten, None)));
    g.bench_function("run_8_study_variants_threads_1", |b| {
        b.iter(|| run(&study, Some(1)))
    });
    g.bench_function("run_8_study_variants_threads_2", |b| {
        b.iter(|| run(&study, Some(2)))
    });
    g.finish();
    std::fs::remove_dir_all(&out).ok();
}

/// The report of the 8 study variants (bumpy_ece and random_80, both cars, passive and active) as
/// `ashev run` writes them with CSV channels: reading them back, drawing the figures, the page.
fn report(c: &mut Criterion) {
    let out = std::env::temp_dir().join(format!("ashev-bench-report-{}", std::process::id()));
    for file in ["bumpy_ece.yaml", "random_80.yaml"] {
        let s = load(file);
        for v in &s.variants {
            let p = Prepared::new(&s.name, v, &s.base_dir).unwrap();
            let dir = out.join(&s.name).join(&v.name);
            ashev_core::output::write_result_with(
                &dir,
                &[
                    ashev_core::output::Format::Summary,
                    ashev_core::output::Format::Csv,
                ],
                |sink| p.run(sink),
            )
            .unwrap();
        }
    }
    let mut g = c.benchmark_group("report");
    g.sample_size(10);
    let style = ashev_core::report::FigureStyle::default();
    g.bench_function("study_8_variants", |b| {
        b.iter(|| ashev_core::report::write(black_box(&out), None, &style).unwrap())
    });
    g.finish();
    std::fs::remove_dir_all(&out).ok();
}

criterion_group!(
    benches,
    tables,
    ride_step,
    ride_law_step,
    fuzzy,
    powertrain_step,
    scenarios,
    cli_runs,
    report
);
criterion_main!(benches);
