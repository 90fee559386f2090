//! The simple charge-sustaining electric-assist strategy after ADVISOR's `PTC_PAR`, kept for comparison
//! with the fuzzy controller: its parameters ([`BaselineSpec`], `strategy: {baseline: {...}}`) and the
//! manager ([`BaselineStrategy`]).

use serde::{Deserialize, Serialize};

use crate::check;
use crate::error::Invalid;
use crate::powertrain::strategy::manager::{EnergyManager, SplitDecision, SplitRequest};

/// Parameters of [`BaselineStrategy`] (`strategy: {baseline: {...}}`); defaults are ADVISOR's `PTC_PAR`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct BaselineSpec {
    /// Lower edge of the charge-sustaining band, in [0, 1) (default 0.6, `cs_lo_soc`).
    pub soc_low: f64,
    /// Upper edge of the band, in (soc_low, 1] (default 0.7, `cs_hi_soc`).
    pub soc_high: f64,
    /// Charging torque at the bottom of the band, N·m, in [0, 1000]: the engine adds
    /// `charge_torque × (mid − SOC) / (high − low)` whenever it runs (negative above mid-band, so the motor
    /// assists). Default `0.25 × min(engine T_max curve)`, 15.25 N·m for `FC_SI41_emis` (`cs_charge_trq`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub charge_torque_n_m: Option<f64>,
    /// While charging (SOC fell below `soc_low`, until it is back at mid-band) the engine makes at least
    /// this fraction of its maximum torque, in [0, 1] (default 0.4, `cs_min_trq_frac`).
    pub min_torque_fraction: f64,
    /// Engine off when the request is at most this fraction of the engine's maximum torque and the
    /// battery is not charging, in [0, 1] (default 0, `cs_off_trq_frac`: off when coasting or braking).
    pub off_torque_fraction: f64,
    /// Up to this vehicle speed the motor launches alone when it can and the battery is not charging,
    /// m/s, in [0, 50] (default 0, `cs_electric_launch_spd_lo`: no electric launch).
    pub electric_launch_speed_m_per_s: f64,
}

impl Default for BaselineSpec {
    fn default() -> Self {
        Self {
            soc_low: 0.6,
            soc_high: 0.7,
            charge_torque_n_m: None,
            min_torque_fraction: 0.4,
            off_torque_fraction: 0.0,
            electric_launch_speed_m_per_s: 0.0,
        }
    }
}

impl BaselineSpec {
    /// Range checks; `field` relative to the `baseline` mapping.
    pub fn validate(&self) -> std::result::Result<(), Invalid> {
        super::spec::check_soc_band(self.soc_low, self.soc_high)?;
        if let Some(t) = self.charge_torque_n_m {
            check::in_range("charge_torque_n_m", t, 0.0, 1000.0, "N·m")?;
        }
        check::in_range(
            "min_torque_fraction",
            self.min_torque_fraction,
            0.0,
            1.0,
            "",
        )?;
        check::in_range(
            "off_torque_fraction",
            self.off_torque_fraction,
            0.0,
            1.0,
            "",
        )?;
        check::in_range(
            "electric_launch_speed_m_per_s",
            self.electric_launch_speed_m_per_s,
            0.0,
            50.0,
            "m/s",
        )
    }
}

/// Charge-sustaining electric assist (ADVISOR `PTC_PAR` logic, simplified):
///
/// - SOC below `soc_low` latches "charging" until the SOC is back at mid-band (hysteresis).
/// - Engine off when the request is at most `off_torque_fraction × T_max` (default: coasting and braking)
///   and the battery is not charging, or below `electric_launch_speed` when the motor can launch alone.
///   Braking is always regenerative: the engine is off whenever the request is negative.
/// - Otherwise the engine makes `request + charge_torque × (mid − SOC)/(high − low)`, at least
///   `min_torque_fraction × T_max` while charging, within `[0, T_max]`. The motor covers the difference
///   (assist above the engine's limit and above mid-band; charging below it).
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineStrategy {
    soc_low: f64,
    soc_high: f64,
    charge_torque_n_m: f64,
    min_torque_fraction: f64,
    off_torque_fraction: f64,
    electric_launch_speed_m_per_s: f64,
    /// Charging is latched: the SOC fell below `soc_low` and is not yet back at mid-band.
    charging: bool,
}

impl BaselineStrategy {
    /// From its parameters; the default charging torque is `0.25 × engine_torque_max_min_n_m`.
    pub fn new(spec: &BaselineSpec, engine_torque_max_min_n_m: f64) -> Self {
        Self {
            soc_low: spec.soc_low,
            soc_high: spec.soc_high,
            charge_torque_n_m: spec
                .charge_torque_n_m
                .unwrap_or(0.25 * engine_torque_max_min_n_m.max(0.0)),
            min_torque_fraction: spec.min_torque_fraction,
            off_torque_fraction: spec.off_torque_fraction,
            electric_launch_speed_m_per_s: spec.electric_launch_speed_m_per_s,
            charging: false,
        }
    }

    /// Charging is latched (the SOC fell below `soc_low` and is not yet back at mid-band).
    pub fn charging(&self) -> bool {
        self.charging
    }

    /// The charging torque at the bottom of the band, N·m.
    pub fn charge_torque_n_m(&self) -> f64 {
        self.charge_torque_n_m
    }
}

impl EnergyManager for BaselineStrategy {
    fn decide(&mut self, r: &SplitRequest) -> SplitDecision {
        let mid = 0.5 * (self.soc_low + self.soc_high);
        if r.soc < self.soc_low {
            self.charging = true;
        } else if r.soc >= mid {
            self.charging = false;
        }
        let charging = self.charging;
        let t_max = r.engine_torque_max_n_m.max(0.0);
        let request = r.shaft_torque_request_n_m;
        let off = request < 0.0
            || (!charging && request <= self.off_torque_fraction * t_max)
            || (!charging
                && r.vehicle_speed_m_per_s <= self.electric_launch_speed_m_per_s
                && request <= r.motor_torque_max_n_m);
        if off {
            SplitDecision {
                engine_on: false,
                engine_torque_n_m: 0.0,
            }
        } else {
            let mut t =
                request + self.charge_torque_n_m * (mid - r.soc) / (self.soc_high - self.soc_low);
            if charging {
                t = t.max(self.min_torque_fraction * t_max);
            }
            SplitDecision {
                engine_on: true,
                engine_torque_n_m: t.clamp(0.0, t_max),
            }
        }
    }

    fn name(&self) -> &'static str {
        "baseline"
    }

    fn clone_box(&self) -> Box<dyn EnergyManager> {
        Box::new(self.clone())
    }
}
