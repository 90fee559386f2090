//! The 7-DOF full-vehicle ride model with tyre lift-off and an active (or semi-active) suspension: control
//! laws, a physical actuator and regeneration (docs/MODEL.md §3, §4).
//!
//! # Coordinates and signs
//! Generalised coordinates, all measured from static equilibrium (gravity drops out):
//! `q = [z, θ, φ, z_w,fl, z_w,fr, z_w,rl, z_w,rr]`.
//! - `z` body bounce at the CG, m, **positive up**.
//! - `θ` pitch, rad, **positive nose down** (front corners move down).
//! - `φ` roll, rad, **positive left side up** (left corners move up, right corners down).
//! - Corner `i` sits at `x_i` forward of the CG (front `+l_f`, rear `-l_r`) and `y_i` to the left
//!   (left `+t/2`, right `-t/2`); its body height is `z_b,i = z - x_i θ + y_i φ`.
//! - Corner order everywhere: front-left, front-right, rear-left, rear-right ([`CORNERS`]; indices
//!   [`FL`], [`FR`], [`RL`], [`RR`]).
//!
//! The state vector is `[q, q̇, E_damper, W_act, E_el+, E_el-, F_act, E_cu]` (23 entries, named indices
//! [`I_BOUNCE`] .. [`I_COPPER_J`]): the four integrals after `q̇` are carried by the same RK4 step so
//! energies are as accurate as the motion: energy dissipated in the passive dampers, net mechanical
//! actuator work `∫ Σ P_i dt`, positive and negative electrical actuator energy `∫ Σ max(±P_el,i, 0) dt`,
//! all in J; `F_act` are the four delivered actuator forces (the lag's states, N; zero without a lag);
//! `E_cu` the copper loss, J. A variant integrates only the prefix it moves ([`RideModel::rk4_step`]):
//! 15 entries without an actuator, 18 without lag and copper loss, all 23 otherwise.
//!
//! # Forces
//! Suspension force on the body at corner `i` (up positive):
//! `F_i = -k_s,i (z_b,i - z_w,i) - c_s,i (ż_b,i - ż_w,i) + F_act,i`; the wheel feels `-F_i`.
//! The actuator force `F_act,i` is the control law's ([`ControlSpec`]: skyhook `F_act,i = -C_sky ż_b,i` with
//! the absolute corner velocity, groundhook, hybrid, semi-active, LQR), limited and lagged by the actuator
//! ([`ActuatorSpec`]); its mechanical power (Eq. 5) is `P_i = F_act,i (ż_b,i - ż_w,i)`, positive when the
//! actuator puts work in, its electrical power `P_el,i = P_i + (F_act,i / k_F)² R` (ideal: `R = 0`).
//! Tyre (Eq. 2, read as the total normal force): `N_i = max(0, N_static,i + k_t,i (z_r,i - z_w,i))`; the
//! dynamic part `N_i - N_static,i` acts on the wheel, so a lifted wheel falls under gravity.
//!
//! # Files
//! - `spec`: [`SuspensionSpec`], the suspension as the scenario sets it; `control`: the laws
//!   ([`ControlSpec`]); `actuator`: limit, lag, electrical model and regeneration ([`ActuatorSpec`],
//!   [`RegenerationSpec`]).
//! - `layout`: the state's layout (named indices, corner order, `State`, `Corners`).
//! - `law`: the law and actuator as the model runs them (force asked, limited, delivered); each law its
//!   own type, so the RK4 step picks the law once per step; `at_limit`, the one test of a force
//!   at its limit.
//! - `energy`: [`ActuatorAccounting`], the actuators' energy accounting: the supply and regeneration
//!   efficiencies applied to the state's electrical energies and powers ([`ActuatorEnergy`], handed to
//!   the powertrain and read by the recorder) and the time the force limit acts ([`ActuatorStep`]).
//! - `build`: [`RideModel::build`], the model from its spec (the LQR designed on the open loop).
//! - `lqr`: the Riccati equation ([`lqr::solve_care`]), the LQR cost and gain, the closed-loop check.
//! - `model`: [`RideModel`], its state layout and derivative, stepped by [`crate::numerics::rk4`].
//! - `exact`: [`ExactStep`], the exact discretisation of the ride in contact (`simulation.integrator:
//!   exact`), handing over to RK4 where a tyre lifts off or a limit bites.
//! - `feedback`: `state_feedback`, the file's gain over named states ([`STATE_NAMES`]), resolved to a
//!   gain on the mechanical state and the road.
//! - `sampled`: a law run sampled (zero-order hold over its control period), built in or
//!   [`ExternalLaw`] (written outside the core).
//! - `linear`: the linearised matrices, [`Mode`]s and the step limit ([`RideModel::max_step_s`]).

mod actuator;
mod build;
mod control;
mod energy;
mod exact;
mod feedback;
mod law;
mod layout;
mod linear;
pub mod lqr;
mod model;
mod sampled;
mod spec;

pub use actuator::{
    ActuatorSpec, ElectromagneticSpec, IdealActuatorSpec, RegenerationSpec, ELECTRICAL_KINDS,
};
pub use control::{
    ControlSpec, DesiredLaw, GroundhookSpec, HybridSpec, LqrSpec, LqrWeights, RawControlSpec,
    SemiActiveSpec, SkyhookSpec, StateFeedbackSpec, CONTROL_KINDS, SEMI_ACTIVE_DESCRIPTION,
};
pub use energy::{ActuatorAccounting, ActuatorEnergy, ActuatorStep};
pub use exact::{Carry, ExactStep, StepKind};
pub use feedback::{N_NAMED, STATE_NAMES};
pub use layout::state_name;
pub use layout::{
    Corners, State, CORNERS, FL, FR, I_ACT_FORCE, I_ACT_NEG_J, I_ACT_NET_J, I_ACT_POS_J, I_BOUNCE,
    I_BOUNCE_VEL, I_COPPER_J, I_DAMPER_J, I_PITCH, I_PITCH_VEL, I_ROLL, I_ROLL_VEL, I_WHEEL,
    I_WHEEL_VEL, N_DOF, N_MECH, N_STATE, RL, RR,
};
pub use linear::{DofMatrix, Mode};
pub use model::{CornerOutputs, RideModel};
pub use sampled::{CornerForces, ExternalLaw};
pub use spec::{RawSuspensionSpec, Shorthand, SuspensionMode, SuspensionSpec};

#[cfg(test)]
mod tests;
