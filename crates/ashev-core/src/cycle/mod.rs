//! Drive cycles: the vehicle speed the powertrain must follow and the distance that drives the road input.
//!
//! A [`CycleSpec`] is what the user writes under `cycle:` in a scenario; [`DriveCycle::build`] turns it into
//! a [`DriveCycle`], a speed that is piecewise linear in time between samples. The distance x(t) = ∫v dt is
//! the exact integral of that polyline (quadratic within a segment), so the road seen by the wheels is
//! consistent with the speed to rounding error, however small the simulation step.
//!
//! Built-in cycles ship as CSV files in `maps/cycles/` (embedded at compile time, parsed on demand):
//! `ece15` is built from the official UN ECE R83 breakpoints; `ece15_advisor`, `eudc`, `nedc`, `udds` and
//! `hwfet` are NREL ADVISOR 2003's cycles, stored in mph as ADVISOR stores them and converted with
//! km/h = mph × 1.609344 on load. `maps/cycles/convert_advisor.py` reproduces the files from the reference
//! extracts.
//!
//! CSV cycles (built-in and user): `#` comment lines, a header row naming the columns, then one sample per
//! line. Required: `time_s` (s, starting at 0, strictly increasing) and exactly one speed column,
//! `speed_kmh`, `speed_m_per_s` or `speed_mph` (finite, ≥ 0). Other columns are ignored.

use crate::check;
use crate::error::{Error, Invalid, Result};
use crate::resources::{self, Resource, ResourceKind};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

pub use crate::units::{KMH_PER_MPH, KMH_PER_M_PER_S};

/// Largest allowed `repeat`.
pub const MAX_REPEAT: u32 = 1000;

/// Largest allowed constant-cycle speed, km/h.
pub const MAX_CONSTANT_SPEED_KMH: f64 = 300.0;

/// Largest allowed constant-cycle duration, s (one day).
pub const MAX_CONSTANT_DURATION_S: f64 = 86_400.0;

fn builtin(name: &str) -> Option<&'static Resource> {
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ConstantSpec {
    speed_kmh: f64,
    duration_s: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CsvCycleSpec {
    path: PathBuf,
}

/// The YAML shape of [`CycleSpec`] (serde_yaml 0.9 cannot read externally tagged enums written as maps).
#[derive(Debug, Clone, Serialize, Deserialize)]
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
                return Err(format!(
                    "a cycle needs exactly one of the keys `builtin`, `constant`, `csv` \
                     (plus an optional `repeat`), got {got}"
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

/// Where the last query of a [`DriveCycle`] was (its segment), so that a run's queries at increasing times
/// ([`DriveCycle::distance_m_from`], [`DriveCycle::speed_m_per_s_from`]) skip the binary search. Any cursor
/// gives the same values; a good one only gives them sooner.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Cursor {
    segment: usize,
}

/// A drive cycle: speed piecewise linear in time between samples, starting at t = 0.
///
/// Before t = 0 and after the end the vehicle stands still (speed and acceleration 0; distance 0 before,
/// the total after). All queries are O(log n) binary searches with no allocation; a NaN time gives NaN.
#[derive(Debug, Clone)]
pub struct DriveCycle {
    name: String,
    time_s: Vec<f64>,
    speed_m_per_s: Vec<f64>,
    /// Slope of segment `i` (from sample `i` to `i + 1`), m/s²; one fewer than samples.
    accel_m_per_s2: Vec<f64>,
    /// Distance travelled at sample `i`, m (exact integral of the polyline).
    distance_m: Vec<f64>,
}

impl DriveCycle {
    /// Build from a checked spec; `base_dir` resolves relative CSV paths.
    ///
    /// A malformed CSV gives [`Error::Data`] naming the file, the line and the column; a missing or
    /// unreadable file gives [`Error::Io`]. The spec is validated again here (an invalid one gives
    /// [`Error::Data`] with file `scenario` and a field such as `cycle.builtin`).
    pub fn build(spec: &CycleSpec, base_dir: &Path) -> Result<DriveCycle> {
        spec.validate()
            .map_err(|e| e.within("cycle").in_file("scenario"))?;
        let name = spec.describe();
        let (source, base) = match &spec.kind {
            CycleKind::Builtin(id) => {
                let text = builtin(id).map(|r| r.text).ok_or_else(|| {
                    Invalid::new("builtin", format!("unknown built-in cycle `{id}`"))
                        .in_file("scenario")
                })?;
                let file = format!("built-in cycle {id} (maps/cycles/{id}.csv)");
                let (t, v) = parse_csv(text, &file)?;
                let c = DriveCycle::from_samples(&name, t, v).map_err(|e| e.in_file(&file))?;
                (file, c)
            }
            CycleKind::Constant {
                speed_kmh,
                duration_s,
            } => {
                let v = speed_kmh / KMH_PER_M_PER_S;
                let c = DriveCycle::from_samples(&name, vec![0.0, *duration_s], vec![v, v])
                    .map_err(|e| e.within("cycle.constant").in_file("scenario"))?;
                ("scenario".to_string(), c)
            }
            CycleKind::Csv { path } => {
                let full = if path.is_absolute() {
                    path.clone()
                } else {
                    base_dir.join(path)
                };
                let text = std::fs::read_to_string(&full).map_err(|source| Error::Io {
                    path: full.clone(),
                    source,
                })?;
                let file = full.display().to_string();
                let (t, v) = parse_csv(&text, &file)?;
                let c = DriveCycle::from_samples(&name, t, v).map_err(|e| e.in_file(&file))?;
                (file, c)
            }
        };
        base.repeated(spec.repeat).map_err(|e| e.in_file(source))
    }

    /// From samples: `time_s` strictly increasing from exactly 0, at least two samples, speeds in m/s,
    /// finite and ≥ 0. Errors name the offending sample, e.g. `time_s[3]`.
    pub fn from_samples(
        name: &str,
        time_s: Vec<f64>,
        speed_m_per_s: Vec<f64>,
    ) -> Result<DriveCycle, Invalid> {
        if time_s.len() < 2 {
            return Err(Invalid::new(
                "time_s",
                format!("needs at least 2 samples, got {}", time_s.len()),
            ));
        }
        if speed_m_per_s.len() != time_s.len() {
            return Err(Invalid::new(
                "speed_m_per_s",
                format!(
                    "must have as many samples as time_s ({}), got {}",
                    time_s.len(),
                    speed_m_per_s.len()
                ),
            ));
        }
        if time_s[0] != 0.0 {
            return Err(Invalid::new(
                "time_s[0]",
                format!("the cycle must start at 0 s, got {}", time_s[0]),
            ));
        }
        for i in 1..time_s.len() {
            let (a, b) = (time_s[i - 1], time_s[i]);
            // `a` is finite (checked in the previous round); `is_finite` catches NaN in `b`.
            if !b.is_finite() || b <= a {
                return Err(Invalid::new(
                    format!("time_s[{i}]"),
                    format!("time must be finite and strictly increasing, but {b} s follows {a} s"),
                ));
            }
        }
        for (i, v) in speed_m_per_s.iter().enumerate() {
            check::non_negative(&format!("speed_m_per_s[{i}]"), *v, "m/s")?;
        }
        let n = time_s.len();
        let mut accel = Vec::with_capacity(n - 1);
        let mut dist = Vec::with_capacity(n);
        dist.push(0.0);
        for i in 0..n - 1 {
            let dt = time_s[i + 1] - time_s[i];
            let a = (speed_m_per_s[i + 1] - speed_m_per_s[i]) / dt;
            let d = dist[i] + 0.5 * (speed_m_per_s[i] + speed_m_per_s[i + 1]) * dt;
            if !a.is_finite() || !d.is_finite() {
                return Err(Invalid::new(
                    format!("speed_m_per_s[{}]", i + 1),
                    format!(
                        "acceleration or distance is not finite between {} s and {} s",
                        time_s[i],
                        time_s[i + 1]
                    ),
                ));
            }
            accel.push(a);
            dist.push(d);
        }
        Ok(DriveCycle {
            name: name.to_string(),
            time_s,
            speed_m_per_s,
            accel_m_per_s2: accel,
            distance_m: dist,
        })
    }

    /// This cycle run `n` times back to back (`n` ≥ 1). The joint sample is shared, so the cycle must end at
    /// the speed it starts with (all built-ins start and end at rest). Errors have field `repeat`.
    fn repeated(self, n: u32) -> Result<DriveCycle, Invalid> {
        if n <= 1 {
            return Ok(self);
        }
        let first = self.speed_m_per_s[0];
        let last = self.speed_m_per_s[self.speed_m_per_s.len() - 1];
        if first != last {
            return Err(Invalid::new(
                "repeat",
                format!(
                    "the cycle starts at {} km/h but ends at {} km/h; it can only be repeated if both are equal",
                    first * KMH_PER_M_PER_S,
                    last * KMH_PER_M_PER_S
                ),
            ));
        }
        let m = self.time_s.len();
        let period_s = self.duration_s();
        let total = (m - 1) * n as usize + 1;
        let mut t = Vec::with_capacity(total);
        let mut v = Vec::with_capacity(total);
        t.extend_from_slice(&self.time_s);
        v.extend_from_slice(&self.speed_m_per_s);
        for k in 1..n {
            let offset_s = f64::from(k) * period_s;
            t.extend(self.time_s[1..].iter().map(|x| x + offset_s));
            v.extend_from_slice(&self.speed_m_per_s[1..]);
        }
        DriveCycle::from_samples(&self.name, t, v).map_err(|e| {
            Invalid::new(
                "repeat",
                format!("repeating the cycle {n} times failed: {e}"),
            )
        })
    }

    /// Display name, e.g. `ECE-15` or `UDDS × 3`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Duration, s (time of the last sample).
    pub fn duration_s(&self) -> f64 {
        self.time_s[self.time_s.len() - 1]
    }

    /// Distance over the whole cycle, m.
    pub fn total_distance_m(&self) -> f64 {
        self.distance_m[self.distance_m.len() - 1]
    }

    /// Highest sample speed, m/s.
    pub fn max_speed_m_per_s(&self) -> f64 {
        self.speed_m_per_s.iter().copied().fold(0.0, f64::max)
    }

    /// Index of the segment that starts at or before `t_s`, for `0 <= t_s < duration`.
    #[inline]
    fn segment(&self, t_s: f64) -> usize {
        let p = self.time_s.partition_point(|&a| a <= t_s);
        p.saturating_sub(1).min(self.time_s.len() - 2)
    }

    /// As [`DriveCycle::segment`], starting from the cursor's segment or the next one (a run's queries
    /// move forward in small steps), else searching; the same index either way, since exactly one segment
    /// holds `t_s`.
    #[inline]
    fn segment_from(&self, t_s: f64, cursor: &mut Cursor) -> usize {
        let t = &self.time_s;
        let h = cursor.segment;
        let i = if h + 1 < t.len() && t[h] <= t_s && t_s < t[h + 1] {
            h
        } else if h + 2 < t.len() && t[h + 1] <= t_s && t_s < t[h + 2] {
            h + 1
        } else {
            self.segment(t_s)
        };
        cursor.segment = i;
        i
    }

    /// Speed at `t_s`, m/s: linear between samples, 0 before the start and after the end.
    #[inline]
    pub fn speed_m_per_s(&self, t_s: f64) -> f64 {
        self.speed_with(t_s, |c, t| c.segment(t))
    }

    /// As [`DriveCycle::speed_m_per_s`] (the same value), finding the segment from `cursor` first: O(1)
    /// for queries at increasing times.
    #[inline]
    pub fn speed_m_per_s_from(&self, t_s: f64, cursor: &mut Cursor) -> f64 {
        self.speed_with(t_s, |c, t| c.segment_from(t, cursor))
    }

    #[inline]
    fn speed_with(&self, t_s: f64, segment: impl FnOnce(&Self, f64) -> usize) -> f64 {
        if t_s.is_nan() {
            return f64::NAN;
        }
        let end = self.duration_s();
        if t_s < 0.0 || t_s > end {
            return 0.0;
        }
        if t_s == end {
            return self.speed_m_per_s[self.speed_m_per_s.len() - 1];
        }
        let i = segment(self, t_s);
        self.speed_m_per_s[i] + self.accel_m_per_s2[i] * (t_s - self.time_s[i])
    }

    /// Acceleration at `t_s`, m/s²: the slope of the segment that starts at or before `t_s` (forward-looking
    /// at breakpoints); 0 before the start and from the end on.
    #[inline]
    pub fn accel_m_per_s2(&self, t_s: f64) -> f64 {
        if t_s.is_nan() {
            return f64::NAN;
        }
        if t_s < 0.0 || t_s >= self.duration_s() {
            return 0.0;
        }
        self.accel_m_per_s2[self.segment(t_s)]
    }

    /// Distance travelled at `t_s`, m: the exact integral of the piecewise-linear speed (cumulative distance
    /// at the samples plus the quadratic within the segment); 0 before the start, the total after the end.
    #[inline]
    pub fn distance_m(&self, t_s: f64) -> f64 {
        self.distance_with(t_s, |c, t| c.segment(t))
    }

    /// As [`DriveCycle::distance_m`] (the same value), finding the segment from `cursor` first: O(1) for
    /// queries at increasing times.
    #[inline]
    pub fn distance_m_from(&self, t_s: f64, cursor: &mut Cursor) -> f64 {
        self.distance_with(t_s, |c, t| c.segment_from(t, cursor))
    }

    #[inline]
    fn distance_with(&self, t_s: f64, segment: impl FnOnce(&Self, f64) -> usize) -> f64 {
        if t_s.is_nan() {
            return f64::NAN;
        }
        if t_s <= 0.0 {
            return 0.0;
        }
        if t_s >= self.duration_s() {
            return self.total_distance_m();
        }
        let i = segment(self, t_s);
        let tau = t_s - self.time_s[i];
        self.distance_m[i] + tau * (self.speed_m_per_s[i] + 0.5 * self.accel_m_per_s2[i] * tau)
    }

    /// Sample times, s (for output and the powertrain).
    pub fn time_s(&self) -> &[f64] {
        &self.time_s
    }

    /// Sample speeds, m/s, one per entry of [`DriveCycle::time_s`].
    pub fn speed_samples_m_per_s(&self) -> &[f64] {
        &self.speed_m_per_s
    }

    /// Cumulative distance at each sample, m, one per entry of [`DriveCycle::time_s`].
    pub fn distance_samples_m(&self) -> &[f64] {
        &self.distance_m
    }
}

/// Allowed speed columns (see [`to_m_per_s`] for the conversion).
const SPEED_COLUMNS: [&str; 3] = ["speed_kmh", "speed_m_per_s", "speed_mph"];

/// Speed in m/s from a value in the column `SPEED_COLUMNS[col]`.
#[inline]
fn to_m_per_s(col: usize, value: f64) -> f64 {
    match col {
        0 => value / KMH_PER_M_PER_S,
        1 => value,
        // via km/h so that the km/h value is exactly mph × 1.609344
        _ => value * KMH_PER_MPH / KMH_PER_M_PER_S,
    }
}

/// Parse a cycle CSV into (time s, speed m/s), checking every row. `file` names the source in errors.
fn parse_csv(text: &str, file: &str) -> Result<(Vec<f64>, Vec<f64>)> {
    let data_err = |field: String, message: String| Error::Data {
        file: file.to_string(),
        field,
        message,
    };
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .has_headers(true)
        .from_reader(text.as_bytes());
    let headers = rdr
        .headers()
        .map_err(|e| data_err("header".into(), format!("cannot read the header row: {e}")))?
        .clone();
    let time_col = headers.iter().position(|h| h == "time_s").ok_or_else(|| {
        data_err(
            "header".into(),
            format!(
                "needs a `time_s` column; found columns: {}",
                headers.iter().collect::<Vec<_>>().join(", ")
            ),
        )
    })?;
    let allowed = SPEED_COLUMNS.join(", ");
    let speed_cols: Vec<(usize, usize)> = headers
        .iter()
        .enumerate()
        .filter_map(|(i, h)| SPEED_COLUMNS.iter().position(|n| *n == h).map(|k| (i, k)))
        .collect();
    let (speed_col, speed_kind) = match speed_cols.as_slice() {
        [one] => *one,
        [] => {
            return Err(data_err(
                "header".into(),
                format!(
                    "needs one speed column ({allowed}); found columns: {}",
                    headers.iter().collect::<Vec<_>>().join(", ")
                ),
            ))
        }
        _ => {
            return Err(data_err(
                "header".into(),
                format!("needs exactly one speed column ({allowed}), found several"),
            ))
        }
    };
    let speed_name = SPEED_COLUMNS[speed_kind];

    let mut t_s: Vec<f64> = Vec::new();
    let mut v_m_per_s: Vec<f64> = Vec::new();
    for rec in rdr.records() {
        let rec = rec.map_err(|e| {
            let field = match e.position() {
                Some(p) => format!("line {}", p.line()),
                None => "row".to_string(),
            };
            data_err(field, format!("malformed CSV row: {e}"))
        })?;
        let line = rec.position().map(|p| p.line()).unwrap_or(0);
        let num = |col: usize, name: &str| -> Result<f64> {
            let s = rec.get(col).unwrap_or("");
            let x: f64 = s.parse().map_err(|_| {
                data_err(
                    format!("line {line}, column {name}"),
                    format!("`{s}` is not a number"),
                )
            })?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(data_err(
                    format!("line {line}, column {name}"),
                    format!("must be a finite number, got {s}"),
                ))
            }
        };
        let t = num(time_col, "time_s")?;
        let v = num(speed_col, speed_name)?;
        match t_s.last() {
            None if t != 0.0 => {
                return Err(data_err(
                    format!("line {line}, column time_s"),
                    format!("the first sample must be at 0 s, got {t}"),
                ))
            }
            Some(&prev) if t <= prev => {
                return Err(data_err(
                    format!("line {line}, column time_s"),
                    format!("time must be strictly increasing, but {t} s follows {prev} s"),
                ))
            }
            _ => {}
        }
        if v < 0.0 {
            return Err(data_err(
                format!("line {line}, column {speed_name}"),
                format!("speed must be >= 0, got {v}"),
            ));
        }
        t_s.push(t);
        v_m_per_s.push(to_m_per_s(speed_kind, v));
    }
    if t_s.len() < 2 {
        return Err(data_err(
            "rows".into(),
            format!("needs at least 2 samples, got {}", t_s.len()),
        ));
    }
    Ok((t_s, v_m_per_s))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The built-in cycles as `(name, description)`.
    fn builtin_cycles() -> Vec<(&'static str, String)> {
        resources::of_kind(ResourceKind::Cycle)
            .map(|r| (r.name, r.description()))
            .collect()
    }

    const KMH: f64 = 1.0 / 3.6;

    fn builtin(name: &str) -> DriveCycle {
        DriveCycle::build(&CycleSpec::builtin(name), Path::new(".")).unwrap()
    }

    fn kmh_at(c: &DriveCycle, t: f64) -> f64 {
        c.speed_m_per_s(t) * 3.6
    }

    /// A unique scratch file for a test (no tempfile dev-dependency).
    fn scratch(name: &str, text: &str) -> (PathBuf, PathBuf) {
        let dir = std::env::temp_dir().join(format!("ashev_cycle_{}_{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join(format!("{name}.csv"));
        std::fs::write(&file, text).unwrap();
        (dir, file)
    }

    fn csv_spec(file: &str) -> CycleSpec {
        CycleSpec {
            kind: CycleKind::Csv { path: file.into() },
            repeat: 1,
        }
    }

    // ---- built-ins ----------------------------------------------------------------------------------

    #[test]
    fn every_builtin_parses_and_is_listed() {
        assert_eq!(builtin_cycles().len(), 6);
        for (name, desc) in builtin_cycles() {
            assert!(!desc.is_empty());
            let spec = CycleSpec::builtin(name);
            spec.validate().unwrap();
            let c = builtin(name);
            assert_eq!(c.time_s().len(), c.speed_samples_m_per_s().len());
            assert_eq!(c.time_s()[0], 0.0);
            assert_eq!(c.speed_samples_m_per_s()[0], 0.0, "{name} starts at rest");
            assert_eq!(
                *c.speed_samples_m_per_s().last().unwrap(),
                0.0,
                "{name} ends at rest"
            );
            // all built-ins are sampled at 1 s
            for (i, t) in c.time_s().iter().enumerate() {
                assert_eq!(*t, i as f64, "{name}");
            }
            assert_eq!(c.name(), spec.describe());
        }
    }

    /// Official R83 breakpoints (t s, km/h), typed from /work/shared/reference/cycles/README.md.
    const R83: [(f64, f64); 26] = [
        (0., 0.),
        (11., 0.),
        (15., 15.),
        (23., 15.),
        (25., 10.),
        (28., 0.),
        (49., 0.),
        (54., 15.),
        (56., 15.),
        (61., 32.),
        (85., 32.),
        (93., 10.),
        (96., 0.),
        (117., 0.),
        (122., 15.),
        (124., 15.),
        (133., 35.),
        (135., 35.),
        (143., 50.),
        (155., 50.),
        (163., 35.),
        (176., 35.),
        (178., 35.),
        (185., 10.),
        (188., 0.),
        (195., 0.),
    ];

    #[test]
    fn ece15_matches_r83_breakpoints() {
        let c = builtin("ece15");
        assert_eq!(c.name(), "ECE-15");
        assert_eq!(c.duration_s(), 195.0);
        assert_eq!(c.time_s().len(), 196);
        // README: distance 1.0183 km
        assert!(
            (c.total_distance_m() - 1018.3).abs() <= 0.5,
            "{}",
            c.total_distance_m()
        );
        // exact value from the breakpoints: 3666 km/h·s = 3666/3.6 m
        assert!((c.total_distance_m() - 3666.0 / 3.6).abs() < 1e-9);
        assert!((c.max_speed_m_per_s() * 3.6 - 50.0).abs() < 1e-12);
        for (t, v) in R83 {
            assert!(
                (kmh_at(&c, t) - v).abs() < 1e-9,
                "t = {t}: {} != {v}",
                kmh_at(&c, t)
            );
        }
        assert!((kmh_at(&c, 61.0) - 32.0).abs() < 1e-12);
        assert!((kmh_at(&c, 143.0) - 50.0).abs() < 1e-12);
        // between breakpoints: linear, e.g. halfway through the 35 -> 10 km/h ramp (178 -> 185 s)
        assert!((kmh_at(&c, 181.5) - 22.5).abs() < 1e-9);
        // 25 -> 28 s, 10 -> 0 km/h: at 26 s 20/3 km/h (not the 4-decimal 6.6667)
        assert!((kmh_at(&c, 26.0) - 20.0 / 3.0).abs() < 1e-12);
        // the whole polyline agrees with the breakpoints at every 0.25 s
        for k in 0..=(195 * 4) {
            let t = k as f64 * 0.25;
            let j = R83
                .iter()
                .rposition(|(tb, _)| *tb <= t)
                .unwrap()
                .min(R83.len() - 2);
            let ((t0, v0), (t1, v1)) = (R83[j], R83[j + 1]);
            let expect = v0 + (v1 - v0) * (t - t0) / (t1 - t0);
            assert!((kmh_at(&c, t) - expect).abs() < 1e-9, "t = {t}");
        }
    }

    #[test]
    fn ece15_acceleration_is_forward_looking() {
        let c = builtin("ece15");
        let a = 15.0 * KMH / 4.0; // 0 -> 15 km/h in 11..15 s
        assert_eq!(c.accel_m_per_s2(10.999), 0.0);
        assert!((c.accel_m_per_s2(11.0) - a).abs() < 1e-12);
        assert!((c.accel_m_per_s2(14.5) - a).abs() < 1e-12);
        assert_eq!(c.accel_m_per_s2(15.0), 0.0); // the cruise that starts at 15 s
        assert!((c.accel_m_per_s2(23.0) - (-5.0 * KMH / 2.0)).abs() < 1e-12);
        assert_eq!(c.accel_m_per_s2(195.0), 0.0);
        assert_eq!(c.accel_m_per_s2(-1.0), 0.0);
        assert!(c.accel_m_per_s2(f64::NAN).is_nan());
        assert!(c.speed_m_per_s(f64::NAN).is_nan());
        assert!(c.distance_m(f64::NAN).is_nan());
        assert_eq!(c.speed_m_per_s(f64::INFINITY), 0.0);
        assert_eq!(c.distance_m(f64::INFINITY), c.total_distance_m());
        assert_eq!(c.distance_m(f64::NEG_INFINITY), 0.0);
    }

    /// `(t_s, speed_mph)` literals copied from a reference yaml, checked against the built-in cycle.
    fn check_mph_samples(name: &str, samples: &[(f64, f64)]) {
        let c = builtin(name);
        for &(t, mph) in samples {
            let expect_kmh = mph * 1.609344;
            assert!(
                (kmh_at(&c, t) - expect_kmh).abs() < 1e-9,
                "{name} t = {t}: {} km/h, expected {expect_kmh}",
                kmh_at(&c, t)
            );
        }
    }

    #[test]
    fn advisor_samples_match_reference_yaml() {
        // reference/advisor/cyc_udds.yaml, data.speed_mph (and speed_kmh to 3 decimals)
        check_mph_samples(
            "udds",
            &[
                (20.0, 0.0),
                (21.0, 3.0),
                (22.0, 5.9),
                (50.0, 22.6),
                (100.0, 30.3),
                (200.0, 42.1),
                (240.0, 56.7),
                (300.0, 49.1),
                (1000.0, 23.5),
            ],
        );
        let udds = builtin("udds");
        assert!((kmh_at(&udds, 21.0) - 4.828).abs() < 5e-4); // yaml speed_kmh 4.828
        assert!((kmh_at(&udds, 240.0) - 91.25).abs() < 5e-4); // yaml max_speed_kmh 91.25
                                                              // between samples: linear, 21.5 s halfway between 3.0 and 5.9 mph
        assert!((kmh_at(&udds, 21.5) - 4.45 * 1.609344).abs() < 1e-9);
        // reference/advisor/cyc_hwfet.yaml
        check_mph_samples(
            "hwfet",
            &[
                (12.0, 25.8),
                (21.0, 33.5),
                (22.0, 34.1),
                (50.0, 38.6),
                (100.0, 48.5),
                (200.0, 43.4),
                (300.0, 33.4),
                (422.0, 59.9),
            ],
        );
        // reference/advisor/cyc_ece.yaml
        check_mph_samples(
            "ece15_advisor",
            &[
                (11.0, 0.0),
                (12.0, 2.361206),
                (21.0, 9.32055),
                (50.0, 1.677699),
                (143.0, 31.0685),
            ],
        );
        // reference/advisor/cyc_eudc.yaml
        check_mph_samples(
            "eudc",
            &[
                (21.0, 1.86411),
                (22.0, 3.72822),
                (50.0, 32.994747),
                (100.0, 43.4959),
                (200.0, 42.563845),
                (300.0, 62.137),
                (336.0, 74.5644),
            ],
        );
        // reference/advisor/cyc_nedc.yaml
        check_mph_samples(
            "nedc",
            &[
                (12.0, 2.361206),
                (21.0, 9.32055),
                (50.0, 1.677699),
                (1000.0, 43.4959),
                (1120.0, 74.5644),
            ],
        );
    }

    #[test]
    fn advisor_durations_and_distances_match_yaml_summaries() {
        // (name, samples, duration_s, distance_km_trapezoid, max_speed_kmh) from the `summary` block of
        // reference/advisor/cyc_{ece,eudc,nedc,udds,hwfet}.yaml. The summaries' distances were computed from
        // the 3-decimal km/h column and rounded to 0.1 m, so allow 0.1 m (HWFET from mph: 16506.5497 m).
        let cases = [
            ("ece15_advisor", 196, 195.0, 0.9941, 50.0),
            ("eudc", 401, 400.0, 6.9549, 120.0),
            ("nedc", 1185, 1184.0, 10.9314, 120.0),
            ("udds", 1370, 1369.0, 11.9902, 91.25),
            ("hwfet", 766, 765.0, 16.5066, 96.4),
        ];
        for (name, n, dur, km, vmax) in cases {
            let c = builtin(name);
            assert_eq!(c.time_s().len(), n, "{name}");
            assert_eq!(c.duration_s(), dur, "{name}");
            assert!(
                (c.total_distance_m() - km * 1000.0).abs() <= 0.1,
                "{name}: {} m vs {km} km",
                c.total_distance_m()
            );
            assert!((c.max_speed_m_per_s() * 3.6 - vmax).abs() < 5e-4, "{name}");
        }
    }

    #[test]
    fn nedc_is_four_ece_advisor_plus_eudc() {
        let ece = builtin("ece15_advisor");
        let eudc = builtin("eudc");
        let nedc = builtin("nedc");
        // ADVISOR keeps both end samples of each part: one extra second at each of the 4 joints
        assert_eq!(
            nedc.duration_s(),
            4.0 * ece.duration_s() + eudc.duration_s() + 4.0
        );
        let d = 4.0 * ece.total_distance_m() + eudc.total_distance_m();
        assert!((nedc.total_distance_m() - d).abs() < 1e-6);
        // and sample by sample
        let mut expect = Vec::new();
        for _ in 0..4 {
            expect.extend_from_slice(ece.speed_samples_m_per_s());
        }
        expect.extend_from_slice(eudc.speed_samples_m_per_s());
        assert_eq!(nedc.speed_samples_m_per_s(), expect.as_slice());
    }

    // ---- distance -----------------------------------------------------------------------------------

    #[test]
    fn distance_is_exact_integral_of_speed() {
        for (name, _) in builtin_cycles() {
            let c = builtin(name);
            // midpoint rule at 1 ms; exact except near the kinks (error O(dt²) per kink)
            let dt = 1e-3;
            let steps = (c.duration_s() / dt).round() as usize;
            let mut x = 0.0;
            let mut worst: f64 = 0.0;
            for k in 0..steps {
                let t = k as f64 * dt;
                x += c.speed_m_per_s(t + 0.5 * dt) * dt;
                if (k + 1) % 500 == 0 {
                    worst = worst.max((x - c.distance_m((k + 1) as f64 * dt)).abs());
                }
            }
            assert!(worst < 1e-6, "{name}: worst {worst} m");
            assert!((x - c.total_distance_m()).abs() < 1e-6, "{name}");
            // at samples, the trapezoid sums
            let (t, v) = (c.time_s(), c.speed_samples_m_per_s());
            let mut s = 0.0;
            for i in 1..t.len() {
                s += 0.5 * (v[i - 1] + v[i]) * (t[i] - t[i - 1]);
                assert!((c.distance_m(t[i]) - s).abs() < 1e-9, "{name} at {}", t[i]);
            }
        }
    }

    #[test]
    fn cursor_queries_give_the_searched_values() {
        let c = builtin("udds");
        let mut fwd = Cursor::default();
        let mut jumpy = Cursor::default();
        let end = c.duration_s();
        let mut times: Vec<f64> = (0..=(end as usize * 7 + 20))
            .map(|k| k as f64 / 7.0 - 1.0)
            .collect();
        times.extend(c.time_s().iter().copied());
        times.extend([f64::NAN, end, end + 1e-9, -0.0]);
        for &t in &times {
            assert_eq!(
                c.distance_m_from(t, &mut fwd).to_bits(),
                c.distance_m(t).to_bits(),
                "{t}"
            );
            assert_eq!(
                c.speed_m_per_s_from(t, &mut fwd).to_bits(),
                c.speed_m_per_s(t).to_bits()
            );
        }
        for &t in times.iter().rev().step_by(3) {
            assert_eq!(
                c.distance_m_from(t, &mut jumpy).to_bits(),
                c.distance_m(t).to_bits()
            );
        }
    }

    #[test]
    fn distance_on_single_ramps_is_closed_form() {
        // 0 -> 5 m/s in 10 s: a = 0.5, x = a t² / 2
        let c = DriveCycle::from_samples("ramp", vec![0.0, 10.0], vec![0.0, 5.0]).unwrap();
        for k in 0..=100 {
            let t = k as f64 * 0.1;
            assert!((c.distance_m(t) - 0.25 * t * t).abs() < 1e-12, "t = {t}");
            assert!((c.speed_m_per_s(t) - 0.5 * t).abs() < 1e-12);
        }
        assert_eq!(c.total_distance_m(), 25.0);
        assert_eq!(c.distance_m(11.0), 25.0);
        assert_eq!(c.speed_m_per_s(10.0), 5.0);
        assert_eq!(c.speed_m_per_s(10.0001), 0.0);
        // 2 -> 6 m/s between 3 s and 7 s after a 3 s cruise at 2 m/s
        let c = DriveCycle::from_samples("r2", vec![0.0, 3.0, 7.0], vec![2.0, 2.0, 6.0]).unwrap();
        for k in 0..=70 {
            let t = k as f64 * 0.1;
            let expect = if t <= 3.0 {
                2.0 * t
            } else {
                6.0 + 2.0 * (t - 3.0) + 0.5 * (t - 3.0).powi(2)
            };
            assert!((c.distance_m(t) - expect).abs() < 1e-12, "t = {t}");
        }
        assert!((c.accel_m_per_s2(3.0) - 1.0).abs() < 1e-15);
        assert_eq!(c.accel_m_per_s2(2.999), 0.0);
    }

    #[test]
    fn from_samples_rejects_bad_samples() {
        let e = DriveCycle::from_samples("x", vec![0.0], vec![0.0]).unwrap_err();
        assert_eq!(e.field, "time_s");
        let e = DriveCycle::from_samples("x", vec![0.0, 1.0], vec![0.0]).unwrap_err();
        assert_eq!(e.field, "speed_m_per_s");
        let e = DriveCycle::from_samples("x", vec![1.0, 2.0], vec![0.0, 0.0]).unwrap_err();
        assert_eq!(e.field, "time_s[0]");
        let e = DriveCycle::from_samples("x", vec![0.0, 2.0, 2.0], vec![0.0; 3]).unwrap_err();
        assert_eq!(e.field, "time_s[2]");
        let e = DriveCycle::from_samples("x", vec![0.0, f64::NAN], vec![0.0; 2]).unwrap_err();
        assert_eq!(e.field, "time_s[1]");
        let e = DriveCycle::from_samples("x", vec![0.0, 1.0], vec![0.0, -1.0]).unwrap_err();
        assert_eq!(e.field, "speed_m_per_s[1]");
        let e =
            DriveCycle::from_samples("x", vec![0.0, 1.0], vec![f64::INFINITY, 0.0]).unwrap_err();
        assert_eq!(e.field, "speed_m_per_s[0]");
        let e = DriveCycle::from_samples("x", vec![0.0, 1e-300], vec![0.0, 1e300]).unwrap_err();
        assert_eq!(e.field, "speed_m_per_s[1]");
    }

    // ---- repeat and constant ------------------------------------------------------------------------

    #[test]
    fn repeat_scales_duration_and_distance() {
        let one = builtin("ece15");
        let spec = CycleSpec {
            repeat: 10,
            ..CycleSpec::builtin("ece15")
        };
        let ten = DriveCycle::build(&spec, Path::new(".")).unwrap();
        assert_eq!(ten.name(), "ECE-15 × 10");
        assert_eq!(ten.duration_s(), 1950.0);
        assert_eq!(ten.time_s().len(), 195 * 10 + 1);
        assert!((ten.total_distance_m() - 10.0 * one.total_distance_m()).abs() < 1e-9);
        for t in [0.0, 26.0, 61.0, 143.0, 181.5] {
            for k in 0..10 {
                let tk = t + 195.0 * k as f64;
                assert!((ten.speed_m_per_s(tk) - one.speed_m_per_s(t)).abs() < 1e-12);
                let d = k as f64 * one.total_distance_m() + one.distance_m(t);
                assert!((ten.distance_m(tk) - d).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn constant_cycle_has_analytic_values() {
        let spec = CycleSpec::constant(80.0, 195.0);
        assert_eq!(spec.describe(), "constant 80 km/h for 195 s");
        let c = DriveCycle::build(&spec, Path::new(".")).unwrap();
        let v = 80.0 / 3.6;
        assert_eq!(c.duration_s(), 195.0);
        assert!((c.total_distance_m() - v * 195.0).abs() < 1e-9);
        for t in [0.0, 0.001, 97.5, 194.999, 195.0] {
            assert!((c.speed_m_per_s(t) - v).abs() < 1e-12, "t = {t}");
            assert!((c.distance_m(t) - v * t).abs() < 1e-9);
            assert_eq!(c.accel_m_per_s2(t.min(194.9)), 0.0);
        }
        assert_eq!(c.speed_m_per_s(195.1), 0.0);
        assert_eq!(c.speed_m_per_s(-0.1), 0.0);
        assert_eq!(c.distance_m(500.0), c.total_distance_m());
        // repeated: same speed throughout, distance scales
        let spec = CycleSpec {
            repeat: 3,
            ..CycleSpec::constant(80.0, 195.0)
        };
        let c3 = DriveCycle::build(&spec, Path::new(".")).unwrap();
        assert_eq!(c3.duration_s(), 585.0);
        assert!((c3.distance_m(400.0) - v * 400.0).abs() < 1e-9);
        assert!((c3.speed_m_per_s(390.0) - v).abs() < 1e-12);
        // standstill is allowed
        let c0 = DriveCycle::build(&CycleSpec::constant(0.0, 10.0), Path::new(".")).unwrap();
        assert_eq!(c0.total_distance_m(), 0.0);
    }

    #[test]
    fn repeat_needs_matching_end_speeds() {
        let (dir, _) = scratch("ramp_up", "time_s,speed_kmh\n0,0\n10,36\n");
        let spec = CycleSpec {
            repeat: 2,
            ..csv_spec("ramp_up.csv")
        };
        match DriveCycle::build(&spec, &dir) {
            Err(Error::Data { field, message, .. }) => {
                assert_eq!(field, "repeat");
                assert!(message.contains("36"), "{message}");
            }
            other => panic!("expected Error::Data, got {other:?}"),
        }
        // once is fine
        let c = DriveCycle::build(&csv_spec("ramp_up.csv"), &dir).unwrap();
        assert!((c.total_distance_m() - 50.0).abs() < 1e-12);
        std::fs::remove_dir_all(dir).ok();
    }

    // ---- validation ---------------------------------------------------------------------------------

    #[test]
    fn validate_names_field_and_allowed_values() {
        let e = CycleSpec::builtin("ece").validate().unwrap_err();
        assert_eq!(e.field, "builtin");
        for (name, _) in builtin_cycles() {
            assert!(e.message.contains(name), "{}", e.message);
        }
        assert!(e.message.contains("`ece`"));
        let e = CycleSpec::constant(-1.0, 10.0).validate().unwrap_err();
        assert_eq!(e.field, "constant.speed_kmh");
        let e = CycleSpec::constant(f64::NAN, 10.0).validate().unwrap_err();
        assert_eq!(e.field, "constant.speed_kmh");
        let e = CycleSpec::constant(50.0, 0.0).validate().unwrap_err();
        assert_eq!(e.field, "constant.duration_s");
        let e = CycleSpec {
            repeat: 0,
            ..CycleSpec::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.field, "repeat");
        let e = CycleSpec {
            repeat: MAX_REPEAT + 1,
            ..CycleSpec::default()
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.field, "repeat");
        let e = csv_spec("").validate().unwrap_err();
        assert_eq!(e.field, "csv.path");
        // build re-validates instead of panicking
        assert!(matches!(
            DriveCycle::build(&CycleSpec::builtin("nope"), Path::new(".")),
            Err(Error::Data { .. })
        ));
    }

    // ---- YAML ---------------------------------------------------------------------------------------

    fn parse(yaml: &str) -> std::result::Result<CycleSpec, serde_yaml::Error> {
        serde_yaml::from_str(yaml)
    }

    #[test]
    fn yaml_each_kind_parses() {
        assert_eq!(
            parse("builtin: ece15").unwrap(),
            CycleSpec::builtin("ece15")
        );
        assert_eq!(
            parse("{builtin: udds, repeat: 10}").unwrap(),
            CycleSpec {
                repeat: 10,
                ..CycleSpec::builtin("udds")
            }
        );
        assert_eq!(
            parse("constant: {speed_kmh: 80, duration_s: 195}").unwrap(),
            CycleSpec::constant(80.0, 195.0)
        );
        assert_eq!(
            parse("csv:\n  path: my_cycle.csv\nrepeat: 2\n").unwrap(),
            CycleSpec {
                kind: CycleKind::Csv {
                    path: "my_cycle.csv".into()
                },
                repeat: 2
            }
        );
        // nested in a scenario-like mapping
        #[derive(Deserialize)]
        struct S {
            cycle: CycleSpec,
        }
        let s: S = serde_yaml::from_str("cycle: {builtin: hwfet}").unwrap();
        assert_eq!(s.cycle, CycleSpec::builtin("hwfet"));
    }

    #[test]
    fn yaml_round_trip() {
        let specs = [
            CycleSpec::builtin("ece15"),
            CycleSpec {
                repeat: 10,
                ..CycleSpec::builtin("nedc")
            },
            CycleSpec::constant(80.0, 195.0),
            CycleSpec::constant(12.5, 0.25),
            CycleSpec {
                kind: CycleKind::Csv {
                    path: "dir/c.csv".into(),
                },
                repeat: 3,
            },
        ];
        for s in specs {
            let text = serde_yaml::to_string(&s).unwrap();
            assert_eq!(parse(&text).unwrap(), s, "{text}");
        }
        assert_eq!(
            serde_yaml::to_string(&CycleSpec::builtin("ece15")).unwrap(),
            "builtin: ece15\n"
        );
    }

    #[test]
    fn yaml_rejects_unknown_keys_and_wrong_kind_counts() {
        let e = parse("{builtin: ece15, speed: 3}").unwrap_err().to_string();
        assert!(e.contains("speed"), "{e}");
        let e = parse("constant: {speed_kmh: 80, duration_s: 195, grade: 1}")
            .unwrap_err()
            .to_string();
        assert!(e.contains("grade"), "{e}");
        assert!(parse("constant: {speed_kmh: 80}").is_err());
        let e = parse("{builtin: ece15, constant: {speed_kmh: 80, duration_s: 195}}")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("exactly one") && e.contains("builtin and constant"),
            "{e}"
        );
        let e = parse("repeat: 3").unwrap_err().to_string();
        assert!(e.contains("exactly one") && e.contains("got none"), "{e}");
        assert!(parse("{builtin: ece15, repeat: -1}").is_err());
        assert!(parse("ece15").is_err());
        // an unknown name parses (the shape is fine) but validate() rejects it
        let s = parse("builtin: ece").unwrap();
        let e = s.validate().unwrap_err();
        assert_eq!(e.field, "builtin");
        assert!(
            e.message
                .contains("ece15, ece15_advisor, eudc, nedc, udds, hwfet"),
            "{}",
            e.message
        );
    }

    // ---- CSV ----------------------------------------------------------------------------------------

    #[test]
    fn csv_cycles_in_each_unit() {
        let (dir, _) = scratch(
            "units_kmh",
            "# my cycle\n# km/h\ntime_s,speed_kmh\n0,0\n10, 36\n\n20,36\n# trailing comment\n30,0\n",
        );
        let c = DriveCycle::build(&csv_spec("units_kmh.csv"), &dir).unwrap();
        assert_eq!(c.time_s(), &[0.0, 10.0, 20.0, 30.0]);
        assert!((c.speed_m_per_s(15.0) - 10.0).abs() < 1e-12);
        assert!((c.total_distance_m() - 200.0).abs() < 1e-12);
        assert_eq!(c.name(), "CSV units_kmh.csv");
        std::fs::write(
            dir.join("ms.csv"),
            "speed_m_per_s,time_s,grade\n0,0,1\n10,10,2\n",
        )
        .unwrap();
        let c = DriveCycle::build(&csv_spec("ms.csv"), &dir).unwrap();
        assert!((c.speed_m_per_s(10.0) - 10.0).abs() < 1e-12);
        std::fs::write(dir.join("mph.csv"), "time_s,speed_mph\n0,0\n1,56.7\n").unwrap();
        // absolute path: base_dir ignored
        let c = DriveCycle::build(
            &csv_spec(dir.join("mph.csv").to_str().unwrap()),
            Path::new("/nonexistent"),
        )
        .unwrap();
        assert!((c.speed_m_per_s(1.0) * 3.6 - 56.7 * 1.609344).abs() < 1e-12);
        std::fs::remove_dir_all(dir).ok();
    }

    fn data_error(dir: &Path, file: &str, text: &str) -> (String, String, String) {
        std::fs::write(dir.join(file), text).unwrap();
        match DriveCycle::build(&csv_spec(file), dir) {
            Err(Error::Data {
                file,
                field,
                message,
            }) => (file, field, message),
            other => panic!("expected Error::Data for {text:?}, got {other:?}"),
        }
    }

    #[test]
    fn csv_with_decreasing_time_names_the_row() {
        let (dir, _) = scratch("dec", "x");
        let (file, field, message) = data_error(
            &dir,
            "dec.csv",
            "# comment\ntime_s,speed_kmh\n0,0\n1,5\n3,10\n2,10\n4,0\n",
        );
        assert!(file.ends_with("dec.csv"), "{file}");
        assert_eq!(field, "line 6, column time_s");
        assert!(
            message.contains("strictly increasing") && message.contains("2 s follows 3 s"),
            "{message}"
        );
        std::fs::remove_dir_all(dir).ok();
    }

    #[test]
    fn csv_errors_name_line_and_column() {
        let (dir, _) = scratch("errs", "x");
        let (_, field, message) = data_error(&dir, "a.csv", "time_s,speed_kmh\n0,0\n1,fast\n");
        assert_eq!(field, "line 3, column speed_kmh");
        assert!(message.contains("fast"));
        let (_, field, _) = data_error(&dir, "b.csv", "time_s,speed_kmh\n0,0\n1,-2\n");
        assert_eq!(field, "line 3, column speed_kmh");
        let (_, field, _) = data_error(&dir, "c.csv", "time_s,speed_kmh\n0,0\n1,inf\n");
        assert_eq!(field, "line 3, column speed_kmh");
        let (_, field, message) = data_error(&dir, "d.csv", "time_s,speed_kph\n0,0\n1,2\n");
        assert_eq!(field, "header");
        assert!(
            message.contains("speed_kmh") && message.contains("speed_m_per_s"),
            "{message}"
        );
        let (_, field, _) = data_error(&dir, "e.csv", "t,speed_kmh\n0,0\n1,2\n");
        assert_eq!(field, "header");
        let (_, field, _) = data_error(
            &dir,
            "f.csv",
            "time_s,speed_kmh,speed_m_per_s\n0,0,0\n1,2,3\n",
        );
        assert_eq!(field, "header");
        let (_, field, _) = data_error(&dir, "g.csv", "time_s,speed_kmh\n1,0\n2,2\n");
        assert_eq!(field, "line 2, column time_s");
        let (_, field, _) = data_error(&dir, "h.csv", "time_s,speed_kmh\n0,0\n");
        assert_eq!(field, "rows");
        let (_, field, _) = data_error(&dir, "i.csv", "time_s,speed_kmh\n0,0\n1,2,3\n");
        assert_eq!(field, "line 3");
        let (_, field, _) = data_error(&dir, "j.csv", "");
        assert_eq!(field, "header");
        // missing file
        match DriveCycle::build(&csv_spec("missing.csv"), &dir) {
            Err(Error::Io { path, .. }) => assert!(path.ends_with("missing.csv")),
            other => panic!("expected Error::Io, got {other:?}"),
        }
        std::fs::remove_dir_all(dir).ok();
    }
}
