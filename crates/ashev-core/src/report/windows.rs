//! Where the ride figures zoom in: around the largest road input under the front-left wheel (a hump
//! on a bumpy road) and in the middle of the longest stretch of steady speed (a cruise of the cycle).
//! Both are read from the first variant that has the channel.

use std::ops::Range;

use super::results::ScenarioResults;
use crate::units::KMH_PER_M_PER_S;

/// Seconds shown before and after the largest road input's peak.
const HUMP_BEFORE_S: f64 = 0.5;
const HUMP_AFTER_S: f64 = 2.5;
/// Length of the steady-speed window, s.
const STEADY_S: f64 = 4.0;
/// Speed change that still counts as steady, m/s.
const STEADY_TOL_M_PER_S: f64 = 0.05;
/// Slowest speed that counts as a cruise, m/s.
const STEADY_MIN_M_PER_S: f64 = 1.0;

fn channel<'a>(s: &'a ScenarioResults, name: &str) -> Option<(&'a [f64], &'a [f64])> {
    s.variants
        .iter()
        .find_map(|v| Some((v.channels.get("time_s")?, v.channels.get(name)?)))
}

/// `[t_peak - 0.5 s, t_peak + 2.5 s]` around the largest `|road_fl_m|`; `None` on a flat road.
pub fn hump_window(s: &ScenarioResults) -> Option<Range<f64>> {
    let (t, z) = channel(s, "road_fl_m")?;
    let (i, peak) = z
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
    if *peak == 0.0 {
        return None;
    }
    let t0 = t[i];
    let lo = (t0 - HUMP_BEFORE_S).max(*t.first()?);
    let hi = (t0 + HUMP_AFTER_S).min(*t.last()?);
    (hi > lo).then_some(lo..hi)
}

/// A window of [`STEADY_S`] in the middle of the fastest stretch at least that long where the speed
/// stays within 0.05 m/s of its value at the stretch's start (above 1 m/s; ECE-15's 50 km/h), and that
/// speed in km/h; `None` when no stretch is that long.
pub fn steady_window(s: &ScenarioResults) -> Option<(Range<f64>, f64)> {
    let (t, v) = channel(s, "speed_m_per_s")?;
    if v.is_empty() || t.len() != v.len() {
        return None;
    }
    let mut best: Option<(usize, usize)> = None;
    let mut start = 0;
    for i in 1..=v.len() {
        let ends = i == v.len()
            || (v[i] - v[start]).abs() > STEADY_TOL_M_PER_S
            || v[i] < STEADY_MIN_M_PER_S;
        if ends {
            let long = t[i - 1] - t[start] >= STEADY_S;
            let faster = best.is_none_or(|(a, _)| v[start] > v[a] + STEADY_TOL_M_PER_S);
            if v[start] >= STEADY_MIN_M_PER_S && long && faster {
                best = Some((start, i - 1));
            }
            start = i.min(v.len() - 1);
        }
    }
    let (a, b) = best?;
    let mid = 0.5 * (t[a] + t[b]);
    Some((
        mid - STEADY_S / 2.0..mid + STEADY_S / 2.0,
        v[a] * KMH_PER_M_PER_S,
    ))
}
