//! The fast inference path: per-input lookup of the sets that are on, rule firing over the combinations
//! of on sets, and the fixed-size buffer of fired output sets handed to the exact centroid.

use super::centroid::{envelope, union2, union3, OutputShape, PairTables};
use super::{Aggregation, FuzzySystem, Rules, Variable, MAX_INPUTS, MAX_SETS};

impl FuzzySystem {
    /// [`FuzzySystem::infer_n`] for a slice (dispatch on its length, which must be the input count).
    pub(super) fn infer(&self, inputs: &[f64]) -> Outcome {
        if inputs.len() != self.index.len() {
            return Outcome::BadInput;
        }
        macro_rules! dispatch {
            ($($n:literal)*) => {
                match inputs.len() {
                    $($n => self.infer_n::<$n>(inputs.try_into().expect("length checked")),)*
                    _ => Outcome::BadInput,
                }
            };
        }
        const _: () = assert!(MAX_INPUTS == 8, "extend the dispatch below");
        dispatch!(2 3 4 5 6 7 8)
    }

    /// The inference for `N` inputs (`N` = the system's input count).
    ///
    /// Fuzzification looks each input up in its [`InputIndex`] (a binary search over the sorted set
    /// corners), which yields exactly the sets with μ > 0 there, usually two. Only combinations of those can
    /// fire; for a rule table they are visited in the order of the table's cells (last input fastest, set
    /// indices ascending), for a rule list the list is scanned.
    #[inline]
    pub(super) fn infer_n<const N: usize>(&self, inputs: &[f64; N]) -> Outcome {
        let mut x = [0.0f64; N];
        let mut on: [&[Term]; N] = [&[]; N];
        for i in 0..N {
            if inputs[i].is_nan() {
                return Outcome::BadInput;
            }
            let index = &self.index[i];
            x[i] = inputs[i].clamp(index.lo, index.hi);
            on[i] = index.on(x[i]);
            if on[i].is_empty() {
                // Cannot happen: the sets cover the universe (checked at construction).
                return Outcome::NoRuleFired;
            }
        }
        if self.few_fired {
            self.fire::<N, FEW, { 4 * FEW }>(&x, &on)
        } else {
            self.fire::<N, MAX_SETS, { 4 * MAX_SETS }>(&x, &on)
        }
    }

    /// Rules and defuzzification, with room for `C` distinct fired output sets (`E` = 4·`C`).
    #[inline]
    fn fire<const N: usize, const C: usize, const E: usize>(
        &self,
        x: &[f64; N],
        on: &[&[Term]; N],
    ) -> Outcome {
        let mut fired = Fired::<C>::new(self.aggregation);
        match &self.rules {
            Rules::Table { cells, .. } if N == 2 => {
                for t0 in on[0] {
                    let m0 = t0.mu(x[0]);
                    for t1 in on[1] {
                        let w = m0.min(t1.mu(x[1]));
                        if let Some(&out) = cells.get((t0.offset + t1.offset) as usize) {
                            if out != 0 {
                                fired.fire(&self.shapes, out - 1, w);
                            }
                        }
                    }
                }
            }
            Rules::Table { cells, .. } => {
                // Odometer over the combinations of "on" sets, with the running premise (min) and cell
                // offset of each prefix: premise[i] = min of the memberships of inputs 0..=i.
                let mut pos = [0usize; N];
                let mut premise = [0.0f64; N];
                let mut offset = [0u32; N];
                let mut from = 0;
                'combinations: loop {
                    for i in from..N {
                        let t = &on[i][pos[i]];
                        let m = t.mu(x[i]);
                        let (w0, o0) = if i == 0 {
                            (f64::INFINITY, 0)
                        } else {
                            (premise[i - 1], offset[i - 1])
                        };
                        premise[i] = w0.min(m);
                        offset[i] = o0 + t.offset;
                    }
                    if let Some(&out) = cells.get(offset[N - 1] as usize) {
                        if out != 0 {
                            fired.fire(&self.shapes, out - 1, premise[N - 1]);
                        }
                    }
                    let mut i = N;
                    loop {
                        if i == 0 {
                            break 'combinations;
                        }
                        i -= 1;
                        pos[i] += 1;
                        if pos[i] < on[i].len() {
                            break;
                        }
                        pos[i] = 0;
                    }
                    from = i;
                }
            }
            Rules::List(list) => {
                let mut mu = [[0.0f64; MAX_SETS]; N];
                for i in 0..N {
                    for t in on[i] {
                        mu[i][t.set as usize] = t.mu(x[i]);
                    }
                }
                for r in list {
                    let mut w = f64::INFINITY;
                    for (&k, m) in r.when[..N].iter().zip(&mu) {
                        if k != 0 {
                            w = w.min(m[k as usize - 1]);
                        }
                    }
                    fired.fire(&self.shapes, r.then, w);
                }
            }
        }
        fired.centroid::<E>(&self.shapes, self.pairs.as_ref())
    }
}

/// Room for fired output sets on the fast path: systems that cannot fire more distinct output sets than
/// this at once (the ADVISOR rule bases: two sets per input are on, so at most 4 rules fire) use buffers
/// of this size, others [`MAX_SETS`].
pub(super) const FEW: usize = 4;

/// Most distinct output sets that can fire at once: the output set count, the product of the inputs'
/// largest on-set counts (rule table), the rule count (rule list).
pub(super) fn most_fired(index: &[InputIndex], rules: &Rules, n_out: usize) -> usize {
    let combinations = match rules {
        Rules::Table { .. } => index
            .iter()
            .map(InputIndex::most_on)
            .fold(1usize, usize::saturating_mul),
        Rules::List(list) => list.len(),
    };
    combinations.min(n_out)
}

pub(super) enum Outcome {
    Value(f64),
    NoRuleFired,
    BadInput,
}

// ------------------------------------------------------------------------------------------------
// Precomputed lookup

/// Where the sets of one input are "on" (μ > 0), built once by [`FuzzySystem::new`].
///
/// The universe edges and all set corners, sorted and without repeats, cut the universe into cells:
/// cell `2j` is the point `breaks[j]`, cell `2j + 1` the open interval `(breaks[j], breaks[j + 1])`. On an
/// open cell every set is either 0 throughout or one straight piece that is > 0 throughout (its corners
/// are not inside the cell), so each cell stores the sets that are on there, with their line.
///
/// The break at or after `x` is found from a bucket table: `bucket[g]` is the first break at or after the
/// left end of the g-th of equal buckets over the universe, corrected by stepping over the breaks between
/// (none when the breaks are evenly spaced, as in the ADVISOR rule bases).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct InputIndex {
    lo: f64,
    hi: f64,
    breaks: Vec<f64>,
    /// Buckets per unit of x.
    buckets_per_x: f64,
    bucket: Vec<u32>,
    /// The terms of cell `c` are `terms[first[c]..first[c + 1]]`.
    first: Vec<u32>,
    terms: Vec<Term>,
}

/// A set that is on in a cell, with its membership there.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Term {
    /// μ(x) = level + slope·(x − at) on the cell.
    level: f64,
    slope: f64,
    at: f64,
    /// The set's index in its variable, times the input's rule-table stride (0 for a rule list).
    offset: u32,
    /// The set's index in its variable.
    set: u8,
}

impl Term {
    #[inline]
    fn mu(&self, x: f64) -> f64 {
        self.level + self.slope * (x - self.at)
    }
}

impl InputIndex {
    pub(super) fn new(var: &Variable, stride: usize) -> Self {
        let [lo, hi] = var.universe;
        let mut breaks = vec![lo, hi];
        breaks.extend(var.sets.iter().flat_map(|s| s.corners));
        breaks.sort_unstable_by(f64::total_cmp);
        breaks.dedup();
        let mut first = vec![0u32];
        let mut terms = Vec::new();
        for (j, &x) in breaks.iter().enumerate() {
            let term = |k: usize, level, slope, at| Term {
                level,
                slope,
                at,
                offset: (k * stride) as u32,
                set: k as u8,
            };
            // The point: its exact membership, as a constant.
            for (k, s) in var.sets.iter().enumerate() {
                let m = s.membership(x);
                if m > 0.0 {
                    terms.push(term(k, m, 0.0, 0.0));
                }
            }
            first.push(terms.len() as u32);
            // The open interval to the next break.
            let Some(&r) = breaks.get(j + 1) else {
                break;
            };
            let mid = 0.5 * (x + r);
            for (k, s) in var.sets.iter().enumerate() {
                let [a, b, c, d] = s.corners;
                if mid <= a || mid >= d {
                    continue;
                }
                terms.push(if mid < b {
                    term(k, 0.0, 1.0 / (b - a), a)
                } else if mid > c {
                    term(k, 0.0, -1.0 / (d - c), d)
                } else {
                    term(k, 1.0, 0.0, 0.0)
                });
            }
            first.push(terms.len() as u32);
        }
        let n_buckets = (4 * breaks.len()).min(4096);
        let buckets_per_x = n_buckets as f64 / (hi - lo);
        let bucket = (0..n_buckets)
            .map(|g| breaks.partition_point(|&b| b < lo + g as f64 / buckets_per_x) as u32)
            .collect();
        Self {
            lo,
            hi,
            breaks,
            buckets_per_x,
            bucket,
            first,
            terms,
        }
    }

    /// The sets that are on at `x` (clamped into the universe).
    #[inline]
    fn on(&self, x: f64) -> &[Term] {
        // k = the first break ≥ x; x ≤ hi = the last break, and x = lo if k = 0. The bucket's guess is
        // corrected both ways, so rounding in the bucket arithmetic cannot make it wrong.
        // (Through i32: a saturating f64 → i32 cast is much cheaper than f64 → usize.)
        let g = (((x - self.lo) * self.buckets_per_x) as i32).max(0) as usize;
        let breaks = &self.breaks[..];
        let mut k = self.bucket[g.min(self.bucket.len() - 1)] as usize;
        while k > 0 && breaks[k - 1] >= x {
            k -= 1;
        }
        while k + 1 < breaks.len() && breaks[k] < x {
            k += 1;
        }
        let cell = if breaks[k] == x {
            2 * k
        } else {
            (2 * k).saturating_sub(1)
        };
        match (self.first.get(cell), self.first.get(cell + 1)) {
            (Some(&s), Some(&e)) => &self.terms[s as usize..e as usize],
            _ => &[],
        }
    }

    /// The most sets on in one cell.
    fn most_on(&self) -> usize {
        self.first
            .windows(2)
            .map(|w| (w[1] - w[0]) as usize)
            .max()
            .unwrap_or(0)
    }
}

// ------------------------------------------------------------------------------------------------
// Aggregation and exact defuzzification

/// Collects the fired rules: the distinct output sets fired with their strongest firing (max, up to `C`
/// of them, in the order they first fired), or running area and moment (sum, in firing order).
struct Fired<const C: usize> {
    aggregation: Aggregation,
    pieces: [(u8, f64); C],
    n: usize,
    area: f64,
    moment: f64,
}

impl<const C: usize> Fired<C> {
    #[inline]
    fn new(aggregation: Aggregation) -> Self {
        Self {
            aggregation,
            pieces: [(0, 0.0); C],
            n: 0,
            area: 0.0,
            moment: 0.0,
        }
    }

    #[inline(always)]
    fn fire(&mut self, shapes: &[OutputShape], out: u8, w: f64) {
        if w <= 0.0 {
            return;
        }
        match self.aggregation {
            Aggregation::Max => {
                for (k, h) in &mut self.pieces[..self.n] {
                    if *k == out {
                        *h = h.max(w);
                        return;
                    }
                }
                // C is at least the most distinct output sets the system can fire (`most_fired`).
                self.pieces[self.n] = (out, w);
                self.n += 1;
            }
            Aggregation::Sum => {
                let (a, m) = shapes[out as usize].clipped_moments(w);
                self.area += a;
                self.moment += m;
            }
        }
    }

    #[inline]
    fn centroid<const E: usize>(
        &self,
        shapes: &[OutputShape],
        pairs: Option<&PairTables>,
    ) -> Outcome {
        let (area, moment) = match self.aggregation {
            Aggregation::Sum => (self.area, self.moment),
            Aggregation::Max => match self.pieces[..self.n] {
                [] => return Outcome::NoRuleFired,
                [(k, h)] => shapes[k as usize].clipped_moments(h),
                [p, q] => union2(shapes, pairs, p, q),
                [p, q, r] => union3(shapes, p, q, r),
                ref pieces => envelope::<C, E>(shapes, pieces),
            },
        };
        if area > 0.0 && area.is_finite() && moment.is_finite() {
            Outcome::Value(moment / area)
        } else {
            Outcome::NoRuleFired
        }
    }
}
