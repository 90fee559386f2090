//! Which ISO 8608 class a road profile is: its displacement PSD by Welch's method, the straight line
//! G_d(n) = G_d(n0) (n/n0)^-w fitted to it in log-log over the standard's band, and the class whose
//! range holds the fitted G_d(n0) (docs/MODEL.md §5.7).

use super::spec::IsoClass;
use crate::error::Invalid;
use crate::numerics::welch::welch_psd;

/// The reference spatial frequency of ISO 8608, cycle/m.
pub const N0_CYCLES_PER_M: f64 = 0.1;
/// The band of spatial frequencies ISO 8608 classifies over, cycle/m (wavelengths 90 m to 0.35 m).
pub const ISO_BAND_CYCLES_PER_M: (f64, f64) = (0.011, 2.83);
/// Fewest points of a Welch segment (and so of the profile).
const MIN_SEGMENT: usize = 256;
/// Most points of a Welch segment: 8192 at 0.05 m is 409.6 m, a resolution of 0.0024 cycle/m.
const MAX_SEGMENT: usize = 8192;
/// Bands per octave the PSD is averaged in before the fit (so each octave weighs the same).
const BANDS_PER_OCTAVE: f64 = 3.0;

/// A profile's ISO 8608 classification.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Classification {
    /// The fitted displacement PSD at n0 = 0.1 cycle/m, m³.
    pub g_d_n0_m3: f64,
    /// The fitted waviness w (the PSD's slope in log-log, negated; 2 for the standard's roads).
    pub waviness: f64,
    /// The class whose range holds `g_d_n0_m3` (A below 32e-6 m³, each class a factor 4 wide; H above).
    pub class: IsoClass,
    /// The band fitted over, cycle/m: the ISO band cut to what the profile resolves.
    pub band_cycles_per_m: (f64, f64),
    /// The Welch PSD `(n cycle/m, G_d m³)`, every bin.
    pub psd: Vec<(f64, f64)>,
    /// The band averages the line was fitted to `(n cycle/m, G_d m³)` (geometric mean n, mean G_d).
    pub bands: Vec<(f64, f64)>,
}

/// The class whose range holds `g_d_n0_m3`: class k (A = 0) for 2^(2k+3) ... 2^(2k+5) × 1e-6 m³ (the
/// geometric means 16·4^k × 1e-6 m³ in the middle), A below, H above.
pub fn class_of(g_d_n0_m3: f64) -> IsoClass {
    use IsoClass::*;
    let classes = [A, B, C, D, E, F, G, H];
    classes
        .iter()
        .copied()
        .find(|c| g_d_n0_m3 < 2.0 * c.g_d_n0_m3())
        .unwrap_or(H)
}

/// Classify the profile `z_m` (m) sampled every `dx_m` (m). The Welch segment is a power of two, a
/// quarter of the profile, from 256 to 8192 points; the fit band is the ISO band cut at 4 bins above
/// zero and at a quarter of the sampling frequency. Errors (field `profile`): fewer than 1024 points,
/// a spacing not positive and finite, a non-finite height, or a band left with fewer than 3 averages.
pub fn classify(z_m: &[f64], dx_m: f64) -> Result<Classification, Invalid> {
    if !(dx_m.is_finite() && dx_m > 0.0) {
        return Err(Invalid::new(
            "spacing_m",
            format!("must be > 0, got {dx_m}"),
        ));
    }
    if z_m.len() < 4 * MIN_SEGMENT {
        return Err(Invalid::new(
            "profile",
            format!(
                "needs at least {} points ({} m at {dx_m} m) to classify, got {}",
                4 * MIN_SEGMENT,
                (4 * MIN_SEGMENT) as f64 * dx_m,
                z_m.len()
            ),
        ));
    }
    if let Some(i) = z_m.iter().position(|z| !z.is_finite()) {
        return Err(Invalid::new(
            format!("profile[{i}]"),
            "must be a finite height",
        ));
    }
    let segment = (z_m.len() / 4).clamp(MIN_SEGMENT, MAX_SEGMENT);
    let psd = welch_psd(z_m, dx_m, segment);
    let df = psd.first().map_or(f64::INFINITY, |p| p.0);
    let lo = ISO_BAND_CYCLES_PER_M.0.max(4.0 * df);
    let hi = ISO_BAND_CYCLES_PER_M.1.min(0.25 / dx_m);
    // Averages in bands of 1/3 octave from `lo`.
    let mut bands = Vec::new();
    let mut start = lo;
    while start < hi {
        let end = (start * 2f64.powf(1.0 / BANDS_PER_OCTAVE)).min(hi);
        let inside: Vec<&(f64, f64)> = psd.iter().filter(|p| p.0 >= start && p.0 < end).collect();
        if !inside.is_empty() {
            let k = inside.len() as f64;
            let n = (inside.iter().map(|p| p.0.ln()).sum::<f64>() / k).exp();
            let g = inside.iter().map(|p| p.1).sum::<f64>() / k;
            if g > 0.0 {
                bands.push((n, g));
            }
        }
        start = end;
    }
    if bands.len() < 3 {
        return Err(Invalid::new(
            "profile",
            format!(
                "resolves too little of the ISO 8608 band ({lo:.3} to {hi:.3} cycle/m, {} band(s)): \
                 give a longer or finer profile",
                bands.len()
            ),
        ));
    }
    // Least squares of log10 G on log10(n/n0): log10 G = a - w log10(n/n0).
    let pts: Vec<(f64, f64)> = bands
        .iter()
        .map(|&(n, g)| ((n / N0_CYCLES_PER_M).log10(), g.log10()))
        .collect();
    let k = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / k,
        pts.iter().map(|p| p.1).sum::<f64>() / k,
    );
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let slope = sxy / sxx;
    let a = my - slope * mx;
    let g_d_n0_m3 = 10f64.powf(a);
    Ok(Classification {
        g_d_n0_m3,
        waviness: -slope,
        class: class_of(g_d_n0_m3),
        band_cycles_per_m: (lo, hi),
        psd,
        bands,
    })
}

/// Classify track `side` of `road` sampled every `dx_m` (m) from `from_m` to `to_m` (m).
pub fn classify_road(
    road: &super::Road,
    side: super::Side,
    from_m: f64,
    to_m: f64,
    dx_m: f64,
) -> Result<Classification, Invalid> {
    if !(dx_m.is_finite() && dx_m > 0.0) {
        return Err(Invalid::new(
            "spacing_m",
            format!("must be > 0, got {dx_m}"),
        ));
    }
    let n = ((to_m - from_m) / dx_m).floor();
    if !(n.is_finite() && n >= 0.0) || n > 1e8 {
        return Err(Invalid::new(
            "length_m",
            format!("cannot sample {from_m} m to {to_m} m every {dx_m} m"),
        ));
    }
    let z: Vec<f64> = (0..=n as usize)
        .map(|j| road.height_m(side, from_m + j as f64 * dx_m))
        .collect();
    classify(&z, dx_m)
}
