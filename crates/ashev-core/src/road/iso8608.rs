//! ISO 8608 random roads: one realisation per seed on a periodic uniform grid (see [`Grid::new`]).

use super::shape::{ramp, Side};
use super::spec::{Iso8608Spec, IsoTracks};
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rustfft::num_complex::Complex;
use rustfft::FftPlannerScalar;
use std::f64::consts::PI;

/// Largest ISO 8608 grid (points per track, 4 MiB): 26.2 km at the default 0.05 m spacing. A longer
/// road repeats this tile, so memory stays bounded however long the run (a 10 h run at 80 km/h is 800 km).
/// The tile's lowest line, 1/26.2 km, lies far below the 0.01 cycle/m the spectrum starts at, so the PSD
/// is the same.
pub(crate) const MAX_GRID: usize = 1 << 19;
/// Smallest ISO 8608 grid, so short drive cycles share one realisation per seed (3.3 km at 0.05 m).
pub(crate) const MIN_GRID: usize = 1 << 16;

/// ISO 8608 profile on a periodic uniform grid; `right` is None for identical tracks.
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    pub(crate) left: Vec<f64>,
    pub(crate) right: Option<Vec<f64>>,
    dx_m: f64,
    pub(super) period_m: f64,
    fade_in_m: f64,
}

impl Grid {
    /// The grid for a checked spec and a road of `length_m` (see [`super::Road::build`] for the
    /// synthesis): N = 2^m >= max(2^16, length_m/spacing_m + 1) points, at most 2^19.
    pub(crate) fn new(spec: &Iso8608Spec, length_m: f64) -> Grid {
        let points = (length_m / spec.spacing_m).ceil() + 1.0;
        let n = if points >= MAX_GRID as f64 {
            MAX_GRID
        } else {
            (points as usize)
                .next_power_of_two()
                .clamp(MIN_GRID, MAX_GRID)
        };
        Grid {
            left: iso_track(spec, n, 0),
            right: (spec.tracks == IsoTracks::Independent).then(|| iso_track(spec, n, 1)),
            dx_m: spec.spacing_m,
            period_m: n as f64 * spec.spacing_m,
            fade_in_m: spec.fade_in_m,
        }
    }

    /// Height of track `side` at `x_m` > 0, m: linear between grid points, periodic, faded in.
    #[inline]
    pub(crate) fn height_m(&self, side: Side, x_m: f64) -> f64 {
        let z = match (side, &self.right) {
            (Side::Right, Some(r)) => r,
            _ => &self.left,
        };
        let pos = if x_m < self.period_m {
            x_m
        } else {
            x_m % self.period_m
        } / self.dx_m;
        let j = (pos as usize).min(z.len() - 1);
        let j1 = if j + 1 == z.len() { 0 } else { j + 1 };
        let h = z[j] + (pos - j as f64) * (z[j1] - z[j]);
        h * ramp(x_m, self.fade_in_m)
    }
}

/// One ISO 8608 track on an N-point periodic grid from ChaCha8 stream `stream` of the spec's seed.
fn iso_track(spec: &Iso8608Spec, n: usize, stream: u64) -> Vec<f64> {
    const N0: f64 = 0.1;
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    rng.set_stream(stream);
    let dn = 1.0 / (n as f64 * spec.spacing_m);
    let g0 = spec.g_d_n0_m3();
    let mut coef = vec![Complex::new(0.0, 0.0); n];
    for (k, c) in coef.iter_mut().enumerate().take(n / 2).skip(1) {
        let u = (rng.next_u64() >> 11) as f64 * 2f64.powi(-53);
        let n_k = k as f64 * dn;
        if n_k >= spec.n_min_cycles_per_m && n_k <= spec.n_max_cycles_per_m {
            let amp = (2.0 * g0 * (n_k / N0).powi(-2) * dn).sqrt();
            *c = Complex::from_polar(amp, 2.0 * PI * u);
        }
    }
    FftPlannerScalar::new()
        .plan_fft_inverse(n)
        .process(&mut coef);
    coef.iter().map(|c| c.re).collect()
}
