//! The one-sided power spectral density of a uniformly sampled signal by Welch's method, for the
//! report's spectra (in time) and the road classification (in space).

use std::f64::consts::PI;

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

/// One-sided power spectral density of `y` sampled every `dt_s` (s, or m for a profile in space: the frequency is then in cycle/m) by Welch's method: Hann-windowed
/// segments of `segment` samples (rounded down to a power of two, at most the signal's length),
/// overlapping by half, the mean removed from each. Returns `(f_hz, psd)` from the first non-zero
/// frequency up to Nyquist; the PSD is in the signal's unit squared per hertz, scaled so that its sum
/// times the frequency step is the signal's variance (Parseval).
pub fn welch_psd(y: &[f64], dt_s: f64, segment: usize) -> Vec<(f64, f64)> {
    let n = prev_power_of_two(segment.min(y.len()));
    if n < 8 || dt_s <= 0.0 {
        return Vec::new();
    }
    let window: Vec<f64> = (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / n as f64).cos())
        .collect();
    let w2: f64 = window.iter().map(|w| w * w).sum();
    let fft = FftPlanner::new().plan_fft_forward(n);
    let mut acc = vec![0.0; n / 2 + 1];
    let mut segments = 0;
    let mut buf = vec![Complex::new(0.0, 0.0); n];
    let mut start = 0;
    while start + n <= y.len() {
        let seg = &y[start..start + n];
        let mean = seg.iter().sum::<f64>() / n as f64;
        for ((b, &v), &w) in buf.iter_mut().zip(seg).zip(&window) {
            *b = Complex::new((v - mean) * w, 0.0);
        }
        fft.process(&mut buf);
        for (a, b) in acc.iter_mut().zip(&buf) {
            *a += b.norm_sqr();
        }
        segments += 1;
        start += n / 2;
    }
    let df = 1.0 / (n as f64 * dt_s);
    let scale = dt_s / (w2 * segments as f64);
    (1..=n / 2)
        .map(|k| {
            // One-sided: every bin but Nyquist holds the power of its negative twin too.
            let twice = if k == n / 2 { 1.0 } else { 2.0 };
            (k as f64 * df, acc[k] * scale * twice)
        })
        .collect()
}

fn prev_power_of_two(n: usize) -> usize {
    if n == 0 {
        0
    } else {
        1 << (usize::BITS - 1 - n.leading_zeros())
    }
}
