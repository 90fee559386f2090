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

/// An output set as inference uses it: its corners and the reciprocal widths of its rising and falling
/// edges (1/(b − a), 1/(d − c), in 1 per unit of the output; infinite for a vertical edge, and then never
/// used, since no stretch of the sweep lies on such an edge). Derived once per system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct OutputShape {
    corners: [f64; 4],
    up: f64,
    down: f64,
}

impl OutputShape {
    pub(super) fn new(k: [f64; 4]) -> Self {
        Self {
            corners: k,
            up: 1.0 / (k[1] - k[0]),
            down: 1.0 / (k[3] - k[2]),
        }
    }
}

/// An output set clipped at height `h` (0 < h ≤ 1): clipped corners `[a, b', c', d]` (μ = h on
/// `[b', c']`) and the edges' reciprocal widths of [`OutputShape`].
#[derive(Debug, Clone, Copy, Default)]
struct Piece {
    /// The output set's index.
    set: u8,
    corners: [f64; 4],
    h: f64,
    up: f64,
    down: f64,
}

impl Piece {
    #[inline]
    fn clip(shape: &OutputShape, set: u8, h: f64) -> Self {
        Self {
            set,
            corners: clipped_corners(&shape.corners, h),
            h,
            up: shape.up,
            down: shape.down,
        }
    }
}

/// Fuzzify both inputs, fire the rules of the combinations of sets that are on (premise = min of the
/// memberships), aggregate and take the centre of gravity. `rules` is the row-major rule table (cell
/// `i·n1 + j` the 1-based output set of "input 0 in set i and input 1 in set j", 0 = no rule); `shapes`
/// are the output variable's sets ([`OutputShape`]); `C` is room for the sets on per input and for the
/// fired output sets (see [`FEW`]).
pub(super) fn infer<const C: usize>(
    inputs: &[Variable; INPUTS],
    index: &[OnIndex; INPUTS],
    rules: &[u8],
    shapes: &[OutputShape],
    aggregation: Aggregation,
    x: [f64; INPUTS],
) -> Outcome {
    if x[0].is_nan() || x[1].is_nan() {
        return Outcome::BadInput;
    }
    let (area, moment) = match aggregation {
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
                *p = Piece::clip(&shapes[p.set as usize], p.set, p.h);
            }
            envelope::<C>(&pieces[..n])
        }
        Aggregation::Sum => {
            let (mut area, mut moment) = (0.0, 0.0);
            fire_rules::<C>(inputs, index, rules, x, |k, w| {
                let (a, m6) = clipped_moments6(&shapes[k as usize].corners, w);
                area += a;
                moment += m6;
            });
            (area, moment / 6.0)
        }
    };
    let value = moment / area;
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

/// Area and 6 × the first moment ∫x·y dx of the straight segment from `(x0, y0)` to `(x1, y1)` down to
/// y = 0 (the division by 6 is left to the sum of the segments).
#[inline]
fn segment_moments(x0: f64, y0: f64, x1: f64, y1: f64) -> (f64, f64) {
    let w = x1 - x0;
    (
        0.5 * w * (y0 + y1),
        w * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1)),
    )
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
/// (corners k, height h_k), at most `C` of them (more are not looked at), exactly.
///
/// Where one piece alone is on, the envelope is that piece; where several are, it is their sum less the
/// excess Σ_k y_k − max_k y_k. So the envelope's moments are those of every clipped piece in closed form
/// ([`clipped_moments`]) less the moments of the excess, which is found only where two or more pieces
/// overlap: between the second-smallest left corner and the second-largest right corner. The clipped
/// corners there cut it into stretches on which every piece is one straight line (or zero); on each
/// stretch with two or more pieces on, the sum of the lines is one line and their upper envelope is
/// walked from the left ([`upper_envelope_moments`]). Every linear stretch is integrated in closed form
/// ([`segment_moments`]).
#[cfg(test)]
pub(super) fn envelope_moments<const C: usize>(pieces: &[([f64; 4], f64)]) -> (f64, f64) {
    let mut clipped = [Piece::default(); C];
    let n = pieces.len().min(C);
    for (c, &(k, h)) in clipped.iter_mut().zip(&pieces[..n]) {
        *c = Piece::clip(&OutputShape::new(k), 0, h);
    }
    envelope::<C>(&clipped[..n])
}

/// [`envelope_moments`] of pieces already clipped (at most `C`; `C` bounds the buffers).
#[inline]
fn envelope<const C: usize>(pieces: &[Piece]) -> (f64, f64) {
    let (mut area, mut moment) = (0.0, 0.0);
    // The two smallest left corners and the two largest right corners.
    let (mut a_lo, mut a_2nd) = (f64::INFINITY, f64::INFINITY);
    let (mut d_hi, mut d_2nd) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for p in pieces {
        let (da, dm) = clipped_moments6_of(&p.corners, p.h);
        area += da;
        moment += dm;
        let [a, _, _, d] = p.corners;
        if a < a_lo {
            (a_lo, a_2nd) = (a, a_lo);
        } else if a < a_2nd {
            a_2nd = a;
        }
        if d > d_hi {
            (d_hi, d_2nd) = (d, d_hi);
        } else if d > d_2nd {
            d_2nd = d;
        }
    }
    let (lo, hi) = (a_2nd, d_2nd);
    if lo >= hi {
        // At most one piece is on anywhere (fewer than two pieces, or supports that do not overlap).
        return (area, moment / 6.0);
    }
    // The corners inside the overlap [lo, hi] (lo and hi are corners themselves), ascending: each
    // piece's corners are ascending already, so each is inserted from the top end of the sorted run
    // (insertion sort; all values are finite).
    let mut bp = [[0.0f64; 4]; C];
    let bp = bp.as_flattened_mut();
    let mut n_bp = 0;
    for p in pieces {
        for &x in &p.corners {
            if x >= lo && x <= hi {
                let mut i = n_bp;
                while i > 0 && bp[i - 1] > x {
                    bp[i] = bp[i - 1];
                    i -= 1;
                }
                bp[i] = x;
                n_bp += 1;
            }
        }
    }
    let bp = &bp[..n_bp];

    // The pieces that are on on the current stretch, as lines: (value at its left end, slope).
    let mut lines = [(0.0f64, 0.0f64); C];
    for stretch in bp.windows(2) {
        let (l, r) = (stretch[0], stretch[1]);
        if r <= l {
            continue;
        }
        // The corners are breakpoints, so the stretch lies on one edge of each piece: the one at `l`.
        let (mut n_on, mut y_sum, mut m_sum) = (0, 0.0, 0.0);
        for p in pieces {
            let [a, b1, c1, d] = p.corners;
            let (y, m) = if l < a || l >= d {
                continue;
            } else if l < b1 {
                ((l - a) * p.up, p.up)
            } else if l < c1 {
                (p.h, 0.0)
            } else {
                ((d - l) * p.down, -p.down)
            };
            lines[n_on] = (y, m);
            n_on += 1;
            y_sum += y;
            m_sum += m;
        }
        if n_on < 2 {
            continue;
        }
        let (sa, sm) = segment_moments(l, y_sum, r, y_sum + m_sum * (r - l));
        let (ea, em) = match lines[..n_on] {
            [p, q] => two_line_moments(p, q, l, r),
            ref on => upper_envelope_moments(on, l, r - l),
        };
        area -= sa - ea;
        moment -= sm - em;
    }
    (area, moment / 6.0)
}

/// [`upper_envelope_moments`] (area, 6 × moment) for two lines `p`, `q` over `[l, r]`: the higher one at `l` (the steeper one
/// on a tie), and from where they cross, if they do inside, the other.
#[inline]
fn two_line_moments(p: (f64, f64), q: (f64, f64), l: f64, r: f64) -> (f64, f64) {
    let ((yc, mc), (y, m)) = if q.0 > p.0 || (q.0 == p.0 && q.1 > p.1) {
        (q, p)
    } else {
        (p, q)
    };
    let width = r - l;
    if m > mc {
        let tx = (yc - y) / (m - mc);
        if tx > 0.0 && tx < width {
            let (a1, m1) = segment_moments(l, yc, l + tx, yc + mc * tx);
            let (a2, m2) = segment_moments(l + tx, y + m * tx, r, y + m * width);
            return (a1 + a2, m1 + m2);
        }
    }
    segment_moments(l, yc, r, yc + mc * width)
}

/// Area and 6 × the first moment, over `[l, l + width]`, of the upper envelope of the straight `lines` (value at
/// `l`, slope), walked from the left: start with the highest line (the steeper one on a tie); the next
/// line to take over is, among the steeper ones, the one that crosses the current line first.
fn upper_envelope_moments(lines: &[(f64, f64)], l: f64, width: f64) -> (f64, f64) {
    let mut cur = 0;
    for (j, &(y, m)) in lines.iter().enumerate().skip(1) {
        let (yc, mc) = lines[cur];
        if y > yc || (y == yc && m > mc) {
            cur = j;
        }
    }
    let (mut area, mut moment) = (0.0, 0.0);
    let mut t = 0.0; // offset from l of the current position
    loop {
        let (yc, mc) = lines[cur];
        let mut next: Option<(usize, f64)> = None;
        for (j, &(y, m)) in lines.iter().enumerate() {
            if m <= mc {
                continue;
            }
            // Where line j catches up with the current one.
            let tx = (yc - y) / (m - mc);
            if tx > t && tx < width {
                let better = match next {
                    None => true,
                    Some((nj, nt)) => tx < nt || (tx == nt && m > lines[nj].1),
                };
                if better {
                    next = Some((j, tx));
                }
            }
        }
        let t_end = next.map_or(width, |(_, tx)| tx);
        let (da, dm) = segment_moments(l + t, yc + mc * t, l + t_end, yc + mc * t_end);
        area += da;
        moment += dm;
        match next {
            Some((j, tx)) => {
                cur = j;
                t = tx;
            }
            None => return (area, moment),
        }
    }
}
