//! What a figure draws of a channel: long runs cut to a few thousand points by a min/max envelope (so
//! peaks survive), and the one-sided power spectral density of a signal (Welch's method).

/// At most `2·buckets` points of `(x, y)`: the samples split into `buckets` runs of consecutive points,
/// each run giving its minimum and its maximum in the order they occur. Every local extreme of the
/// signal that is the extreme of its run is kept, so peaks survive at any length. Shorter series are
/// returned whole.
pub fn min_max_envelope(x: &[f64], y: &[f64], buckets: usize) -> Vec<(f64, f64)> {
    let n = x.len().min(y.len());
    if n <= 2 * buckets.max(1) {
        return x.iter().copied().zip(y.iter().copied()).take(n).collect();
    }
    let mut out = Vec::with_capacity(2 * buckets);
    for b in 0..buckets {
        let (lo, hi) = (b * n / buckets, ((b + 1) * n / buckets).min(n));
        if lo >= hi {
            continue;
        }
        let run = &y[lo..hi];
        let (mut i_min, mut i_max) = (0, 0);
        for (i, &v) in run.iter().enumerate() {
            if v < run[i_min] {
                i_min = i;
            }
            if v > run[i_max] {
                i_max = i;
            }
        }
        let (first, second) = if i_min <= i_max {
            (i_min, i_max)
        } else {
            (i_max, i_min)
        };
        out.push((x[lo + first], y[lo + first]));
        if second != first {
            out.push((x[lo + second], y[lo + second]));
        }
    }
    out
}

pub use crate::numerics::welch::welch_psd;
