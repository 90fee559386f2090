//! The exact discretisation of the ride in contact (`simulation.integrator: exact`), beside RK4.
//!
//! While every tyre is on the ground, no force limit bites and the law is linear (passive, skyhook,
//! groundhook, hybrid, LQR), the mechanical state `x = [q, q̇]` follows the linear time-invariant system
//! `ẋ = A x + E r(t)`: `A` the closed loop ([`RideModel::state_matrix`]), `E` the tyre stiffness over the
//! wheel mass at each wheel's acceleration, `r` the four road heights, m. Over one step `h` the road is
//! held as the quadratic through the three heights the RK4 step also reads (start, middle, end:
//! `r(s) = c0 + c1 s + c2 s²/2`, `s` in [0, h]), so
//!
//! `x(h) = Φ x(0) + Γ0 c0 + Γ1 c1 + Γ2 c2`, `Φ = e^{A h}`, `Γj = ∫_0^h e^{A (h - s)} E s^j / j! ds`,
//!
//! all four read off one matrix exponential of the augmented matrix
//! `[[A, E, 0, 0], [0, 0, I, 0], [0, 0, 0, I], [0, 0, 0, 0]] h` (Van Loan), computed once per variant.
//! The same at `h/2` gives the state at the middle of the step. The motion is then exact for that
//! road; a first-order hold (the chord, `c2 = 0`) would be second order on a curved road, which the
//! agreement with RK4 at a small step (1e-6 relative on the ride metrics) does not allow.
//!
//! The energy integrals (damper, actuator work, electrical energy, copper loss) are Simpson's rule on the
//! model's own rates at the start, middle and end states (fourth order, as the RK4 step carries them).
//!
//! A step is taken exactly only if at its start, middle and end every tyre force is positive and,
//! with a force limit, every asked force within it; otherwise the same step is taken by
//! [`RideModel::rk4_step`] from the same state (the hand-over needs nothing else: both steps start from
//! the state and its derivative, and both end with the new state's derivative and corner outputs). A
//! variant whose actuator has a lag or copper loss, or whose law is the semi-active damper, runs RK4
//! throughout ([`ExactStep::new`] gives `None`).

use super::law::{Ask, Law};
use super::layout::{State, StateExtent, I_WHEEL_VEL, N_IDEAL, N_MECH, N_PASSIVE};
use super::model::{CornerOutputs, RideModel};
use nalgebra::{DMatrix, SMatrix, SVector};

/// The three road samples of a step, stacked: start, middle, end (four corners each), m.
const N_ROAD: usize = 12;

/// The mechanical state.
type Mech = SVector<f64, N_MECH>;

/// One discretised interval: `x(t) = Φ x(0) + P [r_start; r_mid; r_end]`.
#[derive(Debug, Clone)]
struct Interval {
    /// `e^{A t}`.
    phi: SMatrix<f64, N_MECH, N_MECH>,
    /// The road samples' input matrix (the hold's `Γj` folded with its coefficients), 1/m · m.
    road: SMatrix<f64, N_MECH, N_ROAD>,
}

impl Interval {
    /// `x(t)` from `x(0) = x` and the road samples `u`.
    #[inline(always)]
    fn apply(&self, x: &Mech, u: &SVector<f64, N_ROAD>) -> Mech {
        self.phi * x + self.road * u
    }
}

/// The exact step of one variant at one step size (built once per variant).
#[derive(Debug, Clone)]
pub struct ExactStep {
    /// The step, s.
    h_s: f64,
    /// Over the whole step.
    end: Interval,
    /// Over its first half (the state Simpson's rule reads).
    mid: Interval,
}

/// Which integrator took a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepKind {
    /// The exact discretisation.
    Exact,
    /// RK4 (a tyre off the ground, a limit biting, or a law the exact step does not cover).
    Rk4,
}

impl ExactStep {
    /// The exact step of `model` over `h_s` (s), or `None` if the variant's actuator is one the exact
    /// step does not cover (a lag, copper loss, the semi-active damper) or the matrix exponential is not
    /// finite.
    pub fn new(model: &RideModel, h_s: f64) -> Option<Self> {
        if matches!(model.act.law, Law::SemiActive(_))
            || matches!(model.act.extent(), StateExtent::Full)
        {
            return None;
        }
        let a = model.state_matrix();
        let mut e = SMatrix::<f64, N_MECH, 4>::zeros();
        for c in 0..4 {
            e[(I_WHEEL_VEL[c], c)] = model.k_t[c] / model.m_u[c];
        }
        let (end, mid) = (
            interval(&a, &e, h_s, h_s)?,
            interval(&a, &e, 0.5 * h_s, h_s)?,
        );
        Some(Self { h_s, end, mid })
    }

    /// The step this was built for, s.
    pub fn h_s(&self) -> f64 {
        self.h_s
    }
}

/// `x(t) = Φ(t) x(0) + P(t) [r_start; r_mid; r_end]` for the quadratic road hold over a step `h` through
/// the three samples, at `t` (`h` or `h/2`); `None` if the exponential is not finite.
fn interval(
    a: &SMatrix<f64, N_MECH, N_MECH>,
    e: &SMatrix<f64, N_MECH, 4>,
    t: f64,
    h: f64,
) -> Option<Interval> {
    const N: usize = N_MECH + N_ROAD;
    let mut m = DMatrix::<f64>::zeros(N, N);
    m.view_mut((0, 0), (N_MECH, N_MECH)).copy_from(&(a * t));
    m.view_mut((0, N_MECH), (N_MECH, 4)).copy_from(&(e * t));
    for i in 0..8 {
        m[(N_MECH + i, N_MECH + 4 + i)] = t;
    }
    let f = m.exp();
    if f.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let phi = SMatrix::<f64, N_MECH, N_MECH>::from_fn(|r, c| f[(r, c)]);
    let g = |j: usize| SMatrix::<f64, N_MECH, 4>::from_fn(|r, c| f[(r, N_MECH + 4 * j + c)]);
    let (g0, g1, g2) = (g(0), g(1), g(2));
    // The quadratic through (0, r0), (h/2, rm), (h, re): c0 = r0, c1 = (-3 r0 + 4 rm - re) / h,
    // c2 = 4 (r0 - 2 rm + re) / h² (r = c0 + c1 s + c2 s²/2).
    let (ih, ih2) = (1.0 / h, 1.0 / (h * h));
    let p_start = g0 - g1 * (3.0 * ih) + g2 * (4.0 * ih2);
    let p_mid = g1 * (4.0 * ih) - g2 * (8.0 * ih2);
    let p_end = -g1 * ih + g2 * (4.0 * ih2);
    let mut road = SMatrix::<f64, N_MECH, N_ROAD>::zeros();
    road.fixed_columns_mut::<4>(0).copy_from(&p_start);
    road.fixed_columns_mut::<4>(4).copy_from(&p_mid);
    road.fixed_columns_mut::<4>(8).copy_from(&p_end);
    Some(Interval { phi, road })
}

/// `true` if a state's corner outputs allow the linear model: every tyre on the ground and, with a
/// limit `f_max`, every asked force within it.
#[inline(always)]
fn linear_at(corners: &[CornerOutputs; 4], limited: bool, f_max: f64) -> bool {
    corners
        .iter()
        .all(|c| c.tyre_force_n > 0.0 && (!limited || c.actuator_force_asked_n.abs() <= f_max))
}

impl RideModel {
    /// One ride step over `exact.h_s()` as [`RideModel::rk4_step`] does it (same arguments, and the
    /// road at the start of the step `z_road_start_m`), taken by the exact discretisation where it holds
    /// and by RK4 where it does not; returns which one took it.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn exact_step(
        &self,
        exact: &ExactStep,
        x: &mut State,
        k: &mut State,
        corners: &mut [CornerOutputs; 4],
        z_road_start_m: &[f64; 4],
        z_road_mid_m: &[f64; 4],
        z_road_end_m: &[f64; 4],
    ) -> StepKind {
        let roads = (z_road_start_m, z_road_mid_m, z_road_end_m);
        let taken = match (self.act.extent(), &self.act.law) {
            (StateExtent::Passive, law) => {
                self.exact_of::<N_PASSIVE, false, _>(law, exact, x, k, corners, roads)
            }
            (StateExtent::Ideal, Law::Velocity(law)) => {
                self.exact_of::<N_IDEAL, true, _>(law, exact, x, k, corners, roads)
            }
            (StateExtent::Ideal, Law::Lqr(law)) => {
                self.exact_of::<N_IDEAL, true, _>(&**law, exact, x, k, corners, roads)
            }
            (StateExtent::Unlagged, law) => {
                self.exact_of::<N_IDEAL, false, _>(law, exact, x, k, corners, roads)
            }
            _ => false,
        };
        if taken {
            StepKind::Exact
        } else {
            self.rk4_step(x, k, corners, exact.h_s, z_road_mid_m, z_road_end_m);
            StepKind::Rk4
        }
    }

    /// The exact step on the first `N` entries under `law` (`IDEAL` as [`super::law::Actuation::forces`]);
    /// `false`, with nothing changed, if the step leaves the linear model.
    #[inline(always)]
    fn exact_of<const N: usize, const IDEAL: bool, L: Ask>(
        &self,
        law: &L,
        exact: &ExactStep,
        x: &mut State,
        k: &mut State,
        corners: &mut [CornerOutputs; 4],
        (r0, rm, re): (&[f64; 4], &[f64; 4], &[f64; 4]),
    ) -> bool {
        let (limited, f_max) = (self.act.limited, self.act.force_max_n);
        if !linear_at(corners, limited, f_max) {
            return false;
        }
        let u = SVector::<f64, N_ROAD>::from_fn(|i, _| [r0, rm, re][i / 4][i % 4]);
        let x0: Mech = x.fixed_rows::<N_MECH>(0).into_owned();
        let xp: SVector<f64, N> = x.fixed_rows::<N>(0).into_owned();
        // The middle and end states: the mechanical part exact, the energies (not read by any rate)
        // as they were.
        let with_mech = |m: Mech| {
            let mut s = xp;
            s.fixed_rows_mut::<N_MECH>(0).copy_from(&m);
            s
        };
        let x_mid = with_mech(exact.mid.apply(&x0, &u));
        let (d_mid, c_mid) = self.prefix_derivative_and_corners::<N, IDEAL, L>(law, &x_mid, rm);
        if !linear_at(&c_mid, limited, f_max) {
            return false;
        }
        let mut x_end = with_mech(exact.end.apply(&x0, &u));
        let (d_end, c_end) = self.prefix_derivative_and_corners::<N, IDEAL, L>(law, &x_end, re);
        if !linear_at(&c_end, limited, f_max) {
            return false;
        }
        // Simpson's rule on the energy rates.
        let sixth = exact.h_s / 6.0;
        for i in N_MECH..N {
            x_end[i] += (k[i] + 4.0 * d_mid[i] + d_end[i]) * sixth;
        }
        x.fixed_rows_mut::<N>(0).copy_from(&x_end);
        k.fixed_rows_mut::<N>(0).copy_from(&d_end);
        *corners = c_end;
        true
    }
}
