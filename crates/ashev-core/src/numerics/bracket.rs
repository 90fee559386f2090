//! A zero of a scalar function whose every evaluation is expensive (a whole simulation run) and may
//! fail: bracketed, then narrowed by the Illinois method, inside a closed band, in a bounded number of
//! evaluations. Used for the zero-ΔSOC start of a balanced HEV run (`sim/balance.rs`) and for the
//! charge-sustaining equivalence factor of ECMS.
//!
//! Not a crate's root finder: the evaluations here return `Result` (a run can diverge or be cancelled),
//! each counts against a budget, and the outcome must say *how* it ended (a zero, a jump across zero,
//! no sign change in the band, out of evaluations) with the points that show it, none of which the
//! closure-to-`f64` interfaces of `roots` or argmin express.
//!
//! **Expansion.** From `x0` (f₀ = f(x₀)) the first step is the fixed-point step `x₁ = x₀ + gain·f₀`
//! (for f = SOC_end - SOC_start and gain 1: the next run starts where the last one ended). While the
//! sign of f does not change, the next point is the secant root through the last two points, kept
//! between two and eight times the last step in the same direction (a flat stretch of f sends the
//! secant far past the root), every point clamped to the band `[lo, hi]`. Where the
//! band's end is reached with no sign change, the other end is evaluated; both ends of one sign is
//! [`Found::NoSignChange`] with both ends' values.
//!
//! **Narrowing.** The bracket `[a, b]` (f(a) f(b) < 0) is narrowed by regula falsi with the Illinois
//! modification (the retained end's value halved when the same end is retained twice in a row), and a
//! bisection wherever the last two steps did not halve the bracket's width, so the width at least
//! halves every three evaluations (a kinked f, slow on one side and steep on the other, stalls regula
//! falsi; on the shipped cases' ΔSOC this rule took fewer runs than a bisection after every step that
//! did not halve it). A bracket narrower than `x_tol` whose both ends still miss
//! `f_tol` is [`Found::Jump`]: across it f changes by more than `2 f_tol` over `x_tol`, a discontinuity
//! (a rule-based controller switching) rather than a root the tolerance can reach.

/// One evaluation: the argument and the function's value there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// The argument.
    pub x: f64,
    /// f(x).
    pub f: f64,
}

/// What to search and how long.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZeroSearch {
    /// The band the argument stays in, `[lo, hi]`, lo < hi.
    pub band: [f64; 2],
    /// A point with |f| <= `f_tol` is a zero (> 0).
    pub f_tol: f64,
    /// A bracket narrower than this with both ends' |f| > `f_tol` is a jump (> 0).
    pub x_tol: f64,
    /// The fixed-point gain of the first step: x₁ = x₀ + gain f(x₀) (its sign says which way f falls).
    pub gain: f64,
    /// Most evaluations (>= 1).
    pub max_evals: u32,
}

/// How a search ended; `evals` counts the evaluations made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Found {
    /// |f(at.x)| <= f_tol.
    Zero {
        /// The zero.
        at: Point,
        /// Evaluations made.
        evals: u32,
    },
    /// f changes sign between `below.x < above.x`, less than `x_tol` apart, with no zero on either side.
    Jump {
        /// The lower side.
        below: Point,
        /// The upper side.
        above: Point,
        /// Evaluations made.
        evals: u32,
    },
    /// f has one sign at both ends of the band (`low` at lo, `high` at hi).
    NoSignChange {
        /// At the band's low end.
        low: Point,
        /// At the band's high end.
        high: Point,
        /// Evaluations made.
        evals: u32,
    },
    /// The budget ran out: the last point evaluated, and the bracket if one was found.
    OutOfEvals {
        /// The last point evaluated.
        last: Point,
        /// The bracket (lower, upper) if one was found.
        bracket: Option<(Point, Point)>,
        /// Evaluations made.
        evals: u32,
    },
}

impl Found {
    /// The evaluations made.
    pub fn evals(&self) -> u32 {
        match *self {
            Found::Zero { evals, .. }
            | Found::Jump { evals, .. }
            | Found::NoSignChange { evals, .. }
            | Found::OutOfEvals { evals, .. } => evals,
        }
    }
}

/// The search of the module docs from `x0` (clamped to the band). `eval` is called at most
/// `spec.max_evals` times; its first error ends the search.
pub fn find_zero<E>(
    spec: &ZeroSearch,
    x0: f64,
    mut eval: impl FnMut(f64) -> Result<f64, E>,
) -> Result<Found, E> {
    let [lo, hi] = spec.band;
    let mut evals = 0u32;
    let mut at = |x: f64, evals: &mut u32| -> Result<Point, E> {
        *evals += 1;
        Ok(Point { x, f: eval(x)? })
    };
    let zero = |p: &Point| p.f.abs() <= spec.f_tol;
    let out = |last: Point, bracket, evals| Found::OutOfEvals {
        last,
        bracket,
        evals,
    };
    // Expansion: every point so far has the sign of f at x0.
    let p0 = at(x0.clamp(lo, hi), &mut evals)?;
    if zero(&p0) {
        return Ok(Found::Zero { at: p0, evals });
    }
    let mut last = p0;
    let mut step = spec.gain * p0.f;
    let mut x = (p0.x + step).clamp(lo, hi);
    let bracket = loop {
        if x == last.x {
            // The step points out of the band at its end: the other end, where x0 is the point nearest
            // it (the expansion went the other way), brackets with x0 or the band has no sign change.
            let far = if last.x >= hi { lo } else { hi };
            if evals >= spec.max_evals {
                return Ok(out(last, None, evals));
            }
            let p = at(far, &mut evals)?;
            if zero(&p) {
                return Ok(Found::Zero { at: p, evals });
            }
            if p.f.signum() != p0.f.signum() {
                break (p0, p);
            }
            let (low, high) = if far == lo { (p, last) } else { (last, p) };
            return Ok(Found::NoSignChange { low, high, evals });
        }
        if evals >= spec.max_evals {
            return Ok(out(last, None, evals));
        }
        let p = at(x, &mut evals)?;
        if zero(&p) {
            return Ok(Found::Zero { at: p, evals });
        }
        if p.f.signum() != p0.f.signum() {
            break (last, p);
        }
        // Secant root ahead, at least twice the last step.
        step = x - last.x;
        let secant = if p.f != last.f {
            -p.f * (p.x - last.x) / (p.f - last.f)
        } else {
            0.0
        };
        let ahead = if secant * step > 0.0 {
            secant.abs().clamp(2.0 * step.abs(), 8.0 * step.abs()) * step.signum()
        } else {
            2.0 * step
        };
        last = p;
        x = (p.x + ahead).clamp(lo, hi);
    };
    narrow(spec, bracket, evals, &mut at)
}

/// The Illinois narrowing of the module docs on a bracket (f of opposite signs at its ends).
fn narrow<E>(
    spec: &ZeroSearch,
    (first, second): (Point, Point),
    mut evals: u32,
    at: &mut impl FnMut(f64, &mut u32) -> Result<Point, E>,
) -> Result<Found, E> {
    // a, b the bracket's ends (b the newest); fa the Illinois-scaled value of a.
    let (mut a, mut b) = (first, second);
    let mut fa = a.f;
    let mut kept_a = false;
    // The bracket's width at each step so far.
    let mut widths: Vec<f64> = Vec::new();
    loop {
        let (below, above) = if a.x < b.x { (a, b) } else { (b, a) };
        if (b.x - a.x).abs() <= spec.x_tol {
            return Ok(Found::Jump {
                below,
                above,
                evals,
            });
        }
        if evals >= spec.max_evals {
            return Ok(Found::OutOfEvals {
                last: b,
                bracket: Some((below, above)),
                evals,
            });
        }
        let width = (b.x - a.x).abs();
        let falsi = b.x - b.f * (b.x - a.x) / (b.f - fa);
        let inside = falsi > below.x && falsi < above.x;
        // Bisect where the width did not halve over the last two steps.
        let halved = widths.len() < 2 || width <= 0.5 * widths[widths.len() - 2];
        widths.push(width);
        let x = if inside && halved {
            falsi
        } else {
            0.5 * (a.x + b.x)
        };
        let p = at(x, &mut evals)?;
        if p.f.abs() <= spec.f_tol {
            return Ok(Found::Zero { at: p, evals });
        }
        if p.f.signum() != b.f.signum() {
            // The new point and b bracket: b becomes the other end.
            a = b;
            fa = b.f;
            kept_a = false;
        } else {
            // a retained: Illinois halves its value the second time in a row.
            if kept_a {
                fa *= 0.5;
            }
            kept_a = true;
        }
        b = p;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::convert::Infallible;

    fn spec(max_evals: u32) -> ZeroSearch {
        ZeroSearch {
            band: [0.05, 0.95],
            f_tol: 1e-9,
            x_tol: 1e-9,
            gain: 1.0,
            max_evals,
        }
    }

    fn run(s: &ZeroSearch, x0: f64, f: impl Fn(f64) -> f64) -> (Found, Vec<f64>) {
        let mut xs = Vec::new();
        let found = find_zero::<Infallible>(s, x0, |x| {
            xs.push(x);
            Ok(f(x))
        })
        .unwrap();
        (found, xs)
    }

    #[test]
    fn a_linear_function_is_solved_on_the_secant_step() {
        // f = 0.3 (0.62 - x): the root 0.62 exactly; the fixed-point step and one secant reach it.
        let (found, xs) = run(&spec(8), 0.3, |x| 0.3 * (0.62 - x));
        match found {
            Found::Zero { at, evals } => {
                assert!((at.x - 0.62).abs() < 1e-12, "{at:?}");
                assert_eq!(evals, 3);
            }
            other => panic!("{other:?}"),
        }
        assert!(xs.iter().all(|x| (0.05..=0.95).contains(x)));
    }

    #[test]
    fn a_smooth_nonlinear_root_is_found_to_the_tolerance_from_either_side() {
        // f = cos(πx) - x... scaled to fall monotonically; root of cos(x) = x is 0.739085133215161.
        let root = 0.739_085_133_215_160_6;
        for x0 in [0.05, 0.3, 0.5, 0.8, 0.95] {
            let (found, _) = run(&spec(20), x0, |x| x.cos() - x);
            match found {
                Found::Zero { at, evals } => {
                    assert!(
                        at.f.abs() <= 1e-9 && (at.x - root).abs() < 1e-8,
                        "{x0}: {at:?}"
                    );
                    assert!(evals <= 10, "{x0}: {evals} evaluations");
                }
                other => panic!("{x0}: {other:?}"),
            }
        }
    }

    #[test]
    fn a_rising_function_is_bracketed_from_the_far_end() {
        // gain 1 assumes f falls; this one rises: the step runs to the band's end, the other end brackets.
        let (found, _) = run(&spec(40), 0.5, |x| x - 0.2);
        match found {
            Found::Zero { at, .. } => assert!((at.x - 0.2).abs() < 1e-8, "{at:?}"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_jump_across_zero_is_reported_with_both_sides() {
        // f = 0.01 below 0.4, -0.02 above: no zero; the bracket closes on 0.4 from both sides.
        let s = ZeroSearch {
            x_tol: 1e-3,
            ..spec(30)
        };
        let (found, _) = run(&s, 0.6, |x| if x < 0.4 { 0.01 } else { -0.02 });
        match found {
            Found::Jump {
                below,
                above,
                evals,
            } => {
                assert!(below.x < 0.4 && above.x >= 0.4 && above.x - below.x <= 1e-3);
                assert_eq!((below.f, above.f), (0.01, -0.02));
                // Expansion 0.6, 0.58, 0.54, 0.46, 0.30 (bracket, 0.16 wide), then at most two steps per halving
                // down to 1e-3 (8 halvings).
                assert!(evals <= 5 + 2 * 8, "{evals}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn no_sign_change_in_the_band_names_both_ends() {
        let (found, xs) = run(&spec(20), 0.5, |x| 0.1 + x);
        match found {
            Found::NoSignChange { low, high, .. } => {
                assert_eq!((low.x, high.x), (0.05, 0.95));
                assert_eq!((low.f, high.f), (0.1 + 0.05, 0.1 + 0.95));
            }
            other => panic!("{other:?}"),
        }
        assert!(xs.len() <= 4, "{xs:?}");
    }

    #[test]
    fn the_budget_is_kept_and_an_error_ends_the_search() {
        let (found, xs) = run(&spec(2), 0.1, |x| 1e-3 * (0.9 - x));
        assert!(
            matches!(found, Found::OutOfEvals { evals: 2, .. }),
            "{found:?}"
        );
        assert_eq!(xs.len(), 2);
        let r = find_zero(
            &spec(5),
            0.5,
            |x| if x > 0.5 { Err("bad") } else { Ok(1.0) },
        );
        assert_eq!(r, Err("bad"));
    }
}
