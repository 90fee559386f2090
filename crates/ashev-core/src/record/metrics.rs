//! The recorder's statistics: running RMS and peak values, and the ride and active-suspension metrics
//! reported in `summary.json` (their key names are public interface).

use serde::Serialize;

/// Running mean square and peak magnitude of a sampled signal (equal sample weights).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stat {
    sum_sq: f64,
    n: u64,
    peak_abs: f64,
}

impl Stat {
    /// Add one sample.
    #[inline]
    pub fn push(&mut self, v: f64) {
        self.sum_sq += v * v;
        self.n += 1;
        // A compare-and-select: the same as `f64::max` here (a NaN sample leaves the peak), cheaper.
        let a = v.abs();
        if a > self.peak_abs {
            self.peak_abs = a;
        }
    }

    /// Root mean square of the samples (0 with none).
    pub fn rms(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            (self.sum_sq / self.n as f64).sqrt()
        }
    }

    /// Largest magnitude seen.
    pub fn peak(&self) -> f64 {
        self.peak_abs
    }
}

/// Ride comfort and road holding over a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RideMetrics {
    /// RMS of body bounce acceleration at the CG, m/s².
    pub bounce_acc_rms_m_per_s2: f64,
    /// Peak |body bounce acceleration| at the CG, m/s².
    pub bounce_acc_peak_m_per_s2: f64,
    /// RMS of pitch angular acceleration, rad/s².
    pub pitch_acc_rms_rad_per_s2: f64,
    /// Peak |pitch angular acceleration|, rad/s².
    pub pitch_acc_peak_rad_per_s2: f64,
    /// RMS of roll angular acceleration, rad/s².
    pub roll_acc_rms_rad_per_s2: f64,
    /// Peak |roll angular acceleration|, rad/s².
    pub roll_acc_peak_rad_per_s2: f64,
    /// ISO 2631-1 Wk-weighted RMS of the bounce acceleration at the CG, m/s².
    pub iso2631_wk_rms_m_per_s2: f64,
    /// Time with at least one tyre off the ground (normal force zero), s.
    pub tyre_contact_loss_s: f64,
    /// Smallest tyre normal force seen at any corner, N (never negative).
    pub tyre_force_min_n: f64,
    /// Largest |suspension deflection from static| at any corner, m.
    pub suspension_travel_max_m: f64,
    /// RMS suspension deflection over the four corners, m.
    pub suspension_travel_rms_m: f64,
    /// Energy dissipated in the passive dampers, J.
    pub damper_energy_j: f64,
}

/// What the active suspension cost over a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ActiveSuspensionMetrics {
    /// Energy drawn from the supply, `∫ Σ max(P_i, 0) / η dt`, J.
    pub energy_j: f64,
    /// Mean net actuator power `∫ Σ P_i dt / T`, W (negative power is absorbed by the actuators).
    pub mean_power_w: f64,
    /// Mean positive actuator power `∫ Σ max(P_i, 0) dt / T`, W.
    pub mean_positive_power_w: f64,
    /// Peak supply power `max_t Σ max(P_i, 0) / η`, W.
    pub peak_power_w: f64,
}

/// Mean of a time integral over a duration (0 for an empty run).
pub fn mean_over(integral: f64, duration_s: f64) -> f64 {
    if duration_s > 0.0 {
        integral / duration_s
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rms_and_peak_of_a_sampled_sine() {
        // RMS of a full-period sampled sine is amplitude/√2 exactly (discrete orthogonality).
        let mut s = Stat::default();
        let n = 1000;
        for k in 0..n {
            s.push(3.0 * (2.0 * std::f64::consts::PI * k as f64 / n as f64).sin());
        }
        assert!((s.rms() - 3.0 / 2f64.sqrt()).abs() < 1e-12);
        assert!((s.peak() - 3.0).abs() < 1e-12);
        assert_eq!(Stat::default().rms(), 0.0);
    }
}
