//! Trace miss: how far the real car would fall behind the cycle where the powertrain cannot deliver what
//! the backward model asks.
//!
//! The backward model always follows the cycle; what it could not deliver at the wheels is booked as
//! shortage. A forward car would instead lose speed. The estimate integrates the missing tractive force
//! forward: with `F_short = P_short / v̄` and the effective mass `m_eff = m + J_wheels/r²`,
//!
//! - a step with shortage at the wheels: `e ← e + F_short/m_eff · h`;
//! - a step without: the car catches up with the spare force the driveline has at this speed (engine and
//!   motor at their steady maximum, `F_spare = (P_max,wheel − P_wheel)/v̄`): `e ← max(0, e − F_spare/m_eff · h)`;
//! - at a standstill of the cycle, `e ← 0`.
//!
//! The car is **off the trace** while `e` exceeds the tolerance (default 2 km/h, the NEDC's speed tolerance);
//! the summary reports that time and the largest `e`. A short lag deficit at the start of an acceleration
//! gives `e` of a few cm/s that the spare force recovers at once; a powertrain too weak for the cycle (a
//! 10 kW engine on HWFET) accumulates metres per second.

/// The speed-error estimate (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceEstimator {
    effective_mass_kg: f64,
    tolerance_m_per_s: f64,
    error_m_per_s: f64,
    worst_m_per_s: f64,
    miss_time_s: f64,
}

impl TraceEstimator {
    /// With the car's effective mass and the tolerance, m/s.
    pub fn new(effective_mass_kg: f64, tolerance_m_per_s: f64) -> Self {
        Self {
            effective_mass_kg,
            tolerance_m_per_s,
            error_m_per_s: 0.0,
            worst_m_per_s: 0.0,
            miss_time_s: 0.0,
        }
    }

    /// Advance over a step of `dt_s` at mean speed `v̄` with the wheel shortage power and the spare power
    /// (both ≥ 0, W); returns the current speed error, m/s.
    pub fn step(
        &mut self,
        dt_s: f64,
        speed_mean_m_per_s: f64,
        shortage_w: f64,
        spare_w: f64,
    ) -> f64 {
        if speed_mean_m_per_s <= 0.0 {
            self.error_m_per_s = 0.0;
            return 0.0;
        }
        let per_force = dt_s / (self.effective_mass_kg * speed_mean_m_per_s);
        if shortage_w > 0.0 {
            self.error_m_per_s += shortage_w * per_force;
        } else {
            self.error_m_per_s = (self.error_m_per_s - spare_w.max(0.0) * per_force).max(0.0);
        }
        self.worst_m_per_s = self.worst_m_per_s.max(self.error_m_per_s);
        if self.error_m_per_s > self.tolerance_m_per_s {
            self.miss_time_s += dt_s;
        }
        self.error_m_per_s
    }

    /// Current speed error, m/s.
    pub fn error_m_per_s(&self) -> f64 {
        self.error_m_per_s
    }

    /// Largest speed error so far, m/s.
    pub fn worst_m_per_s(&self) -> f64 {
        self.worst_m_per_s
    }

    /// Time off the trace so far, s.
    pub fn miss_time_s(&self) -> f64 {
        self.miss_time_s
    }
}
