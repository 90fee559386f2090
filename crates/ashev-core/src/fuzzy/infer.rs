//! Inference for one pair of inputs: fuzzification, the rules of the sets that are on, aggregation and the
//! exact centre of gravity (the formulas are in the [module documentation](super)).

use super::index::OnIndex;
use super::set::{Aggregation, Variable, INPUTS};

/// What an inference gives before the fallbacks of [`FuzzySystem::eval2`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Outcome {
    /// The centre of gravity, in the output variable's units.
    Value(f64),
    /// No rule fired (or the aggregated set has no area).
    NoRuleFired,
    /// An input is NaN.
    BadInput,
}

/// Room for the sets of one input that are on and for the fired output sets, fixed per system so that
/// evaluation needs no heap allocation: [`FEW`] when no cell of an input has more sets on and no more
/// output sets can fire at once (the ADVISOR rule bases: two sets per input, at most four rules),
/// [`MAX_SETS`](super::MAX_SETS) otherwise. The two sizes run the same code; the small one only clears less memory.
pub(super) const FEW: usize = 4;

/// An output set as inference uses it: its corners `[a, b, c, d]` and the widths of its rising and
/// falling edges, `b − a` and `d − c` (in output units; 0 for a vertical edge). At level y ∈ [0, 1) the
/// set's μ > y on the interval `(a + y·(b − a), d − y·(d − c))`. Derived once per system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct OutputShape {
    corners: [f64; 4],
    rise: f64,
    fall: f64,
}

impl OutputShape {
    pub(super) fn new(k: [f64; 4]) -> Self {
        Self {
            corners: k,
            rise: k[1] - k[0],
            fall: k[3] - k[2],
        }
    }
}

/// The output variable's sets as inference uses them: each set's [`OutputShape`], and per ordered pair
/// of sets (p, q) the levels in (0, 1) where the lines of their interval ends cross (see [`envelope`]:
/// L_p = L_q, U_p = U_q, L_p = U_q, U_p = L_q), ascending, +∞ in the slots left over. Levels outside
/// (0, 1) and the NaN or ±∞ of parallel lines are left out: a clipped piece's height is at most 1. They
/// depend on the sets only, so they are derived once per system.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct OutputSets {
    shapes: Vec<OutputShape>,
    crossings: Vec<[f64; 4]>,
}

impl OutputSets {
    pub(super) fn new(corners: impl IntoIterator<Item = [f64; 4]>) -> Self {
        let shapes: Vec<OutputShape> = corners.into_iter().map(OutputShape::new).collect();
        let crossings = shapes
            .iter()
            .flat_map(|p| {
                shapes
                    .iter()
                    .map(move |q| crossings_inside(crossing_levels(p, q)))
            })
            .collect();
        Self { shapes, crossings }
    }

    /// The crossing levels of sets `p` and `q` ([`OutputSets`]).
    #[inline]
    fn crossings(&self, p: u8, q: u8) -> &[f64; 4] {
        &self.crossings[p as usize * self.shapes.len() + q as usize]
    }
}

/// The levels in (0, 1) of `levels`, ascending, then +∞ ([`OutputSets`]).
fn crossings_inside(levels: [f64; 4]) -> [f64; 4] {
    let mut inside = [f64::INFINITY; 4];
    let mut n = 0;
    for y in levels {
        if y > 0.0 && y < 1.0 {
            inside[n] = y;
            n += 1;
        }
    }
    inside[..n].sort_unstable_by(f64::total_cmp);
    inside
}

/// The levels where the interval ends of sets `p` and `q` cross: L_p = L_q, U_p = U_q, L_p = U_q, U_p = L_q
/// (with L(y) = a + y·rise, U(y) = d − y·fall).
fn crossing_levels(p: &OutputShape, q: &OutputShape) -> [f64; 4] {
    let ([pa, _, _, pd], [qa, _, _, qd]) = (p.corners, q.corners);
    [
        (qa - pa) / (p.rise - q.rise),
        (pd - qd) / (p.fall - q.fall),
        (qd - pa) / (p.rise + q.fall),
        (pd - qa) / (q.rise + p.fall),
    ]
}

/// An output set clipped at height `h` (0 < h ≤ 1): its outer corners `a` and `d` and the edges' widths
/// of [`OutputShape`] (μ = h on `[a + h·rise, d − h·fall]`).
#[derive(Debug, Clone, Copy, Default)]
struct Piece {
    /// The output set's index.
    set: u8,
    h: f64,
    a: f64,
    d: f64,
    rise: f64,
    fall: f64,
}

impl Piece {
    #[inline]
    fn clip(shape: &OutputShape, set: u8, h: f64) -> Self {
        Self {
            set,
            a: shape.corners[0],
            d: shape.corners[3],
            h,
            rise: shape.rise,
            fall: shape.fall,
        }
    }

    /// The left end of the piece's interval at level `y` (below `h`).
    #[inline]
    fn left(&self, y: f64) -> f64 {
        self.a + y * self.rise
    }

    /// The right end of the piece's interval at level `y` (below `h`).
    #[inline]
    fn right(&self, y: f64) -> f64 {
        self.d - y * self.fall
    }
}

/// Fuzzify both inputs, fire the rules of the combinations of sets that are on (premise = min of the
/// memberships), aggregate and take the centre of gravity. `rules` is the row-major rule table (cell
/// `i·n1 + j` the 1-based output set of "input 0 in set i and input 1 in set j", 0 = no rule); `output`
/// are the output variable's sets ([`OutputSets`]); `C` is room for the sets on per input and for the
/// fired output sets (see [`FEW`]).
#[inline(always)]
pub(super) fn infer<const C: usize>(
    inputs: &[Variable; INPUTS],
    index: &[OnIndex; INPUTS],
    rules: &[u8],
    output: &OutputSets,
    aggregation: Aggregation,
    x: [f64; INPUTS],
) -> Outcome {
    if x[0].is_nan() || x[1].is_nan() {
        return Outcome::BadInput;
    }
    // The area and 6 × the first moment of the aggregated set.
    let (area, moment6) = match aggregation {
        Aggregation::Max => {
            // Per fired output set (in the order they first fire) its strongest firing, then clipped
            // there.
            let mut pieces = [Piece::default(); C];
            let mut n = 0;
            fire_rules::<C>(inputs, index, rules, x, |k, w| {
                match pieces[..n].iter_mut().find(|p| p.set == k) {
                    Some(p) => p.h = max(p.h, w),
                    None if n < C => {
                        pieces[n].set = k;
                        pieces[n].h = w;
                        n += 1;
                    }
                    // Cannot happen: C is at least the number of output sets that can fire at once.
                    None => {}
                }
            });
            for p in &mut pieces[..n] {
                *p = Piece::clip(&output.shapes[p.set as usize], p.set, p.h);
            }
            envelope::<C>(output, &pieces[..n])
        }
        Aggregation::Sum => {
            let (mut area, mut moment6) = (0.0, 0.0);
            fire_rules::<C>(inputs, index, rules, x, |k, w| {
                let (a, m6) = clipped_moments6(&output.shapes[k as usize].corners, w);
                area += a;
                moment6 += m6;
            });
            (area, moment6)
        }
    };
    // One division (the factor 6 goes to the area): a second one would lengthen the chain that every
    // call waits for.
    let value = moment6 / (6.0 * area);
    if area > 0.0 && value.is_finite() {
        Outcome::Value(value)
    } else {
        Outcome::NoRuleFired
    }
}

/// `a.max(b)` for numbers that are not NaN.
#[inline]
fn max(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

/// Fuzzify `x` (clamped into the universes first) and call `fire(k, w)` for every rule that fires: output
/// set `k` (0-based), premise `w` = min of the two memberships, > 0.
#[inline]
fn fire_rules<const C: usize>(
    inputs: &[Variable; INPUTS],
    index: &[OnIndex; INPUTS],
    rules: &[u8],
    x: [f64; INPUTS],
    mut fire: impl FnMut(u8, f64),
) {
    let clamp = |x: f64, [lo, hi]: [f64; 2]| {
        if x < lo {
            lo
        } else if x > hi {
            hi
        } else {
            x
        }
    };
    let x0 = clamp(x[0], inputs[0].universe);
    let x1 = clamp(x[1], inputs[1].universe);
    let on1 = index[1].on(x1);
    let n1 = inputs[1].sets.len();
    for t0 in index[0].on(x0) {
        let m0 = t0.mu(x0);
        let row = t0.set as usize * n1;
        for t1 in on1 {
            let m1 = t1.mu(x1);
            let w = if m0 < m1 { m0 } else { m1 };
            if let Some(&out) = rules.get(row + t1.set as usize) {
                if out != 0 && w > 0.0 {
                    fire(out - 1, w);
                }
            }
        }
    }
}

/// Corners `[a, b', c', d]` of a trapezoid `k` clipped at height `h` (μ = h on `[b', c']`).
#[inline]
fn clipped_corners(k: &[f64; 4], h: f64) -> [f64; 4] {
    let [a, b, c, d] = *k;
    [a, a + h * (b - a), d - h * (d - c), d]
}

/// Area and first moment of one trapezoid `k` clipped at height `h`: its rise, top and fall integrated
/// together. With clipped corners `[a, b, c, d]` the rise gives h·(b − a)/2 and h·(b − a)(a + 2b)/6, the
/// top h·(c − b) and h·(c² − b²)/2, the fall h·(d − c)/2 and h·(d − c)(2c + d)/6; summed, area
/// h·(d + c − b − a)/2 and moment h·(d² + c·d + c² − a² − a·b − b²)/6.
#[cfg(test)]
pub(super) fn clipped_moments(k: &[f64; 4], h: f64) -> (f64, f64) {
    let (area, moment6) = clipped_moments6(k, h);
    (area, moment6 / 6.0)
}

/// [`clipped_moments`] with the moment times 6 (the division is left to the caller's sum).
#[inline]
fn clipped_moments6(k: &[f64; 4], h: f64) -> (f64, f64) {
    clipped_moments6_of(&clipped_corners(k, h), h)
}

/// [`clipped_moments6`] from the clipped corners `[a, b', c', d]` and the height `h`.
#[inline]
fn clipped_moments6_of(&[a, b, c, d]: &[f64; 4], h: f64) -> (f64, f64) {
    (
        0.5 * h * ((d - a) + (c - b)),
        h * ((d - a) * (d + a) + (c - b) * (c + b) + c * d - a * b),
    )
}

/// Area and first moment of the upper envelope max_k min(h_k, μ_k(x)) of the trapezoids `pieces` =
/// (corners k, height h_k), at most `C` of them (more are not looked at), exactly: [`envelope`] of the
/// clipped pieces.
#[cfg(test)]
pub(super) fn envelope_moments<const C: usize>(pieces: &[([f64; 4], f64)]) -> (f64, f64) {
    let n = pieces.len().min(C);
    let output = OutputSets::new(pieces[..n].iter().map(|&(k, _)| k));
    let mut clipped = [Piece::default(); C];
    for (i, (c, &(_, h))) in clipped.iter_mut().zip(&pieces[..n]).enumerate() {
        *c = Piece::clip(&output.shapes[i], i as u8, h);
    }
    let (area, moment6) = envelope::<C>(&output, &clipped[..n]);
    (area, moment6 / 6.0)
}

/// Area and 6 × the first moment of the upper envelope of the clipped `pieces` (at most `C`, sets of
/// `output`), exactly.
///
/// The envelope is the sum of the pieces less the excess Σ_k y_k − max_k y_k where pieces overlap. The
/// pieces are integrated in closed form ([`clipped_moments`]); the excess is integrated by levels: at
/// level y each piece that is on above y is an interval [L_k(y), U_k(y)] (`Piece::left`, `Piece::right`:
/// straight lines in y), and the excess at that level is the length covered more than once, Σ_k |I_k| −
/// |∪_k I_k|. Taking the intervals by their left ends, the part of I_k already covered by earlier ones is
/// [L_k, min(U_k, R)] with R the largest right end before it, so the excess area is ∫ Σ_k (min(U_k, R) −
/// L_k)⁺ dy and its moment ∫ Σ_k (min(U_k, R)² − L_k²)⁺ / 2 dy. Between consecutive levels where two of
/// the lines cross or a piece ends (its height), which line is which in these terms does not change, so
/// each term is a straight line in y and integrates in closed form ([`level_moments6`]). The intervals
/// only shrink as y rises, so once no two overlap, none do above: the walk up the levels stops at the
/// first stretch at whose top no term is left (two overlapping pieces whose rising edges and whose falling
/// edges do not cross below the lower height take one stretch of levels).
#[inline]
fn envelope<const C: usize>(output: &OutputSets, pieces: &[Piece]) -> (f64, f64) {
    let (mut area, mut moment) = (0.0, 0.0);
    // The two largest heights: above the second one at most one piece is on.
    let (mut h_hi, mut h_2nd) = (0.0f64, 0.0f64);
    for p in pieces {
        let (da, dm) = clipped_moments6_of(&[p.a, p.left(p.h), p.right(p.h), p.d], p.h);
        area += da;
        moment += dm;
        if p.h > h_hi {
            (h_hi, h_2nd) = (p.h, h_hi);
        } else if p.h > h_2nd {
            h_2nd = p.h;
        }
    }
    let mut y0 = 0.0;
    while y0 < h_2nd {
        // The next level where a piece ends or two of the lines L_i, L_j, U_i, U_j cross.
        let mut y1 = h_2nd;
        let mut take = |y: f64| {
            if y > y0 && y < y1 {
                y1 = y;
            }
        };
        for (i, p) in pieces.iter().enumerate() {
            take(p.h);
            for q in &pieces[i + 1..] {
                // The first crossing above y0 (they are ascending).
                if let Some(&y) = output.crossings(p.set, q.set).iter().find(|&&y| y > y0) {
                    take(y);
                }
            }
        }
        // The pieces on in (y0, y1), ordered by their left ends in the middle (insertion).
        let y = 0.5 * (y0 + y1);
        let mut order = [0u8; C];
        let mut n_on = 0;
        for (k, p) in pieces.iter().enumerate() {
            if p.h <= y {
                continue;
            }
            let l = p.left(y);
            let mut i = n_on;
            while i > 0 && pieces[order[i - 1] as usize].left(y) > l {
                order[i] = order[i - 1];
                i -= 1;
            }
            order[i] = k as u8;
            n_on += 1;
        }
        // The terms (min(U_k, R) − L_k)⁺, each with the lines it takes; `open`: a term is still positive
        // at the top of the stretch.
        let mut open = false;
        if let Some((&first, rest)) = order[..n_on].split_first() {
            let mut r = &pieces[first as usize];
            for &k in rest {
                let p = &pieces[k as usize];
                let (u_k, u_r) = (p.right(y), r.right(y));
                let (u, u_y) = if u_k < u_r { (p, u_k) } else { (r, u_r) };
                if u_y > p.left(y) {
                    let (u1, l1) = (u.right(y1), p.left(y1));
                    let (da, dm) = level_moments6(y0, y1, [u.right(y0), u1], [p.left(y0), l1]);
                    area -= da;
                    moment -= dm;
                    open |= u1 > l1;
                }
                if u_k > u_r {
                    r = p;
                }
            }
        }
        // No overlap left at y1: the intervals only shrink above it, so none overlap there either.
        if !open {
            break;
        }
        y0 = y1;
    }
    (area, moment)
}

/// Area and 6 × the first moment, over the levels `[y0, y1]`, of the band between two straight lines in
/// y, `right` and `left` (given at y0 and y1, right ≥ left): ∫ (U − L) dy and 6 · ∫ (U² − L²)/2 dy.
#[inline]
fn level_moments6(y0: f64, y1: f64, [u0, u1]: [f64; 2], [l0, l1]: [f64; 2]) -> (f64, f64) {
    let w = y1 - y0;
    (
        0.5 * w * ((u0 - l0) + (u1 - l1)),
        w * ((u0 - l0) * (u0 + l0) + (u1 - l1) * (u1 + l1) + u0 * u1 - l0 * l1),
    )
}
