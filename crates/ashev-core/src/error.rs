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
    /// The charge-sustaining search (`simulation.soc_balance`, docs/MODEL.md §11) found no run within its
    /// tolerance: the balanced fuel does not exist for this case, or not within the runs allowed.
    #[error("SOC not balanced after {runs} runs (tolerance {tolerance}): {ended}")]
    NotBalanced {
        /// Runs made.
        runs: u32,
        /// The tolerance asked for, |SOC_end - SOC_start|.
        tolerance: f64,
        /// How the search ended.
        ended: BalanceEnd,
    },
}

/// How a charge-sustaining search ended without a balance. Each pair is `[argument, SOC_end - SOC_start]`
/// of one run; `knob` names the argument searched (`SOC_start`, or ECMS's equivalence factor).
#[derive(Debug, Clone, PartialEq)]
pub enum BalanceEnd {
    /// The runs allowed (`limit` says by what) were used up; `last` is the last run's.
    OutOfRuns {
        /// The argument searched.
        knob: &'static str,
        /// The last run's `[argument, ΔSOC]`.
        last: [f64; 2],
        /// What set the number of runs (the setting, or the step budget).
        limit: String,
    },
    /// ΔSOC jumps across zero between `below` and `above` (less than the tolerance apart in the argument):
    /// no exact balance exists.
    Jump {
        /// The argument searched.
        knob: &'static str,
        /// `[argument, ΔSOC]` on the jump's lower side.
        below: [f64; 2],
        /// `[argument, ΔSOC]` on the jump's upper side.
        above: [f64; 2],
    },
    /// ΔSOC has one sign at both ends of the argument's allowed band.
    NoSignChange {
        /// The argument searched.
        knob: &'static str,
        /// `[argument, ΔSOC]` at the band's low end.
        low: [f64; 2],
        /// `[argument, ΔSOC]` at the band's high end.
        high: [f64; 2],
    },
}

impl fmt::Display for BalanceEnd {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BalanceEnd::OutOfRuns { knob, last, limit } => write!(
                f,
                "SOC_end - SOC_start = {} at {knob} = {}, the last run {limit} allows; raise it or the tolerance",
                last[1], last[0]
            ),
            BalanceEnd::Jump { knob, below, above } => write!(
                f,
                "SOC_end - SOC_start jumps across zero between {knob} = {} ({}) and {knob} = {} ({}): no start \
                 balances exactly (simulation.soc_balance.on_jump: nearest takes the side nearer zero)",
                below[0], below[1], above[0], above[1]
            ),
            BalanceEnd::NoSignChange { knob, low, high } => write!(
                f,
                "SOC_end - SOC_start has one sign over the whole allowed band of {knob}: {} at {knob} = {}, {} \
                 at {knob} = {}",
                low[1], low[0], high[1], high[0]
            ),
        }
    }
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
