//! Where an input's sets are on: the sorted corners of its sets cut the universe into cells (each open
//! stretch between two cuts, and each cut itself) on which the same sets have μ > 0, each as one straight
//! line. Built once with the system; fuzzification then looks the cell up (a bucket table over the universe
//! gives the first cut at or above x, corrected by stepping over the cuts between: no step at all when the
//! cuts are evenly spaced, as in the ADVISOR rule bases) and evaluates only the sets listed there (usually
//! two of eleven), each by its line.

use super::set::{Variable, MAX_SETS};

/// The cells of one input variable and the sets that are on in each.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct OnIndex {
    /// The distinct set corners inside the universe, ascending (the universe's edges among them).
    cuts: Vec<f64>,
    /// The universe's lower edge, and buckets per unit of x: `bucket[g]` is the first cut at or above
    /// `lo + g / buckets_per_x`, the start of the search for x in bucket g.
    lo: f64,
    buckets_per_x: f64,
    bucket: Vec<u16>,
    /// `on[start[c]..start[c + 1]]`: the sets (ascending) with μ > 0 in cell `c`. Cell `2k` is the open
    /// stretch just below cut `k` (cell `2m` the one above the last of the `m` cuts), cell `2k + 1` is
    /// cut `k` itself.
    start: Vec<u16>,
    on: Vec<Term>,
    /// The most sets on in one cell.
    most_on: usize,
}

impl OnIndex {
    /// Index `var`: each cell's sets are those with μ > 0 at a point of the cell (the cut itself, or the
    /// middle of the stretch: μ is linear between cuts, so it is positive on all of the stretch or on
    /// none of it).
    pub(super) fn new(var: &Variable) -> Self {
        let [lo, hi] = var.universe;
        let mut cuts: Vec<f64> = var
            .sets
            .iter()
            .flat_map(|s| s.corners)
            .filter(|c| (lo..=hi).contains(c))
            .chain([lo, hi])
            .collect();
        cuts.sort_unstable_by(f64::total_cmp);
        cuts.dedup();
        let m = cuts.len();
        let mut start = vec![0u16];
        let mut on = Vec::new();
        let mut most_on = 0;
        for cell in 0..=2 * m {
            let k = cell / 2;
            let x = if cell % 2 == 1 {
                cuts[k]
            } else if k == 0 {
                lo
            } else if k == m {
                hi
            } else {
                0.5 * (cuts[k - 1] + cuts[k])
            };
            let before = on.len();
            for (k, set) in var.sets.iter().enumerate() {
                let mu = set.membership(x);
                if mu > 0.0 {
                    let [a, b, c, d] = set.corners;
                    // On a cut μ is the constant found there; on a stretch the edge it lies on.
                    let (base, slope) = if cell % 2 == 1 || (b..=c).contains(&x) {
                        (x, 0.0)
                    } else if x < b {
                        (a, 1.0 / (b - a))
                    } else {
                        (d, -1.0 / (d - c))
                    };
                    let value = if slope == 0.0 { mu } else { 0.0 };
                    on.push(Term {
                        set: k as u8,
                        value,
                        base,
                        slope,
                    });
                }
            }
            most_on = most_on.max(on.len() - before);
            start.push(on.len() as u16);
        }
        // Four buckets per cut: with evenly spaced cuts the bucket's first cut is the answer or the next.
        let n_buckets = (4 * m).min(4096);
        let buckets_per_x = n_buckets as f64 / (hi - lo);
        let bucket = (0..n_buckets)
            .map(|g| cuts.partition_point(|&c| c < lo + g as f64 / buckets_per_x) as u16)
            .collect();
        Self {
            cuts,
            lo,
            buckets_per_x,
            bucket,
            start,
            on,
            most_on,
        }
    }

    /// The sets that are on at `x` (already clamped into the universe), ascending, with μ as lines.
    #[inline(always)]
    pub(super) fn on(&self, x: f64) -> &[Term] {
        // The index k of the first cut at or above x (x ≤ the last cut, the universe's upper edge): the
        // bucket's guess, corrected both ways so that rounding in the bucket arithmetic cannot make it
        // wrong. (The cast goes through i32, saturating, then clamps at 0.)
        let g = (((x - self.lo) * self.buckets_per_x) as i32).max(0) as usize;
        let cuts = &self.cuts[..];
        let mut k = self.bucket[g.min(self.bucket.len() - 1)] as usize;
        while k > 0 && cuts[k - 1] >= x {
            k -= 1;
        }
        while k < cuts.len() && cuts[k] < x {
            k += 1;
        }
        let cell = if k < cuts.len() && cuts[k] == x {
            2 * k + 1
        } else {
            2 * k
        };
        &self.on[self.start[cell] as usize..self.start[cell + 1] as usize]
    }

    /// The most sets that are on at once (at most [`MAX_SETS`]).
    pub(super) fn most_on(&self) -> usize {
        self.most_on.min(MAX_SETS)
    }
}

/// One set that is on in a cell: μ(x) = `value + (x − base)·slope` there (a constant on a cut or on the
/// set's top, its rising or falling edge on a stretch).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Term {
    /// The set's index in its variable.
    pub(super) set: u8,
    value: f64,
    base: f64,
    slope: f64,
}

impl Term {
    /// μ of the set at `x` in the term's cell, in (0, 1] (the product of the edge's offset and its
    /// reciprocal width can round above 1 next to the top; it is held at 1).
    #[inline]
    pub(super) fn mu(&self, x: f64) -> f64 {
        let mu = self.value + (x - self.base) * self.slope;
        if mu > 1.0 {
            1.0
        } else {
            mu
        }
    }
}
