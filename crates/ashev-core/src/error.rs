//! The core's one error type. Every variant carries the data a user needs to find and fix the cause:
//! the file, the field (a dotted path such as `vehicle.sprung_mass_kg` or `variants[2].road.bumps.height_m`),
//! the line and column where known, and what values are allowed.

use std::fmt;
use std::path::PathBuf;

/// Everything that can go wrong in `ashev-core`.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scenario file (or a file it names) holds something that is not allowed.
    #[error("{}: {}{message}", location(path, *line, *column), field_prefix(field))]
    Scenario {
        /// The scenario file.
        path: PathBuf,
        /// 1-based line of the offending key or value, where it could be found.
        line: Option<usize>,
        /// 1-based column of the offending key or value, where it could be found.
        column: Option<usize>,
        /// Dotted path of the field, e.g. `vehicle.sprung_mass_kg`.
        field: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A data file (drive cycle, road profile, component map) is malformed or out of range.
    #[error("{file}: {field}: {message}")]
    Data {
        /// The file (or built-in resource name) the data came from.
        file: String,
        /// The field, column or row that is wrong.
        field: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A function of the library was called with an argument outside what it accepts (API misuse, not
    /// a file's content).
    #[error("argument `{name}` = {value}: {allowed}")]
    Argument {
        /// The argument's name, e.g. `dt_s`.
        name: String,
        /// The value given, as text.
        value: String,
        /// What is allowed, e.g. `must be in (0, inf) s`.
        allowed: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The numerical solution left the finite numbers: the step is too large or the model is unstable.
    #[error("simulation diverged at t = {t_s} s: {channel} is not finite")]
    Diverged {
        /// Simulated time of the first non-finite value, s.
        t_s: f64,
        /// The quantity that became non-finite.
        channel: String,
    },
    /// A sampled control law written outside the core (e.g. in Python) failed: it raised, or returned
    /// forces that are not four finite numbers; the run stops at the control period's start.
    #[error("the control law failed at t = {t_s} s: {message}")]
    Law {
        /// Simulated time of the call that failed (the start of its control period), s.
        t_s: f64,
        /// The law's own message.
        message: String,
    },
    /// The run was stopped from outside (its [`Observer`](crate::sim::Observer)'s cancel flag: Ctrl-C
    /// in Python) before it finished; nothing of it is kept.
    #[error("run cancelled at t = {t_s} s")]
    Cancelled {
        /// Simulated time at which the run stopped, s.
        t_s: f64,
    },
    /// The zero-ΔSOC iteration (`simulation.soc_balance`) did not bring the SOC change within its
    /// tolerance in the runs it was allowed: the balanced fuel does not exist for this case.
    #[error("SOC not balanced after {runs} runs: SOC_end - SOC_start = {delta_soc} at SOC_start = {soc_initial} (tolerance {tolerance}); raise simulation.soc_balance.max_runs or the tolerance")]
    NotBalanced {
        /// Runs made.
        runs: u32,
        /// SOC_end - SOC_start of the last run.
        delta_soc: f64,
        /// The initial SOC of the last run.
        soc_initial: f64,
        /// The tolerance asked for.
        tolerance: f64,
    },
}

fn field_prefix(field: &str) -> String {
    if field.is_empty() {
        String::new()
    } else {
        format!("{field}: ")
    }
}

fn location(path: &std::path::Path, line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!("{}:{l}:{c}", path.display()),
        (Some(l), None) => format!("{}:{l}", path.display()),
        _ => path.display().to_string(),
    }
}

impl Error {
    /// For `map_err`: an I/O error on `path` as [`Error::Io`].
    pub fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
        move |source| Error::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    /// An [`Error::Argument`] for `name` = `value`.
    pub fn argument(name: &str, value: impl fmt::Display, allowed: impl Into<String>) -> Self {
        Error::Argument {
            name: name.to_string(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// Result with the core's error.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A value that failed a check, before it is known which file it came from.
///
/// `field` is relative to the object that was checked (e.g. `height_m`); callers that know more of the
/// path prepend it with [`Invalid::within`]. The scenario loader turns it into [`Error::Scenario`] with the
/// line and column of the field.
#[derive(Debug, Clone, PartialEq)]
pub struct Invalid {
    /// Dotted path of the field relative to the checked object.
    pub field: String,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl Invalid {
    /// A new check failure for `field`.
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            message: message.into(),
        }
    }

    /// Prefix the field path with `parent` (`parent.field`, or `parent[3]` style if `field` starts with `[`).
    pub fn within(mut self, parent: &str) -> Self {
        self.field = join_field(parent, &self.field);
        self
    }

    /// This failure as a data-file error for `file`.
    pub fn in_file(self, file: impl Into<String>) -> Error {
        Error::Data {
            file: file.into(),
            field: self.field,
            message: self.message,
        }
    }
}

impl fmt::Display for Invalid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

/// Join two parts of a dotted field path.
pub fn join_field(parent: &str, field: &str) -> String {
    if parent.is_empty() {
        field.to_string()
    } else if field.is_empty() {
        parent.to_string()
    } else if field.starts_with('[') {
        format!("{parent}{field}")
    } else {
        format!("{parent}.{field}")
    }
}
