//! A control law written in Python (`ashev.run(..., law=f)`, `ashev.sweep(..., law=f)`): the core's
//! [`ExternalLaw`] calling `f(t_s, state, road_m)` once per control period, with the GIL held (the run
//! goes on this thread).
//!
//! `state` is a dict of the named states (`ashev_core::ride::STATE_NAMES`, SI units), `road_m` a tuple of
//! the road heights under the four wheels (fl, fr, rl, rr, m); `f` returns four forces (N, up on the
//! body) as any sequence of four numbers. An exception from `f` stops the run: the core's error names
//! the time and the exception, and the exception itself is kept as the raised error's `__cause__`
//! (a `KeyboardInterrupt` is raised as it is).

use crate::errors::{guarded, Failure, RunId};
use ashev_core::output::metric_values;
use ashev_core::record::NullSink;
use ashev_core::ride::{CornerForces, ExternalLaw, N_NAMED, STATE_NAMES};
use ashev_core::scenario;
use ashev_core::sim::{Observer, Prepared};
use pyo3::exceptions::{PyKeyboardInterrupt, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};
use std::path::Path;

/// A Python callable as a sampled law.
pub struct PyLaw<'py> {
    f: Bound<'py, PyAny>,
    names: Vec<Bound<'py, PyString>>,
    /// The exception the last failed call raised.
    raised: Option<PyErr>,
}

impl<'py> PyLaw<'py> {
    /// `f` as a law; a `TypeError` naming the argument `law` if it is not callable.
    pub fn new(f: Bound<'py, PyAny>) -> PyResult<Self> {
        if !f.is_callable() {
            return Err(PyTypeError::new_err(format!(
                "law must be a callable law(t_s, state, road_m) returning four forces (N), got {}",
                f.get_type().name()?
            )));
        }
        let py = f.py();
        Ok(Self {
            names: STATE_NAMES.iter().map(|n| PyString::new(py, n)).collect(),
            f,
            raised: None,
        })
    }

    /// The failure `f` of a run with this law as the Python error to raise: a `KeyboardInterrupt`
    /// from the law as it is, else the run's error with the law's exception as its `__cause__`.
    pub fn raise_failure(&mut self, f: Failure) -> PyErr {
        let py = self.f.py();
        let raised = self.raised.take();
        if let Some(e) = &raised {
            if e.is_instance_of::<PyKeyboardInterrupt>(py) {
                return e.clone_ref(py);
            }
        }
        let err = f.into_py(py);
        if let Some(e) = raised {
            err.set_cause(py, Some(e));
        }
        err
    }

    fn call(&self, t_s: f64, states: &[f64; N_NAMED], road_m: &[f64; 4]) -> PyResult<CornerForces> {
        let py = self.f.py();
        let state = PyDict::new(py);
        for (n, v) in self.names.iter().zip(states) {
            state.set_item(n, *v)?;
        }
        let road = PyTuple::new(py, road_m)?;
        let out = self.f.call1((t_s, state, road))?;
        let forces: Vec<f64> = out.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "the law must return four numbers (forces fl, fr, rl, rr in N), got {}",
                out.get_type()
                    .name()
                    .map_or_else(|_| "?".to_string(), |n| n.to_string())
            ))
        })?;
        <CornerForces>::try_from(forces.as_slice()).map_err(|_| {
            PyTypeError::new_err(format!(
                "the law must return four forces (fl, fr, rl, rr, N), got {}",
                forces.len()
            ))
        })
    }
}

impl ExternalLaw for PyLaw<'_> {
    fn forces(
        &mut self,
        t_s: f64,
        states: &[f64; N_NAMED],
        road_m: &[f64; 4],
    ) -> Result<CornerForces, String> {
        self.call(t_s, states, road_m).map_err(|e| {
            let py = self.f.py();
            let kind = e
                .get_type(py)
                .name()
                .map_or_else(|_| "exception".to_string(), |n| n.to_string());
            let message = format!("{kind}: {}", e.value(py));
            self.raised = Some(e);
            message
        })
    }
}

/// One sweep task (a one-variant scenario as text, its file, the run's name) run with the Python law
/// `law` in place of its own: the metrics' values (None where the summary has none).
pub fn sweep_task(
    (text, path, name): &(String, String, String),
    metrics: &[String],
    law: Bound<'_, PyAny>,
) -> PyResult<Vec<Option<f64>>> {
    let py = law.py();
    let mut law = PyLaw::new(law)?;
    let s =
        guarded(None, || scenario::load_str(text, Path::new(path))).map_err(|f| f.into_py(py))?;
    let id = RunId {
        scenario: s.name.clone(),
        variant: name.clone(),
    };
    let obs = Observer {
        steps: None,
        cancel: None,
    };
    guarded(Some(&id), || {
        let p = Prepared::new(&s.name, &s.variants[0], &s.base_dir)?;
        let summary = p.run_with_law(&mut NullSink, obs, &mut law)?;
        Ok(metric_values(&summary, metrics))
    })
    .map_err(|f| law.raise_failure(f))
}
