//! What the user writes under `cycle:`: one kind and a repeat count, checked by [`CycleSpec::validate`].

use super::sample::{check_sample, SpeedColumn, MAX_SPEED_KMH, SPEED_COLUMNS};
use crate::check;
use crate::error::Invalid;
use crate::resources::{self, Resource, ResourceKind};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The keys naming a cycle's kind: `cycle:` holds exactly one of them, beside an optional `repeat`.
pub const CYCLE_KINDS: [&str; 4] = ["builtin", "constant", "csv", "samples"];

/// Most samples a cycle written in the scenario may hold (`cycle: {samples: ...}`): 10 h at 10 Hz
/// many times over; a longer measured cycle belongs in a CSV file.
pub const MAX_SAMPLES: usize = 1_000_000;

/// Largest allowed `repeat`.
pub const MAX_REPEAT: u32 = 1000;

/// Largest allowed constant-cycle speed, km/h.
pub const MAX_CONSTANT_SPEED_KMH: f64 = MAX_SPEED_KMH;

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
/// cycle: {samples: {time_s: [0, 10, 20], speed_kmh: [0, 30, 0]}}  # the same columns, in the scenario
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
    /// Samples written in the scenario (or set from arrays in Python).
    Samples(CycleSamples),
}

/// A cycle's samples written in the scenario: the columns of a cycle CSV, as lists of equal length
/// (at least 2, at most [`MAX_SAMPLES`]), checked sample by sample as a CSV's rows are.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CycleSamples {
    /// Sample times, s: the first 0, strictly increasing, at most 1e7.
    pub time_s: Vec<f64>,
    /// Speeds, km/h (exactly one of `speed_kmh`, `speed_m_per_s`, `speed_mph`), ≥ 0, at most 300 km/h.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_kmh: Option<Vec<f64>>,
    /// Speeds, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_m_per_s: Option<Vec<f64>>,
    /// Speeds, mph.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_mph: Option<Vec<f64>>,
}

impl CycleSamples {
    /// The one speed column given: its conversion to m/s and its values; else why not (field relative
    /// to `samples`).
    pub(super) fn speed(&self) -> Result<(SpeedColumn, &[f64]), Invalid> {
        let given: Vec<(SpeedColumn, &[f64])> =
            [&self.speed_kmh, &self.speed_m_per_s, &self.speed_mph]
                .into_iter()
                .zip(SPEED_COLUMNS)
                .filter_map(|(v, c)| v.as_deref().map(|v| (c, v)))
                .collect();
        match given.as_slice() {
            [one] => Ok(*one),
            _ => Err(Invalid::new(
                "speed_kmh",
                format!(
                    "needs exactly one of {}, got {}",
                    SPEED_COLUMNS.map(|c| c.0).join(", "),
                    given.len()
                ),
            )),
        }
    }

    /// Every sample checked as a cycle CSV's rows are; errors name the sample relative to `samples`,
    /// e.g. `speed_kmh[3]`.
    pub fn check(&self) -> Result<(), Invalid> {
        let (column, speed) = self.speed()?;
        let name = column.0;
        let n = self.time_s.len();
        if !(2..=MAX_SAMPLES).contains(&n) {
            return Err(Invalid::new(
                "time_s",
                format!("needs 2 to {MAX_SAMPLES} samples, got {n}"),
            ));
        }
        if speed.len() != n {
            return Err(Invalid::new(
                name,
                format!("needs as many samples as time_s ({n}), got {}", speed.len()),
            ));
        }
        let mut prev = None;
        for (i, (&t, &v)) in self.time_s.iter().zip(speed).enumerate() {
            check_sample(prev, t, v, column)
                .map_err(|(column, message)| Invalid::new(format!("{column}[{i}]"), message))?;
            prev = Some(t);
        }
        Ok(())
    }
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
    samples: Option<CycleSamples>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    repeat: Option<u32>,
}

impl TryFrom<RawCycleSpec> for CycleSpec {
    type Error = String;
    fn try_from(r: RawCycleSpec) -> std::result::Result<Self, String> {
        let repeat = r.repeat.unwrap_or(1);
        let kinds: Vec<(&str, CycleKind)> = [
            r.builtin.map(|n| ("builtin", CycleKind::Builtin(n))),
            r.constant.map(|c| {
                let (speed_kmh, duration_s) = (c.speed_kmh, c.duration_s);
                (
                    "constant",
                    CycleKind::Constant {
                        speed_kmh,
                        duration_s,
                    },
                )
            }),
            r.csv.map(|c| ("csv", CycleKind::Csv { path: c.path })),
            r.samples.map(|s| ("samples", CycleKind::Samples(s))),
        ]
        .into_iter()
        .flatten()
        .collect();
        let kind = crate::check::exactly_one("a cycle", "kind", &CYCLE_KINDS, kinds)
            .map_err(|e| format!("{e} (plus an optional `repeat`)"))?;
        Ok(CycleSpec { kind, repeat })
    }
}

impl From<CycleSpec> for RawCycleSpec {
    fn from(s: CycleSpec) -> Self {
        let mut r = RawCycleSpec {
            builtin: None,
            constant: None,
            csv: None,
            samples: None,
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
            CycleKind::Samples(samples) => r.samples = Some(samples),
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
            CycleKind::Samples(samples) => {
                samples.check().map_err(|e| e.within("samples"))?;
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
            CycleKind::Samples(samples) => format!(
                "{} samples over {} s",
                samples.time_s.len(),
                samples.time_s.last().copied().unwrap_or(0.0)
            ),
        };
        if self.repeat == 1 {
            base
        } else {
            format!("{base} × {}", self.repeat)
        }
    }
}
