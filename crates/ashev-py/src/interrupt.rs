//! Ctrl-C and progress while the core runs: the work goes to a worker thread and the calling (Python)
//! thread wakes every [`POLL`] (and the moment the work is done) to run Python's signal handlers and
//! report progress. A
//! `KeyboardInterrupt` (or an exception from the progress callback) sets the runs' cancel flag; each
//! run stops at its next check (`ashev_core::sim::CHECK_EVERY` steps, milliseconds of work), the worker
//! is waited for, and the exception is raised: nothing of the cancelled runs is kept.

use crate::errors::Failure;
use pyo3::exceptions::PyImportError;
use pyo3::prelude::*;
use pyo3::types::PyBool;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::time::Duration;

/// How often the calling thread runs the signal handlers and the progress report.
pub const POLL: Duration = Duration::from_millis(50);

/// What `progress=` asked for: nothing, a callable `progress(done_steps, total_steps)`, or a tqdm bar.
pub enum Progress<'py> {
    /// No report.
    Off,
    /// `callback(done, total)`, both in base steps.
    Callback(Bound<'py, PyAny>),
    /// A `tqdm.auto.tqdm` bar over the steps, and the count it shows.
    Bar(Bound<'py, PyAny>, u64),
}

impl<'py> Progress<'py> {
    /// From the `progress=` argument: None or False (off), True (a tqdm bar: ImportError without
    /// tqdm), or a callable.
    pub fn from_arg(py: Python<'py>, arg: Option<Bound<'py, PyAny>>, total: u64) -> PyResult<Self> {
        let Some(arg) = arg else {
            return Ok(Progress::Off);
        };
        if let Ok(b) = arg.cast::<PyBool>() {
            if !b.is_true() {
                return Ok(Progress::Off);
            }
            let tqdm = py.import("tqdm.auto").map_err(|e| {
                let err = PyImportError::new_err(
                    "progress=True draws a tqdm bar, and tqdm is not installed: pip install tqdm \
                     (or pass progress=callback(done_steps, total_steps))",
                );
                err.set_cause(py, Some(e));
                err
            })?;
            let kwargs = pyo3::types::PyDict::new(py);
            kwargs.set_item("total", total)?;
            kwargs.set_item("unit", "step")?;
            kwargs.set_item("unit_scale", true)?;
            let bar = tqdm.getattr("tqdm")?.call((), Some(&kwargs))?;
            return Ok(Progress::Bar(bar, 0));
        }
        if !arg.is_callable() {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "progress must be None, a bool or a callable progress(done_steps, total_steps), got {}",
                arg.get_type().name()?
            )));
        }
        Ok(Progress::Callback(arg))
    }

    /// Report `done` of `total` steps.
    fn report(&mut self, done: u64, total: u64) -> PyResult<()> {
        match self {
            Progress::Off => Ok(()),
            Progress::Callback(f) => f.call1((done.min(total), total)).map(drop),
            Progress::Bar(bar, shown) => {
                let done = done.min(total);
                if done > *shown {
                    bar.call_method1("update", (done - *shown,))?;
                    *shown = done;
                }
                Ok(())
            }
        }
    }

    /// Close a bar.
    fn close(&self) -> PyResult<()> {
        match self {
            Progress::Bar(bar, _) => bar.call_method0("close").map(drop),
            _ => Ok(()),
        }
    }
}

/// Steps done over a set of runs: one counter per run, summed.
pub fn steps_done(counters: &[AtomicU64]) -> u64 {
    counters.iter().map(|c| c.load(Ordering::Relaxed)).sum()
}

/// Run `work` on a worker thread; meanwhile, every [`POLL`], run Python's signal handlers and report
/// `done()` of `total` steps to `progress`. On an exception from either, set `cancel`, wait for the
/// worker and return the exception.
pub fn interruptible<T: Send>(
    py: Python<'_>,
    cancel: &AtomicBool,
    work: impl FnOnce() -> T + Send,
    mut progress: Progress<'_>,
    done: impl Fn() -> u64,
    total: u64,
) -> PyResult<T> {
    let outcome = std::thread::scope(|scope| {
        // The worker says it is done on a channel, so the wait ends the moment it is (a short run
        // costs no poll interval); a worker that panics drops the sender, which ends the wait too.
        let (finished_tx, mut finished) = mpsc::channel::<()>();
        let handle = scope.spawn(move || {
            let value = work();
            let _ = finished_tx.send(());
            value
        });
        loop {
            // The receiver goes into the wait and comes back (it is Send, not Sync).
            let (ended, back) = py.detach(move || {
                let ended = !matches!(finished.recv_timeout(POLL), Err(RecvTimeoutError::Timeout));
                (ended, finished)
            });
            finished = back;
            let status = py
                .check_signals()
                .and_then(|()| progress.report(done(), total));
            if let Err(e) = status {
                cancel.store(true, Ordering::Relaxed);
                let _ = py.detach(move || handle.join());
                return Err(e);
            }
            if ended {
                break;
            }
        }
        py.detach(move || handle.join())
            .map_err(|_| Failure::panic("the worker thread panicked", None).into_py(py))
    });
    let reported = match &outcome {
        Ok(_) => progress.report(done(), total),
        Err(_) => Ok(()),
    };
    let closed = progress.close();
    let value = outcome?;
    reported?;
    closed?;
    Ok(value)
}
