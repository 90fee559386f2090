//! The control law and the actuator as the ride model runs them: the force asked at each corner, its
//! limit and lag, and the electrical power (the formulas of [`super::control`] and [`super::actuator`]).
//!
//! Each law is its own type with the [`Ask`] formula, so the ride step can pick the law once per step
//! and run its stages on that law's formula alone ([`Law`] itself asks by matching on the kind).

use super::feedback::FeedbackGain;
use super::layout::{Corners, StateExtent, I_ACT_FORCE, I_WHEEL_VEL, N_MECH, N_STATE};
use nalgebra::{SMatrix, SVector};

/// A law's force at the corners of one state whose body-corner velocities are `v_b` and relative
/// velocities `v_rel = v_b - v_w` (m/s), on road heights `z_road_m` (m, corner order): `(asked, bounded)`, what it asks and what it asks within its
/// own bounds (the semi-active damper's band; the asked force for every other law), before the
/// actuator's limit, N (up on the body).
pub(crate) trait Ask {
    /// The forces of the first `N` entries of a state (the mechanical state is all a law reads).
    fn ask<const N: usize>(
        &self,
        x: &SVector<f64, N>,
        v_b: &Corners,
        v_rel: &Corners,
        z_road_m: &[f64; 4],
    ) -> (Corners, Corners);
}

/// The wheel velocities `ż_w` of a state by corner, m/s.
#[inline(always)]
fn wheel_velocities<const N: usize>(x: &SVector<f64, N>) -> Corners {
    x.fixed_rows::<4>(I_WHEEL_VEL[0]).into_owned()
}

/// `F = -a ż_b + b ż_w` (skyhook `b = 0`, groundhook `a = 0`, hybrid).
#[derive(Debug, Clone)]
pub(crate) struct Velocity {
    /// Gain on the body-corner velocity, N s/m.
    pub a: f64,
    /// Gain on the wheel velocity, N s/m.
    pub b: f64,
}

impl Ask for Velocity {
    #[inline(always)]
    fn ask<const N: usize>(
        &self,
        x: &SVector<f64, N>,
        v_b: &Corners,
        _v_rel: &Corners,
        _z_road_m: &[f64; 4],
    ) -> (Corners, Corners) {
        let mut asked = v_b * -self.a;
        if self.b != 0.0 {
            asked += wheel_velocities(x) * self.b;
        }
        (asked, asked)
    }
}

/// A variable damper following the velocity law `desired` (`F* = -a ż_b + b ż_w`), clipped to its band
/// `-[c_min, c_max] (ż_b - ż_w)`.
#[derive(Debug, Clone)]
pub(crate) struct SemiActive {
    /// The desired law.
    pub desired: Velocity,
    /// Softest damping, N s/m.
    pub c_min: f64,
    /// Hardest damping, N s/m.
    pub c_max: f64,
}

impl Ask for SemiActive {
    #[inline(always)]
    fn ask<const N: usize>(
        &self,
        x: &SVector<f64, N>,
        v_b: &Corners,
        v_rel: &Corners,
        z_road_m: &[f64; 4],
    ) -> (Corners, Corners) {
        let (asked, _) = self.desired.ask(x, v_b, v_rel, z_road_m);
        (asked, self.clip(&asked, v_rel))
    }
}

impl SemiActive {
    /// `f` clipped into the band `-[c_min, c_max] v_rel` (N; `v_rel` in m/s), corner by corner.
    #[inline(always)]
    fn clip(&self, f: &Corners, v_rel: &Corners) -> Corners {
        // The band's edges -c_min v_rel and -c_max v_rel, ordered; the force clipped into it by
        // compare and select.
        let (soft, hard) = (v_rel * -self.c_min, v_rel * -self.c_max);
        f.zip_zip_map(&soft, &hard, |f, s, h| {
            let (lo, hi) = if s < h { (s, h) } else { (h, s) };
            if f < lo {
                lo
            } else if f > hi {
                hi
            } else {
                f
            }
        })
    }
}

/// The LQR gain `K` (`u = -K x`), kept as the matrix and as its rows (one per corner, for the dot
/// products of the force).
#[derive(Debug, Clone)]
pub(crate) struct LqrGain {
    /// `K`, 4 × 14, N per state unit.
    pub k: SMatrix<f64, 4, N_MECH>,
    /// `K`'s rows as column vectors.
    pub rows: [SVector<f64, N_MECH>; 4],
}

impl LqrGain {
    /// The gain `k` in both forms.
    pub fn new(k: SMatrix<f64, 4, N_MECH>) -> Self {
        Self {
            rows: std::array::from_fn(|c| k.row(c).transpose()),
            k,
        }
    }
}

impl Ask for LqrGain {
    #[inline(always)]
    fn ask<const N: usize>(
        &self,
        x: &SVector<f64, N>,
        _v_b: &Corners,
        _v_rel: &Corners,
        _z_road_m: &[f64; 4],
    ) -> (Corners, Corners) {
        // -K x as four independent dot products (K's rows, one per corner).
        let xm = x.fixed_rows::<N_MECH>(0);
        let asked = Corners::new(
            -self.rows[0].dot(&xm),
            -self.rows[1].dot(&xm),
            -self.rows[2].dot(&xm),
            -self.rows[3].dot(&xm),
        );
        (asked, asked)
    }
}

/// The law in force, resolved to its gains.
#[derive(Debug, Clone)]
pub(crate) enum Law {
    /// No actuator.
    Passive,
    /// Skyhook, groundhook, hybrid.
    Velocity(Velocity),
    /// The semi-active damper.
    SemiActive(SemiActive),
    /// `u = -K x` over the mechanical state, N per state unit.
    Lqr(Box<LqrGain>),
    /// `F = G_x x + G_r z_r` from the file's gain over named states.
    StateFeedback(Box<FeedbackGain>),
}

impl Ask for Law {
    #[inline(always)]
    fn ask<const N: usize>(
        &self,
        x: &SVector<f64, N>,
        v_b: &Corners,
        v_rel: &Corners,
        z_road_m: &[f64; 4],
    ) -> (Corners, Corners) {
        match self {
            Law::Passive => (Corners::zeros(), Corners::zeros()),
            Law::Velocity(l) => l.ask(x, v_b, v_rel, z_road_m),
            Law::SemiActive(l) => l.ask(x, v_b, v_rel, z_road_m),
            Law::Lqr(l) => l.ask(x, v_b, v_rel, z_road_m),
            Law::StateFeedback(l) => l.ask(x, v_b, v_rel, z_road_m),
        }
    }
}

impl Ask for FeedbackGain {
    #[inline(always)]
    fn ask<const N: usize>(
        &self,
        x: &SVector<f64, N>,
        _v_b: &Corners,
        _v_rel: &Corners,
        z_road_m: &[f64; 4],
    ) -> (Corners, Corners) {
        // G_x x as four dot products (one per corner), then G_r z_r where the gain reads the road.
        let xm = x.fixed_rows::<N_MECH>(0);
        let mut asked = Corners::new(
            self.rows[0].dot(&xm),
            self.rows[1].dot(&xm),
            self.rows[2].dot(&xm),
            self.rows[3].dot(&xm),
        );
        if self.reads_road {
            asked += self.road * Corners::from(*z_road_m);
        }
        (asked, asked)
    }
}

/// A sampled law's force, held over its control period (zero-order hold): what the law asked on the
/// state at the period's start, N; the semi-active damper's band still acts on it continuously (it is
/// the damper's physics, not the law's).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Held<'a> {
    /// The held force by corner, N (up on the body).
    pub force: Corners,
    /// The semi-active damper whose band clips the held force (`None` for a powered actuator).
    pub band: Option<&'a SemiActive>,
}

impl Ask for Held<'_> {
    #[inline(always)]
    fn ask<const N: usize>(
        &self,
        _x: &SVector<f64, N>,
        _v_b: &Corners,
        v_rel: &Corners,
        _z_road_m: &[f64; 4],
    ) -> (Corners, Corners) {
        match self.band {
            Some(sa) => (self.force, sa.clip(&self.force, v_rel)),
            None => (self.force, self.force),
        }
    }
}

/// `true` if the force limit acts on an asked force: `|asked_n| ≥ force_max_n` (N; never with no
/// limit, `force_max_n` infinite, and a finite force). The one test of "limited": the time limited of
/// [`super::energy`] and the exact step's linear regime ([`super::exact`]) both ask it.
#[inline(always)]
pub(crate) fn at_limit(asked_n: f64, force_max_n: f64) -> bool {
    asked_n.abs() >= force_max_n
}

/// The law with its actuator.
#[derive(Debug, Clone)]
pub(crate) struct Actuation {
    pub law: Law,
    /// `|F| ≤ force_max_n` (infinite without a limit), N.
    pub force_max_n: f64,
    /// `force_max_n` is finite.
    pub limited: bool,
    /// `1/τ` of the lag, 1/s (0 without one).
    pub inv_tau_per_s: f64,
    /// The delivered force is the lag's state.
    pub lagged: bool,
    /// `R / k_F²` (0 for the ideal actuator), W/N².
    pub copper_w_per_n2: f64,
    /// 1 for a powered actuator, 0 for the semi-active damper (it has no supply).
    pub powered: f64,
    /// The electrical power is the mechanical one (a powered ideal actuator: no copper loss).
    pub electrical_is_mechanical: bool,
}

/// The actuator forces at the corners of one state, N (up on the body).
#[derive(Debug, Clone, Copy)]
pub(crate) struct ActuatorForces {
    /// What the law asks.
    pub asked: Corners,
    /// After the limit (and, for the semi-active damper, its dissipative band): the lag's input.
    pub limited: Corners,
    /// What acts on body and wheel.
    pub delivered: Corners,
}

impl ActuatorForces {
    /// No actuator: every force zero.
    #[inline(always)]
    pub fn none() -> Self {
        Self {
            asked: Corners::zeros(),
            limited: Corners::zeros(),
            delivered: Corners::zeros(),
        }
    }
}

impl Actuation {
    /// No actuator.
    pub fn passive() -> Self {
        Self {
            law: Law::Passive,
            force_max_n: f64::INFINITY,
            limited: false,
            inv_tau_per_s: 0.0,
            lagged: false,
            copper_w_per_n2: 0.0,
            powered: 0.0,
            electrical_is_mechanical: false,
        }
    }

    /// How much of the state this actuation needs integrated: nothing of the actuator without one, no
    /// copper loss and no lag state where the actuator has neither (and, for the ideal actuator without
    /// limit and lag, no limit or electrical model to evaluate).
    pub fn extent(&self) -> StateExtent {
        match self.law {
            Law::Passive => StateExtent::Passive,
            _ if self.electrical_is_mechanical && !self.limited && !self.lagged => {
                StateExtent::Ideal
            }
            _ if !self.lagged && self.copper_w_per_n2 == 0.0 => StateExtent::Unlagged,
            _ => StateExtent::Full,
        }
    }

    /// The forces of state `x` (its first `N` entries, [`StateExtent`]: the lag's states are read only
    /// from the full state) whose body-corner velocities are `v_b` and relative velocities
    /// `v_rel = v_b - v_w` (m/s) on road heights `z_road_m` (m), asked by `law` (the actuation's own law, or the same law as its own
    /// type). `IDEAL`: the actuation is known to have no limit and no lag ([`StateExtent::Ideal`]).
    #[inline(always)]
    pub fn forces<const N: usize, const IDEAL: bool, L: Ask>(
        &self,
        law: &L,
        x: &SVector<f64, N>,
        v_b: &Corners,
        v_rel: &Corners,
        z_road_m: &[f64; 4],
    ) -> ActuatorForces {
        let f_max = self.force_max_n;
        // Compare and select (a NaN passes, for the divergence check); the identity without a limit.
        let limit = |f: f64| {
            if f > f_max {
                f_max
            } else if f < -f_max {
                -f_max
            } else {
                f
            }
        };
        let (asked, bounded) = law.ask(x, v_b, v_rel, z_road_m);
        let limited = if !IDEAL && self.limited {
            bounded.map(limit)
        } else {
            bounded
        };
        ActuatorForces {
            asked,
            limited,
            delivered: if !IDEAL && N == N_STATE && self.lagged {
                x.fixed_rows::<4>(I_ACT_FORCE[0]).into_owned()
            } else {
                limited
            },
        }
    }
}
