//! Running scenarios from Python: `ashev.run` (one scenario, serially) and `ashev.run_many` (many, on
//! worker threads of `ashev_core::batch`). Everything between reading the arguments and building the results runs with the
//! GIL released.

use crate::errors::{guarded, Failure, RunId};
use crate::interrupt::{interruptible, steps_done, Progress};
use crate::law::PyLaw;
use crate::result::PyRunResult;
use crate::scenario::{variant_index, PyScenario, ScenarioData};
use ashev_core::batch;
use ashev_core::record::{MemorySink, NullSink, Summary};
use ashev_core::sim::{Observer, Prepared};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyString, PyTuple};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64};

/// Where a scenario comes from.
enum Source {
    /// A `Scenario` object (a snapshot of it: later changes do not affect the run).
    Data(Box<ScenarioData>),
    /// A scenario file.
    Path(PathBuf),
}

/// One argument of `run` / one item of `run_many`.
struct Request {
    source: Source,
    variant: Option<String>,
}

/// A variant built and ready to run.
struct Job {
    id: RunId,
    prepared: Prepared,
    /// The variant as a scenario file of its own (`Result.spec_yaml`, `scenario.yaml`, the MCAP's `scenario` record).
    spec_yaml: String,
}

type Output = Result<(Summary, MemorySink, String), Failure>;

fn source_of(obj: &Bound<'_, PyAny>) -> PyResult<Source> {
    if let Ok(s) = obj.cast::<PyScenario>() {
        return Ok(Source::Data(Box::new(s.borrow().snapshot())));
    }
    if obj.is_instance_of::<PyString>() || obj.hasattr("__fspath__")? {
        return Ok(Source::Path(obj.extract::<PathBuf>()?));
    }
    Err(PyTypeError::new_err(format!(
        "expected an ashev.Scenario or a scenario file path (str or os.PathLike), got {}",
        obj.get_type().name()?
    )))
}

fn request_of(item: &Bound<'_, PyAny>) -> PyResult<Request> {
    if let Ok(t) = item.cast::<PyTuple>() {
        if t.len() != 2 {
            return Err(PyTypeError::new_err(format!(
                "a run_many item that is a tuple must be (scenario_or_path, variant), got {} items",
                t.len()
            )));
        }
        return Ok(Request {
            source: source_of(&t.get_item(0)?)?,
            variant: t.get_item(1)?.extract::<Option<String>>()?,
        });
    }
    Ok(Request {
        source: source_of(item)?,
        variant: None,
    })
}

/// Build the variants asked for: a `Scenario` object's from its loaded (and edited) variants, taking
/// the roads they were built with where the edits left them as they were; a path's loaded now.
fn plan(req: &Request, decimate: Option<u64>) -> Result<Vec<Job>, Failure> {
    let loaded;
    let (core, built) = match &req.source {
        Source::Data(d) => (&d.core, Some(&d.built)),
        Source::Path(p) => {
            loaded = ScenarioData::load_unbuilt(p)?;
            (&loaded, None)
        }
    };
    let picked: Vec<usize> = match &req.variant {
        Some(name) => vec![variant_index(core, name)?],
        None => (0..core.variants.len()).collect(),
    };
    let mut jobs = Vec::with_capacity(picked.len());
    for i in picked {
        let v = &core.variants[i];
        let id = RunId {
            scenario: core.name.clone(),
            variant: v.name.clone(),
        };
        let mut prepared = guarded(Some(&id), || match built.and_then(|b| b.0.get(i)) {
            Some(before) => before.rebuilt(v, &core.base_dir),
            None => Prepared::new(&core.name, v, &core.base_dir),
        })?;
        if let Some(n) = decimate {
            prepared.set_decimation(n);
        }
        let spec_yaml = ashev_core::output::scenario_yaml(&core.name, v, &core.base_dir);
        jobs.push(Job {
            id,
            prepared,
            spec_yaml,
        });
    }
    Ok(jobs)
}

/// Run one job, watched by `obs`; with `record` false the rows go nowhere (summary only, no channel
/// memory).
fn execute(job: &Job, record: bool, obs: Observer<'_>) -> Output {
    guarded(Some(&job.id), || {
        let mut sink = MemorySink::default();
        let summary = if record {
            job.prepared.run_watched(&mut sink, obs)?
        } else {
            job.prepared.run_watched(&mut NullSink, obs)?
        };
        Ok((summary, sink, job.spec_yaml.clone()))
    })
}

/// Check and build every request on up to `threads` threads; the jobs in request order, or the first
/// failure in request order.
fn plan_all(
    requests: &[Request],
    threads: usize,
    decimate: Option<u64>,
) -> Result<Vec<Vec<Job>>, Failure> {
    batch::map(requests, threads, |r| plan(r, decimate))
        .into_iter()
        .map(|p| p.unwrap_or_else(|p| Err(Failure::panic(p.message, None))))
        .collect()
}

/// Run every job on up to `threads` worker threads; outputs in job order. Ctrl-C cancels them all
/// (`KeyboardInterrupt`), and `progress` is told the steps done (see [`crate::interrupt`]).
fn execute_all(
    py: Python<'_>,
    jobs: &[Job],
    threads: usize,
    record: bool,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<Vec<Output>> {
    let total = jobs.iter().map(|j| j.prepared.progress_steps()).sum();
    let progress = Progress::from_arg(py, progress, total)?;
    let counters: Vec<AtomicU64> = jobs.iter().map(|_| AtomicU64::new(0)).collect();
    let cancel = AtomicBool::new(false);
    let work = || {
        let indexed: Vec<usize> = (0..jobs.len()).collect();
        batch::map(&indexed, threads, |&i| {
            let obs = Observer {
                steps: Some(&counters[i]),
                cancel: Some(&cancel),
            };
            execute(&jobs[i], record, obs)
        })
        .into_iter()
        .zip(jobs)
        .map(|(o, job)| o.unwrap_or_else(|p| Err(Failure::panic(p.message, Some(job.id.clone())))))
        .collect()
    };
    interruptible(py, &cancel, work, progress, || steps_done(&counters), total)
}

/// Run every job one after the other on this thread with `law` in place of each variant's control law
/// (the GIL held: the law is Python); outputs in job order, stopping at the first failure (raised as
/// [`PyLaw::raise_failure`] makes it).
fn execute_with_law(jobs: &[Job], record: bool, law: &mut PyLaw<'_>) -> PyResult<Vec<Output>> {
    let mut outputs = Vec::with_capacity(jobs.len());
    for job in jobs {
        let obs = Observer {
            steps: None,
            cancel: None,
        };
        let out = guarded(Some(&job.id), || {
            let mut sink = MemorySink::default();
            let summary = if record {
                job.prepared.run_with_law(&mut sink, obs, &mut *law)?
            } else {
                job.prepared.run_with_law(&mut NullSink, obs, &mut *law)?
            };
            Ok((summary, sink, job.spec_yaml.clone()))
        });
        match out {
            Ok(o) => outputs.push(Ok(o)),
            Err(f) => return Err(law.raise_failure(f)),
        }
    }
    Ok(outputs)
}

fn positive(name: &str, v: Option<i64>) -> PyResult<Option<u64>> {
    match v {
        None => Ok(None),
        Some(n) if n >= 1 => Ok(Some(n as u64)),
        Some(n) => Err(PyValueError::new_err(format!(
            "{name} must be an integer >= 1, got {n}"
        ))),
    }
}

fn into_results(py: Python<'_>, outputs: Vec<Output>) -> PyResult<Vec<Py<PyRunResult>>> {
    let mut results = Vec::with_capacity(outputs.len());
    for o in outputs {
        let (summary, sink, spec_yaml) = o.map_err(|f| f.into_py(py))?;
        results.push(Py::new(py, PyRunResult::new(summary, sink, spec_yaml))?);
    }
    Ok(results)
}

/// Run a scenario: one variant, or all of them.
///
/// A `Scenario` object runs as it was loaded and edited: the files it names were read when it was
/// loaded (or when a `set` reached them), and a road no edit reached is not read again; load it again
/// to pick up a file changed on disk since. A path is loaded at the call. Variants run one after the
/// other with the GIL released; use `run_many` to run on several threads.
///
/// Args:
///     scenario: An `ashev.Scenario` (as it is now: later changes do not affect the run) or a scenario
///         file path (str or os.PathLike).
///     variant: The variant to run, or None for all of them.
///     decimate: Keep every n-th step (and the last) in the channels (default: the scenario's
///         `simulation.output_decimation`); the summary does not depend on it.
///     record: False for the summary only: no channels are kept (`Result.channels` is empty), so a
///         long run needs no memory for them; the summary is the same.
///     progress: None; a callable `progress(done_steps, total_steps)`, called from this thread about
///         every 50 ms while the runs go on (an exception from it stops the runs and is raised); or True
///         for a tqdm bar (needs tqdm). Not with `law`.
///     law: None (the variants' own control laws), or a callable `law(t_s, state, road_m)` run in place
///         of each variant's law: a sampled controller called once per control period (the variant's
///         `suspension.control_period_s`, else every step) with the period's start time (s), a dict of
///         the named states (`ashev.STATE_NAMES`, SI units) and the road heights under the wheels
///         (fl, fr, rl, rr, m); it returns four forces (N, up on the body), held over the period. The
///         variant keeps its actuator and springs, so it needs a control law; the runs go on this
///         thread with the GIL held.
///
/// Returns:
///     Result | list[Result]: one Result if `variant` is given, else a list with one Result per
///     variant in file order (one item for a file that declares no variants: its variant `base`).
///
/// Raises:
///     ScenarioError: the scenario is not valid, a file it names is missing or wrong, or there is no
///         variant of that name.
///     SimulationError: a run failed (e.g. the solution diverged; the law raised, with its exception
///         as `__cause__`, or returned a force that is not finite: the message names the time).
///     TypeError: `law` is not callable.
///     KeyboardInterrupt: Ctrl-C while running (the runs stop within about 0.1 s; nothing is kept).
#[pyfunction]
#[pyo3(signature = (scenario, variant = None, *, decimate = None, record = true, progress = None, law = None))]
#[allow(clippy::too_many_arguments)]
pub fn run<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    variant: Option<String>,
    decimate: Option<i64>,
    record: bool,
    progress: Option<Bound<'py, PyAny>>,
    law: Option<Bound<'py, PyAny>>,
) -> PyResult<Py<PyAny>> {
    let decimate = positive("decimate", decimate)?;
    let mut law = law.map(PyLaw::new).transpose()?;
    if law.is_some() && progress.is_some() {
        return Err(PyValueError::new_err(
            "progress is not reported for a run with law; give one of them",
        ));
    }
    let req = Request {
        source: source_of(scenario)?,
        variant,
    };
    let single = req.variant.is_some();
    let jobs = py
        .detach(|| plan(&req, decimate))
        .map_err(|f| f.into_py(py))?;
    let outputs = match &mut law {
        Some(law) => execute_with_law(&jobs, record, law)?,
        None => execute_all(py, &jobs, 1, record, progress)?,
    };
    let mut results = into_results(py, outputs)?;
    if single {
        if let Some(r) = results.pop() {
            return Ok(r.into_any());
        }
    }
    Ok(PyList::new(py, results)?.into_any().unbind())
}

/// Run many scenarios on worker threads, with the GIL released; results in input order.
///
/// Every item is checked and built (on the worker threads too) before any runs, so bad input raises
/// before anything runs. If runs fail, the error of the first failed one (in input order) is raised
/// after all have finished.
///
/// Args:
///     items: Scenarios to run, each an `ashev.Scenario`, a scenario file path, or a tuple
///         `(scenario_or_path, variant)` with a variant name or None. An item without a variant
///         contributes all of its variants, in file order (as the command line's `ashev run` does).
///     threads: Number of worker threads (default: one per CPU core), at least 1.
///     decimate: Keep every n-th step (and the last) in the channels (default: each scenario's own).
///     record: False for summaries only (no channels kept), as for `run`.
///     progress: As for `run`, over the steps of every run.
///
/// Returns:
///     list[Result]: one Result per variant run, in the order of `items` (and of the variants within
///     an item).
///
/// Raises:
///     ScenarioError: an item is not a valid scenario, or names a variant it does not have.
///     SimulationError: a run failed.
///     KeyboardInterrupt: Ctrl-C while running (every run stops; nothing is kept).
#[pyfunction]
#[pyo3(signature = (items, threads = None, *, decimate = None, record = true, progress = None))]
pub fn run_many<'py>(
    py: Python<'py>,
    items: &Bound<'py, PyAny>,
    threads: Option<i64>,
    decimate: Option<i64>,
    record: bool,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Vec<Py<PyRunResult>>> {
    let threads = positive("threads", threads)?;
    let decimate = positive("decimate", decimate)?;
    let requests = items
        .try_iter()?
        .map(|item| request_of(&item?))
        .collect::<PyResult<Vec<_>>>()?;
    let threads = threads.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |t| t as usize,
    );
    let jobs: Vec<Job> = py
        .detach(|| plan_all(&requests, threads, decimate))
        .map_err(|f| f.into_py(py))?
        .into_iter()
        .flatten()
        .collect();
    let outputs = execute_all(py, &jobs, threads, record, progress)?;
    into_results(py, outputs)
}
