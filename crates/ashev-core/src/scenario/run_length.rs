//! How long a variant runs, checked when it is loaded (so `validate` and `run` refuse alike, and the
//! message points at the line): the drive cycle is built (a CSV cycle read) for its duration, the
//! duration must hold at least one step and not outlast the cycle, and the number of steps must stay
//! within the step budget (`simulation.max_steps`, or the command line's).

use super::path::FieldPath;
use super::refused::Refused;
use super::spec::{ScenarioSpec, DEFAULT_MAX_STEPS};
use crate::check::num;
use crate::cycle::{CycleKind, DriveCycle};
use crate::error::Error;
use std::path::Path;

/// The field of the cycle's file (for a CSV cycle) or of the cycle, to blame for a cycle that cannot
/// be built.
fn cycle_field(spec: &ScenarioSpec) -> FieldPath {
    match spec.cycle.kind {
        CycleKind::Csv { .. } => FieldPath::root().key("cycle").key("csv").key("path"),
        CycleKind::Samples(_) => FieldPath::root().key("cycle").key("samples"),
        _ => FieldPath::root().key("cycle"),
    }
}

/// The run's number of base steps, or why not: a field to blame and the message, or the error of the
/// cycle's data file (which names its file, line and column).
pub(super) fn check(spec: &ScenarioSpec, base_dir: &Path) -> Result<u64, Refused> {
    let cycle =
        DriveCycle::build(&spec.cycle, base_dir).map_err(|e| data_file(cycle_field(spec), e))?;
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

/// A data file named at `field` that failed: one that cannot be read (missing, empty path, not a
/// regular file, too large) is the field's error, at its line; bad content is the file's own error.
pub(super) fn data_file(field: FieldPath, e: Error) -> Refused {
    match e {
        Error::Io { .. } => Refused::At(field, e.to_string()),
        other => Refused::Vehicle(other),
    }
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
