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
    fn digital_gain(&self, f_hz: f64) -> f64 {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// ISO 2631-1:1997 Table 3, column W_k (weighting factor × 1000) at the nominal one-third-octave
    /// band centres 0.1 Hz to 400 Hz. Transcribed from the standard's table as reproduced in several
    /// independent public sources (vibration-analysis scripts quoting "ISO 2631-1 Table 3"), which agree
    /// entry for entry; e.g. 1 Hz: 482, 4 Hz: 967, 8 Hz: 1036, 16 Hz: 768.
    const TABLE3_WK: [(f64, f64); 37] = [
        (0.1, 31.2),
        (0.125, 48.6),
        (0.16, 79.0),
        (0.2, 121.0),
        (0.25, 182.0),
        (0.315, 263.0),
        (0.4, 352.0),
        (0.5, 418.0),
        (0.63, 459.0),
        (0.8, 477.0),
        (1.0, 482.0),
        (1.25, 484.0),
        (1.6, 494.0),
        (2.0, 531.0),
        (2.5, 631.0),
        (3.15, 804.0),
        (4.0, 967.0),
        (5.0, 1039.0),
        (6.3, 1054.0),
        (8.0, 1036.0),
        (10.0, 988.0),
        (12.5, 902.0),
        (16.0, 768.0),
        (20.0, 636.0),
        (25.0, 513.0),
        (31.5, 405.0),
        (40.0, 314.0),
        (50.0, 246.0),
        (63.0, 186.0),
        (80.0, 132.0),
        (100.0, 88.7),
        (125.0, 54.0),
        (160.0, 28.5),
        (200.0, 15.2),
        (250.0, 7.90),
        (315.0, 3.98),
        (400.0, 1.95),
    ];

    fn table3(f_hz: f64) -> f64 {
        TABLE3_WK
            .iter()
            .find(|(f, _)| *f == f_hz)
            .map(|(_, w)| w / 1000.0)
            .unwrap()
    }

    /// Steady-state gain measured by simulation: a sine of amplitude 1 m/s² at `f_hz`, 10 s to settle
    /// (the slowest pole, the 0.4 Hz high-pass, decays as e^{-1.78 t}), then RMS(out)/RMS(in) over 20
    /// periods.
    fn simulated_gain(dt_s: f64, f_hz: f64) -> f64 {
        let mut w = WkFilter::new(dt_s).unwrap();
        let settle = (10.0 / dt_s).round() as usize;
        let measure = (20.0 / f_hz / dt_s).round() as usize;
        let (mut sx, mut sy) = (0.0, 0.0);
        for i in 0..settle + measure {
            let x = (2.0 * PI * f_hz * i as f64 * dt_s).sin();
            let y = w.step(x);
            if i >= settle {
                sx += x * x;
                sy += y * y;
            }
        }
        (sy / sx).sqrt()
    }

    #[test]
    fn analog_gain_matches_iso2631_table3() {
        // Table 3 is the Annex A formula evaluated at the nominal band centres and printed to three
        // significant figures; half a unit in the last printed digit is at most 0.4 % (at 132, 80 Hz).
        // The formula matches every entry 0.1 Hz to 400 Hz within 0.3 %; allow 0.5 %.
        for (f, w1000) in TABLE3_WK {
            let g = wk_gain_analog(f);
            let rel = g / (w1000 / 1000.0) - 1.0;
            assert!(
                rel.abs() < 0.005,
                "{f} Hz: analog {g:.5}, table {w1000}, {rel:+.4}"
            );
        }
        assert_eq!(wk_gain_analog(0.0), 0.0);
        assert_eq!(wk_gain_analog(-4.0), wk_gain_analog(4.0));
    }

    #[test]
    fn simulated_sine_gain_at_1ms_matches_table3() {
        for f in [1.0, 4.0, 8.0, 16.0] {
            let g = simulated_gain(1e-3, f);
            let t = table3(f);
            let rel = g / t - 1.0;
            println!(
                "{f:5} Hz: simulated {g:.4}, table {t:.3}, {:+.2} %",
                100.0 * rel
            );
            assert!(rel.abs() < 0.03, "{f} Hz: simulated {g:.4}, table {t}");
        }
    }

    #[test]
    fn digital_response_follows_analog() {
        // dt = 1 ms: within 0.5 % from 0.1 Hz to 40 Hz, 1.5 % at 80 Hz.
        let w = WkFilter::new(1e-3).unwrap();
        for (f, _) in TABLE3_WK.iter().filter(|(f, _)| *f <= 80.0) {
            let rel = w.digital_gain(*f) / wk_gain_analog(*f) - 1.0;
            let tol = if *f <= 40.0 { 0.005 } else { 0.015 };
            assert!(rel.abs() < tol, "dt 1 ms, {f} Hz: {rel:+.4}");
        }
        // dt = 4 ms (coarsest accepted): within 0.5 % to 16 Hz, 8 % at 40 Hz.
        let w = WkFilter::new(MAX_DT_S).unwrap();
        for (f, _) in TABLE3_WK.iter().filter(|(f, _)| *f <= 40.0) {
            let rel = w.digital_gain(*f) / wk_gain_analog(*f) - 1.0;
            let tol = if *f <= 16.0 { 0.005 } else { 0.08 };
            assert!(rel.abs() < tol, "dt 4 ms, {f} Hz: {rel:+.4}");
        }
        // Very fine steps stay well conditioned.
        for dt in [1e-5, MIN_DT_S] {
            let w = WkFilter::new(dt).unwrap();
            for f in [0.1, 1.0, 8.0, 80.0] {
                let rel = w.digital_gain(f) / wk_gain_analog(f) - 1.0;
                assert!(rel.abs() < 1e-3, "dt {dt}, {f} Hz: {rel:+.2e}");
            }
        }
    }

    #[test]
    fn constant_input_decays_to_zero() {
        let mut w = WkFilter::new(1e-3).unwrap();
        let mut y = f64::NAN;
        for _ in 0..30_000 {
            y = w.step(9.81);
        }
        assert!(y.abs() < 1e-9 * 9.81, "after 30 s of 1 g: {y}");
    }

    #[test]
    fn reset_returns_to_rest() {
        let mut fresh = WkFilter::new(2e-3).unwrap();
        let mut used = fresh.clone();
        for i in 0..1000 {
            used.step((i as f64 * 0.1).sin() + 3.0);
        }
        used.reset();
        for i in 0..100 {
            let x = (i as f64 * 0.37).cos();
            assert_eq!(used.step(x), fresh.step(x));
        }
        assert_eq!(used.dt_s(), 2e-3);
    }

    #[test]
    fn new_rejects_bad_time_steps() {
        for dt in [
            0.0,
            -1e-3,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.005,
            0.01,
            1e-7,
        ] {
            let e = WkFilter::new(dt).unwrap_err();
            assert_eq!(e.field, "dt_s", "{dt}");
            assert!(e.message.contains("0.004"), "{}", e.message);
        }
        for dt in [MIN_DT_S, 1e-4, 1e-3, MAX_DT_S] {
            assert!(WkFilter::new(dt).is_ok(), "{dt}");
        }
    }
}
