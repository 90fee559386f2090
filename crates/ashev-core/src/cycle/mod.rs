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
//!
//! `spec.rs` is what the user writes, this file the built cycle, `csv.rs` the CSV samples.

mod csv;
mod sample;
mod spec;

pub use spec::{
    CycleKind, CycleSamples, CycleSpec, CYCLE_KINDS, MAX_CONSTANT_DURATION_S,
    MAX_CONSTANT_SPEED_KMH, MAX_REPEAT, MAX_SAMPLES,
};

use crate::check;
use crate::error::{Error, Invalid, Result};
use crate::resources;
use crate::units::KMH_PER_M_PER_S;
use csv::parse_csv;
use spec::builtin;
use std::path::Path;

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
    /// unreadable file gives [`Error::Io`]. A spec that did not come through the scenario loader and
    /// fails [`CycleSpec::validate`] is API misuse: [`Error::Argument`] naming the field (`cycle.builtin`).
    pub fn build(spec: &CycleSpec, base_dir: &Path) -> Result<DriveCycle> {
        #[cfg(test)]
        crate::build_count::note(crate::build_count::Build::Cycle);
        let misuse = |inv: Invalid| {
            let inv = inv.within("cycle");
            Error::argument(&inv.field, spec.describe(), inv.message)
        };
        spec.validate().map_err(misuse)?;
        let name = spec.describe();
        let (source, base) = match &spec.kind {
            CycleKind::Builtin(id) => {
                let r = builtin(id).ok_or_else(|| {
                    misuse(Invalid::new(
                        "builtin",
                        format!("unknown built-in cycle `{id}`"),
                    ))
                })?;
                let file = format!("built-in cycle {id} (maps/cycles/{id}.csv)");
                // Parsed once per process; the name is the spec's (the case the user wrote).
                let mut c = resources::parsed(r, |r| {
                    let (t, v) = parse_csv(r.text, &file)?;
                    DriveCycle::from_samples(r.label, t, v).map_err(|e| e.in_file(&file))
                })?;
                c.name = name.clone();
                (file, c)
            }
            CycleKind::Constant {
                speed_kmh,
                duration_s,
            } => {
                let v = speed_kmh / KMH_PER_M_PER_S;
                let c = DriveCycle::from_samples(&name, vec![0.0, *duration_s], vec![v, v])
                    .map_err(|e| misuse(e.within("constant")))?;
                ("scenario".to_string(), c)
            }
            CycleKind::Csv { path } => {
                let full = if path.is_absolute() {
                    path.clone()
                } else {
                    base_dir.join(path)
                };
                let text = crate::input::read_text(&full, crate::input::FileKind::Csv)?;
                let file = full.display().to_string();
                let (t, v) = parse_csv(&text, &file)?;
                let c = DriveCycle::from_samples(&name, t, v).map_err(|e| e.in_file(&file))?;
                (file, c)
            }
            CycleKind::Samples(samples) => {
                // Checked by `validate` above: only the speeds' unit is looked up again.
                let within = |e: Invalid| misuse(e.within("samples"));
                let ((_, to_m_per_s), v) = samples.speed().map_err(within)?;
                let v = v.iter().map(|&v| to_m_per_s(v)).collect();
                let c =
                    DriveCycle::from_samples(&name, samples.time_s.clone(), v).map_err(within)?;
                ("scenario".to_string(), c)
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

#[cfg(test)]
mod tests;
