//! Deterministic dynamic programming over a known horizon with one state (an HEV's SOC) and one control:
//! Bellman's recursion backward in time on a uniform state grid, the cost-to-go interpolated linearly in
//! the state, and the boundary-line method of Sundström & Guzzella ("A generic dynamic programming Matlab
//! function", IEEE CCA 2009) for a narrow end constraint (a charge-sustaining run ends in a band thinner
//! than the grid's spacing, often of zero width).
//!
//! **Problem.** Steps k = 0 … N-1; the model gives, for state x and control u at step k, the next state
//! x' = f_k(x, u) and the stage cost g_k(x, u) (or `None`: u is infeasible there). The run starts at
//! `x_start` and must end in `[end_low, end_high]`. Minimise Σ g_k.
//!
//! **Boundary lines.** Backward from the end band: the lower line lo_k is the lowest state from which the
//! control raising the state most still reaches lo_{k+1}, the upper line hi_k the highest state from which
//! the control lowering it most reaches hi_{k+1} (the controls taken as spanning the range between their
//! extremes; the states that reach are taken to form an interval, whose ends are found by bisection from
//! the outermost grid point inside it). Between the lines the end band is reachable, outside it is not.
//! Each line carries its own cost-to-go (the cost of riding the line to the end). Where a line reaches
//! the grid's edge it stays there and its cost-to-go is the grid's. No state reaching the band at some
//! step is [`DpFailure::Unreachable`] with NaN lines.
//!
//! **Recursion.** J_N = 0 in the end band. J_k at a grid point between the lines is the least over the
//! controls of g_k + J_{k+1}(x'), with J_{k+1}(x') interpolated linearly between the nodes of step k+1:
//! its grid points between the lines and the two lines' points (so a next state between a line and the
//! first grid point inside it interpolates to the line's exact cost, not to a penalty). A next state
//! outside the lines, and a grid point outside them, is infeasible: it gets the large finite cost
//! [`INFEASIBLE_COST`] (so that interpolation next to it stays finite and is penalised).
//!
//! **Forward pass.** From `x_start` (not snapped to the grid) each step takes the control minimising
//! g_k + J_{k+1}(x'); the returned cost is the sum of the stage costs of that trajectory, i.e. the true
//! cost of a feasible control sequence, which ends inside the band (to [`STATE_EPS`]).
//!
//! **Discrete controls and a narrow band.** With a control grid, a grid point can end in a band narrower
//! than the state change between neighbouring controls only where it lies on the controls' lattice; the
//! others are infeasible, and the interpolation between them and their feasible neighbours penalises the
//! cells around them. The band should be at least that change wide (or the grid's spacing a multiple of
//! it) for refinement to converge.

use crate::error::Invalid;

/// The cost given to an infeasible state or next state (large and finite).
pub const INFEASIBLE_COST: f64 = 1e15;

/// How far (in state units) a next state may lie outside a boundary line and still count as on it (the
/// lines are found by bisection to this width).
pub const STATE_EPS: f64 = 1e-12;

/// The dynamic system: N steps, a control grid per step, and the transition with its stage cost.
pub trait DpModel {
    /// Number of steps N (≥ 1).
    fn steps(&self) -> usize;
    /// The control values tried at step k (non-empty).
    fn controls(&self, k: usize) -> &[f64];
    /// The next state and the stage cost of control `u` in state `x` at step `k`, `None` where `u` is
    /// infeasible there.
    fn step(&self, k: usize, x: f64, u: f64) -> Option<(f64, f64)>;
}

/// The state grid and the start and end constraints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DpProblem {
    /// Lowest grid state.
    pub x_min: f64,
    /// Highest grid state (> `x_min`).
    pub x_max: f64,
    /// Grid points (≥ 2), uniformly from `x_min` to `x_max`.
    pub points: usize,
    /// The state at k = 0 (inside the grid's range).
    pub x_start: f64,
    /// The end band `[low, high]` at k = N (inside the grid's range, low ≤ high).
    pub end: [f64; 2],
}

impl DpProblem {
    /// Range checks; fields `x_min`, `x_max`, `points`, `x_start`, `end`.
    pub fn validate(&self) -> Result<(), Invalid> {
        let finite = [
            self.x_min,
            self.x_max,
            self.x_start,
            self.end[0],
            self.end[1],
        ];
        if finite.iter().any(|v| !v.is_finite()) {
            return Err(Invalid::new(
                "x_min",
                "the grid's range, the start and the end band must be finite",
            ));
        }
        if self.points < 2 {
            return Err(Invalid::new(
                "points",
                format!("{} grid points; at least 2 are needed", self.points),
            ));
        }
        if self.x_max <= self.x_min {
            return Err(Invalid::new(
                "x_max",
                format!("{} must be above x_min = {}", self.x_max, self.x_min),
            ));
        }
        let inside = |v: f64| (self.x_min..=self.x_max).contains(&v);
        if !inside(self.x_start) {
            return Err(Invalid::new(
                "x_start",
                format!(
                    "{} is outside the grid [{}, {}]",
                    self.x_start, self.x_min, self.x_max
                ),
            ));
        }
        if !(inside(self.end[0]) && inside(self.end[1]) && self.end[0] <= self.end[1]) {
            return Err(Invalid::new(
                "end",
                format!(
                    "[{}, {}] must be a band (low ≤ high) inside the grid [{}, {}]",
                    self.end[0], self.end[1], self.x_min, self.x_max
                ),
            ));
        }
        Ok(())
    }

    /// Grid spacing.
    pub fn spacing(&self) -> f64 {
        (self.x_max - self.x_min) / (self.points - 1) as f64
    }

    fn node(&self, j: usize) -> f64 {
        if j + 1 == self.points {
            self.x_max
        } else {
            self.x_min + j as f64 * self.spacing()
        }
    }
}

/// The optimum found.
#[derive(Debug, Clone, PartialEq)]
pub struct DpSolution {
    /// Σ g_k along the optimal trajectory.
    pub cost: f64,
    /// The state at k = 0 … N (N + 1 values).
    pub states: Vec<f64>,
    /// The control at k = 0 … N-1.
    pub controls: Vec<f64>,
    /// The boundary lines, (lo_k, hi_k) for k = 0 … N.
    pub lines: Vec<(f64, f64)>,
}

/// One step's cost-to-go: its grid values and its two boundary lines' points.
struct CostToGo {
    grid: Vec<f64>,
    lo: (f64, f64),
    hi: (f64, f64),
}

impl CostToGo {
    /// J at `y`, `None` outside the lines.
    fn at(&self, p: &DpProblem, y: f64) -> Option<f64> {
        let (lo, hi) = (self.lo.0, self.hi.0);
        if y < lo - STATE_EPS || y > hi + STATE_EPS {
            return None;
        }
        let y = y.clamp(lo, hi);
        let h = p.spacing();
        let j = (((y - p.x_min) / h).floor().max(0.0) as usize).min(p.points - 2);
        let (xa, ja) = if p.node(j) >= lo {
            (p.node(j), self.grid[j])
        } else {
            self.lo
        };
        let (xb, jb) = if p.node(j + 1) <= hi {
            (p.node(j + 1), self.grid[j + 1])
        } else {
            self.hi
        };
        if xb <= xa {
            return Some(ja.min(jb));
        }
        let t = ((y - xa) / (xb - xa)).clamp(0.0, 1.0);
        Some(ja + t * (jb - ja))
    }
}

/// Why a problem has no solution.
#[derive(Debug, Clone, PartialEq)]
pub enum DpFailure {
    /// The problem failed its checks.
    Invalid(Invalid),
    /// The end band cannot be reached from `x_start` (or from anywhere on the grid): the lines at k = 0.
    Unreachable {
        /// The lowest start that reaches the band.
        lo: f64,
        /// The highest start that reaches the band.
        hi: f64,
    },
}

/// The boundary lines at step k, (lo_k, hi_k): the ends of the set of states whose reachable next
/// states, [least, most] over the feasible controls, overlap the band `[lo1, hi1]` of step k+1. The set
/// is taken to be an interval: its members are looked for at the grid points and at `lo1`, `hi1`, and
/// each end is found by bisection between the outermost member and the grid point beyond it. `None`
/// where no state reaches the band.
fn lines_at(
    model: &dyn DpModel,
    p: &DpProblem,
    k: usize,
    lo1: f64,
    hi1: f64,
) -> Option<(f64, f64)> {
    let member = |x: f64| -> bool {
        let mut least = f64::INFINITY;
        let mut most = f64::NEG_INFINITY;
        for &u in model.controls(k) {
            if let Some((y, _)) = model.step(k, x, u) {
                least = least.min(y);
                most = most.max(y);
            }
        }
        most >= lo1 - STATE_EPS && least <= hi1 + STATE_EPS
    };
    let mut candidates: Vec<f64> = (0..p.points).map(|j| p.node(j)).collect();
    candidates.extend([lo1, hi1]);
    candidates.sort_by(f64::total_cmp);
    let members: Vec<usize> = (0..candidates.len())
        .filter(|&i| member(candidates[i]))
        .collect();
    let (&first, &last) = (members.first()?, members.last()?);
    let bisect = |mut good: f64, mut bad: f64| {
        while (good - bad).abs() > STATE_EPS * 0.5 {
            let mid = 0.5 * (good + bad);
            if member(mid) {
                good = mid;
            } else {
                bad = mid;
            }
        }
        good
    };
    let lo = if first == 0 {
        candidates[0]
    } else {
        bisect(candidates[first], candidates[first - 1])
    };
    let hi = if last + 1 == candidates.len() {
        candidates[last]
    } else {
        bisect(candidates[last], candidates[last + 1])
    };
    Some((lo, hi))
}

/// The least cost g_k + J_{k+1}(x') over the controls and the control taking it.
fn best(
    model: &dyn DpModel,
    p: &DpProblem,
    next: &CostToGo,
    k: usize,
    x: f64,
) -> Option<(f64, f64)> {
    let mut out: Option<(f64, f64)> = None;
    for &u in model.controls(k) {
        if let Some((y, g)) = model.step(k, x, u) {
            if let Some(j) = next.at(p, y) {
                let c = g + j;
                if out.is_none_or(|(b, _)| c < b) {
                    out = Some((c, u));
                }
            }
        }
    }
    out
}

/// Solve `problem` for `model` (see the module docs).
pub fn solve(model: &dyn DpModel, problem: &DpProblem) -> Result<DpSolution, DpFailure> {
    problem.validate().map_err(DpFailure::Invalid)?;
    let p = problem;
    let n = model.steps();
    if n == 0 {
        return Err(DpFailure::Invalid(Invalid::new(
            "steps",
            "the horizon has no steps",
        )));
    }
    // Boundary lines, backward.
    let mut lines = vec![(0.0, 0.0); n + 1];
    lines[n] = (p.end[0], p.end[1]);
    for k in (0..n).rev() {
        let (lo1, hi1) = lines[k + 1];
        match lines_at(model, p, k, lo1, hi1) {
            Some(l) => lines[k] = l,
            None => {
                return Err(DpFailure::Unreachable {
                    lo: f64::NAN,
                    hi: f64::NAN,
                })
            }
        }
    }
    let (lo0, hi0) = lines[0];
    if p.x_start < lo0 - STATE_EPS || p.x_start > hi0 + STATE_EPS {
        return Err(DpFailure::Unreachable { lo: lo0, hi: hi0 });
    }
    // Backward recursion.
    let end_node = |x: f64| {
        if (p.end[0]..=p.end[1]).contains(&x) {
            0.0
        } else {
            INFEASIBLE_COST
        }
    };
    let mut togo: Vec<CostToGo> = Vec::with_capacity(n + 1);
    togo.push(CostToGo {
        grid: (0..p.points).map(|j| end_node(p.node(j))).collect(),
        lo: (p.end[0], 0.0),
        hi: (p.end[1], 0.0),
    });
    for k in (0..n).rev() {
        let next = togo.last().expect("J_{k+1} is computed");
        let (lo, hi) = lines[k];
        let value = |x: f64| best(model, p, next, k, x).map_or(INFEASIBLE_COST, |(c, _)| c);
        let grid: Vec<f64> = (0..p.points)
            .map(|j| {
                let x = p.node(j);
                if x < lo - STATE_EPS || x > hi + STATE_EPS {
                    INFEASIBLE_COST
                } else {
                    value(x)
                }
            })
            .collect();
        let here = CostToGo {
            grid,
            lo: (lo, value(lo)),
            hi: (hi, value(hi)),
        };
        togo.push(here);
    }
    togo.reverse();
    // Forward pass.
    let mut x = p.x_start.clamp(lo0, hi0);
    let mut states = vec![x];
    let mut controls = Vec::with_capacity(n);
    let mut cost = 0.0;
    for k in 0..n {
        let (_, u) = best(model, p, &togo[k + 1], k, x).ok_or(DpFailure::Unreachable {
            lo: lines[k].0,
            hi: lines[k].1,
        })?;
        let (y, g) = model
            .step(k, x, u)
            .expect("the control was feasible in the search");
        cost += g;
        x = y;
        states.push(x);
        controls.push(u);
    }
    Ok(DpSolution {
        cost,
        states,
        controls,
        lines,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x' = x + u h with the controls `us`, a stage cost `g(k, x, u)`, states kept in `[lo, hi]`.
    struct Lattice<G: Fn(usize, f64, f64) -> Option<f64>> {
        n: usize,
        us: Vec<f64>,
        h: f64,
        band: [f64; 2],
        g: G,
    }

    impl<G: Fn(usize, f64, f64) -> Option<f64>> DpModel for Lattice<G> {
        fn steps(&self) -> usize {
            self.n
        }
        fn controls(&self, _k: usize) -> &[f64] {
            &self.us
        }
        fn step(&self, k: usize, x: f64, u: f64) -> Option<(f64, f64)> {
            let y = x + u * self.h;
            if y < self.band[0] - 1e-9 || y > self.band[1] + 1e-9 {
                return None;
            }
            (self.g)(k, x, u).map(|c| (y, c))
        }
    }

    /// The least cost over every control sequence from `x0` ending within 1e-9 of `end`, by enumeration.
    fn brute_force(m: &dyn DpModel, x0: f64, end: [f64; 2]) -> Option<f64> {
        fn go(m: &dyn DpModel, k: usize, x: f64, end: [f64; 2], best: &mut Option<f64>, acc: f64) {
            if k == m.steps() {
                if x >= end[0] - 1e-9 && x <= end[1] + 1e-9 && best.is_none_or(|b| acc < b) {
                    *best = Some(acc);
                }
                return;
            }
            for &u in m.controls(k) {
                if let Some((y, g)) = m.step(k, x, u) {
                    go(m, k + 1, y, end, best, acc + g);
                }
            }
        }
        let mut best = None;
        go(m, 0, x0, end, &mut best, 0.0);
        best
    }

    fn fuel_like(demand: &'static [f64]) -> impl Fn(usize, f64, f64) -> Option<f64> {
        move |k, x, u| {
            // The engine covers the demand plus the charging u; at step 3 the largest charge is
            // infeasible (an engine limit); a state-dependent loss makes the cost depend on x.
            if k == 3 && u >= 2.0 {
                return None;
            }
            let e = demand[k] + u;
            let fuel = if e > 0.0 { 0.5 + e + 0.1 * e * e } else { 0.0 };
            Some(fuel + 0.3 * (x - 0.45).abs())
        }
    }

    #[test]
    fn the_optimum_on_grid_transitions_is_the_brute_force_optimum() {
        // 6 steps, 5 controls: 5^6 sequences enumerated; the states land on the grid's points, so the
        // discretisation is exact and DP must match the enumeration, the zero-width end band included.
        const D: [f64; 6] = [3.0, -1.0, 4.0, 0.0, 2.0, -2.0];
        let m = Lattice {
            n: 6,
            us: vec![-2.0, -1.0, 0.0, 1.0, 2.0],
            h: 0.01,
            band: [0.40, 0.60],
            g: fuel_like(&D),
        };
        for end in [[0.5, 0.5], [0.49, 0.52], [0.55, 0.55]] {
            let p = DpProblem {
                x_min: 0.40,
                x_max: 0.60,
                points: 21,
                x_start: 0.5,
                end,
            };
            let dp = solve(&m, &p).unwrap();
            let bf = brute_force(&m, 0.5, end).unwrap();
            assert!(
                (dp.cost - bf).abs() < 1e-9,
                "{end:?}: DP {} brute force {bf}",
                dp.cost
            );
            let last = *dp.states.last().unwrap();
            assert!(last >= end[0] - 1e-9 && last <= end[1] + 1e-9, "{last}");
            assert_eq!(dp.states.len(), 7);
            assert_eq!(dp.controls.len(), 6);
        }
    }

    #[test]
    fn an_end_on_the_grids_edge_with_no_standing_control_meets_the_brute_force_optimum() {
        // No control keeps the state: at the grid's top every raising control leaves the grid, so the
        // most a state there can reach is below it, and the states that reach the band (here the top
        // itself) lie below the top. The lines must still be found (they once were looked for from the
        // grid's edge only).
        const D: [f64; 6] = [3.0, -1.0, 4.0, 0.0, 2.0, -2.0];
        let m = Lattice {
            n: 6,
            us: vec![-2.0, -1.0, 1.0, 2.0],
            h: 0.01,
            band: [0.40, 0.60],
            g: fuel_like(&D),
        };
        let p = DpProblem {
            x_min: 0.40,
            x_max: 0.60,
            points: 21,
            x_start: 0.5,
            end: [0.6, 0.6],
        };
        let dp = solve(&m, &p).unwrap();
        let bf = brute_force(&m, 0.5, p.end).unwrap();
        assert!(
            (dp.cost - bf).abs() < 1e-9,
            "DP {} brute force {bf}",
            dp.cost
        );
        assert!((dp.states[6] - 0.6).abs() < 1e-9);
    }

    #[test]
    fn a_coarser_grid_than_the_moves_still_meets_the_brute_force_optimum_from_its_lines() {
        // Grid spacing 0.02 against moves of 0.01: half the states lie between grid points, where the
        // cost-to-go is interpolated; the end band (zero width) is met through the boundary lines. The
        // interpolated optimum is a feasible sequence, so it costs at least the enumeration's optimum,
        // and with this cost (linear in x and piecewise smooth in u) not much more.
        const D: [f64; 6] = [3.0, -1.0, 4.0, 0.0, 2.0, -2.0];
        let m = Lattice {
            n: 6,
            us: vec![-2.0, -1.0, 0.0, 1.0, 2.0],
            h: 0.01,
            band: [0.40, 0.60],
            g: fuel_like(&D),
        };
        let p = DpProblem {
            x_min: 0.40,
            x_max: 0.60,
            points: 11,
            x_start: 0.5,
            end: [0.5, 0.5],
        };
        let dp = solve(&m, &p).unwrap();
        let bf = brute_force(&m, 0.5, p.end).unwrap();
        assert!(dp.cost >= bf - 1e-9, "{} < {bf}", dp.cost);
        assert!(dp.cost <= bf * 1.05, "{} against {bf}", dp.cost);
        assert!((dp.states[6] - 0.5).abs() < 1e-9);
    }

    #[test]
    fn a_quadratic_cost_converges_to_its_analytic_optimum_as_the_grids_refine() {
        // min Σ (d_k + u_k)² with Σ u_k = 0 (x' = x + u h, end = start): u_k = mean(d) - d_k, cost
        // N mean(d)² (a Lagrange multiplier). The controls are a grid of step `du` on which the analytic u
        // lies, so the DP optimum (a feasible sequence's true cost) approaches N mean(d)² from above as the
        // state grid refines. The spacings are multiples of the state change between neighbouring controls
        // (h du), so every grid point can end exactly on the zero-width band (see the module docs).
        const D: [f64; 8] = [1.0, 2.5, -0.5, 3.0, 0.7, 1.8, -1.2, 2.2];
        let mean = D.iter().sum::<f64>() / 8.0;
        let exact = 8.0 * mean * mean;
        let du = 0.0125;
        let us: Vec<f64> = (0..=800).map(|i| -5.0 + i as f64 * du).collect();
        let m = Lattice {
            n: 8,
            us,
            h: 0.001,
            band: [0.45, 0.55],
            g: |k: usize, _x: f64, u: f64| Some((D[k] + u).powi(2)),
        };
        let mut errors = Vec::new();
        for points in [11, 41, 161, 801] {
            let p = DpProblem {
                x_min: 0.45,
                x_max: 0.55,
                points,
                x_start: 0.5,
                end: [0.5, 0.5],
            };
            let dp = solve(&m, &p).unwrap();
            assert!(dp.cost >= exact - 1e-9, "{points}: {} < {exact}", dp.cost);
            assert!((dp.states[8] - 0.5).abs() < 1e-9);
            errors.push(dp.cost - exact);
        }
        // The cost-to-go is quadratic in x, so linear interpolation errs by O(spacing²): each refinement
        // (4×, 4×, 5×) must cut the excess by at least 4 (measured 6.6 and 19 for the first two).
        for w in errors.windows(2) {
            assert!(w[1] < w[0] / 4.0, "{errors:?}");
        }
        assert!(errors[3] < 1e-3 * exact, "{errors:?} of {exact}");
    }

    #[test]
    fn an_unreachable_end_and_a_bad_grid_are_refused() {
        const D: [f64; 6] = [3.0, -1.0, 4.0, 0.0, 2.0, -2.0];
        let m = Lattice {
            n: 6,
            us: vec![-2.0, -1.0, 0.0, 1.0, 2.0],
            h: 0.01,
            band: [0.40, 0.60],
            g: fuel_like(&D),
        };
        // Six moves of at most 0.02 (one of them at most 0.01) cannot climb from 0.42 to 0.58.
        let far = DpProblem {
            x_min: 0.40,
            x_max: 0.60,
            points: 21,
            x_start: 0.42,
            end: [0.58, 0.58],
        };
        match solve(&m, &far) {
            Err(DpFailure::Unreachable { lo, hi }) => {
                assert!(lo > 0.42 && hi >= lo, "{lo} {hi}");
            }
            other => panic!("{other:?}"),
        }
        for (bad, field) in [
            (DpProblem { points: 0, ..far }, "points"),
            (DpProblem { points: 1, ..far }, "points"),
            (DpProblem { x_max: 0.40, ..far }, "x_max"),
            (
                DpProblem {
                    end: [0.7, 0.7],
                    ..far
                },
                "end",
            ),
            (
                DpProblem {
                    x_start: f64::NAN,
                    ..far
                },
                "x_min",
            ),
        ] {
            match solve(&m, &bad) {
                Err(DpFailure::Invalid(inv)) => assert_eq!(inv.field, field, "{inv}"),
                other => panic!("{bad:?}: {other:?}"),
            }
        }
    }
}
