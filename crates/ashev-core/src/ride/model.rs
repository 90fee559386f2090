//! The ride model's parameters per corner, its state layout and its derivative (the equations of the
//! module docs of [`crate::ride`]), stepped by the generic RK4 of [`crate::numerics::rk4`].

use super::spec::{SuspensionMode, SuspensionSpec};
use crate::numerics::rk4;
use crate::vehicle::{RideParams, DEFAULT_GRAVITY_M_PER_S2};
use nalgebra::SVector;

/// Degrees of freedom.
pub const N_DOF: usize = 7;
/// Entries of the mechanical state `[q, q̇]`.
pub const N_MECH: usize = 2 * N_DOF;
/// Entries of the full state: mechanical state plus three energy integrals.
pub const N_STATE: usize = N_MECH + 3;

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
    N_DOF + I_WHEEL[0],
    N_DOF + I_WHEEL[1],
    N_DOF + I_WHEEL[2],
    N_DOF + I_WHEEL[3],
];
/// Index of the damper-dissipated energy in the state, J.
pub const I_DAMPER_J: usize = N_MECH;
/// Index of the net actuator work in the state, J.
pub const I_ACT_NET_J: usize = N_MECH + 1;
/// Index of the positive actuator work in the state, J.
pub const I_ACT_POS_J: usize = N_MECH + 2;

/// Corner index of the front-left corner (in every per-corner array).
pub const FL: usize = 0;
/// Corner index of the front-right corner.
pub const FR: usize = 1;
/// Corner index of the rear-left corner.
pub const RL: usize = 2;
/// Corner index of the rear-right corner.
pub const RR: usize = 3;
/// Corner names in corner order ([`FL`], [`FR`], [`RL`], [`RR`]).
pub const CORNERS: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// The full state vector (see the module docs of [`crate::ride`] for its layout).
pub type State = SVector<f64, N_STATE>;

/// Instantaneous quantities at one corner, derived from a state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CornerOutputs {
    /// Body corner height, m.
    pub body_height_m: f64,
    /// Body corner vertical velocity, m/s.
    pub body_velocity_m_per_s: f64,
    /// Suspension deflection `z_b - z_w` (extension positive), m.
    pub travel_m: f64,
    /// Actuator force on the body (up positive), N.
    pub actuator_force_n: f64,
    /// Actuator power `P = F_act (ż_b - ż_w)`, positive when drawn from the supply, W.
    pub actuator_power_w: f64,
    /// Total tyre normal force (static + dynamic, never negative), N.
    pub tyre_force_n: f64,
}

/// The ride model with its parameters resolved per corner (arrays in corner order).
#[derive(Debug, Clone)]
pub struct RideModel {
    pub(super) m_s: f64,
    pub(super) i_x: f64,
    pub(super) i_y: f64,
    pub(super) x_c: [f64; 4],
    pub(super) y_c: [f64; 4],
    pub(super) m_u: [f64; 4],
    pub(super) k_t: [f64; 4],
    pub(super) k_s: [f64; 4],
    pub(super) c_s: [f64; 4],
    pub(super) c_sky: f64,
    pub(super) n_static: [f64; 4],
    /// `1 / m_s`, `1 / I_y`, `1 / I_x`, `1 / m_u`: the derivative multiplies.
    inv_m_s: f64,
    inv_i_y: f64,
    inv_i_x: f64,
    inv_m_u: [f64; 4],
}

/// `max(v, 0)` as compare-and-select (NaN gives 0, as `f64::max(NaN, 0.0)` does).
#[inline(always)]
fn positive(v: f64) -> f64 {
    if v > 0.0 {
        v
    } else {
        0.0
    }
}

/// Sum of four corner values, `(fl + fr) + (rl + rr)`.
#[inline(always)]
fn sum4(v: [f64; 4]) -> f64 {
    (v[FL] + v[FR]) + (v[RL] + v[RR])
}

impl RideModel {
    /// Build the model. In `skyhook` mode the springs are scaled by `active_spring_scale` and the
    /// actuators act with `c_sky_n_s_per_m`; in `passive` mode there is no actuator.
    pub fn new(p: &RideParams, s: &SuspensionSpec) -> Self {
        Self::with_gravity(p, s, DEFAULT_GRAVITY_M_PER_S2)
    }

    /// As [`RideModel::new`] with an explicit gravitational acceleration (for the static tyre loads), m/s².
    pub fn with_gravity(p: &RideParams, s: &SuspensionSpec, g_m_per_s2: f64) -> Self {
        let (lf, lr, half_t) = (
            p.cg_to_front_axle_m,
            p.cg_to_rear_axle_m,
            0.5 * p.track_width_m,
        );
        let active = s.mode == SuspensionMode::Skyhook;
        let scale = if active { s.active_spring_scale } else { 1.0 };
        let wheelbase = lf + lr;
        // Static sprung load per corner from the moment balance about each axle.
        let sprung_front = 0.5 * p.sprung_mass_kg * g_m_per_s2 * lr / wheelbase;
        let sprung_rear = 0.5 * p.sprung_mass_kg * g_m_per_s2 * lf / wheelbase;
        let (muf, mur) = (p.unsprung_mass_front_kg, p.unsprung_mass_rear_kg);
        // A front and a rear value as the four corners.
        let axles = |front: f64, rear: f64| [front, front, rear, rear];
        let m_u = axles(muf, mur);
        Self {
            m_s: p.sprung_mass_kg,
            i_x: p.roll_inertia_kg_m2,
            i_y: p.pitch_inertia_kg_m2,
            x_c: axles(lf, -lr),
            y_c: [half_t, -half_t, half_t, -half_t],
            m_u,
            k_t: axles(
                p.tyre_stiffness_front_n_per_m,
                p.tyre_stiffness_rear_n_per_m,
            ),
            k_s: axles(
                scale * p.spring_stiffness_front_n_per_m,
                scale * p.spring_stiffness_rear_n_per_m,
            ),
            c_s: axles(p.damper_front_n_s_per_m, p.damper_rear_n_s_per_m),
            c_sky: if active { s.c_sky_n_s_per_m } else { 0.0 },
            n_static: axles(
                sprung_front + muf * g_m_per_s2,
                sprung_rear + mur * g_m_per_s2,
            ),
            inv_m_s: 1.0 / p.sprung_mass_kg,
            inv_i_y: 1.0 / p.pitch_inertia_kg_m2,
            inv_i_x: 1.0 / p.roll_inertia_kg_m2,
            inv_m_u: m_u.map(|m| 1.0 / m),
        }
    }

    /// Static tyre normal force per corner (sprung share plus wheel weight), N.
    pub fn static_tyre_force_n(&self) -> [f64; 4] {
        self.n_static
    }

    /// Static tyre deflection per corner: the lift-off threshold, m.
    pub fn static_tyre_deflection_m(&self) -> [f64; 4] {
        std::array::from_fn(|c| self.n_static[c] / self.k_t[c])
    }

    /// Body corner heights `z - x_i θ + y_i φ` of a state, m.
    #[inline]
    pub fn corner_body_heights_m(&self, x: &State) -> [f64; 4] {
        std::array::from_fn(|c| x[I_BOUNCE] - self.x_c[c] * x[I_PITCH] + self.y_c[c] * x[I_ROLL])
    }

    /// Time derivative of the state for road heights `z_road_m` under the four tyres (corner order).
    #[inline]
    pub fn derivative(&self, x: &State, z_road_m: &[f64; 4]) -> State {
        self.derivative_and_corners(x, z_road_m).0
    }

    /// [`RideModel::derivative`] and [`RideModel::corner_outputs`] of one state in one pass (the corner
    /// quantities are the derivative's intermediate results): the formulas of the module docs, corner by
    /// corner.
    #[inline]
    pub fn derivative_and_corners(
        &self,
        x: &State,
        z_road_m: &[f64; 4],
    ) -> (State, [CornerOutputs; 4]) {
        let mut d = State::zeros();
        let mut corners = [CornerOutputs::default(); 4];
        // Suspension force on the body, up positive, N, and power dissipated in the damper, W, per corner.
        let mut force = [0.0; 4];
        let mut damper_w = [0.0; 4];
        for c in 0..4 {
            let (x_c, y_c) = (self.x_c[c], self.y_c[c]);
            let z_w = x[I_WHEEL[c]];
            let body_height_m = x[I_BOUNCE] - x_c * x[I_PITCH] + y_c * x[I_ROLL];
            let body_velocity_m_per_s =
                x[I_BOUNCE_VEL] - x_c * x[I_PITCH_VEL] + y_c * x[I_ROLL_VEL];
            let rel_v = body_velocity_m_per_s - x[I_WHEEL_VEL[c]];
            let actuator_force_n = -self.c_sky * body_velocity_m_per_s;
            let travel_m = body_height_m - z_w;
            force[c] = -self.k_s[c] * travel_m - self.c_s[c] * rel_v + actuator_force_n;
            damper_w[c] = self.c_s[c] * rel_v * rel_v;
            let tyre_force_n = positive(self.n_static[c] + self.k_t[c] * (z_road_m[c] - z_w));
            d[I_WHEEL_VEL[c]] = (tyre_force_n - self.n_static[c] - force[c]) * self.inv_m_u[c];
            corners[c] = CornerOutputs {
                body_height_m,
                body_velocity_m_per_s,
                travel_m,
                actuator_force_n,
                actuator_power_w: actuator_force_n * rel_v,
                tyre_force_n,
            };
        }
        d.fixed_rows_mut::<N_DOF>(0)
            .copy_from(&x.fixed_rows::<N_DOF>(N_DOF));
        d[I_BOUNCE_VEL] = sum4(force) * self.inv_m_s;
        d[I_PITCH_VEL] = -sum4(std::array::from_fn(|c| self.x_c[c] * force[c])) * self.inv_i_y;
        d[I_ROLL_VEL] = sum4(std::array::from_fn(|c| self.y_c[c] * force[c])) * self.inv_i_x;
        let power = corners.map(|c| c.actuator_power_w);
        d[I_DAMPER_J] = sum4(damper_w);
        d[I_ACT_NET_J] = sum4(power);
        d[I_ACT_POS_J] = sum4(power.map(positive));
        (d, corners)
    }

    /// One classical RK4 step of the ride model over `h` ([`rk4::step_with_k1`]), in place: on entry `x`
    /// is the state and `k` its derivative (on the road at the start of the step); on return `x` is the
    /// new state, `k` its derivative on `z_road_end_m` (the next step's first stage) and `corners` its
    /// corner outputs. The two middle stages see `z_road_mid_m`, the last `z_road_end_m`.
    #[inline]
    pub fn rk4_step(
        &self,
        x: &mut State,
        k: &mut State,
        corners: &mut [CornerOutputs; 4],
        h: f64,
        z_road_mid_m: &[f64; 4],
        z_road_end_m: &[f64; 4],
    ) {
        // Stage times from 0: h/2, h/2, h.
        let mut f =
            |t: f64, s: &State| self.derivative(s, if t < h { z_road_mid_m } else { z_road_end_m });
        *x = rk4::step_with_k1(&mut f, 0.0, x, k, h);
        (*k, *corners) = self.derivative_and_corners(x, z_road_end_m);
    }

    /// Per-corner outputs of a state on road heights `z_road_m`.
    pub fn corner_outputs(&self, x: &State, z_road_m: &[f64; 4]) -> [CornerOutputs; 4] {
        self.derivative_and_corners(x, z_road_m).1
    }
}
