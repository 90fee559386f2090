//! The 7-DOF full-vehicle ride model with tyre lift-off and skyhook active suspension (DESIGN §2-3).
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
//! The state vector is `[q, q̇, E_damper, W_act, W_act+]` (17 entries, named indices [`I_BOUNCE`] ..
//! [`I_ACT_POS_J`]): the last three are integrals carried
//! by the same RK4 step so energies are as accurate as the motion: energy dissipated in the passive
//! dampers, net actuator work `∫ Σ P_i dt` and positive actuator work `∫ Σ max(P_i, 0) dt`, all in J.
//!
//! # Forces
//! Suspension force on the body at corner `i` (up positive):
//! `F_i = -k_s,i (z_b,i - z_w,i) - c_s,i (ż_b,i - ż_w,i) + F_act,i`; the wheel feels `-F_i`.
//! Skyhook actuator: `F_act,i = -C_sky ż_b,i` (absolute corner velocity); its power (Eq. 5) is
//! `P_i = F_act,i (ż_b,i - ż_w,i)`, positive when drawn from the supply.
//! Tyre (Eq. 2, read as the total normal force): `N_i = max(0, N_static,i + k_t,i (z_r,i - z_w,i))`; the
//! dynamic part `N_i - N_static,i` acts on the wheel, so a lifted wheel falls under gravity.
//!
//! # Files
//! - `spec`: [`SuspensionSpec`], the suspension as the scenario sets it.
//! - `model`: [`RideModel`], its state layout and derivative, stepped by [`crate::numerics::rk4`].
//! - `linear`: the linearised matrices, [`Mode`]s and the step limit ([`RideModel::max_step_s`]).

mod linear;
mod model;
mod spec;

pub use linear::{DofMatrix, Mode};
pub use model::{
    CornerOutputs, RideModel, State, CORNERS, FL, FR, I_ACT_NET_J, I_ACT_POS_J, I_BOUNCE,
    I_BOUNCE_VEL, I_DAMPER_J, I_PITCH, I_PITCH_VEL, I_ROLL, I_ROLL_VEL, I_WHEEL, I_WHEEL_VEL,
    N_DOF, N_MECH, N_STATE, RL, RR,
};
pub use spec::{SuspensionMode, SuspensionSpec};

#[cfg(test)]
mod tests;
