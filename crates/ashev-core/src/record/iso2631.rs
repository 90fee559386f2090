//! ISO 2631-1:1997 frequency weighting W_k (vertical, z-axis, whole-body vibration).
//!
//! The weighting is defined in ISO 2631-1:1997 Annex A as a product of four analog transfer functions
//! (p = jω, ω_i = 2π f_i):
//!
//! * band-limiting high-pass, 2nd-order Butterworth: `H_h = p² / (p² + ω1 p/Q1 + ω1²)`;
//! * band-limiting low-pass, 2nd-order Butterworth: `H_l = ω2² / (p² + ω2 p/Q2 + ω2²)`;
//! * acceleration-velocity transition: `H_t = (1 + p/ω3) / (1 + p/(Q4 ω4) + p²/ω4²)`;
//! * upward step: `H_s = (p² + ω5 p/Q5 + ω5²) / (p² + ω6 p/Q6 + ω6²)`
//!   (gain (f5/f6)² ≈ 0.5 well below f5, 1 well above f6);
//!
//! with the gain K = 1 and the constants below: f1 = 0.4 Hz, Q1 = 1/√2; f2 = 100 Hz, Q2 = 1/√2;
//! f3 = f4 = 12.5 Hz, Q4 = 0.63; f5 = 2.37 Hz, Q5 = 0.91; f6 = 3.35 Hz, Q6 = 0.91.
//!
//! [`wk_gain_analog`] evaluates |H_h H_l H_t H_s| exactly; [`WkFilter`] is a causal digital version
//! for time-domain signals (four biquads in transposed direct form II, bilinear transform with every
//! second-order polynomial pre-warped at its own natural frequency, so each section's characteristic
//! frequency is mapped exactly).
//!
//! Accuracy of [`WkFilter`] against the analog weighting (frequency response, checked in the tests of
//! this module): at dt = 1 ms within 0.4 % from 0.1 Hz to 40 Hz and 1.5 % at 80 Hz; at the coarsest
//! accepted step, dt = 4 ms, within 0.5 % up to 16 Hz but -7 % at 40 Hz and -26 % at 80 Hz (bilinear
//! frequency warping near the 125 Hz Nyquist frequency). Use dt <= 1 ms when content above ~20 Hz
//! matters.
//!
//! Sources: the constants are from ISO 2631-1:1997 Annex A (also tabulated in ISO 8041), checked
//! against its reproduction in the Larson Davis HVM200 reference manual, Table 3.1 "Parameters and
//! transfer functions of the frequency weightings (source: ISO 8041)"
//! (<https://manualshive.com/en/manual/larson-davis/hvm200/3698114?page=33>). The analog formula
//! reproduces every W_k entry of ISO 2631-1 Table 3 (0.1 Hz to 400 Hz) within 0.3 %.

use crate::error::Invalid;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// High-pass (band-limiting) corner frequency f1, Hz.
pub const F1_HZ: f64 = 0.4;
/// High-pass quality factor Q1 (Butterworth, 1/√2).
pub const Q1: f64 = FRAC_1_SQRT_2;
/// Low-pass (band-limiting) corner frequency f2, Hz.
pub const F2_HZ: f64 = 100.0;
/// Low-pass quality factor Q2 (Butterworth, 1/√2).
pub const Q2: f64 = FRAC_1_SQRT_2;
/// Acceleration-velocity transition: numerator corner frequency f3, Hz.
pub const F3_HZ: f64 = 12.5;
/// Acceleration-velocity transition: denominator corner frequency f4, Hz.
pub const F4_HZ: f64 = 12.5;
/// Acceleration-velocity transition quality factor Q4.
pub const Q4: f64 = 0.63;
/// Upward step: numerator frequency f5, Hz.
pub const F5_HZ: f64 = 2.37;
/// Upward step: numerator quality factor Q5.
pub const Q5: f64 = 0.91;
/// Upward step: denominator frequency f6, Hz.
pub const F6_HZ: f64 = 3.35;
/// Upward step: denominator quality factor Q6.
pub const Q6: f64 = 0.91;

/// Largest accepted sample interval, s (sample rate 250 Hz, Nyquist 125 Hz above the 100 Hz band limit).
pub const MAX_DT_S: f64 = 0.004;
/// Smallest accepted sample interval, s (1 MHz; below this the 0.4 Hz high-pass poles sit so close to
/// z = 1 that rounding dominates).
pub const MIN_DT_S: f64 = 1e-6;

/// A real polynomial `c2 s² + c1 s + c0` in the Laplace variable.
#[derive(Debug, Clone, Copy)]
struct Poly2 {
    c2: f64,
    c1: f64,
    c0: f64,
}

impl Poly2 {
    /// `s² + ω s/Q + ω²` for natural frequency `f_hz`.
    fn resonant(f_hz: f64, q: f64) -> Self {
        let w = 2.0 * PI * f_hz;
        Self {
            c2: 1.0,
            c1: w / q,
            c0: w * w,
        }
    }

    /// |P(jω)| at `f_hz`.
    fn magnitude(&self, f_hz: f64) -> f64 {
        let w = 2.0 * PI * f_hz;
        let re = self.c0 - self.c2 * w * w;
        let im = self.c1 * w;
        re.hypot(im)
    }

    /// Bilinear image with warp constant `k` (s = k (1 - z⁻¹)/(1 + z⁻¹)), multiplied by (1 + z⁻¹)²:
    /// coefficients of z⁰, z⁻¹, z⁻².
    fn bilinear(&self, k: f64) -> [f64; 3] {
        let a = self.c2 * k * k;
        let b = self.c1 * k;
        [a + b + self.c0, 2.0 * (self.c0 - a), a - b + self.c0]
    }
}

/// One analog second-order section: numerator and denominator with the frequencies at which each is
/// pre-warped.
#[derive(Debug, Clone, Copy)]
struct AnalogSection {
    num: Poly2,
    num_warp_hz: f64,
    den: Poly2,
    den_warp_hz: f64,
}

/// The four analog sections of W_k.
fn analog_sections() -> [AnalogSection; 4] {
    let w2 = 2.0 * PI * F2_HZ;
    let w3 = 2.0 * PI * F3_HZ;
    let w4 = 2.0 * PI * F4_HZ;
    [
        // High-pass band limit.
        AnalogSection {
            num: Poly2 {
                c2: 1.0,
                c1: 0.0,
                c0: 0.0,
            },
            num_warp_hz: F1_HZ,
            den: Poly2::resonant(F1_HZ, Q1),
            den_warp_hz: F1_HZ,
        },
        // Acceleration-velocity transition, scaled to monic denominator:
        // (1 + p/ω3) / (1 + p/(Q4 ω4) + p²/ω4²) = (ω4²/ω3) (p + ω3) / (p² + ω4 p/Q4 + ω4²).
        AnalogSection {
            num: Poly2 {
                c2: 0.0,
                c1: w4 * w4 / w3,
                c0: w4 * w4,
            },
            num_warp_hz: F3_HZ,
            den: Poly2::resonant(F4_HZ, Q4),
            den_warp_hz: F4_HZ,
        },
        // Upward step.
        AnalogSection {
            num: Poly2::resonant(F5_HZ, Q5),
            num_warp_hz: F5_HZ,
            den: Poly2::resonant(F6_HZ, Q6),
            den_warp_hz: F6_HZ,
        },
        // Low-pass band limit.
        AnalogSection {
            num: Poly2 {
                c2: 0.0,
                c1: 0.0,
                c0: w2 * w2,
            },
            num_warp_hz: F2_HZ,
            den: Poly2::resonant(F2_HZ, Q2),
            den_warp_hz: F2_HZ,
        },
    ]
}

/// Magnitude of the analog W_k transfer function of ISO 2631-1:1997 Annex A at `f_hz` (dimensionless,
/// the factor by which an acceleration component at that frequency is weighted).
///
/// Returns 0 at `f_hz == 0` (the band-limiting high-pass) and NaN for a NaN input; negative
/// frequencies are treated as their absolute value.
pub fn wk_gain_analog(f_hz: f64) -> f64 {
    let f = f_hz.abs();
    analog_sections()
        .iter()
        .map(|s| s.num.magnitude(f) / s.den.magnitude(f))
        .product()
}

/// A digital second-order section in transposed direct form II.
#[derive(Debug, Clone, Copy)]
struct Biquad {
    b: [f64; 3],
    a1: f64,
    a2: f64,
    s1: f64,
    s2: f64,
}

impl Biquad {
    fn from_analog(sec: &AnalogSection, dt_s: f64) -> Self {
        let warp = |f_hz: f64| {
            let w = 2.0 * PI * f_hz;
            w / (w * dt_s / 2.0).tan()
        };
        let n = sec.num.bilinear(warp(sec.num_warp_hz));
        let d = sec.den.bilinear(warp(sec.den_warp_hz));
        Self {
            b: [n[0] / d[0], n[1] / d[0], n[2] / d[0]],
            a1: d[1] / d[0],
            a2: d[2] / d[0],
            s1: 0.0,
            s2: 0.0,
        }
    }

    #[inline]
    fn step(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.s1;
        self.s1 = self.b[1] * x - self.a1 * y + self.s2;
        self.s2 = self.b[2] * x - self.a2 * y;
        y
    }
}

/// Causal time-domain W_k weighting filter of ISO 2631-1:1997 (band-limiting high-pass 0.4 Hz and
/// low-pass 100 Hz, 2nd-order Butterworth each; acceleration-velocity transition f3 = f4 = 12.5 Hz,
/// Q4 = 0.63; upward step f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91), discretised for a fixed
/// sample interval.
///
/// Feed it one acceleration sample per time step with [`WkFilter::step`]; it returns the weighted
/// acceleration (same unit). The filter starts at rest (zero state). See the module documentation for
/// its accuracy against the analog weighting.
#[derive(Debug, Clone)]
pub struct WkFilter {
    dt_s: f64,
    sections: [Biquad; 4],
}

impl WkFilter {
    /// A filter at rest for sample interval `dt_s`.
    ///
    /// `dt_s` must be finite and between [`MIN_DT_S`] and [`MAX_DT_S`] inclusive (1 µs to 4 ms, i.e. a
    /// sample rate of 250 Hz to 1 MHz); otherwise an [`Invalid`] for field `dt_s` is returned.
    pub fn new(dt_s: f64) -> Result<WkFilter, Invalid> {
        if !(dt_s.is_finite() && (MIN_DT_S..=MAX_DT_S).contains(&dt_s)) {
            return Err(Invalid::new(
                "dt_s",
                format!(
                    "the ISO 2631-1 W_k filter needs a time step in [{MIN_DT_S}, {MAX_DT_S}] s \
                     (sample rate 250 Hz to 1 MHz, above twice its 100 Hz band limit), got {dt_s}"
                ),
            ));
        }
        let secs = analog_sections();
        Ok(WkFilter {
            dt_s,
            sections: [
                Biquad::from_analog(&secs[0], dt_s),
                Biquad::from_analog(&secs[1], dt_s),
                Biquad::from_analog(&secs[2], dt_s),
                Biquad::from_analog(&secs[3], dt_s),
            ],
        })
    }

    /// The sample interval the filter was designed for, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Feed one acceleration sample (m/s²) and return the W_k-weighted acceleration (m/s²).
    ///
    /// No allocation. A non-finite input makes the state non-finite until [`WkFilter::reset`].
    #[inline]
    pub fn step(&mut self, accel_m_per_s2: f64) -> f64 {
        let mut y = accel_m_per_s2;
        for s in &mut self.sections {
            y = s.step(y);
        }
        y
    }

    /// Return to rest (zero state), keeping the design.
    pub fn reset(&mut self) {
        for s in &mut self.sections {
            s.s1 = 0.0;
            s.s2 = 0.0;
        }
    }

    /// Magnitude of the digital frequency response at `f_hz` (evaluated on the unit circle).
    #[cfg(test)]
    pub(crate) fn digital_gain(&self, f_hz: f64) -> f64 {
        let th = 2.0 * PI * f_hz * self.dt_s;
        // |b0 + b1 z⁻¹ + b2 z⁻²| / |1 + a1 z⁻¹ + a2 z⁻²| with z⁻¹ = e^{-jθ}.
        let mag = |c0: f64, c1: f64, c2: f64| {
            let re = c0 + c1 * th.cos() + c2 * (2.0 * th).cos();
            let im = -c1 * th.sin() - c2 * (2.0 * th).sin();
            re.hypot(im)
        };
        self.sections
            .iter()
            .map(|s| mag(s.b[0], s.b[1], s.b[2]) / mag(1.0, s.a1, s.a2))
            .product()
    }
}
