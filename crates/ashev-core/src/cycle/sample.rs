//! What a drive cycle's sample may be, from a CSV file or written in the scenario
//! (`cycle: {samples: {...}}`): the speed columns and their units, and the check of one sample.

use crate::units::{KMH_PER_MPH, KMH_PER_M_PER_S};

/// Latest sample time of a cycle, s: the bound of `simulation.duration_s`.
const MAX_TIME_S: f64 = 1e7;

/// Largest speed of any cycle, km/h (a constant cycle's too).
pub(super) const MAX_SPEED_KMH: f64 = 300.0;

/// A speed column's name and its value in m/s.
pub(super) type SpeedColumn = (&'static str, fn(f64) -> f64);

/// The allowed speed columns, each with its conversion to m/s.
pub(super) const SPEED_COLUMNS: [SpeedColumn; 3] = [
    ("speed_kmh", |v| v / KMH_PER_M_PER_S),
    ("speed_m_per_s", |v| v),
    // via km/h so that the km/h value is exactly mph × 1.609344
    ("speed_mph", |v| v * KMH_PER_MPH / KMH_PER_M_PER_S),
];

/// One sample of a cycle, `t` s after the sample at `prev` s (None for the first), at speed `v` in the
/// units of `speed`: the first at 0 s, times strictly increasing and at most [`MAX_TIME_S`], speed ≥ 0
/// and at most the constant cycle's bound. Else the column to blame (`time_s` or the speed's) and why.
pub(super) fn check_sample(
    prev: Option<f64>,
    t: f64,
    v: f64,
    (speed_name, to_m_per_s): SpeedColumn,
) -> std::result::Result<(), (&'static str, String)> {
    match prev {
        None if t != 0.0 => {
            return Err((
                "time_s",
                format!("the first sample must be at 0 s, got {t}"),
            ))
        }
        Some(prev) if t.is_nan() || t <= prev => {
            return Err((
                "time_s",
                format!("time must be strictly increasing, but {t} s follows {prev} s"),
            ))
        }
        _ => {}
    }
    if t > MAX_TIME_S {
        return Err((
            "time_s",
            format!("must be in [0, {MAX_TIME_S:e}] s (as simulation.duration_s), got {t}"),
        ));
    }
    if v.is_nan() || v < 0.0 {
        return Err((speed_name, format!("speed must be >= 0, got {v}")));
    }
    let kmh = to_m_per_s(v) * KMH_PER_M_PER_S;
    if kmh > MAX_SPEED_KMH * (1.0 + 1e-12) {
        return Err((
            speed_name,
            format!("must be at most {MAX_SPEED_KMH} km/h (as a constant cycle), got {v} ({kmh:.1} km/h)"),
        ));
    }
    Ok(())
}
