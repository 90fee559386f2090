//! What the user writes under `cycle:`: one kind and a repeat count, checked by [`CycleSpec::validate`].

use crate::check;
use crate::error::Invalid;
use crate::resources::{self, Resource, ResourceKind};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The keys naming a cycle's kind: `cycle:` holds exactly one of them, beside an optional `repeat`.
pub const CYCLE_KINDS: [&str; 3] = ["builtin", "constant", "csv"];

/// Largest allowed `repeat`.
pub const MAX_REPEAT: u32 = 1000;

/// Largest allowed constant-cycle speed, km/h.
pub const MAX_CONSTANT_SPEED_KMH: f64 = 300.0;

/// Largest allowed constant-cycle duration, s (one day).
pub const MAX_CONSTANT_DURATION_S: f64 = 86_400.0;

pub(super) fn builtin(name: &str) -> Option<&'static Resource> {
    resources::find(ResourceKind::Cycle, name)
}

/// What the user writes under `cycle:` in a scenario.
///
/// YAML form: a mapping with exactly ONE key naming the kind:
///
/// ```yaml
/// cycle: {builtin: ece15}            # ece15, ece15_advisor, eudc, nedc, udds, hwfet
/// cycle: {constant: {speed_kmh: 80, duration_s: 195}}
/// cycle: {csv: {path: my_cycle.csv}} # columns time_s and speed_kmh, speed_m_per_s or speed_mph; '#' comments
/// ```
///
/// plus an optional sibling key in the same mapping, `repeat: 10` (default 1), to run the cycle N times back
/// to back. Deserialisation checks the shape only (unknown keys, exactly one kind); [`CycleSpec::validate`]
/// checks the values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(try_from = "RawCycleSpec", into = "RawCycleSpec")]
pub struct CycleSpec {
    /// Which cycle.
    pub kind: CycleKind,
    /// How many times to run it back to back (≥ 1).
    pub repeat: u32,
}

/// The kind of a [`CycleSpec`].
#[derive(Debug, Clone, PartialEq)]
pub enum CycleKind {
    /// A built-in cycle by name (see [`crate::resources`]).
    Builtin(String),
    /// Constant speed for a given time.
    Constant {
        /// Speed, km/h.
        speed_kmh: f64,
        /// Duration, s.
        duration_s: f64,
    },
    /// A user CSV file; a relative path is resolved against the scenario's folder.
    Csv {
        /// Path of the CSV file.
        path: PathBuf,
    },
}

impl Default for CycleSpec {
    /// One ECE-15 (the paper's "ECE").
    fn default() -> Self {
        Self {
            kind: CycleKind::Builtin("ece15".to_string()),
            repeat: 1,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
struct ConstantSpec {
    speed_kmh: f64,
    duration_s: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
struct CsvCycleSpec {
    path: PathBuf,
}

/// The YAML shape of [`CycleSpec`] (serde_yaml 0.9 cannot read externally tagged enums written as maps).
#[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
struct RawCycleSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    builtin: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    constant: Option<ConstantSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    csv: Option<CsvCycleSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    repeat: Option<u32>,
}

impl TryFrom<RawCycleSpec> for CycleSpec {
    type Error = String;
    fn try_from(r: RawCycleSpec) -> std::result::Result<Self, String> {
        let mut given = Vec::new();
        if r.builtin.is_some() {
            given.push("builtin");
        }
        if r.constant.is_some() {
            given.push("constant");
        }
        if r.csv.is_some() {
            given.push("csv");
        }
        let repeat = r.repeat.unwrap_or(1);
        let kind = match (r.builtin, r.constant, r.csv) {
            (Some(name), None, None) => CycleKind::Builtin(name),
            (None, Some(c), None) => CycleKind::Constant {
                speed_kmh: c.speed_kmh,
                duration_s: c.duration_s,
            },
            (None, None, Some(c)) => CycleKind::Csv { path: c.path },
            _ => {
                let got = if given.is_empty() {
                    "none".to_string()
                } else {
                    given.join(" and ")
                };
                let keys = CYCLE_KINDS.map(|k| format!("`{k}`")).join(", ");
                return Err(format!(
                    "a cycle needs exactly one of the keys {keys} (plus an optional `repeat`), got {got}"
                ));
            }
        };
        Ok(CycleSpec { kind, repeat })
    }
}

impl From<CycleSpec> for RawCycleSpec {
    fn from(s: CycleSpec) -> Self {
        let mut r = RawCycleSpec {
            builtin: None,
            constant: None,
            csv: None,
            repeat: (s.repeat != 1).then_some(s.repeat),
        };
        match s.kind {
            CycleKind::Builtin(name) => r.builtin = Some(name),
            CycleKind::Constant {
                speed_kmh,
                duration_s,
            } => {
                r.constant = Some(ConstantSpec {
                    speed_kmh,
                    duration_s,
                })
            }
            CycleKind::Csv { path } => r.csv = Some(CsvCycleSpec { path }),
        }
        r
    }
}

impl CycleSpec {
    /// One run of a built-in cycle (the name is checked by [`CycleSpec::validate`]).
    pub fn builtin(name: &str) -> Self {
        Self {
            kind: CycleKind::Builtin(name.to_string()),
            repeat: 1,
        }
    }

    /// One run at constant speed.
    pub fn constant(speed_kmh: f64, duration_s: f64) -> Self {
        Self {
            kind: CycleKind::Constant {
                speed_kmh,
                duration_s,
            },
            repeat: 1,
        }
    }

    /// Range checks; [`Invalid::field`] is a dotted path relative to the `cycle` mapping, e.g.
    /// `constant.speed_kmh`, `builtin` (unknown name: the message lists the allowed names), `repeat`.
    pub fn validate(&self) -> Result<(), Invalid> {
        match &self.kind {
            CycleKind::Builtin(name) => {
                if builtin(name).is_none() {
                    return Err(Invalid::new(
                        "builtin",
                        format!(
                            "unknown built-in cycle `{name}`; allowed: {}",
                            resources::names(ResourceKind::Cycle)
                        ),
                    ));
                }
            }
            CycleKind::Constant {
                speed_kmh,
                duration_s,
            } => {
                check::in_range(
                    "constant.speed_kmh",
                    *speed_kmh,
                    0.0,
                    MAX_CONSTANT_SPEED_KMH,
                    "km/h",
                )?;
                check::in_range_open_low(
                    "constant.duration_s",
                    *duration_s,
                    0.0,
                    MAX_CONSTANT_DURATION_S,
                    "s",
                )?;
            }
            CycleKind::Csv { path } => {
                if path.as_os_str().is_empty() {
                    return Err(Invalid::new(
                        "csv.path",
                        "must name a CSV file, got an empty path",
                    ));
                }
            }
        }
        if self.repeat < 1 || self.repeat > MAX_REPEAT {
            return Err(Invalid::new(
                "repeat",
                format!(
                    "must be an integer in [1, {MAX_REPEAT}], got {}",
                    self.repeat
                ),
            ));
        }
        Ok(())
    }

    /// Short name for tables, e.g. `ECE-15`, `constant 80 km/h for 195 s`, `UDDS × 3`.
    pub fn describe(&self) -> String {
        let base = match &self.kind {
            CycleKind::Builtin(name) => match builtin(name) {
                Some(r) => r.label.to_string(),
                None => name.clone(),
            },
            CycleKind::Constant {
                speed_kmh,
                duration_s,
            } => format!("constant {speed_kmh} km/h for {duration_s} s"),
            CycleKind::Csv { path } => format!("CSV {}", path.display()),
        };
        if self.repeat == 1 {
            base
        } else {
            format!("{base} × {}", self.repeat)
        }
    }
}
