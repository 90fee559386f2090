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
//! - Corner order everywhere: front-left, front-right, rear-left, rear-right ([`CORNERS`]).
//!
//! The state vector is `[q, q̇, E_damper, W_act, W_act+]` (17 entries): the last three are integrals carried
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

use crate::check;
use crate::error::Invalid;
use crate::vehicle::{RideParams, DEFAULT_GRAVITY_M_PER_S2};
use nalgebra::{Complex, DMatrix, DVector, SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Degrees of freedom.
pub const N_DOF: usize = 7;
/// Entries of the mechanical state `[q, q̇]`.
pub const N_MECH: usize = 2 * N_DOF;
/// Entries of the full state: mechanical state plus three energy integrals.
pub const N_STATE: usize = N_MECH + 3;
/// Index of the damper-dissipated energy in the state, J.
pub const I_DAMPER_J: usize = N_MECH;
/// Index of the net actuator work in the state, J.
pub const I_ACT_NET_J: usize = N_MECH + 1;
/// Index of the positive actuator work in the state, J.
pub const I_ACT_POS_J: usize = N_MECH + 2;
/// Corner names in state order.
pub const CORNERS: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// The full state vector (see the module docs for its layout).
pub type State = SVector<f64, N_STATE>;

/// How the suspension is controlled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SuspensionMode {
    /// Springs and dampers only.
    #[default]
    Passive,
    /// Fully active skyhook actuator at each corner, beside the passive damper (DESIGN §3).
    Skyhook,
}

fn default_c_sky() -> f64 {
    2500.0
}
fn default_spring_scale() -> f64 {
    0.75
}
fn one() -> f64 {
    1.0
}

/// The suspension as the scenario sets it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuspensionSpec {
    /// `passive` (default) or `skyhook`.
    #[serde(default)]
    pub mode: SuspensionMode,
    /// Skyhook gain per corner, N s/m (default 2500; DESIGN §3). Used in `skyhook` mode.
    #[serde(default = "default_c_sky")]
    pub c_sky_n_s_per_m: f64,
    /// Factor on the spring rates in `skyhook` mode (default 0.75, the study's ¾ springs).
    #[serde(default = "default_spring_scale")]
    pub active_spring_scale: f64,
    /// Actuator efficiency: the supply delivers `max(P, 0) / η` (default 1, as the study).
    #[serde(default = "one")]
    pub actuator_efficiency: f64,
}

impl Default for SuspensionSpec {
    fn default() -> Self {
        Self {
            mode: SuspensionMode::Passive,
            c_sky_n_s_per_m: default_c_sky(),
            active_spring_scale: default_spring_scale(),
            actuator_efficiency: 1.0,
        }
    }
}

impl SuspensionSpec {
    /// Range checks; `Invalid.field` is relative to the `suspension` mapping.
    pub fn validate(&self) -> Result<(), Invalid> {
        check::in_range("c_sky_n_s_per_m", self.c_sky_n_s_per_m, 0.0, 1e6, "N s/m")?;
        check::in_range_open_low(
            "active_spring_scale",
            self.active_spring_scale,
            0.0,
            2.0,
            "",
        )?;
        check::in_range_open_low(
            "actuator_efficiency",
            self.actuator_efficiency,
            0.0,
            1.0,
            "",
        )?;
        Ok(())
    }

    /// Short description for tables.
    pub fn describe(&self) -> String {
        match self.mode {
            SuspensionMode::Passive => "passive".to_string(),
            SuspensionMode::Skyhook => format!(
                "skyhook C_sky {} N s/m, springs x{}",
                self.c_sky_n_s_per_m, self.active_spring_scale
            ),
        }
    }
}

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

/// One mode of the linearised model.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// `bounce`, `pitch`, `roll` or `wheel hop`.
    pub kind: &'static str,
    /// Index (0..7) of the generalised coordinate that dominates the mode's kinetic energy.
    pub dominant_dof: usize,
    /// Undamped natural frequency |λ| / 2π, Hz.
    pub natural_hz: f64,
    /// Damped frequency Im(λ) / 2π, Hz.
    pub damped_hz: f64,
    /// Damping ratio -Re(λ) / |λ|.
    pub damping_ratio: f64,
    /// Mode shape (position part, real, normalised so the dominant entry is +1).
    pub shape: [f64; N_DOF],
    /// A mechanical state `[q, q̇]` that excites this mode alone: the real part of the complex eigenvector,
    /// scaled like `shape`. The linear free response from it is `Re(v e^{λt})`.
    pub initial_state: [f64; N_MECH],
}

/// The ride model with its parameters resolved per corner.
#[derive(Debug, Clone)]
pub struct RideModel {
    m_s: f64,
    i_x: f64,
    i_y: f64,
    x_c: [f64; 4],
    y_c: [f64; 4],
    m_u: [f64; 4],
    k_t: [f64; 4],
    k_s: [f64; 4],
    c_s: [f64; 4],
    c_sky: f64,
    n_static: [f64; 4],
    /// `1 / m_s`, `1 / I_y`, `1 / I_x`: the derivative multiplies.
    inv_m_s: f64,
    inv_i_y: f64,
    inv_i_x: f64,
    /// The corner parameters as lanes.
    lanes: Lanes,
}

/// Eigenvalues of `a` by the real Schur decomposition with a bounded number of iterations (None if it
/// does not converge: extreme parameter values must not hang a run).
fn eigenvalues(a: &SMatrix<f64, N_MECH, N_MECH>) -> Option<Vec<Complex<f64>>> {
    nalgebra::Schur::try_new(*a, f64::EPSILON, 10_000)
        .map(|s| s.complex_eigenvalues().iter().copied().collect())
}

/// Four `f64` lanes, one per corner: the element-wise operations below compile to packed vector
/// instructions.
#[derive(Debug, Clone, Copy, PartialEq)]
struct F4([f64; 4]);

impl F4 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        Self([v; 4])
    }
    #[inline(always)]
    fn at(s: &[f64], i: usize) -> Self {
        Self([s[i], s[i + 1], s[i + 2], s[i + 3]])
    }
    /// `max(v, 0)` per lane as compare-and-select (NaN gives 0, as `f64::max(NaN, 0.0)` does).
    #[inline(always)]
    fn pos(self) -> Self {
        Self(self.0.map(|v| if v > 0.0 { v } else { 0.0 }))
    }
    /// Sum of the lanes, `(l0 + l1) + (l2 + l3)`.
    #[inline(always)]
    fn sum(self) -> f64 {
        (self.0[0] + self.0[1]) + (self.0[2] + self.0[3])
    }
}

macro_rules! f4_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl std::ops::$tr for F4 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, o: F4) -> F4 {
                F4([
                    self.0[0] $op o.0[0],
                    self.0[1] $op o.0[1],
                    self.0[2] $op o.0[2],
                    self.0[3] $op o.0[3],
                ])
            }
        }
    };
}
f4_op!(Add, add, +);
f4_op!(Sub, sub, -);
f4_op!(Mul, mul, *);

/// The corner parameters as lanes (corner order) for the derivative.
#[derive(Debug, Clone, Copy)]
struct Lanes {
    x_c: F4,
    y_c: F4,
    neg_k_s: F4,
    c_s: F4,
    neg_c_sky: F4,
    k_t: F4,
    n_static: F4,
    inv_m_u: F4,
}

impl Lanes {
    /// All zero, until [`RideModel::with_lanes`] fills them.
    fn placeholder() -> Self {
        let z = F4::splat(0.0);
        Self {
            x_c: z,
            y_c: z,
            neg_k_s: z,
            c_s: z,
            neg_c_sky: z,
            k_t: z,
            n_static: z,
            inv_m_u: z,
        }
    }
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
        Self {
            m_s: p.sprung_mass_kg,
            i_x: p.roll_inertia_kg_m2,
            i_y: p.pitch_inertia_kg_m2,
            x_c: [lf, lf, -lr, -lr],
            y_c: [half_t, -half_t, half_t, -half_t],
            m_u: [muf, muf, mur, mur],
            k_t: [
                p.tyre_stiffness_front_n_per_m,
                p.tyre_stiffness_front_n_per_m,
                p.tyre_stiffness_rear_n_per_m,
                p.tyre_stiffness_rear_n_per_m,
            ],
            k_s: [
                scale * p.spring_stiffness_front_n_per_m,
                scale * p.spring_stiffness_front_n_per_m,
                scale * p.spring_stiffness_rear_n_per_m,
                scale * p.spring_stiffness_rear_n_per_m,
            ],
            c_s: [
                p.damper_front_n_s_per_m,
                p.damper_front_n_s_per_m,
                p.damper_rear_n_s_per_m,
                p.damper_rear_n_s_per_m,
            ],
            c_sky: if active { s.c_sky_n_s_per_m } else { 0.0 },
            n_static: [
                sprung_front + muf * g_m_per_s2,
                sprung_front + muf * g_m_per_s2,
                sprung_rear + mur * g_m_per_s2,
                sprung_rear + mur * g_m_per_s2,
            ],
            inv_m_s: 1.0 / p.sprung_mass_kg,
            inv_i_y: 1.0 / p.pitch_inertia_kg_m2,
            inv_i_x: 1.0 / p.roll_inertia_kg_m2,
            lanes: Lanes::placeholder(),
        }
        .with_lanes()
    }

    /// Fill `lanes` from the per-corner arrays (the one source of the corner parameters).
    fn with_lanes(mut self) -> Self {
        self.lanes = Lanes {
            x_c: F4(self.x_c),
            y_c: F4(self.y_c),
            neg_k_s: F4(self.k_s.map(|k| -k)),
            c_s: F4(self.c_s),
            neg_c_sky: F4::splat(-self.c_sky),
            k_t: F4(self.k_t),
            n_static: F4(self.n_static),
            inv_m_u: F4(self.m_u.map(|m| 1.0 / m)),
        };
        self
    }

    /// Static tyre normal force per corner (sprung share plus wheel weight), N.
    pub fn static_tyre_force_n(&self) -> [f64; 4] {
        self.n_static
    }

    /// Static tyre deflection per corner: the lift-off threshold, m.
    pub fn static_tyre_deflection_m(&self) -> [f64; 4] {
        std::array::from_fn(|i| self.n_static[i] / self.k_t[i])
    }

    /// Body corner heights `z - x_i θ + y_i φ` of a state, m.
    #[inline]
    pub fn corner_body_heights_m(&self, x: &State) -> [f64; 4] {
        std::array::from_fn(|i| x[0] - self.x_c[i] * x[1] + self.y_c[i] * x[2])
    }

    /// Time derivative of the state for road heights `z_road_m` under the four tyres (corner order).
    #[inline]
    pub fn derivative(&self, x: &State, z_road_m: &[f64; 4]) -> State {
        let mut d = [0.0; N_STATE];
        self.kernel(x.as_slice(), z_road_m, &mut d, None);
        State::from(d)
    }

    /// [`RideModel::derivative`] and [`RideModel::corner_outputs`] of one state in one pass (the corner
    /// quantities are the derivative's intermediate results).
    #[inline]
    pub fn derivative_and_corners(
        &self,
        x: &State,
        z_road_m: &[f64; 4],
    ) -> (State, [CornerOutputs; 4]) {
        let mut d = [0.0; N_STATE];
        let mut c = [CornerOutputs::default(); 4];
        self.kernel(x.as_slice(), z_road_m, &mut d, Some(&mut c));
        (State::from(d), c)
    }

    /// The derivative of `x` into `d`, and the corner outputs into `corners` when asked. The corners are
    /// computed in two pairs of lanes (front, rear), each pair written as two-element operations so the
    /// compiler maps them onto vector registers.
    #[inline(always)]
    fn kernel(
        &self,
        x: &[f64],
        zr: &[f64; 4],
        d: &mut [f64; N_STATE],
        corners: Option<&mut [CornerOutputs; 4]>,
    ) {
        let l = &self.lanes;
        let (z, th, ph) = (F4::splat(x[0]), F4::splat(x[1]), F4::splat(x[2]));
        let (vz, vth, vph) = (F4::splat(x[7]), F4::splat(x[8]), F4::splat(x[9]));
        let zw = F4::at(x, 3);
        let vw = F4::at(x, 10);
        let zb = z - l.x_c * th + l.y_c * ph;
        let vb = vz - l.x_c * vth + l.y_c * vph;
        let rel_v = vb - vw;
        let f_act = l.neg_c_sky * vb;
        let travel = zb - zw;
        let f = l.neg_k_s * travel - l.c_s * rel_v + f_act;
        let tyre = (l.n_static + l.k_t * (F4::at(zr, 0) - zw)).pos();
        let acc = (tyre - l.n_static - f) * l.inv_m_u;
        d[10..14].copy_from_slice(&acc.0);
        let p = f_act * rel_v;
        let total = [f, l.x_c * f, l.y_c * f, l.c_s * rel_v * rel_v, p, p.pos()].map(F4::sum);
        if let Some(c) = corners {
            for (i, c) in c.iter_mut().enumerate() {
                *c = CornerOutputs {
                    body_height_m: zb.0[i],
                    body_velocity_m_per_s: vb.0[i],
                    travel_m: travel.0[i],
                    actuator_force_n: f_act.0[i],
                    actuator_power_w: p.0[i],
                    tyre_force_n: tyre.0[i],
                };
            }
        }
        d[..N_DOF].copy_from_slice(&x[N_DOF..N_MECH]);
        d[7] = total[0] * self.inv_m_s;
        d[8] = -total[1] * self.inv_i_y;
        d[9] = total[2] * self.inv_i_x;
        d[I_DAMPER_J] = total[3];
        d[I_ACT_NET_J] = total[4];
        d[I_ACT_POS_J] = total[5];
    }

    /// One classical RK4 step of the ride model over `h` (the same stages and arithmetic as
    /// [`crate::numerics::rk4::step_with_k1`]), in place: on entry `x` is the state and `k` its derivative (on the
    /// road at the start of the step); on return `x` is the new state, `k` its derivative on
    /// `z_road_end_m` (the next step's first stage) and `corners` its corner outputs. The stage states
    /// carry the mechanical entries only: the energy integrals do not feed back into the derivative.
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
        let half = 0.5 * h;
        let xs: &mut [f64; N_STATE] = &mut x.data.0[0];
        let k1: &mut [f64; N_STATE] = &mut k.data.0[0];
        let stage = |x: &[f64; N_STATE], k: &[f64; N_STATE], c: f64| {
            let mut s = [0.0; N_MECH];
            for i in 0..N_MECH {
                s[i] = x[i] + k[i] * c;
            }
            s
        };
        let mut k2 = [0.0; N_STATE];
        self.stage_derivative(&stage(xs, k1, half), z_road_mid_m, &mut k2);
        let mut k3 = [0.0; N_STATE];
        self.stage_derivative(&stage(xs, &k2, half), z_road_mid_m, &mut k3);
        let mut k4 = [0.0; N_STATE];
        self.stage_derivative(&stage(xs, &k3, h), z_road_end_m, &mut k4);
        let sixth = h / 6.0;
        for i in 0..N_STATE {
            xs[i] += (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * sixth;
        }
        self.kernel(xs, z_road_end_m, k1, Some(corners));
    }

    /// The derivative at one RK4 stage state (kept out of line: four inlined copies cost more).
    #[inline(never)]
    fn stage_derivative(&self, s: &[f64; N_MECH], zr: &[f64; 4], d: &mut [f64; N_STATE]) {
        self.kernel(s, zr, d, None);
    }

    /// Per-corner outputs of a state on road heights `z_road_m`.
    pub fn corner_outputs(&self, x: &State, z_road_m: &[f64; 4]) -> [CornerOutputs; 4] {
        self.derivative_and_corners(x, z_road_m).1
    }

    /// Mechanical energy of a state relative to static equilibrium on a flat road (kinetic plus spring and
    /// tyre potential, linear tyres), J. With the road at zero and all tyres in contact, the change of this
    /// energy equals actuator work minus damper dissipation.
    pub fn mechanical_energy_j(&self, x: &State) -> f64 {
        let q = x.fixed_rows::<N_DOF>(0).into_owned();
        let v = x.fixed_rows::<N_DOF>(N_DOF).into_owned();
        let (m, _, k) = self.linear_matrices();
        0.5 * (v.transpose() * m * v)[0] + 0.5 * (q.transpose() * k * q)[0]
    }

    /// Corner Jacobian: body-corner height = `J_i · [z, θ, φ]`.
    fn jacobian(&self, i: usize) -> [f64; 3] {
        [1.0, -self.x_c[i], self.y_c[i]]
    }

    /// Mass, damping and stiffness matrices of the linearised model (tyres always in contact, skyhook as an
    /// actuator force `-C_sky ż_b,i` between body and wheel, so `C` is not symmetric then), in the
    /// coordinates `q`.
    pub fn linear_matrices(&self) -> (SMatrix<f64, 7, 7>, SMatrix<f64, 7, 7>, SMatrix<f64, 7, 7>) {
        let mut m = SMatrix::<f64, 7, 7>::zeros();
        let mut c = SMatrix::<f64, 7, 7>::zeros();
        let mut k = SMatrix::<f64, 7, 7>::zeros();
        m[(0, 0)] = self.m_s;
        m[(1, 1)] = self.i_y;
        m[(2, 2)] = self.i_x;
        for i in 0..4 {
            m[(3 + i, 3 + i)] = self.m_u[i];
            // Suspension element between body corner (J_i q_body) and wheel i: coupling vector b = [J_i, -e_i].
            let mut b = SVector::<f64, 7>::zeros();
            let j = self.jacobian(i);
            b[0] = j[0];
            b[1] = j[1];
            b[2] = j[2];
            b[3 + i] = -1.0;
            k += b * b.transpose() * self.k_s[i];
            c += b * b.transpose() * self.c_s[i];
            // Skyhook: a force set by the body corner's absolute velocity (s · q̇), acting between body and
            // wheel like the suspension (b): not symmetric.
            let mut s = SVector::<f64, 7>::zeros();
            s[0] = j[0];
            s[1] = j[1];
            s[2] = j[2];
            c += b * s.transpose() * self.c_sky;
            k[(3 + i, 3 + i)] += self.k_t[i];
        }
        (m, c, k)
    }

    /// State matrix `A` of the linearised model: `d[q, q̇]/dt = A [q, q̇]`.
    pub fn state_matrix(&self) -> SMatrix<f64, N_MECH, N_MECH> {
        let (m, c, k) = self.linear_matrices();
        let minv = SMatrix::<f64, 7, 7>::from_diagonal(&m.diagonal().map(|v| 1.0 / v));
        let mut a = SMatrix::<f64, N_MECH, N_MECH>::zeros();
        a.fixed_view_mut::<7, 7>(0, 7)
            .copy_from(&SMatrix::<f64, 7, 7>::identity());
        a.fixed_view_mut::<7, 7>(7, 0).copy_from(&(-minv * k));
        a.fixed_view_mut::<7, 7>(7, 7).copy_from(&(-minv * c));
        a
    }

    /// Eigen-analysis of the linearised model: one [`Mode`] per complex-conjugate pair (over-damped real
    /// pairs are skipped), sorted by natural frequency. Mode shapes come from inverse iteration on `A`.
    /// Empty if the eigenvalue iteration does not converge (bounded, see [`RideModel::max_eigen_rad_per_s`]).
    pub fn modes(&self) -> Vec<Mode> {
        let a = self.state_matrix();
        let (m, _, _) = self.linear_matrices();
        let Some(eig) = eigenvalues(&a) else {
            return Vec::new();
        };
        let ad =
            DMatrix::<Complex<f64>>::from_fn(N_MECH, N_MECH, |r, c| Complex::new(a[(r, c)], 0.0));
        let mut modes = Vec::new();
        for lam in eig.iter().filter(|l| l.im > 1e-9) {
            let shift = *lam + Complex::new(1e-9 * lam.norm(), 1e-9 * lam.norm());
            let mut shifted = ad.clone();
            for d in 0..N_MECH {
                shifted[(d, d)] -= shift;
            }
            let lu = shifted.lu();
            let mut v = DVector::<Complex<f64>>::from_element(N_MECH, Complex::new(1.0, 0.3));
            for _ in 0..3 {
                let Some(w) = lu.solve(&v) else { break };
                let n = w.norm();
                v = w / Complex::new(n, 0.0);
            }
            // Kinetic-energy share of each coordinate identifies the mode.
            let share: Vec<f64> = (0..N_DOF).map(|j| m[(j, j)] * v[j].norm_sqr()).collect();
            let dom = (0..N_DOF)
                .max_by(|&p, &q| share[p].total_cmp(&share[q]))
                .unwrap_or(0);
            // Rotate so the dominant entry is real and positive, then keep the real part.
            let phase = v[dom] / Complex::new(v[dom].norm(), 0.0);
            let scale = Complex::new(v[dom].norm(), 0.0) * phase;
            let initial_state: [f64; N_MECH] = std::array::from_fn(|j| (v[j] / scale).re);
            let shape: [f64; N_DOF] = std::array::from_fn(|j| initial_state[j]);
            let kind = match dom {
                0 => "bounce",
                1 => "pitch",
                2 => "roll",
                _ => "wheel hop",
            };
            let wn = lam.norm();
            modes.push(Mode {
                kind,
                dominant_dof: dom,
                natural_hz: wn / (2.0 * std::f64::consts::PI),
                damped_hz: lam.im / (2.0 * std::f64::consts::PI),
                damping_ratio: -lam.re / wn,
                shape,
                initial_state,
            });
        }
        modes.sort_by(|p, q| p.natural_hz.total_cmp(&q.natural_hz));
        modes
    }

    /// Largest eigenvalue magnitude of the linearised model, rad/s (sets the stable RK4 step).
    /// If the eigenvalue iteration does not converge, the Gershgorin bound (largest absolute row sum of
    /// `A`), which is never below the true value.
    pub fn max_eigen_rad_per_s(&self) -> f64 {
        let a = self.state_matrix();
        match eigenvalues(&a) {
            Some(eig) => eig.iter().map(|l| l.norm()).fold(0.0, f64::max),
            None => a
                .row_iter()
                .map(|r| r.iter().map(|v| v.abs()).sum::<f64>())
                .fold(0.0, f64::max),
        }
    }

    /// Largest step the simulation accepts: at most 1/20 of the period of the fastest mode and inside
    /// RK4's stability region with margin (|λ| h ≤ 2.5), s.
    pub fn max_step_s(&self) -> f64 {
        let lam = self.max_eigen_rad_per_s();
        let f_max = lam / (2.0 * std::f64::consts::PI);
        (1.0 / (20.0 * f_max)).min(2.5 / lam)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::Vehicle;

    fn params() -> RideParams {
        let v: Vehicle = serde_yaml::from_str(
            crate::resources::find(crate::resources::ResourceKind::Vehicle, "small_car")
                .unwrap()
                .text,
        )
        .unwrap();
        v.ride
    }

    /// The plain scalar derivative, written straight from the module docs (the reference for the
    /// vectorised kernel).
    fn derivative_reference(m: &RideModel, x: &State, zr: &[f64; 4]) -> State {
        let mut d = State::zeros();
        for k in 0..N_DOF {
            d[k] = x[N_DOF + k];
        }
        for i in 0..4 {
            let zb = x[0] - m.x_c[i] * x[1] + m.y_c[i] * x[2];
            let vb = x[7] - m.x_c[i] * x[8] + m.y_c[i] * x[9];
            let rel_v = vb - x[10 + i];
            let f_act = -m.c_sky * vb;
            let f = -m.k_s[i] * (zb - x[3 + i]) - m.c_s[i] * rel_v + f_act;
            let n = (m.n_static[i] + m.k_t[i] * (zr[i] - x[3 + i])).max(0.0);
            d[7] += f / m.m_s;
            d[8] -= m.x_c[i] * f / m.i_y;
            d[9] += m.y_c[i] * f / m.i_x;
            d[10 + i] = (n - m.n_static[i] - f) / m.m_u[i];
            d[I_DAMPER_J] += m.c_s[i] * rel_v * rel_v;
            d[I_ACT_NET_J] += f_act * rel_v;
            d[I_ACT_POS_J] += (f_act * rel_v).max(0.0);
        }
        d
    }

    /// A reproducible state with every entry moving, large enough to lift one tyre off.
    fn busy_state(seed: u64) -> (State, [f64; 4]) {
        let mut u = seed;
        let mut next = move || {
            u = u
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (u >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut x = State::zeros();
        for i in 0..N_DOF {
            x[i] = 0.05 * next();
            x[N_DOF + i] = 0.8 * next();
        }
        x[3] = 0.1; // well above the road: the front-left tyre is off the ground
        let zr = std::array::from_fn(|_| 0.02 * next());
        (x, zr)
    }

    #[test]
    fn vectorised_derivative_and_rk4_step_equal_the_plain_formulas() {
        for spec in [
            SuspensionSpec::default(),
            SuspensionSpec {
                mode: SuspensionMode::Skyhook,
                ..SuspensionSpec::default()
            },
        ] {
            let m = RideModel::new(&params(), &spec);
            for seed in 0..50 {
                let (x, zr) = busy_state(seed);
                let (fast, corners) = m.derivative_and_corners(&x, &zr);
                let slow = derivative_reference(&m, &x, &zr);
                for i in 0..N_STATE {
                    let tol = 1e-12 * (1.0 + slow[i].abs());
                    assert!(
                        (fast[i] - slow[i]).abs() <= tol,
                        "entry {i}: {} vs {}",
                        fast[i],
                        slow[i]
                    );
                }
                assert_eq!(
                    corners[0].tyre_force_n, 0.0,
                    "seed {seed}: the lifted tyre carries nothing"
                );
                // The in-place RK4 step against the generic stepper on the reference derivative.
                let h = 1e-3;
                let zr_mid = zr.map(|z| 0.5 * z);
                let mut f = |t: f64, s: &State| {
                    derivative_reference(&m, s, if t < 0.75 * h { &zr_mid } else { &zr })
                };
                let k1 = derivative_reference(&m, &x, &[0.0; 4]);
                let want = crate::numerics::rk4::step_with_k1(&mut f, 0.0, &x, &k1, h);
                let (mut got, mut k, mut c) = (x, k1, [CornerOutputs::default(); 4]);
                m.rk4_step(&mut got, &mut k, &mut c, h, &zr_mid, &zr);
                for i in 0..N_STATE {
                    let tol = 1e-12 * (1.0 + want[i].abs());
                    assert!(
                        (got[i] - want[i]).abs() <= tol,
                        "rk4 entry {i}: {} vs {}",
                        got[i],
                        want[i]
                    );
                }
                let k_want = derivative_reference(&m, &want, &zr);
                assert!((k - k_want).amax() <= 1e-9 * (1.0 + k_want.amax()));
            }
        }
    }

    #[test]
    fn pure_pitch_and_roll_move_the_corners_with_the_documented_signs() {
        let m = RideModel::new(&params(), &SuspensionSpec::default());
        let mut x = State::zeros();
        x[1] = 0.01; // nose down
        let h = m.corner_body_heights_m(&x);
        assert!(h[0] < 0.0 && h[1] < 0.0, "front corners go down: {h:?}");
        assert!(h[2] > 0.0 && h[3] > 0.0, "rear corners go up: {h:?}");
        assert!((h[0] + 1.12 * 0.01).abs() < 1e-15 && (h[2] - 1.51 * 0.01).abs() < 1e-15);
        let mut x = State::zeros();
        x[2] = 0.01; // left up
        let h = m.corner_body_heights_m(&x);
        assert!(h[0] > 0.0 && h[2] > 0.0, "left corners go up: {h:?}");
        assert!(h[1] < 0.0 && h[3] < 0.0, "right corners go down: {h:?}");
        assert!((h[0] - 0.72 * 0.01).abs() < 1e-15);
    }

    #[test]
    fn static_deflection_is_the_designs_lift_off_threshold() {
        let m = RideModel::new(&params(), &SuspensionSpec::default());
        let d = m.static_tyre_deflection_m();
        // DESIGN §2: about 23 mm front and 18 mm rear.
        assert!(
            (d[0] - 0.023).abs() < 0.001 && (d[2] - 0.018).abs() < 0.001,
            "{d:?}"
        );
    }

    #[test]
    fn eigen_frequencies_are_in_the_designs_bands() {
        let m = RideModel::new(&params(), &SuspensionSpec::default());
        let modes = m.modes();
        assert_eq!(modes.len(), 7, "{modes:#?}");
        for kind in ["bounce", "pitch", "roll"] {
            let md = modes.iter().find(|md| md.kind == kind).unwrap();
            assert!((1.0..1.6).contains(&md.natural_hz), "{kind}: {md:?}");
        }
        let hops: Vec<_> = modes.iter().filter(|md| md.kind == "wheel hop").collect();
        assert_eq!(hops.len(), 4);
        for md in hops {
            assert!((10.0..12.5).contains(&md.natural_hz), "{md:?}");
        }
    }
}
