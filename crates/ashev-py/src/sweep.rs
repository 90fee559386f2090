//! `ashev.sweep`'s compiled half: the scenario's sweep expanded by the core (the same expansion as a
//! `sweep:` section in a file), each run as a task that travels as text (a one-variant scenario: the
//! run's layered spec), and the tasks run here on the core's thread pool or one at a time wherever an
//! executor sends them. The pure-Python half (`ashev/__init__.py`) builds the DataFrame.

use crate::errors::{guarded, Failure, RunId};
use crate::interrupt::{interruptible, Progress};
use crate::scenario::PyScenario;
use crate::yaml;
use ashev_core::batch;
use ashev_core::output::metric_values;
use ashev_core::record::NullSink;
use ashev_core::scenario;
use ashev_core::sim::Observer;
use ashev_core::sim::Prepared;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_yaml::{Mapping, Value};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;

/// One run of a sweep: a one-variant scenario as YAML, the file it is taken to come from, and the
/// run's name (for messages).
type Task = (String, String, String);

/// Expand `axes` (the `axes:` mapping of a sweep section, or a whole section with `axes`) over the
/// scenario; returns a dict: keys, metrics, variant, point, values (one list per run) and tasks.
#[pyfunction]
#[pyo3(signature = (scenario, axes, metrics = None))]
pub fn _sweep_plan<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyScenario>,
    axes: &Bound<'py, PyAny>,
    metrics: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let data = scenario.borrow().snapshot();
    let axes = yaml::from_py(axes)?;
    let mut section = match &axes {
        Value::Mapping(m) if m.contains_key("axes") => m.clone(),
        _ => {
            let mut m = Mapping::new();
            m.insert("axes".into(), axes);
            m
        }
    };
    if let Some(m) = metrics {
        section.insert("metrics".into(), yaml::from_py(m)?);
    }
    let mut doc = data.doc.clone();
    if let Value::Mapping(m) = &mut doc {
        m.insert("sweep".into(), Value::Mapping(section));
    }
    let path = data.path.clone();
    let plan = py.detach(|| -> Result<_, Failure> {
        let text = serde_yaml::to_string(&doc).map_err(|e| {
            Failure::scenario(&path, "sweep", format!("cannot be written as YAML: {e}"))
        })?;
        let core = guarded(None, || {
            crate::scenario::load_checked(&text, &path).map(|(core, _)| core)
        })
        .map_err(|f| f.edited(&path))?;
        let mut tasks: Vec<Task> = Vec::with_capacity(core.variants.len());
        for v in &core.variants {
            let mut one = serde_yaml::to_value(&v.spec).unwrap_or(Value::Null);
            if let Value::Mapping(m) = &mut one {
                m.insert("name".into(), Value::String(core.name.clone()));
            }
            let t = serde_yaml::to_string(&one).map_err(|e| {
                Failure::scenario(
                    &path,
                    "sweep",
                    format!("a run cannot be written as YAML: {e}"),
                )
            })?;
            tasks.push((t, path.display().to_string(), v.name.clone()));
        }
        Ok((core, tasks))
    });
    let (core, tasks) = plan.map_err(|f| f.into_py(py))?;
    let sweep = core
        .sweep
        .as_ref()
        .expect("a scenario with a sweep section has a sweep");
    let d = PyDict::new(py);
    d.set_item("keys", &sweep.keys)?;
    d.set_item("metrics", &sweep.metrics)?;
    let variant: Vec<&str> = sweep.runs.iter().map(|r| r.variant.as_str()).collect();
    let point: Vec<&str> = sweep
        .runs
        .iter()
        .map(|r| sweep.points[r.point].name.as_str())
        .collect();
    d.set_item("variant", variant)?;
    d.set_item("point", point)?;
    let values = PyList::empty(py);
    for r in &sweep.runs {
        let row = sweep.points[r.point]
            .values
            .iter()
            .map(|v| yaml::to_py(py, v))
            .collect::<PyResult<Vec<_>>>()?;
        values.append(row)?;
    }
    d.set_item("values", values)?;
    d.set_item("tasks", tasks)?;
    Ok(d)
}

fn run_task(
    task: &Task,
    metrics: &[String],
    obs: Observer<'_>,
) -> Result<Vec<Option<f64>>, Failure> {
    let (text, path, name) = task;
    let path = PathBuf::from(path);
    let s = guarded(None, || scenario::load_str(text, Path::new(&path)))?;
    let id = RunId {
        scenario: s.name.clone(),
        variant: name.clone(),
    };
    let v = &s.variants[0];
    guarded(Some(&id), || {
        let summary = Prepared::new(&s.name, v, &s.base_dir)?.run_watched(&mut NullSink, obs)?;
        Ok(metric_values(&summary, metrics))
    })
}

/// Run one sweep task (from `_sweep_plan`) with the GIL released; the metrics' values (None where the
/// summary has none). With `law` (a Python law, `ashev.sweep(..., law=f)`): run with it in place of
/// the variant's law, on this thread with the GIL held ([`crate::law::sweep_task`]).
#[pyfunction]
#[pyo3(signature = (task, metrics, law = None))]
pub fn _run_sweep_task(
    py: Python<'_>,
    task: Task,
    metrics: Vec<String>,
    law: Option<Bound<'_, PyAny>>,
) -> PyResult<Vec<Option<f64>>> {
    if let Some(law) = law {
        return crate::law::sweep_task(&task, &metrics, law);
    }
    let cancel = AtomicBool::new(false);
    let obs = Observer {
        steps: None,
        cancel: Some(&cancel),
    };
    interruptible(
        py,
        &cancel,
        || run_task(&task, &metrics, obs),
        Progress::Off,
        || 0,
        0,
    )?
    .map_err(|f| f.into_py(py))
}

/// One run's outcome as `ashev.sweep` takes it: the metrics' values, or (values empty) the message of
/// the exception the run's failure raises.
type Row = (Vec<Option<f64>>, Option<String>);

/// Run sweep tasks on up to `threads` worker threads of the core's pool, GIL released; one row per
/// task, in task order. With `raise_on_error` the first failure in task order is raised instead (the
/// exception a single run raises). Ctrl-C stops every task (`KeyboardInterrupt`).
#[pyfunction]
#[pyo3(signature = (tasks, metrics, threads = None, raise_on_error = true))]
pub fn _run_sweep_tasks(
    py: Python<'_>,
    tasks: Vec<Task>,
    metrics: Vec<String>,
    threads: Option<usize>,
    raise_on_error: bool,
) -> PyResult<Vec<Row>> {
    let threads = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1);
    let cancel = AtomicBool::new(false);
    let obs = Observer {
        steps: None,
        cancel: Some(&cancel),
    };
    let work = || {
        batch::map(&tasks, threads, |t| run_task(t, &metrics, obs))
            .into_iter()
            .map(|r| r.unwrap_or_else(|p| Err(Failure::panic(p.message, None))))
            .collect::<Vec<_>>()
    };
    let outcomes = interruptible(py, &cancel, work, Progress::Off, || 0, 0)?;
    let mut rows = Vec::with_capacity(outcomes.len());
    for o in outcomes {
        rows.push(match o {
            Ok(values) => (values, None),
            Err(f) if raise_on_error => return Err(f.into_py(py)),
            Err(f) => (Vec::new(), Some(f.into_py(py).value(py).str()?.to_string())),
        });
    }
    Ok(rows)
}
