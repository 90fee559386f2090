//! A sampled law (`suspension.sampled` or `suspension.control_period_s`, or a law written outside the
//! core): the law evaluated once per control period on the state at the period's start, its force
//! held over the period (zero-order hold); the actuator's limit and lag act on the held force, and the
//! semi-active damper's band clips it continuously (the damper's physics, not the law's).
//!
//! The ride step under a held force is [`RideModel::rk4_step_held`]; the continuous laws keep their
//! own step ([`RideModel::rk4_step`]), untouched by this file.

use super::feedback::{named_states, N_NAMED};
use super::law::{Ask, Held, Law};
use super::layout::{Corners, State, StateExtent, N_IDEAL, N_STATE};
use super::model::{prefix, CornerOutputs, RideModel};

/// The force a law asks of a state, and the force held over a period, at the four corners (N, up on
/// the body).
pub type CornerForces = [f64; 4];

/// What a sampled law written outside the core computes: called once per control period.
pub trait ExternalLaw {
    /// The four actuator forces (N, up on the body, corner order fl, fr, rl, rr) at time `t_s` (s, the
    /// period's start) from the named states `states` (in [`super::STATE_NAMES`]' order) and the road
    /// heights under the wheels `road_m` (m); an `Err` (the law's message) stops the run.
    fn forces(
        &mut self,
        t_s: f64,
        states: &[f64; N_NAMED],
        road_m: &[f64; 4],
    ) -> Result<CornerForces, String>;
}

impl RideModel {
    /// `true` if the model has a law (an actuator to hold a force on).
    pub fn has_law(&self) -> bool {
        !matches!(self.act.law, Law::Passive)
    }

    /// The named states of `x` on road heights `z_road_m` (m), in [`super::STATE_NAMES`]' order.
    pub fn named_states(&self, x: &State, z_road_m: &[f64; 4]) -> [f64; N_NAMED] {
        named_states(&self.x_c, &self.y_c, x.as_slice(), z_road_m)
    }

    /// The force the model's law asks of state `x` on road heights `z_road_m` (before the semi-active
    /// band, the limit and the lag), N: what a sampled built-in law holds over its period.
    pub fn asked_force_n(&self, x: &State, z_road_m: &[f64; 4]) -> CornerForces {
        let k = self.kinematics(x);
        let (asked, _) = self.act.law.ask(
            x,
            &k.body_velocity_m_per_s,
            &k.rel_velocity_m_per_s,
            z_road_m,
        );
        asked.into()
    }

    /// One RK4 step as [`RideModel::rk4_step`] (same arguments) with the law's force held at `held`
    /// (N). `fresh`: the held force changed at this step's start (a new control period), so the
    /// derivative `k` on entry (the last step's end, under the last held force) is recomputed on
    /// `z_road_start_m` first; the stages then see the held force alone.
    #[allow(clippy::too_many_arguments)]
    pub fn rk4_step_held(
        &self,
        held: &CornerForces,
        fresh: bool,
        x: &mut State,
        k: &mut State,
        corners: &mut [CornerOutputs; 4],
        h: f64,
        z_road_start_m: &[f64; 4],
        z_road_mid_m: &[f64; 4],
        z_road_end_m: &[f64; 4],
    ) {
        let band = match &self.act.law {
            Law::SemiActive(sa) => Some(sa),
            Law::Passive | Law::Velocity(_) | Law::Lqr(_) | Law::StateFeedback(_) => None,
        };
        let law = Held {
            force: Corners::from(*held),
            band,
        };
        let road = (h, z_road_mid_m, z_road_end_m);
        if fresh {
            *k = self.derivative_under(&law, x, z_road_start_m);
        }
        match self.act.extent() {
            StateExtent::Passive => self.rk4_step(x, k, corners, h, z_road_mid_m, z_road_end_m),
            StateExtent::Ideal => {
                self.prefix_rk4_step::<N_IDEAL, true, _>(&law, x, k, corners, road)
            }
            StateExtent::Unlagged => {
                self.prefix_rk4_step::<N_IDEAL, false, _>(&law, x, k, corners, road)
            }
            StateExtent::Full => self.step_of::<N_STATE, false, _>(&law, x, k, corners, road),
        }
    }

    /// The derivative of the full state `x` under `law` on `z_road_m`, its entries past the variant's
    /// extent zero (as [`RideModel::rk4_step`] leaves them).
    fn derivative_under(&self, law: &Held<'_>, x: &State, z_road_m: &[f64; 4]) -> State {
        let mut d = State::zeros();
        match self.act.extent() {
            StateExtent::Passive | StateExtent::Full => {
                d = self.prefix_derivative::<N_STATE, false, _>(law, x, z_road_m);
            }
            StateExtent::Ideal => {
                let p = self.prefix_derivative::<N_IDEAL, true, _>(
                    law,
                    &prefix::<N_IDEAL>(x),
                    z_road_m,
                );
                d.as_mut_slice()[..N_IDEAL].copy_from_slice(p.as_slice());
            }
            StateExtent::Unlagged => {
                let p = self.prefix_derivative::<N_IDEAL, false, _>(
                    law,
                    &prefix::<N_IDEAL>(x),
                    z_road_m,
                );
                d.as_mut_slice()[..N_IDEAL].copy_from_slice(p.as_slice());
            }
        }
        d
    }
}
