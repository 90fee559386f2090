//! The recorder's statistics: running RMS and peak values, and the ride and active-suspension metrics
//! reported in `summary.json` (their key names are public interface).

use super::channels::RideFrame;
use super::iso2631::WkFilter;
use crate::error::Invalid;
use crate::ride::{ActuatorEnergy, I_BOUNCE_VEL, I_DAMPER_J, I_PITCH_VEL, I_ROLL_VEL};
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
        // A compare-and-select: the same as `f64::max` here (a NaN sample leaves the peak).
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
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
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
    /// RMS of the dynamic tyre force (total normal force minus its static value) over the four
    /// corners: road holding, N.
    pub tyre_force_rms_n: f64,
}

/// What the active suspension cost over a run.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct ActiveSuspensionMetrics {
    /// Energy drawn from the supply, `∫ Σ max(P_i, 0) / η dt`, J.
    pub energy_j: f64,
    /// Mean net actuator power `∫ Σ P_i dt / T`, W (negative power is absorbed by the actuators).
    pub mean_power_w: f64,
    /// Mean positive actuator power `∫ Σ max(P_i, 0) dt / T`, W.
    pub mean_positive_power_w: f64,
    /// Peak supply power `max_t Σ max(P_i, 0) / η`, W.
    pub peak_power_w: f64,
    /// Energy the actuators returned, `η_regen ∫ Σ max(-P_el,i, 0) dt`, J (HEV: onto the bus;
    /// conventional car: against the accessory load, the rest lost).
    pub regenerated_energy_j: f64,
    /// `energy_j - regenerated_energy_j`, J.
    pub net_energy_j: f64,
    /// Copper loss in the actuators' coils, `∫ Σ (F_i / k_F)² R dt` (0 for the ideal actuator), J.
    pub copper_loss_j: f64,
    /// Time with at least one corner's asked force at or beyond the force limit, s.
    pub force_limited_s: f64,
}

/// Mean of a time integral over a duration (0 for an empty run).
pub fn mean_over(integral: f64, duration_s: f64) -> f64 {
    if duration_s > 0.0 {
        integral / duration_s
    } else {
        0.0
    }
}

/// The ride's recorder: fed the [`RideFrame`] of every step, it fills the frame's Wk-weighted bounce
/// acceleration and keeps the statistics behind [`RideMetrics`] and [`ActiveSuspensionMetrics`]. It
/// reads the actuators' energies, powers and time limited as the ride side accounted them
/// ([`crate::ride::ActuatorAccounting`]).
#[derive(Debug, Clone)]
pub struct RideRecorder {
    wk: WkFilter,
    /// Static tyre force per corner, N.
    static_tyre_n: [f64; 4],
    tyre_dynamic: Stat,
    bounce: Stat,
    pitch: Stat,
    roll: Stat,
    wk_stat: Stat,
    travel: Stat,
    /// Time with a tyre off the ground, s.
    lift_s: f64,
    /// Smallest tyre force seen, N.
    tyre_min_n: f64,
    /// Largest supply power seen, W.
    peak_supply_w: f64,
}

impl RideRecorder {
    /// A recorder for steps of `dt_s` (the Wk filter's sample interval) of a car whose static tyre
    /// forces are `static_tyre_n` (N, corner order).
    pub fn new(dt_s: f64, static_tyre_n: [f64; 4]) -> Result<Self, Invalid> {
        Ok(Self {
            wk: WkFilter::new(dt_s)?,
            static_tyre_n,
            tyre_dynamic: Stat::default(),
            bounce: Stat::default(),
            pitch: Stat::default(),
            roll: Stat::default(),
            wk_stat: Stat::default(),
            travel: Stat::default(),
            lift_s: 0.0,
            tyre_min_n: f64::INFINITY,
            peak_supply_w: 0.0,
        })
    }

    /// Record the step of length `h_s` that ended in `frame` (its actuators already accounted:
    /// [`RideFrame::actuator`]), filling its Wk-weighted acceleration first.
    #[inline]
    pub fn record(&mut self, frame: &mut RideFrame, h_s: f64) {
        let acc = &frame.derivative;
        frame.bounce_acc_wk_m_per_s2 = self.wk.step(acc[I_BOUNCE_VEL]);
        self.bounce.push(acc[I_BOUNCE_VEL]);
        self.pitch.push(acc[I_PITCH_VEL]);
        self.roll.push(acc[I_ROLL_VEL]);
        self.wk_stat.push(frame.bounce_acc_wk_m_per_s2);
        for (c, n0) in frame.corners.iter().zip(self.static_tyre_n) {
            self.tyre_dynamic.push(c.tyre_force_n - n0);
            self.travel.push(c.travel_m);
            if c.tyre_force_n < self.tyre_min_n {
                self.tyre_min_n = c.tyre_force_n;
            }
        }
        if frame.corners.iter().any(|c| c.tyre_force_n <= 0.0) {
            self.lift_s += h_s;
        }
        self.peak_supply_w = self.peak_supply_w.max(frame.actuator.supply_power_w);
    }

    /// The metrics of a run of `duration_s` that ended in `frame`, with the actuators' energies
    /// `energy` at its end.
    pub fn metrics(
        &self,
        frame: &RideFrame,
        energy: &ActuatorEnergy,
        duration_s: f64,
    ) -> (RideMetrics, ActiveSuspensionMetrics) {
        let x = &frame.state;
        (
            RideMetrics {
                bounce_acc_rms_m_per_s2: self.bounce.rms(),
                bounce_acc_peak_m_per_s2: self.bounce.peak(),
                pitch_acc_rms_rad_per_s2: self.pitch.rms(),
                pitch_acc_peak_rad_per_s2: self.pitch.peak(),
                roll_acc_rms_rad_per_s2: self.roll.rms(),
                roll_acc_peak_rad_per_s2: self.roll.peak(),
                iso2631_wk_rms_m_per_s2: self.wk_stat.rms(),
                tyre_contact_loss_s: self.lift_s,
                tyre_force_min_n: if self.tyre_min_n.is_finite() {
                    self.tyre_min_n
                } else {
                    0.0
                },
                suspension_travel_max_m: self.travel.peak(),
                suspension_travel_rms_m: self.travel.rms(),
                damper_energy_j: x[I_DAMPER_J],
                tyre_force_rms_n: self.tyre_dynamic.rms(),
            },
            ActiveSuspensionMetrics {
                energy_j: energy.supply_energy_j,
                mean_power_w: mean_over(energy.net_work_j, duration_s),
                mean_positive_power_w: mean_over(energy.positive_electrical_energy_j, duration_s),
                peak_power_w: self.peak_supply_w,
                regenerated_energy_j: energy.regenerated_energy_j,
                net_energy_j: energy.supply_energy_j - energy.regenerated_energy_j,
                copper_loss_j: energy.copper_loss_j,
                force_limited_s: frame.actuator.limited_s,
            },
        )
    }
}
