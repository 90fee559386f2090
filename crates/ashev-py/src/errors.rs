//! The exception tree (`AshevError` ← `ScenarioError`, `SimulationError`) and the mapping of the core's
//! [`ashev_core::Error`] onto it.
//!
//! Work that runs without the GIL returns a [`Failure`] (plain Rust data); it becomes a Python exception
//! once the GIL is held again, with the structured fields of the core error as exception attributes.

use ashev_core::Error;
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

create_exception!(
    ashev,
    AshevError,
    PyException,
    "Base class of every error ashev raises on purpose.\n\n\
     Catch it to handle bad input and failed runs alike; its subclasses say which."
);
create_exception!(
    ashev,
    ScenarioError,
    AshevError,
    "Bad input: a scenario (or a file it names) that cannot be run as written.\n\n\
     Raised when a scenario file is missing, malformed or out of range, when `Scenario.set` is given a\n\
     value the scenario does not allow, or when a data file (drive cycle, road profile, map) is wrong.\n\
     The message names the file, the field and, where known, the line and column.\n\n\
     Attributes:\n\
         file: The file the mistake is in (str), or None.\n\
         field: Dotted path of the offending field, e.g. `vehicle.ride.sprung_mass_kg`, or None.\n\
         line: 1-based line in `file`, or None when unknown (always None after `Scenario.set`: the\n\
             edited scenario has no file of its own).\n\
         column: 1-based column in `file`, or None when unknown."
);
create_exception!(
    ashev,
    SimulationError,
    AshevError,
    "A run that was accepted as input but failed while running (e.g. the solution diverged).\n\n\
     Also raised, as a last resort, for an internal error (a bug in ashev) instead of a crash.\n\n\
     Attributes:\n\
         scenario: Name of the scenario whose run failed, or None.\n\
         variant: Name of the variant whose run failed, or None.\n\
         t_s: Simulated time of the failure in s, or None.\n\
         channel: The quantity that stopped being finite, or None."
);
create_exception!(
    ashev,
    ShadowedSettingWarning,
    pyo3::exceptions::PyUserWarning,
    "A setting was written that no run reads: every variant overrides it with its own value or its\n\
     suspension ignores it (e.g. a skyhook gain on a passive car).\n\n\
     Issued by `Scenario.set` (and `scenario[path] = value`) after the change was made and checked; the\n\
     message names the path and which variants override or ignore it. Turn it into an error with\n\
     `warnings.simplefilter(\"error\", ashev.ShadowedSettingWarning)`."
);

/// The attributes every instance of each exception class has (class-level defaults: None).
pub const SCENARIO_ATTRS: [&str; 4] = ["file", "field", "line", "column"];
/// See [`SCENARIO_ATTRS`].
pub const SIMULATION_ATTRS: [&str; 4] = ["scenario", "variant", "t_s", "channel"];

/// Which run a failure belongs to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunId {
    /// Scenario name.
    pub scenario: String,
    /// Variant name.
    pub variant: String,
}

/// An error produced away from the GIL, turned into a Python exception by [`Failure::into_py`]
/// (boxed: it travels in every `Result` of the run path).
#[derive(Debug)]
pub struct Failure(Box<FailureKind>);

/// What a [`Failure`] is.
#[derive(Debug)]
pub enum FailureKind {
    /// An error of the core.
    Core {
        /// The error.
        error: Error,
        /// The run it happened in, if it happened while running.
        at: Option<RunId>,
        /// The scenario was edited through `Scenario.set`: line and column refer to no file.
        edited: bool,
    },
    /// A Rust panic, caught before it could reach Python.
    Panic {
        /// The panic's message.
        message: String,
        /// The run it happened in, if known.
        at: Option<RunId>,
    },
}

impl Failure {
    /// A core error outside of any run.
    pub fn core(error: Error) -> Self {
        Failure(Box::new(FailureKind::Core {
            error,
            at: None,
            edited: false,
        }))
    }

    /// A panic caught in run `at`.
    pub fn panic(message: impl Into<String>, at: Option<RunId>) -> Self {
        Failure(Box::new(FailureKind::Panic {
            message: message.into(),
            at,
        }))
    }

    /// The same failure, from checking the edited text of the scenario file `scenario`: an error in
    /// that file has a line and column in no file (one in a vehicle file it names keeps its own).
    pub fn edited(mut self, scenario: &Path) -> Self {
        if let FailureKind::Core {
            error: Error::Scenario { path, .. },
            edited,
            ..
        } = self.0.as_mut()
        {
            *edited = path.as_path() == scenario;
        }
        self
    }

    /// A scenario error made here (not by the core): `field` in `file`.
    pub fn scenario(file: impl Into<PathBuf>, field: &str, message: impl Into<String>) -> Self {
        Failure::core(Error::Scenario {
            path: file.into(),
            line: None,
            column: None,
            field: field.to_string(),
            message: message.into(),
        })
    }

    /// Turn into the Python exception.
    pub fn into_py(self, py: Python<'_>) -> PyErr {
        match *self.0 {
            FailureKind::Core { error, at, edited } => core_error(py, &error, at.as_ref(), edited),
            FailureKind::Panic { message, at } => {
                let prefix = at
                    .as_ref()
                    .map(|a| format!("{} / {}: ", a.scenario, a.variant))
                    .unwrap_or_default();
                let err = SimulationError::new_err(format!(
                    "{prefix}internal error (a bug in ashev, please report it): {message}"
                ));
                set_run_attrs(py, &err, at.as_ref(), None, None);
                err
            }
        }
    }
}

fn set_opt_str(py: Python<'_>, err: &PyErr, name: &str, value: Option<String>) {
    let _ = err.value(py).setattr(name, value);
}

fn set_run_attrs(
    py: Python<'_>,
    err: &PyErr,
    at: Option<&RunId>,
    t_s: Option<f64>,
    channel: Option<String>,
) {
    set_opt_str(py, err, "scenario", at.map(|a| a.scenario.clone()));
    set_opt_str(py, err, "variant", at.map(|a| a.variant.clone()));
    let _ = err.value(py).setattr("t_s", t_s);
    set_opt_str(py, err, "channel", channel);
}

fn non_empty(s: &str) -> Option<String> {
    (!s.is_empty()).then(|| s.to_string())
}

fn core_error(py: Python<'_>, error: &Error, at: Option<&RunId>, edited: bool) -> PyErr {
    let prefix = at
        .map(|a| format!("{} / {}: ", a.scenario, a.variant))
        .unwrap_or_default();
    match error {
        Error::Scenario {
            path,
            line,
            column,
            field,
            message,
        } => {
            let (line, column) = if edited {
                (None, None)
            } else {
                (*line, *column)
            };
            let text = if edited {
                let field = if field.is_empty() {
                    String::new()
                } else {
                    format!("{field}: ")
                };
                format!("{prefix}{} (as edited): {field}{message}", path.display())
            } else {
                format!("{prefix}{error}")
            };
            let err = ScenarioError::new_err(text);
            set_opt_str(py, &err, "file", Some(path.display().to_string()));
            set_opt_str(py, &err, "field", non_empty(field));
            let _ = err.value(py).setattr("line", line);
            let _ = err.value(py).setattr("column", column);
            err
        }
        Error::Data { file, field, .. } => {
            let err = ScenarioError::new_err(format!("{prefix}{error}"));
            set_opt_str(py, &err, "file", non_empty(file));
            set_opt_str(py, &err, "field", non_empty(field));
            err
        }
        Error::Io { path, .. } => {
            // A file that cannot be read is bad input (most often: a path that does not exist).
            let err = ScenarioError::new_err(format!("{prefix}{error}"));
            set_opt_str(py, &err, "file", Some(path.display().to_string()));
            err
        }
        Error::Law { t_s, .. } => {
            let err = SimulationError::new_err(format!("{prefix}{error}"));
            set_run_attrs(py, &err, at, Some(*t_s), None);
            err
        }
        Error::Diverged { t_s, channel } => {
            let err = SimulationError::new_err(format!("{prefix}{error}"));
            set_run_attrs(py, &err, at, Some(*t_s), Some(channel.clone()));
            err
        }
        // `ashev_core::Error` may gain variants; anything else is a failed run.
        #[allow(unreachable_patterns)]
        other => {
            let err = SimulationError::new_err(format!("{prefix}{other}"));
            set_run_attrs(py, &err, at, None, None);
            err
        }
    }
}

/// Run `f`, turning a core error into a [`Failure`] for `at` and a panic into [`Failure::Panic`]: no
/// Rust panic reaches Python.
pub fn guarded<T>(at: Option<&RunId>, f: impl FnOnce() -> Result<T, Error>) -> Result<T, Failure> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(error)) => Err(Failure(Box::new(FailureKind::Core {
            error,
            at: at.cloned(),
            edited: false,
        }))),
        Err(payload) => {
            let message = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "panic with a non-text payload".to_string());
            Err(Failure::panic(message, at.cloned()))
        }
    }
}

/// Add the exception classes to the module, with every documented attribute defaulting to None.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let scenario = py.get_type::<ScenarioError>();
    for a in SCENARIO_ATTRS {
        scenario.setattr(a, py.None())?;
    }
    let simulation = py.get_type::<SimulationError>();
    for a in SIMULATION_ATTRS {
        simulation.setattr(a, py.None())?;
    }
    m.add("AshevError", py.get_type::<AshevError>())?;
    m.add("ScenarioError", scenario)?;
    m.add("SimulationError", simulation)?;
    m.add(
        "ShadowedSettingWarning",
        py.get_type::<ShadowedSettingWarning>(),
    )?;
    Ok(())
}
