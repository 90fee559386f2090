//! The ride state's layout: sizes, the named index of every entry, the corner order, and the state and
//! per-corner vector types every file of the folder shares.

use nalgebra::SVector;

/// Degrees of freedom.
pub const N_DOF: usize = 7;
/// Entries of the mechanical state `[q, q̇]`.
pub const N_MECH: usize = 2 * N_DOF;
/// Entries of the full state: mechanical state, four energy integrals, the four delivered actuator
/// forces and the copper loss, in this order, so what a variant integrates is a prefix of it (the mechanical state and
/// the damper energy without an actuator; up to the negative electrical energy for the ideal
/// actuator without limit and lag).
pub const N_STATE: usize = N_MECH + 5 + 4;
/// Entries a variant without an actuator integrates: the mechanical state and the damper energy.
pub(crate) const N_PASSIVE: usize = I_DAMPER_J + 1;
/// Entries a variant with the ideal actuator without limit and lag integrates: [`N_PASSIVE`]'s, the net
/// actuator work and the positive and negative electrical energy.
pub(crate) const N_IDEAL: usize = I_ACT_NEG_J + 1;

/// How much of the state a variant integrates (chosen once, when the model is built): a prefix of the
/// full state. The entries after it keep their value, their rate is zero (what the full state's
/// derivative gives them for that variant: no actuator work, no copper loss, no lag).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StateExtent {
    /// No actuator: [`N_PASSIVE`] entries.
    Passive,
    /// A powered ideal actuator (no copper loss: its electrical power is the mechanical one) without
    /// force limit and lag: [`N_IDEAL`] entries.
    Ideal,
    /// Any other actuator without copper loss and lag (a force limit, the semi-active damper): the
    /// same [`N_IDEAL`] entries.
    Unlagged,
    /// Everything: [`N_STATE`] entries.
    Full,
}

/// Index of the body bounce `z` at the CG in the state (and in `q`), m, positive up.
pub const I_BOUNCE: usize = 0;
/// Index of the pitch angle `θ` in the state (and in `q`), rad, positive nose down.
pub const I_PITCH: usize = 1;
/// Index of the roll angle `φ` in the state (and in `q`), rad, positive left side up.
pub const I_ROLL: usize = 2;
/// Indices of the wheel heights `z_w` in the state (and in `q`) by corner ([`FL`]..[`RR`]), m, positive up.
pub const I_WHEEL: [usize; 4] = [3, 4, 5, 6];
/// Index of the bounce velocity `ż`, m/s.
pub const I_BOUNCE_VEL: usize = N_DOF + I_BOUNCE;
/// Index of the pitch rate `θ̇`, rad/s.
pub const I_PITCH_VEL: usize = N_DOF + I_PITCH;
/// Index of the roll rate `φ̇`, rad/s.
pub const I_ROLL_VEL: usize = N_DOF + I_ROLL;
/// Indices of the wheel velocities `ż_w` by corner, m/s.
pub const I_WHEEL_VEL: [usize; 4] = [
    N_DOF + I_WHEEL[FL],
    N_DOF + I_WHEEL[FR],
    N_DOF + I_WHEEL[RL],
    N_DOF + I_WHEEL[RR],
];
/// Index of the energy dissipated in the passive dampers, J.
pub const I_DAMPER_J: usize = N_MECH;
/// Index of the net mechanical actuator work `∫ Σ F_i (ż_b,i - ż_w,i) dt`, J.
pub const I_ACT_NET_J: usize = N_MECH + 1;
/// Index of the positive electrical actuator energy `∫ Σ max(P_el,i, 0) dt`, J.
pub const I_ACT_POS_J: usize = N_MECH + 2;
/// Index of the negative electrical actuator energy `∫ Σ max(-P_el,i, 0) dt` (what regeneration can
/// return, before its efficiency), J.
pub const I_ACT_NEG_J: usize = N_MECH + 3;
/// Indices of the delivered actuator forces by corner (the lag's states; zero without a lag), N.
pub const I_ACT_FORCE: [usize; 4] = [N_MECH + 4, N_MECH + 5, N_MECH + 6, N_MECH + 7];
/// Index of the copper loss `∫ Σ (F_i / k_F)² R dt` (zero for the ideal actuator), J.
pub const I_COPPER_J: usize = N_MECH + 8;

/// Corner index of the front-left corner (in every per-corner array).
pub const FL: usize = 0;
/// Corner index of the front-right corner.
pub const FR: usize = 1;
/// Corner index of the rear-left corner.
pub const RL: usize = 2;
/// Corner index of the rear-right corner.
pub const RR: usize = 3;
/// The name of state entry `i` (with its unit, as the channels are named), for messages.
pub fn state_name(i: usize) -> String {
    const Q: [&str; N_DOF] = [
        "body_bounce",
        "body_pitch",
        "body_roll",
        "wheel_fl",
        "wheel_fr",
        "wheel_rl",
        "wheel_rr",
    ];
    const UNIT: [&str; N_DOF] = ["m", "rad", "rad", "m", "m", "m", "m"];
    const REST: [&str; N_STATE - N_MECH] = [
        "damper_energy_j",
        "actuator_net_work_j",
        "actuator_positive_electrical_energy_j",
        "actuator_negative_electrical_energy_j",
        "actuator_force_fl_n",
        "actuator_force_fr_n",
        "actuator_force_rl_n",
        "actuator_force_rr_n",
        "actuator_copper_loss_j",
    ];
    match i {
        i if i < N_DOF => format!("{}_{}", Q[i], UNIT[i]),
        i if i < N_MECH => format!("{}_vel_{}_per_s", Q[i - N_DOF], UNIT[i - N_DOF]),
        i => REST
            .get(i - N_MECH)
            .map_or_else(|| format!("ride state {i}"), |n| (*n).to_string()),
    }
}

/// Corner names in corner order ([`FL`], [`FR`], [`RL`], [`RR`]).
pub const CORNERS: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// The full state vector (see the module docs of [`crate::ride`] for its layout).
pub type State = SVector<f64, N_STATE>;

/// A value per corner, in corner order ([`FL`], [`FR`], [`RL`], [`RR`]).
pub type Corners = SVector<f64, 4>;
