//! The ride model's parameters per corner, its state layout and its derivative (the equations of the
//! module docs of [`crate::ride`]), stepped by the generic RK4 of [`crate::numerics::rk4`].

use super::law::{Actuation, ActuatorForces, Ask, Law, LqrGain};
use super::layout::{
    Corners, State, StateExtent, FL, FR, I_ACT_FORCE, I_ACT_NEG_J, I_ACT_NET_J, I_ACT_POS_J,
    I_BOUNCE, I_BOUNCE_VEL, I_COPPER_J, I_DAMPER_J, I_PITCH, I_PITCH_VEL, I_ROLL, I_ROLL_VEL,
    I_WHEEL, I_WHEEL_VEL, N_DOF, N_IDEAL, N_MECH, N_PASSIVE, N_STATE, RL, RR,
};
use crate::numerics::rk4;
use nalgebra::{SMatrix, SVector};

/// Instantaneous quantities at one corner, derived from a state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CornerOutputs {
    /// Body corner height, m.
    pub body_height_m: f64,
    /// Body corner vertical velocity, m/s.
    pub body_velocity_m_per_s: f64,
    /// Suspension deflection `z_b - z_w` (extension positive), m.
    pub travel_m: f64,
    /// Actuator force asked by the law (before limit, band and lag), on the body, up positive, N.
    pub actuator_force_asked_n: f64,
    /// Actuator force delivered (acting on body and wheel), on the body, up positive, N.
    pub actuator_force_n: f64,
    /// Mechanical actuator power `P = F (ż_b - ż_w)`, positive when the actuator puts work in, W.
    pub actuator_power_w: f64,
    /// Electrical actuator power `P_el = P + (F/k_F)² R` (0 for the semi-active damper), positive when
    /// drawn, W.
    pub actuator_electrical_power_w: f64,
    /// Total tyre normal force (static + dynamic, never negative), N.
    pub tyre_force_n: f64,
}

/// The ride model with its parameters resolved per corner.
#[derive(Debug, Clone)]
pub struct RideModel {
    pub(super) m_s: f64,
    pub(super) i_x: f64,
    pub(super) i_y: f64,
    pub(super) x_c: Corners,
    pub(super) y_c: Corners,
    pub(super) m_u: Corners,
    pub(super) k_t: Corners,
    pub(super) k_s: Corners,
    /// Passive damper rates (zero where the semi-active damper replaces them), N s/m.
    pub(super) c_s: Corners,
    /// The control law and its actuator.
    pub(super) act: Actuation,
    pub(super) n_static: Corners,
    /// `1 / m_s`, `1 / I_y`, `1 / I_x`, `1 / m_u`: the derivative multiplies.
    pub(super) inv_m_s: f64,
    pub(super) inv_i_y: f64,
    pub(super) inv_i_x: f64,
    pub(super) inv_m_u: Corners,
}

/// Corner positions and velocities of a state (of a state's derivative: corner velocities and
/// accelerations).
pub(super) struct Kinematics {
    /// Body corner height `z - x_c θ + y_c φ`, m.
    pub(super) body_height_m: Corners,
    /// Body corner velocity, m/s.
    pub(super) body_velocity_m_per_s: Corners,
    /// Suspension deflection `z_b - z_w`, m.
    pub(super) travel_m: Corners,
    /// `ż_b - ż_w`, m/s.
    pub(super) rel_velocity_m_per_s: Corners,
}

/// Corner forces of a state.
struct Forces {
    /// Actuator forces (asked, limited, delivered) on the body, up positive, N.
    actuator: ActuatorForces,
    /// Spring, damper and actuator force on the body, up positive, N.
    suspension_force_n: Corners,
    /// Tyre normal force (never negative), N.
    tyre_force_n: Corners,
    /// Mechanical actuator power, W.
    actuator_power_w: Corners,
    /// Electrical actuator power, positive when drawn, W.
    electrical_power_w: Corners,
    /// Copper loss, W.
    copper_w: Corners,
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

/// The first `N` entries of a state, copied as one block.
#[inline(always)]
pub(super) fn prefix<const N: usize>(x: &State) -> SVector<f64, N> {
    let mut p = [0.0; N];
    p.copy_from_slice(&x.as_slice()[..N]);
    SVector::from(p)
}

/// Sum over the corners, `(fl + fr) + (rl + rr)`.
#[inline(always)]
fn sum4(v: &Corners) -> f64 {
    (v[FL] + v[FR]) + (v[RL] + v[RR])
}

impl RideModel {
    /// Put the LQR gain `K` (`u = -K x`) in force.
    pub(super) fn set_lqr_gain(&mut self, k: SMatrix<f64, 4, N_MECH>) {
        self.act.law = Law::Lqr(Box::new(LqrGain::new(k)));
    }

    /// `true` if the delivered force lags the asked one.
    pub(super) fn lagged(&self) -> bool {
        self.act.lagged
    }

    /// Static tyre normal force per corner (sprung share plus wheel weight), N.
    pub fn static_tyre_force_n(&self) -> [f64; 4] {
        self.n_static.into()
    }

    /// Static tyre deflection per corner: the lift-off threshold, m.
    pub fn static_tyre_deflection_m(&self) -> [f64; 4] {
        std::array::from_fn(|c| self.n_static[c] / self.k_t[c])
    }

    /// The LQR gain `K` (`u = -K x` over the mechanical state `[q, q̇]`, N per state unit), if the law
    /// is `lqr`.
    pub fn lqr_gain(&self) -> Option<SMatrix<f64, 4, N_MECH>> {
        match &self.act.law {
            Law::Lqr(k) => Some(k.k),
            Law::Passive | Law::Velocity(_) | Law::SemiActive(_) | Law::StateFeedback(_) => None,
        }
    }

    /// Largest actuator force per corner, N (infinite without a limit).
    pub fn force_max_n(&self) -> f64 {
        self.act.force_max_n
    }

    /// Body corner heights `z - x_i θ + y_i φ` of a state, m.
    #[inline]
    pub fn corner_body_heights_m(&self, x: &State) -> [f64; 4] {
        self.kinematics(x).body_height_m.into()
    }

    /// Time derivative of the state for road heights `z_road_m` under the four tyres (corner order).
    #[inline]
    pub fn derivative(&self, x: &State, z_road_m: &[f64; 4]) -> State {
        self.prefix_derivative::<N_STATE, false, _>(&self.act.law, x, z_road_m)
    }

    /// Body corner heights and velocities, suspension travel and relative velocity of a state.
    #[inline(always)]
    pub(super) fn kinematics<const N: usize>(&self, x: &SVector<f64, N>) -> Kinematics {
        let body = |q: usize| {
            Corners::repeat(x[I_BOUNCE + q]) - self.x_c * x[I_PITCH + q] + self.y_c * x[I_ROLL + q]
        };
        let body_height_m = body(0);
        let body_velocity_m_per_s = body(N_DOF);
        Kinematics {
            travel_m: body_height_m - x.fixed_rows::<4>(I_WHEEL[FL]),
            rel_velocity_m_per_s: body_velocity_m_per_s - x.fixed_rows::<4>(I_WHEEL_VEL[FL]),
            body_height_m,
            body_velocity_m_per_s,
        }
    }

    /// Actuator, suspension and tyre forces and the actuator powers at the corners (of the first `N`
    /// entries of a state; a passive extent has no actuator to ask).
    #[inline(always)]
    fn forces<const N: usize, const IDEAL: bool, L: Ask>(
        &self,
        law: &L,
        x: &SVector<f64, N>,
        k: &Kinematics,
        z_road_m: &[f64; 4],
    ) -> Forces {
        let actuator = if N > N_PASSIVE {
            self.act.forces::<N, IDEAL, L>(
                law,
                x,
                &k.body_velocity_m_per_s,
                &k.rel_velocity_m_per_s,
                z_road_m,
            )
        } else {
            ActuatorForces::none()
        };
        let f = &actuator.delivered;
        let suspension_force_n = -self.k_s.component_mul(&k.travel_m)
            - self.c_s.component_mul(&k.rel_velocity_m_per_s)
            + f;
        let tyre_deflection_m = Corners::from(*z_road_m) - x.fixed_rows::<4>(I_WHEEL[FL]);
        let actuator_power_w = f.component_mul(&k.rel_velocity_m_per_s);
        let (electrical_power_w, copper_w) = if IDEAL || self.act.electrical_is_mechanical {
            (actuator_power_w, Corners::zeros())
        } else {
            let copper_w = f.component_mul(f) * (self.act.copper_w_per_n2 * self.act.powered);
            ((actuator_power_w + copper_w) * self.act.powered, copper_w)
        };
        Forces {
            suspension_force_n,
            tyre_force_n: (self.n_static + self.k_t.component_mul(&tyre_deflection_m))
                .map(positive),
            electrical_power_w,
            actuator_power_w,
            copper_w,
            actuator,
        }
    }

    /// The time derivative of the first `N` entries of a state from the corner forces.
    #[inline(always)]
    fn rates<const N: usize>(
        &self,
        x: &SVector<f64, N>,
        k: &Kinematics,
        c: &Forces,
    ) -> SVector<f64, N> {
        let f = &c.suspension_force_n;
        let mut d = SVector::<f64, N>::zeros();
        d.fixed_rows_mut::<N_DOF>(0)
            .copy_from(&x.fixed_rows::<N_DOF>(N_DOF));
        d[I_BOUNCE_VEL] = sum4(f) * self.inv_m_s;
        d[I_PITCH_VEL] = -sum4(&self.x_c.component_mul(f)) * self.inv_i_y;
        d[I_ROLL_VEL] = sum4(&self.y_c.component_mul(f)) * self.inv_i_x;
        d.fixed_rows_mut::<4>(I_WHEEL_VEL[FL])
            .copy_from(&(c.tyre_force_n - self.n_static - f).component_mul(&self.inv_m_u));
        if N == N_STATE && self.act.lagged {
            d.fixed_rows_mut::<4>(I_ACT_FORCE[FL]).copy_from(
                &((c.actuator.limited - x.fixed_rows::<4>(I_ACT_FORCE[FL]))
                    * self.act.inv_tau_per_s),
            );
        }
        let rel_v = &k.rel_velocity_m_per_s;
        d[I_DAMPER_J] = sum4(&self.c_s.component_mul(rel_v).component_mul(rel_v));
        if N > I_ACT_NEG_J {
            d[I_ACT_NET_J] = sum4(&c.actuator_power_w);
            d[I_ACT_POS_J] = sum4(&c.electrical_power_w.map(positive));
            d[I_ACT_NEG_J] = sum4(&c.electrical_power_w.map(|p| positive(-p)));
        }
        if N > I_COPPER_J {
            d[I_COPPER_J] = sum4(&c.copper_w);
        }
        d
    }

    /// [`RideModel::derivative`] and [`RideModel::corner_outputs`] of one state in one pass (the corner
    /// quantities are the derivative's intermediate results): the formulas of the module docs on the
    /// four corners at once.
    #[inline(always)]
    pub fn derivative_and_corners(
        &self,
        x: &State,
        z_road_m: &[f64; 4],
    ) -> (State, [CornerOutputs; 4]) {
        self.prefix_derivative_and_corners::<N_STATE, false, _>(&self.act.law, x, z_road_m)
    }

    /// [`RideModel::derivative_and_corners`] of the first `N` entries of a state (the rates of those)
    /// under `law` (the model's own, or the same law as its own type).
    #[inline(always)]
    pub(super) fn prefix_derivative_and_corners<const N: usize, const IDEAL: bool, L: Ask>(
        &self,
        law: &L,
        x: &SVector<f64, N>,
        z_road_m: &[f64; 4],
    ) -> (SVector<f64, N>, [CornerOutputs; 4]) {
        let k = self.kinematics(x);
        let c = self.forces::<N, IDEAL, L>(law, x, &k, z_road_m);
        let d = self.rates(x, &k, &c);
        let corners = std::array::from_fn(|i| CornerOutputs {
            body_height_m: k.body_height_m[i],
            body_velocity_m_per_s: k.body_velocity_m_per_s[i],
            travel_m: k.travel_m[i],
            actuator_force_asked_n: c.actuator.asked[i],
            actuator_force_n: c.actuator.delivered[i],
            actuator_power_w: c.actuator_power_w[i],
            actuator_electrical_power_w: c.electrical_power_w[i],
            tyre_force_n: c.tyre_force_n[i],
        });
        (d, corners)
    }
    /// One classical RK4 step of the ride model over `h` ([`rk4::step_with_k1`]), in place: on entry `x`
    /// is the state and `k` its derivative (on the road at the start of the step); on return `x` is the
    /// new state, `k` its derivative on `z_road_end_m` (the next step's first stage) and `corners` its
    /// corner outputs. The two middle stages see `z_road_mid_m`, the last `z_road_end_m`.
    ///
    /// Only the entries the variant moves are integrated (a prefix of the state: no actuator entries
    /// without an actuator, no copper loss or lag states where the actuator has neither); the others
    /// keep their value, as their zero rate would leave them, and their rate in `k` is set to zero. The
    /// law is picked here, once per step, not at every stage.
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
        let road = (h, z_road_mid_m, z_road_end_m);
        match (self.act.extent(), &self.act.law) {
            (StateExtent::Passive, law) => {
                self.prefix_rk4_step::<N_PASSIVE, false, _>(law, x, k, corners, road)
            }
            (StateExtent::Ideal, Law::Velocity(law)) => {
                self.prefix_rk4_step::<N_IDEAL, true, _>(law, x, k, corners, road)
            }
            (StateExtent::Ideal, Law::Lqr(law)) => {
                self.prefix_rk4_step::<N_IDEAL, true, _>(&**law, x, k, corners, road)
            }
            (StateExtent::Ideal, Law::StateFeedback(law)) => {
                self.prefix_rk4_step::<N_IDEAL, true, _>(&**law, x, k, corners, road)
            }
            (StateExtent::Unlagged, law) => {
                self.prefix_rk4_step::<N_IDEAL, false, _>(law, x, k, corners, road)
            }
            (StateExtent::Ideal | StateExtent::Full, law) => {
                self.step_of::<N_STATE, false, _>(law, x, k, corners, road)
            }
        }
    }

    /// [`RideModel::rk4_step`] on the first `N` entries of the state under `law` (`IDEAL` as
    /// [`Actuation::forces`]); `road` is `(h, z_road_mid_m, z_road_end_m)`.
    #[inline(always)]
    pub(super) fn prefix_rk4_step<const N: usize, const IDEAL: bool, L: Ask>(
        &self,
        law: &L,
        x: &mut State,
        k: &mut State,
        corners: &mut [CornerOutputs; 4],
        road: (f64, &[f64; 4], &[f64; 4]),
    ) {
        let (mut xp, mut kp) = (prefix::<N>(x), prefix::<N>(k));
        self.step_of::<N, IDEAL, L>(law, &mut xp, &mut kp, corners, road);
        x.as_mut_slice()[..N].copy_from_slice(xp.as_slice());
        k.as_mut_slice()[..N].copy_from_slice(kp.as_slice());
        k.rows_mut(N, N_STATE - N).fill(0.0);
    }

    /// The RK4 step of the `N` entries `x` with derivative `k` under `law`, in place as
    /// [`RideModel::rk4_step`]; `road` as [`RideModel::prefix_rk4_step`].
    #[inline(always)]
    pub(super) fn step_of<const N: usize, const IDEAL: bool, L: Ask>(
        &self,
        law: &L,
        x: &mut SVector<f64, N>,
        k: &mut SVector<f64, N>,
        corners: &mut [CornerOutputs; 4],
        (h, z_road_mid_m, z_road_end_m): (f64, &[f64; 4], &[f64; 4]),
    ) {
        // Stage times from 0: h/2, h/2, h.
        let mut f = |t: f64, s: &SVector<f64, N>| {
            self.stage_derivative::<N, IDEAL, L>(
                law,
                s,
                if t < h { z_road_mid_m } else { z_road_end_m },
            )
        };
        *x = rk4::step_with_k1(&mut f, 0.0, x, k, h);
        (*k, *corners) = self.prefix_derivative_and_corners::<N, IDEAL, L>(law, x, z_road_end_m);
    }

    /// The derivative of the first `N` entries at one RK4 stage (kept out of line: docs/PERFORMANCE.md,
    /// "Shapes in the hot path").
    #[inline(never)]
    fn stage_derivative<const N: usize, const IDEAL: bool, L: Ask>(
        &self,
        law: &L,
        x: &SVector<f64, N>,
        z_road_m: &[f64; 4],
    ) -> SVector<f64, N> {
        self.prefix_derivative::<N, IDEAL, L>(law, x, z_road_m)
    }

    /// The derivative of the first `N` entries of a state under `law` (`IDEAL` as [`Actuation::forces`]).
    #[inline(always)]
    pub(super) fn prefix_derivative<const N: usize, const IDEAL: bool, L: Ask>(
        &self,
        law: &L,
        x: &SVector<f64, N>,
        z_road_m: &[f64; 4],
    ) -> SVector<f64, N> {
        let k = self.kinematics(x);
        let c = self.forces::<N, IDEAL, L>(law, x, &k, z_road_m);
        self.rates(x, &k, &c)
    }

    /// Per-corner outputs of a state on road heights `z_road_m`.
    pub fn corner_outputs(&self, x: &State, z_road_m: &[f64; 4]) -> [CornerOutputs; 4] {
        self.derivative_and_corners(x, z_road_m).1
    }
}
