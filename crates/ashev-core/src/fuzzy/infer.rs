//! Inference for one pair of inputs: fuzzification, the rules of the sets that are on, aggregation and the
//! exact centre of gravity (the formulas are in the [module documentation](super)).

use super::set::{Aggregation, FuzzySet, Variable, INPUTS, MAX_SETS};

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

/// The sets of one input that are on (μ > 0) at a value: `set[..n]` with memberships `mu[..n]`.
struct On {
    set: [u8; MAX_SETS],
    mu: [f64; MAX_SETS],
    n: usize,
}

impl On {
    const NONE: On = On {
        set: [0; MAX_SETS],
        mu: [0.0; MAX_SETS],
        n: 0,
    };

    /// Fuzzify `x`, clamped into the variable's universe first.
    #[inline]
    fn fuzzify(&mut self, var: &Variable, x: f64) {
        let x = x.clamp(var.universe[0], var.universe[1]);
        self.n = 0;
        for (k, s) in var.sets.iter().enumerate() {
            let m = s.membership(x);
            if m > 0.0 {
                self.set[self.n] = k as u8;
                self.mu[self.n] = m;
                self.n += 1;
            }
        }
    }

    fn iter(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.set[..self.n]
            .iter()
            .zip(&self.mu[..self.n])
            .map(|(&k, &m)| (k as usize, m))
    }
}

/// Fuzzify both inputs, fire the rules of the combinations of sets that are on (premise = min of the
/// memberships), aggregate and take the centre of gravity. `rules` is the row-major rule table (cell
/// `i·n1 + j` the 1-based output set of "input 0 in set i and input 1 in set j", 0 = no rule).
pub(super) fn infer(
    inputs: &[Variable; INPUTS],
    rules: &[u8],
    output: &Variable,
    aggregation: Aggregation,
    x: [f64; INPUTS],
) -> Outcome {
    if x.iter().any(|v| v.is_nan()) {
        return Outcome::BadInput;
    }
    let mut on = [On::NONE, On::NONE];
    for ((on, var), &x) in on.iter_mut().zip(inputs).zip(&x) {
        on.fuzzify(var, x);
    }
    let [on0, on1] = &on;
    let n1 = inputs[1].sets.len();
    let sets = &output.sets;
    let mut fired = Fired::new(aggregation);
    for (i, m0) in on0.iter() {
        for (j, m1) in on1.iter() {
            let out = rules[i * n1 + j];
            if out != 0 {
                let k = out as usize - 1;
                fired.fire(&sets[k], k, m0.min(m1));
            }
        }
    }
    let (area, moment) = fired.moments(sets);
    if area > 0.0 && area.is_finite() && moment.is_finite() {
        Outcome::Value(moment / area)
    } else {
        Outcome::NoRuleFired
    }
}

/// The fired rules: per output set its strongest firing (max), or the running area and moment (sum).
struct Fired {
    aggregation: Aggregation,
    strength: [f64; MAX_SETS],
    area: f64,
    moment: f64,
}

impl Fired {
    #[inline]
    fn new(aggregation: Aggregation) -> Self {
        Self {
            aggregation,
            strength: [0.0; MAX_SETS],
            area: 0.0,
            moment: 0.0,
        }
    }

    /// Rule implying output set `k` (`set`) fired at strength `w`.
    #[inline]
    fn fire(&mut self, set: &FuzzySet, k: usize, w: f64) {
        if w <= 0.0 {
            return;
        }
        match self.aggregation {
            Aggregation::Max => self.strength[k] = self.strength[k].max(w),
            Aggregation::Sum => {
                let (a, m) = clipped_moments(&set.corners, w);
                self.area += a;
                self.moment += m;
            }
        }
    }

    /// Area and first moment of the aggregated output set.
    #[inline]
    fn moments(&self, sets: &[FuzzySet]) -> (f64, f64) {
        match self.aggregation {
            Aggregation::Sum => (self.area, self.moment),
            Aggregation::Max => {
                let mut pieces = [([0.0f64; 4], 0.0f64); MAX_SETS];
                let mut n = 0;
                for (set, &h) in sets.iter().zip(&self.strength) {
                    if h > 0.0 {
                        pieces[n] = (set.corners, h);
                        n += 1;
                    }
                }
                envelope_moments(&pieces[..n])
            }
        }
    }
}

/// Area and first moment ∫x·y dx of the straight segment from `(x0, y0)` to `(x1, y1)` down to y = 0.
#[inline]
fn segment_moments(x0: f64, y0: f64, x1: f64, y1: f64) -> (f64, f64) {
    let w = x1 - x0;
    (
        0.5 * w * (y0 + y1),
        w * (x0 * (2.0 * y0 + y1) + x1 * (y0 + 2.0 * y1)) / 6.0,
    )
}

/// Corners `[a, b', c', d]` of a trapezoid `k` clipped at height `h` (μ = h on `[b', c']`).
#[inline]
fn clipped_corners(k: &[f64; 4], h: f64) -> [f64; 4] {
    let [a, b, c, d] = *k;
    [a, a + h * (b - a), d - h * (d - c), d]
}

/// Area and first moment of one trapezoid `k` clipped at height `h`: its rise, top and fall.
pub(super) fn clipped_moments(k: &[f64; 4], h: f64) -> (f64, f64) {
    let [a, b, c, d] = clipped_corners(k, h);
    let (a1, m1) = segment_moments(a, 0.0, b, h);
    let (a2, m2) = segment_moments(b, h, c, h);
    let (a3, m3) = segment_moments(c, h, d, 0.0);
    (a1 + a2 + a3, m1 + m2 + m3)
}

/// Area and first moment of the upper envelope max_k min(h_k, μ_k(x)) of the trapezoids `pieces` =
/// (corners k, height h_k), at most [`MAX_SETS`] of them, exactly.
///
/// The corners of the clipped pieces cut the axis into stretches on which every piece is one straight line
/// (or zero). On each stretch the envelope of those lines is convex and is walked from the left: start
/// with the highest line (the steeper one on a tie); the next line to take over is, among the steeper
/// ones, the one that crosses the current line first. Each linear stretch of the envelope is integrated in
/// closed form ([`segment_moments`]).
pub(super) fn envelope_moments(pieces: &[([f64; 4], f64)]) -> (f64, f64) {
    let pieces = &pieces[..pieces.len().min(MAX_SETS)];
    // Per piece: clipped corners [a, b', c', d], height, slopes of the rising and falling edge (not used
    // where an edge is vertical, since no stretch then lies on it).
    let mut clipped = [([0.0f64; 4], 0.0f64, 0.0f64, 0.0f64); MAX_SETS];
    let mut bp = [0.0f64; 4 * MAX_SETS];
    for (j, &(k, h)) in pieces.iter().enumerate() {
        let corners = clipped_corners(&k, h);
        clipped[j] = (corners, h, 1.0 / (k[1] - k[0]), 1.0 / (k[3] - k[2]));
        bp[4 * j..4 * j + 4].copy_from_slice(&corners);
    }
    let clipped = &clipped[..pieces.len()];
    let bp = &mut bp[..4 * pieces.len()];
    bp.sort_unstable_by(f64::total_cmp);

    let mut area = 0.0;
    let mut moment = 0.0;
    // Lines on the current stretch: (value at its left end, slope).
    let mut lines = [(0.0f64, 0.0f64); MAX_SETS];
    for s in 1..bp.len() {
        let (l, r) = (bp[s - 1], bp[s]);
        if r <= l {
            continue;
        }
        let mid = 0.5 * (l + r);
        let mut n_lines = 0;
        for &([a, b1, c1, d], h, up, down) in clipped {
            lines[n_lines] = if mid <= a || mid >= d {
                continue;
            } else if mid < b1 {
                ((l - a) * up, up)
            } else if mid > c1 {
                ((d - l) * down, -down)
            } else {
                (h, 0.0)
            };
            n_lines += 1;
        }
        if n_lines == 0 {
            continue;
        }
        let lines = &lines[..n_lines];
        // The highest line at the left end (ties: the steepest, which stays highest to the right).
        let mut cur = 0;
        for (j, &(y, m)) in lines.iter().enumerate().skip(1) {
            let (yc, mc) = lines[cur];
            if y > yc || (y == yc && m > mc) {
                cur = j;
            }
        }
        let width = r - l;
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
                None => break,
            }
        }
    }
    (area, moment)
}
