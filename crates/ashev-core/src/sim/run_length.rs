//! How long a variant runs, checked once when it is built (so `validate` and `run` refuse alike, and the
//! message points at the line): the duration must hold at least one step and not outlast the drive
//! cycle, and the number of steps must stay within the step budget (`simulation.max_steps`, or the
//! command line's).

use crate::check::num;
use crate::cycle::DriveCycle;
use crate::scenario::path::FieldPath;
use crate::scenario::{Refused, ScenarioSpec, DEFAULT_MAX_STEPS};

/// The run's number of base steps along `cycle` (the variant's, built), or the field to blame and why.
pub(super) fn steps(spec: &ScenarioSpec, cycle: &DriveCycle) -> Result<u64, Refused> {
    let sim = &spec.simulation;
    let dt = sim.dt_s;
    let duration = sim.duration_s.unwrap_or_else(|| cycle.duration_s());
    let at = |k: &str| FieldPath::root().key("simulation").key(k);
    if sim.duration_s.is_some() && duration > cycle.duration_s() + 1e-9 {
        return Err(Refused::At(
            at("duration_s"),
            format!(
                "must be in (0, {}] s, the drive cycle's duration (repeat the cycle for longer runs), got {duration}",
                cycle.duration_s()
            ),
        ));
    }
    if duration < dt {
        return Err(Refused::At(
            at("duration_s"),
            format!(
                "must be at least one step (simulation.dt_s = {} s), got {} s",
                num(dt),
                num(duration)
            ),
        ));
    }
    let steps = (duration / dt).round();
    let budget = sim.max_steps.unwrap_or(DEFAULT_MAX_STEPS);
    if steps > budget as f64 {
        // The coupled run takes ~0.45 µs a step on the reference machine (docs/PERFORMANCE.md).
        let hours = steps * 0.45e-6 / 3600.0;
        let field = match sim.duration_s {
            Some(_) if sim.dt_s >= 1e-4 => at("duration_s"),
            _ => at("dt_s"),
        };
        return Err(Refused::At(
            field,
            format!(
                "the run would take {:.3e} steps ({} s / {} s), more than the step budget of {budget} \
                 (simulation.max_steps; about {} of computing at ~0.45 µs a step); use a larger dt_s or a \
                 shorter duration_s, or raise simulation.max_steps (or --max-steps)",
                steps,
                num(duration),
                num(dt),
                human_hours(hours)
            ),
        ));
    }
    Ok(steps.max(1.0) as u64)
}

fn human_hours(h: f64) -> String {
    if h < 1.0 / 60.0 {
        format!("{:.0} s", h * 3600.0)
    } else if h < 1.0 {
        format!("{:.0} min", h * 60.0)
    } else if h < 24.0 * 365.0 {
        format!("{h:.0} h")
    } else {
        format!("{:.1e} years", h / (24.0 * 365.0))
    }
}
