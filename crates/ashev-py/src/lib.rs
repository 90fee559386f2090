//! Python bindings for ashev: the extension module `ashev._ashev`, re-exported by the pure-Python
//! package `ashev` (`python/ashev/__init__.py`, with its type stubs `__init__.pyi` and `py.typed`).
//!
//! Thin newtypes over the core: [`scenario::PyScenario`] holds a scenario's YAML document and the core's
//! checked view of it, [`result::PyRunResult`] a finished run. Core errors become the exception tree in
//! [`errors`]; no Rust panic reaches Python.
use ashev_core::resources::{of_kind, ResourceKind};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

mod cli;
mod errors;
mod interrupt;
mod law;
mod map_arrays;
mod perf;
mod result;
mod run;
mod scenario;
mod scenario_data;
mod sweep;
mod yaml;

/// The version of the ashev package (and of its Rust core).
///
/// Returns:
///     str: the version, e.g. `0.1.0`.
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// The built-in drive cycles (usable as `cycle: {builtin: NAME}`).
///
/// Returns:
///     dict[str, str]: cycle name to a one-line description.
#[pyfunction]
fn cycles(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for r in of_kind(ResourceKind::Cycle) {
        d.set_item(r.name, r.description())?;
    }
    Ok(d)
}

/// The shipped scenarios (usable as `load_scenario("builtin:NAME")`, and by the command line).
///
/// Returns:
///     dict[str, str]: scenario name to a one-line description.
#[pyfunction]
fn scenarios(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for r in of_kind(ResourceKind::Scenario) {
        d.set_item(r.name, r.description())?;
    }
    Ok(d)
}

/// A built-in drive cycle as numpy arrays.
///
/// Args:
///     name: A cycle name (see `cycles()`), e.g. `udds`.
///
/// Returns:
///     dict[str, numpy.ndarray]: `time_s` (s), `speed_m_per_s` and `speed_kmh` at the cycle's own samples
///     (the breakpoints ashev interpolates linearly between), and `distance_m` travelled at each.
///
/// Raises:
///     KeyError: no built-in cycle of that name (the message lists them).
#[pyfunction]
fn cycle<'py>(py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyDict>> {
    use ashev_core::cycle::{CycleSpec, DriveCycle};
    if ashev_core::resources::find(ResourceKind::Cycle, name).is_none() {
        return Err(pyo3::exceptions::PyKeyError::new_err(format!(
            "no built-in cycle `{name}` (cycles: {})",
            ashev_core::resources::names(ResourceKind::Cycle)
        )));
    }
    let mut m = serde_yaml::Mapping::new();
    m.insert("builtin".into(), name.into());
    let built = errors::guarded(None, || {
        let spec: CycleSpec = serde_yaml::from_value(serde_yaml::Value::Mapping(m))
            .map_err(|e| ashev_core::Error::argument("cycle", name, e.to_string()))?;
        DriveCycle::build(&spec, std::path::Path::new(""))
    })
    .map_err(|f| f.into_py(py))?;
    let d = PyDict::new(py);
    let v = built.speed_samples_m_per_s();
    let kmh: Vec<f64> = v
        .iter()
        .map(|x| x * ashev_core::units::KMH_PER_M_PER_S)
        .collect();
    d.set_item("time_s", numpy::PyArray1::from_slice(py, built.time_s()))?;
    d.set_item("speed_m_per_s", numpy::PyArray1::from_slice(py, v))?;
    d.set_item("speed_kmh", numpy::PyArray1::from_vec(py, kmh))?;
    d.set_item(
        "distance_m",
        numpy::PyArray1::from_slice(py, built.distance_samples_m()),
    )?;
    Ok(d)
}

/// The built-in vehicles (usable as `vehicle: {base: NAME}`).
///
/// Returns:
///     dict[str, str]: vehicle name to a one-line description.
#[pyfunction]
fn vehicles(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for r in of_kind(ResourceKind::Vehicle) {
        d.set_item(r.name, r.description())?;
    }
    Ok(d)
}

/// The built-in component maps, by kind (engine, motor, battery, catalyst, gearbox).
///
/// Returns:
///     dict[str, dict[str, str]]: map kind to {map name: one-line description}; every kind is present,
///     possibly with no maps.
#[pyfunction]
fn maps(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    use ResourceKind as K;
    for kind in [K::Engine, K::Catalyst, K::Motor, K::Battery, K::Gearbox] {
        let inner = PyDict::new(py);
        for r in of_kind(kind) {
            inner.set_item(r.name, r.description())?;
        }
        d.set_item(kind.name(), inner)?;
    }
    Ok(d)
}

/// Test hook (not public API): raise the exception that a core error or panic of `kind` maps to.
///
/// The shipped scenarios cannot be made to diverge (the loader refuses steps that could), so the
/// test suite provokes `SimulationError` through this hook; it goes through the same mapping and the
/// same panic guard as a real run.
///
/// Args:
///     kind: One of `scenario`, `data`, `io`, `diverged`, `panic`.
///
/// Raises:
///     ScenarioError: for `scenario`, `data` and `io`.
///     SimulationError: for `diverged` and `panic`.
///     ValueError: for any other kind.
#[pyfunction]
fn _raise_for_test(py: Python<'_>, kind: &str) -> PyResult<()> {
    use ashev_core::Error;
    use errors::{guarded, RunId};
    let at = RunId {
        scenario: "test_scenario".into(),
        variant: "test_variant".into(),
    };
    let failure = match kind {
        "scenario" => guarded(None, || -> ashev_core::Result<()> {
            Err(Error::Scenario {
                path: "test.yaml".into(),
                line: Some(3),
                column: Some(5),
                field: "vehicle.ride.sprung_mass_kg".into(),
                message: "must be in (0, 10000] kg, got -1".into(),
            })
        }),
        "data" => guarded(None, || -> ashev_core::Result<()> {
            Err(Error::Data {
                file: "cycle.csv".into(),
                field: "speed_kmh".into(),
                message: "row 4: must be finite".into(),
            })
        }),
        "io" => guarded(None, || -> ashev_core::Result<()> {
            Err(Error::Io {
                path: "missing.yaml".into(),
                source: std::io::Error::from(std::io::ErrorKind::NotFound),
            })
        }),
        "diverged" => guarded(Some(&at), || -> ashev_core::Result<()> {
            Err(Error::Diverged {
                t_s: 1.5,
                channel: "ride state 0".into(),
            })
        }),
        "panic" => py.detach(|| {
            guarded(Some(&at), || -> ashev_core::Result<()> {
                panic!("deliberate panic from ashev._raise_for_test")
            })
        }),
        other => {
            return Err(PyValueError::new_err(format!(
                "unknown kind `{other}` (scenario, data, io, diverged, panic)"
            )))
        }
    };
    failure.map_err(|f| f.into_py(py))
}

/// Write the report of an output folder (the command line's `ashev report`): `figures/*.svg` beside each
/// scenario's variants and one HTML page. Public as `ashev.report`, which also takes Results.
///
/// Args:
///     results: The output folder (`<scenario>/<variant>/summary.json` and `channels.csv`).
///     html: The page to write; `None` for `results/report.html`.
///
/// Returns:
///     str: the page's path.
///
/// Raises:
///     ScenarioError: a folder with no results, a result without channels.csv, a corrupt summary.json
///         (the message names the file).
#[pyfunction]
#[pyo3(signature = (results, html = None))]
fn _report(py: Python<'_>, results: PathBuf, html: Option<PathBuf>) -> PyResult<String> {
    py.detach(|| {
        errors::guarded(None, || {
            ashev_core::report::write(
                &results,
                html.as_deref(),
                &ashev_core::report::FigureStyle::default(),
            )
            .map(|w| w.html)
        })
    })
    .map(|p| p.display().to_string())
    .map_err(|f| f.into_py(py))
}

/// ashev: simultaneous simulation of active suspension and (hybrid) powertrain (compiled part).
#[pymodule]
#[pyo3(name = "_ashev")]
fn ashev_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<result::PyRunResult>()?;
    m.add_function(wrap_pyfunction!(scenario::load_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(run::run_many, m)?)?;
    m.add_function(wrap_pyfunction!(result::_result_from_state, m)?)?;
    m.add_function(wrap_pyfunction!(result::load_result, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::_sweep_plan, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::_run_sweep_task, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::_run_sweep_tasks, m)?)?;
    m.add_function(wrap_pyfunction!(_report, m)?)?;
    m.add_function(wrap_pyfunction!(perf::performance, m)?)?;
    m.add_function(wrap_pyfunction!(maps, m)?)?;
    m.add_function(wrap_pyfunction!(cycles, m)?)?;
    m.add_function(wrap_pyfunction!(vehicles, m)?)?;
    m.add_function(wrap_pyfunction!(scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(cycle, m)?)?;
    m.add_function(wrap_pyfunction!(map_arrays::map, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_function(wrap_pyfunction!(_raise_for_test, m)?)?;
    m.add_function(wrap_pyfunction!(cli::_cli_main, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("STATE_NAMES", ashev_core::ride::STATE_NAMES.to_vec())?;
    Ok(())
}
