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
//! `[[A, E, 0, 0], [0, 0, I, 0], [0, 0, 0, I], [0, 0, 0, 0]] h` (Van Loan), computed once per variant
//! and folded into one 14 × 26 matrix over `[x; r_start; r_mid; r_end]`. The motion is then exact for
//! that road; a first-order hold (the chord, `c2 = 0`) would misplace a curved road by O(h²) within a
//! step, the quadratic by O(h³).
//!
//! The energy integrals (damper, net actuator work, positive and negative electrical energy) are the
//! two-point Hermite rule `∫ f = h/2 (f0 + f1) + h²/12 (ḟ0 - ḟ1)` (fourth order, as the RK4 step carries
//! them): `f` the model's own rates at the start and end states, `ḟ` their time derivatives from the
//! states and their derivatives (`d/dt c v² = 2 c v a`, `d/dt F v = Ḟ v + F a`, `Ḟ` the linear law on
//! the derivative; `max(P, 0)` has the slope of `P` where `P > 0`; where the rule, across the kink of
//! `max`, would let the positive or negative electrical energy fall, that step's gain is zero). In the steps
//! this covers, the electrical power is the mechanical one (a powered actuator without copper loss) or
//! zero (the semi-active damper: it has no supply, its net work `∫ F v` is what it dissipates).
//!
//! The semi-active damper: its force is the desired velocity law `F* = -a ż_b + b ż_w` clipped into
//! the band `-[c_min, c_max] (ż_b - ż_w)`; while the clip is not active (`F*` inside the band) the
//! force is `F*`, a linear law, and the closed loop is the desired law's on the model without passive
//! dampers (the semi-active damper replaces them): `A` is [`RideModel::state_matrix`] of the model with
//! the desired law in force, not the semi-active model's own (which linearises at `c_max`).
//!
//! A step is taken exactly only if at its start and end every tyre force is positive and, with a
//! force limit, every asked force below it (not at the limit, as the time limited counts it:
//! [`super::energy`]; for the semi-active damper: every delivered force the
//! asked one, the clip and the limit not active); otherwise the same step is taken by
//! [`RideModel::rk4_step`] from the same state (the hand-over needs nothing else: both steps start from
//! the state and its derivative, and both end with the new state's derivative and corner outputs). A
//! variant whose actuator has a lag or copper loss runs RK4 throughout ([`ExactStep::new`] gives
//! `None`).

use super::law::{at_limit, Ask, Law};
use super::layout::{Corners, State, StateExtent, I_WHEEL_VEL, N_IDEAL, N_MECH, N_PASSIVE};
use super::model::{prefix, CornerOutputs, RideModel};
use nalgebra::{DMatrix, SMatrix, SVector};

/// The three road samples of a step, stacked: start, middle, end (four corners each), m.
const N_ROAD: usize = 12;

/// Rows of a column taken two at a time (one SSE2 register).
const N_PAIRS: usize = N_MECH / 2;

/// Two consecutive rows of a column: an SSE2 register on x86-64 (baseline: no `target-cpu` needed),
/// else a plain pair; the product is the same multiplies and adds in the same order either way.
#[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
type Pair = std::arch::x86_64::__m128d;
#[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
type Pair = [f64; 2];

/// The columns of the step matrix by row pairs (a column is 14 doubles).
#[derive(Debug, Clone, Copy)]
struct Columns([[Pair; N_PAIRS]; N_IN]);

/// The pair `[lo, hi]`.
#[inline(always)]
fn pair(lo: f64, hi: f64) -> Pair {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    // SAFETY: the intrinsic needs SSE2, which this build has (the cfg).
    return unsafe { std::arch::x86_64::_mm_set_pd(hi, lo) };
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
    return [lo, hi];
}

/// `acc + col z` pair by pair: one multiply and one add per pair (SSE2 `mulpd`, `addpd`; no fused
/// multiply-add, so the same result as the scalar code).
#[inline(always)]
fn axpy(acc: &mut [Pair; N_PAIRS], col: &[Pair; N_PAIRS], z: f64) {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    {
        use std::arch::x86_64::{_mm_add_pd, _mm_mul_pd, _mm_set1_pd};
        // SAFETY: the intrinsics need SSE2, which this build has (the cfg); they read no memory.
        unsafe {
            let zz = _mm_set1_pd(z);
            for (a, c) in acc.iter_mut().zip(col) {
                *a = _mm_add_pd(*a, _mm_mul_pd(*c, zz));
            }
        }
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
    for (a, c) in acc.iter_mut().zip(col) {
        a[0] += c[0] * z;
        a[1] += c[1] * z;
    }
}

/// The two entries of a pair, `[lo, hi]`.
#[inline(always)]
fn unpair(p: Pair) -> [f64; 2] {
    #[cfg(all(target_arch = "x86_64", target_feature = "sse2"))]
    {
        use std::arch::x86_64::{_mm_cvtsd_f64, _mm_unpackhi_pd};
        // SAFETY: the intrinsics need SSE2, which this build has (the cfg); they read no memory.
        unsafe { [_mm_cvtsd_f64(p), _mm_cvtsd_f64(_mm_unpackhi_pd(p, p))] }
    }
    #[cfg(not(all(target_arch = "x86_64", target_feature = "sse2")))]
    p
}

/// The exact step of one variant at one step size (built once per variant).
#[derive(Debug, Clone)]
pub struct ExactStep {
    /// The step, s.
    h_s: f64,
    /// `x(h) = M [x(0); r_start; r_mid; r_end]` by columns: `Φ`, then the hold's `Γj` folded with
    /// its coefficients (one column block per road sample).
    m: Columns,
}

/// What an exact step leaves for the next step of the same state: the energy rates' slopes at its
/// end state, the next step's start slopes (so each step evaluates them once). Start a state with
/// [`Carry::default`] (nothing carried) and pass the same one to each of its steps; a step that RK4
/// takes carries nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct Carry {
    /// The slopes at the state the last step ended on, W/s (as [`RideModel::exact_step`] computes them).
    slopes: Option<[f64; 4]>,
}

/// Which integrator took a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepKind {
    /// The exact discretisation.
    Exact,
    /// RK4 (a tyre off the ground, a limit or the semi-active clip biting, or a law the exact step
    /// does not cover).
    Rk4,
}

impl ExactStep {
    /// The exact step of `model` over `h_s` (s), or `None` if the variant's actuator is one the exact
    /// step does not cover (a lag, copper loss) or the matrix exponential is not finite.
    pub fn new(model: &RideModel, h_s: f64) -> Option<Self> {
        if matches!(model.act.extent(), StateExtent::Full) {
            return None;
        }
        let a = match &model.act.law {
            // The unclipped semi-active damper: its desired law alone (`c_s` is already zero).
            Law::SemiActive(sa) => {
                let mut unclipped = model.clone();
                unclipped.act.law = Law::Velocity(sa.desired.clone());
                unclipped.state_matrix()
            }
            // A gain on the tyre deflection feeds the road through: not the road hold below.
            Law::StateFeedback(f) if f.reads_road => return None,
            Law::Passive | Law::Velocity(_) | Law::Lqr(_) | Law::StateFeedback(_) => {
                model.state_matrix()
            }
        };
        let mut e = SMatrix::<f64, N_MECH, 4>::zeros();
        for c in 0..4 {
            e[(I_WHEEL_VEL[c], c)] = model.k_t[c] / model.m_u[c];
        }
        let m = discretise(&a, &e, h_s)?;
        Some(Self {
            h_s,
            m: Columns(std::array::from_fn(|c| {
                std::array::from_fn(|p| pair(m[(2 * p, c)], m[(2 * p + 1, c)]))
            })),
        })
    }

    /// The step this was built for, s.
    pub fn h_s(&self) -> f64 {
        self.h_s
    }

    /// `x(h)` from `x(0) = x` (its mechanical entries) and the road samples `roads` (start, middle,
    /// end): `M`'s columns scaled and summed in column order on plain arrays, which the compiler keeps
    /// in vector registers.
    #[inline(always)]
    fn apply(&self, x: &[f64], roads: [&[f64; 4]; 3]) -> [f64; N_MECH] {
        let (phi, gamma) = self.m.0.split_at(N_MECH);
        let mut acc = [pair(0.0, 0.0); N_PAIRS];
        for (col, &z) in phi.iter().zip(x) {
            axpy(&mut acc, col, z);
        }
        for (cols, road) in gamma.chunks_exact(4).zip(roads) {
            for (col, &z) in cols.iter().zip(road) {
                axpy(&mut acc, col, z);
            }
        }
        let acc = acc.map(unpair);
        std::array::from_fn(|r| acc[r / 2][r % 2])
    }
}

/// Columns of the step matrix: the mechanical state and the road samples.
const N_IN: usize = N_MECH + N_ROAD;

/// `x(h) = M [x(0); r_start; r_mid; r_end]` for the quadratic road hold through the three samples of a
/// step `h`; `None` if the exponential is not finite.
fn discretise(
    a: &SMatrix<f64, N_MECH, N_MECH>,
    e: &SMatrix<f64, N_MECH, 4>,
    h: f64,
) -> Option<SMatrix<f64, N_MECH, N_IN>> {
    let mut m = DMatrix::<f64>::zeros(N_IN, N_IN);
    m.view_mut((0, 0), (N_MECH, N_MECH)).copy_from(&(a * h));
    m.view_mut((0, N_MECH), (N_MECH, 4)).copy_from(&(e * h));
    for i in 0..8 {
        m[(N_MECH + i, N_MECH + 4 + i)] = h;
    }
    let f = m.exp();
    if f.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let g = |j: usize| SMatrix::<f64, N_MECH, 4>::from_fn(|r, c| f[(r, N_MECH + 4 * j + c)]);
    let (g0, g1, g2) = (g(0), g(1), g(2));
    // The quadratic through (0, r0), (h/2, rm), (h, re): c0 = r0, c1 = (-3 r0 + 4 rm - re) / h,
    // c2 = 4 (r0 - 2 rm + re) / h² (r = c0 + c1 s + c2 s²/2).
    let (ih, ih2) = (1.0 / h, 1.0 / (h * h));
    let mut out = SMatrix::<f64, N_MECH, N_IN>::zeros();
    out.fixed_columns_mut::<N_MECH>(0)
        .copy_from(&SMatrix::<f64, N_MECH, N_MECH>::from_fn(|r, c| f[(r, c)]));
    out.fixed_columns_mut::<4>(N_MECH)
        .copy_from(&(g0 - g1 * (3.0 * ih) + g2 * (4.0 * ih2)));
    out.fixed_columns_mut::<4>(N_MECH + 4)
        .copy_from(&(g1 * (4.0 * ih) - g2 * (8.0 * ih2)));
    out.fixed_columns_mut::<4>(N_MECH + 8)
        .copy_from(&(-g1 * ih + g2 * (4.0 * ih2)));
    Some(out)
}

/// `true` if a state's corner outputs allow the linear model: every tyre on the ground and no asked
/// force at the limit `f_max` ([`at_limit`]; infinite without one); `SEMI` (the semi-active damper, no
/// lag): every delivered force the asked one (neither the band's clip nor the limit active).
#[inline(always)]
fn linear_at<const SEMI: bool>(corners: &[CornerOutputs; 4], f_max: f64) -> bool {
    corners.iter().all(|c| {
        c.tyre_force_n > 0.0
            && if SEMI {
                c.actuator_force_n == c.actuator_force_asked_n
            } else {
                !at_limit(c.actuator_force_asked_n, f_max)
            }
    })
}

impl RideModel {
    /// One ride step over `exact.h_s()` as [`RideModel::rk4_step`] does it (same arguments, and the
    /// road at the start of the step `z_road_start_m`), taken by the exact discretisation where it holds
    /// and by RK4 where it does not; returns which one took it. `carry` is the state's [`Carry`].
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn exact_step(
        &self,
        exact: &ExactStep,
        carry: &mut Carry,
        x: &mut State,
        k: &mut State,
        corners: &mut [CornerOutputs; 4],
        z_road_start_m: &[f64; 4],
        z_road_mid_m: &[f64; 4],
        z_road_end_m: &[f64; 4],
    ) -> StepKind {
        let roads = (z_road_start_m, z_road_mid_m, z_road_end_m);
        let taken = match (self.act.extent(), &self.act.law) {
            (StateExtent::Passive, law) => self.exact_of::<N_PASSIVE, false, false, _, _>(
                law, law, exact, carry, x, k, corners, roads,
            ),
            (StateExtent::Ideal, Law::Velocity(law)) => self
                .exact_of::<N_IDEAL, true, false, _, _>(
                    law, law, exact, carry, x, k, corners, roads,
                ),
            (StateExtent::Ideal, Law::Lqr(law)) => {
                let law = &**law;
                self.exact_of::<N_IDEAL, true, false, _, _>(
                    law, law, exact, carry, x, k, corners, roads,
                )
            }
            (StateExtent::Ideal, Law::StateFeedback(law)) => {
                let law = &**law;
                self.exact_of::<N_IDEAL, true, false, _, _>(
                    law, law, exact, carry, x, k, corners, roads,
                )
            }
            (StateExtent::Unlagged, Law::SemiActive(law)) => self
                .exact_of::<N_IDEAL, false, true, _, _>(
                    law,
                    &law.desired,
                    exact,
                    carry,
                    x,
                    k,
                    corners,
                    roads,
                ),
            (StateExtent::Unlagged, law) => self.exact_of::<N_IDEAL, false, false, _, _>(
                law, law, exact, carry, x, k, corners, roads,
            ),
            _ => false,
        };
        if taken {
            StepKind::Exact
        } else {
            carry.slopes = None;
            self.rk4_step(x, k, corners, exact.h_s, z_road_mid_m, z_road_end_m);
            StepKind::Rk4
        }
    }

    /// The exact step on the first `N` entries under `law` (`IDEAL` as [`super::law::Actuation::forces`]),
    /// whose linear regime is the law `linear` (`law` itself, or for the semi-active damper, `SEMI`, its
    /// desired law); `false`, with nothing changed, if the step leaves the linear model.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn exact_of<const N: usize, const IDEAL: bool, const SEMI: bool, L: Ask, R: Ask>(
        &self,
        law: &L,
        linear: &R,
        exact: &ExactStep,
        carry: &mut Carry,
        x: &mut State,
        k: &mut State,
        corners: &mut [CornerOutputs; 4],
        (r0, rm, re): (&[f64; 4], &[f64; 4], &[f64; 4]),
    ) -> bool {
        let f_max = self.act.force_max_n;
        if !linear_at::<SEMI>(corners, f_max) {
            return false;
        }
        let x0: SVector<f64, N> = prefix(x);
        // The end state: the mechanical part exact, the energies (read by no rate) as they were.
        let mut x_end = x0;
        x_end.as_mut_slice()[..N_MECH].copy_from_slice(&exact.apply(x0.as_slice(), [r0, rm, re]));
        let (d_end, c_end) = self.prefix_derivative_and_corners::<N, IDEAL, L>(law, &x_end, re);
        if !linear_at::<SEMI>(&c_end, f_max) {
            return false;
        }
        // The two-point Hermite rule on the energy rates.
        let s0 = match carry.slopes {
            Some(s) => s,
            None => self.rate_slopes::<N, SEMI, R>(linear, &x0, &prefix(k)),
        };
        let s1 = self.rate_slopes::<N, SEMI, R>(linear, &x_end, &d_end);
        let h = exact.h_s;
        let (half, twelfth) = (0.5 * h, h * h / 12.0);
        let mut gain = [0.0; 4];
        for (j, i) in (N_MECH..N).enumerate() {
            gain[j] = (k[i] + d_end[i]) * half + (s0[j] - s1[j]) * twelfth;
        }
        // `max(±P, 0)` has a kink where a corner's power changes sign; across one the rule can give
        // a negative gain of the positive or negative electrical energy, whose integrand is never
        // negative: the gain is then the nearest it can be, zero (RK4's positive weights give a
        // gain of at least zero too).
        for g in &mut gain[2..] {
            if *g < 0.0 {
                *g = 0.0;
            }
        }
        for (j, i) in (N_MECH..N).enumerate() {
            x_end[i] += gain[j];
        }
        x.as_mut_slice()[..N].copy_from_slice(x_end.as_slice());
        k.as_mut_slice()[..N].copy_from_slice(d_end.as_slice());
        *corners = c_end;
        carry.slopes = Some(s1);
        true
    }

    /// Time derivatives of the energy rates `[Σ c v², Σ F v, Σ max(F v, 0), Σ max(-F v, 0)]` (the
    /// first `N - 14` of them) of state `x` with derivative `d`, while the law is linear and in force
    /// unlimited and the electrical power is the mechanical one, W/s; `SEMI` (the semi-active damper,
    /// unclipped, `law` its desired law): the electrical power is zero, so are its two slopes.
    #[inline(always)]
    fn rate_slopes<const N: usize, const SEMI: bool, L: Ask>(
        &self,
        law: &L,
        x: &SVector<f64, N>,
        d: &SVector<f64, N>,
    ) -> [f64; 4] {
        let (kx, kd) = (self.kinematics(x), self.kinematics(d));
        // v and a: relative corner velocity and acceleration.
        let (v, a) = (&kx.rel_velocity_m_per_s, &kd.rel_velocity_m_per_s);
        let damper = 2.0 * sum4(&self.c_s.component_mul(v).component_mul(a));
        if N == N_PASSIVE {
            return [damper, 0.0, 0.0, 0.0];
        }
        // F of the state and Ḟ, the same linear law on the derivative (a law the exact step covers
        // reads no road).
        let (f, _) = law.ask(x, &kx.body_velocity_m_per_s, v, &[0.0; 4]);
        let (fd, _) = law.ask(d, &kd.body_velocity_m_per_s, a, &[0.0; 4]);
        let (p, pd) = (f.component_mul(v), fd.component_mul(v) + f.component_mul(a));
        if SEMI {
            return [damper, sum4(&pd), 0.0, 0.0];
        }
        let (mut pos, mut neg) = (0.0, 0.0);
        for c in 0..4 {
            if p[c] > 0.0 {
                pos += pd[c];
            } else if p[c] < 0.0 {
                neg -= pd[c];
            }
        }
        [damper, sum4(&pd), pos, neg]
    }
}

/// Sum over the corners, `(fl + fr) + (rl + rr)`.
#[inline(always)]
fn sum4(v: &Corners) -> f64 {
    (v[0] + v[1]) + (v[2] + v[3])
}
