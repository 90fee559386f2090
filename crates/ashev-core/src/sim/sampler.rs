//! A sampled law's clock in the run loop ([`super::run`]): the law (the model's own, or one written
//! outside the core) asked at the start of each control period, its force held until the next
//! (`ride/sampled.rs` steps the ride under it).

use super::prepare::RidePart;
use crate::error::{Error, Result};
use crate::ride::{CornerForces, ExternalLaw, State};

/// A sampled law's clock and held force: the law (the model's own, or `external`) is asked at the
/// start of every `every`-th step and its force held until the next.
pub(super) struct Sampler<'a> {
    /// The control period, steps.
    pub(super) every: u64,
    /// Steps left of the current period (0: a new period starts at the next step).
    pub(super) left: u64,
    /// The force held over the current period, N.
    pub(super) held: CornerForces,
    /// A law written outside the core in place of the model's (its actuator and springs kept).
    pub(super) external: Option<&'a mut dyn ExternalLaw>,
}

/// The force a sampled law holds over the period starting at `t_s` (s) from state `x` on road heights
/// `road_m` (m): the model's own law's asked force, or the external law's, refused unless four finite
/// numbers ([`Error::Law`], as is the law's own error).
pub(super) fn sample(
    part: &RidePart,
    s: &mut Sampler<'_>,
    x: &State,
    road_m: &[f64; 4],
    t_s: f64,
) -> Result<CornerForces> {
    let Some(law) = s.external.as_mut() else {
        return Ok(part.model.asked_force_n(x, road_m));
    };
    let states = part.model.named_states(x, road_m);
    let forces = law
        .forces(t_s, &states, road_m)
        .map_err(|message| Error::Law { t_s, message })?;
    if let Some(c) = forces.iter().position(|f| !f.is_finite()) {
        return Err(Error::Law {
            t_s,
            message: format!(
                "returned a force that is not finite at corner {}: {:?} N",
                crate::ride::CORNERS[c],
                forces
            ),
        });
    }
    Ok(forces)
}
