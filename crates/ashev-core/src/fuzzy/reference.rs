//! The reference inference (tests only): the general algorithm the fast path replaced.

use super::centroid::{clipped_corners, clipped_moments, segment_moments};
use super::infer::Outcome;
use super::{Aggregation, FuzzySet, FuzzySystem, Rules, MAX_INPUTS, MAX_SETS};

/// The general algorithm the fast path replaced, kept as a second method to test it against: every set's
/// membership, an odometer over the on sets, per-output strength over all sets, and an envelope sweep that
/// classifies every piece on every stretch by the stretch's midpoint.
impl FuzzySystem {
    pub(super) fn infer_reference(&self, inputs: &[f64]) -> Outcome {
        let n = self.inputs.len();
        if inputs.len() != n {
            return Outcome::BadInput;
        }
        // Fuzzification: memberships of every set, and the sets that are "on" (μ > 0) per input.
        let mut mu = [[0.0f64; MAX_SETS]; MAX_INPUTS];
        let mut on = [[0u8; MAX_SETS]; MAX_INPUTS];
        let mut n_on = [0usize; MAX_INPUTS];
        for (i, (var, &x)) in self.inputs.iter().zip(inputs).enumerate() {
            if x.is_nan() {
                return Outcome::BadInput;
            }
            let x = var.clamp(x);
            for (k, set) in var.sets.iter().enumerate() {
                let m = set.membership(x);
                mu[i][k] = m;
                if m > 0.0 {
                    on[i][n_on[i]] = k as u8;
                    n_on[i] += 1;
                }
            }
            if n_on[i] == 0 {
                // Cannot happen: the sets cover the universe (checked at construction).
                return Outcome::NoRuleFired;
            }
        }

        let mut acc = Accumulator::new(self.aggregation);
        match &self.rules {
            Rules::Table { strides, cells } => {
                // Odometer over the combinations of "on" sets: only those rules can fire.
                let mut pos = [0usize; MAX_INPUTS];
                'combinations: loop {
                    let mut cell = 0usize;
                    let mut w = f64::INFINITY;
                    for i in 0..n {
                        let k = on[i][pos[i]] as usize;
                        cell += k * strides[i];
                        w = w.min(mu[i][k]);
                    }
                    if let Some(&out) = cells.get(cell) {
                        if out != 0 {
                            acc.fire(&self.output.sets[out as usize - 1].corners, out - 1, w);
                        }
                    }
                    let mut i = n;
                    loop {
                        if i == 0 {
                            break 'combinations;
                        }
                        i -= 1;
                        pos[i] += 1;
                        if pos[i] < n_on[i] {
                            break;
                        }
                        pos[i] = 0;
                    }
                }
            }
            Rules::List(list) => {
                for r in list {
                    let mut w = f64::INFINITY;
                    for (&k, m) in r.when[..n].iter().zip(&mu[..n]) {
                        if k != 0 {
                            w = w.min(m[k as usize - 1]);
                        }
                    }
                    if w > 0.0 {
                        acc.fire(&self.output.sets[r.then as usize].corners, r.then, w);
                    }
                }
            }
        }
        match acc.centroid(&self.output.sets) {
            Some(v) => Outcome::Value(v),
            None => Outcome::NoRuleFired,
        }
    }
}

/// Collects the fired rules: per output set the strongest firing (max), or running area and moment (sum).
struct Accumulator {
    aggregation: Aggregation,
    strength: [f64; MAX_SETS],
    area: f64,
    moment: f64,
}

impl Accumulator {
    fn new(aggregation: Aggregation) -> Self {
        Self {
            aggregation,
            strength: [0.0; MAX_SETS],
            area: 0.0,
            moment: 0.0,
        }
    }

    #[inline]
    fn fire(&mut self, corners: &[f64; 4], out: u8, w: f64) {
        if w <= 0.0 {
            return;
        }
        match self.aggregation {
            Aggregation::Max => {
                let s = &mut self.strength[out as usize];
                *s = s.max(w);
            }
            Aggregation::Sum => {
                let (a, m) = clipped_moments(corners, w);
                self.area += a;
                self.moment += m;
            }
        }
    }

    fn centroid(&self, sets: &[FuzzySet]) -> Option<f64> {
        let (area, moment) = match self.aggregation {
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
        };
        if area > 0.0 && area.is_finite() && moment.is_finite() {
            Some(moment / area)
        } else {
            None
        }
    }
}

/// Area and first moment of the upper envelope max_k min(h_k, μ_k(x)) of clipped trapezoids, exactly.
///
/// The corners of the clipped pieces cut the axis into stretches on which every piece is one straight line
/// (or zero). On each stretch the envelope of those lines is convex and is walked from the left: start
/// with the highest line (the steeper one on a tie); the next line to take over is, among the steeper
/// ones, the one that crosses the current line first. Each linear stretch of the envelope is integrated in
/// closed form ([`segment_moments`]).
pub(super) fn envelope_moments(pieces: &[([f64; 4], f64)]) -> (f64, f64) {
    let mut clipped = [[0.0f64; 4]; MAX_SETS];
    let mut bp = [0.0f64; 4 * MAX_SETS];
    let mut n_bp = 0;
    for (j, (k, h)) in pieces.iter().enumerate() {
        clipped[j] = clipped_corners(k, *h);
        for &x in &clipped[j] {
            bp[n_bp] = x;
            n_bp += 1;
        }
    }
    let bp = &mut bp[..n_bp];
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
        for (j, (k, h)) in pieces.iter().enumerate() {
            let [a, b1, c1, d] = clipped[j];
            let line = if mid <= a || mid >= d {
                continue;
            } else if mid < b1 {
                let slope = 1.0 / (k[1] - k[0]);
                ((l - a) * slope, slope)
            } else if mid > c1 {
                let slope = -1.0 / (k[3] - k[2]);
                ((d - l) / (k[3] - k[2]), slope)
            } else {
                (*h, 0.0)
            };
            lines[n_lines] = line;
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
