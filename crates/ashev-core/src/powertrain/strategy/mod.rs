//! HEV energy management: the interface a strategy implements ([`EnergyManager`]), the scenario's choice
//! of strategy ([`StrategySpec`]: the fuzzy controller of DESIGN §6 by default,
//! [`crate::powertrain::strategy::fuzzy`]) and the simple charge-sustaining electric-assist baseline
//! ([`BaselineStrategy`]), after ADVISOR's `PTC_PAR`, kept for comparison.
//!
//! Each powertrain step the HEV asks its manager for the engine's state and torque at the shaft
//! ([`SplitRequest`] → [`SplitDecision`]). The powertrain then makes the decision feasible: the engine
//! torque is moved into the range where the motor can cover the rest (the engine covers what the motor
//! cannot), into the engine's own limits, and the engine is off at a standstill whatever the manager says.
//! The motor takes `request − delivered engine torque` within its and the battery's limits; what neither
//! can deliver is shortage. A manager must be deterministic (the same requests in the same order give the
//! same decisions); what it remembers between steps (hysteresis, latches, filters) are its own fields.

pub mod fuzzy;
pub mod optimal_line;

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::check;
use crate::error::{Invalid, Result};
use crate::powertrain::checked::{present_or_default, Checked};
use crate::powertrain::engine::map::EngineMap;
use crate::powertrain::strategy::fuzzy::{FuzzySpec, FuzzyStrategy};

/// What the manager is asked each step. Torques are at the engine shaft (the gearbox input).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SplitRequest {
    /// Powertrain step, s.
    pub dt_s: f64,
    /// Shaft (gearbox input) speed, rad/s; the engine runs at `max(shaft, idle)` when on.
    pub shaft_speed_rad_per_s: f64,
    /// Torque the shaft must deliver to follow the cycle (negative when braking), N·m.
    pub shaft_torque_request_n_m: f64,
    /// Battery state of charge, fraction.
    pub soc: f64,
    /// Engine wide-open-throttle torque at the speed it would run, N·m (≥ 0).
    pub engine_torque_max_n_m: f64,
    /// Largest motoring torque of the motor at the shaft, within motor and battery limits, N·m (≥ 0).
    pub motor_torque_max_n_m: f64,
    /// Largest regenerating torque at the shaft (most negative), within motor and battery limits, N·m (≤ 0).
    pub motor_torque_min_n_m: f64,
    /// Vehicle speed (step mean), m/s (≥ 0).
    pub vehicle_speed_m_per_s: f64,
    /// The engine ran in the previous step (as the powertrain ran it: off at a standstill whatever the
    /// manager said); `false` at the start of a run.
    pub engine_was_on: bool,
}

/// The manager's answer.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SplitDecision {
    /// Run the engine this step.
    pub engine_on: bool,
    /// Engine torque wanted at the shaft, N·m (ignored when the engine is off).
    pub engine_torque_n_m: f64,
}

/// An HEV energy-management strategy. Object safe; implementations must be deterministic. A manager is
/// built at the start of a run (its state is its own, as built), and cloned with the powertrain.
pub trait EnergyManager: Send + Sync + std::fmt::Debug {
    /// The engine decision for this step (updating what the manager remembers).
    fn decide(&mut self, request: &SplitRequest) -> SplitDecision;

    /// Short name for tables (e.g. `baseline`).
    fn name(&self) -> &'static str;

    /// A boxed copy (so that a [`crate::powertrain::Powertrain`] can be cloned): `Box::new(self.clone())`.
    fn clone_box(&self) -> Box<dyn EnergyManager>;
}

impl Clone for Box<dyn EnergyManager> {
    fn clone(&self) -> Self {
        self.clone_box()
    }
}

/// Parameters of [`BaselineStrategy`] (`strategy: {baseline: {...}}`); defaults are ADVISOR's `PTC_PAR`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
        check::in_range("soc_low", self.soc_low, 0.0, 1.0, "")?;
        check::in_range("soc_high", self.soc_high, 0.0, 1.0, "")?;
        if self.soc_high <= self.soc_low {
            return Err(Invalid::new(
                "soc_high",
                format!(
                    "must be above soc_low ({}), got {}",
                    self.soc_low, self.soc_high
                ),
            ));
        }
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

/// Which strategy drives the HEV: `strategy:` is a mapping with exactly one key, `fuzzy` (the default,
/// [`FuzzyStrategy`], DESIGN §6) or `baseline` ([`BaselineStrategy`], for comparison). `fuzzy:` or
/// `baseline:` with no value takes that strategy's defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawStrategySpec", into = "RawStrategySpec")]
pub enum StrategySpec {
    /// [`BaselineStrategy`].
    Baseline(BaselineSpec),
    /// [`FuzzyStrategy`] (boxed: its spec is much larger than the baseline's).
    Fuzzy(Box<FuzzySpec>),
}

impl Default for StrategySpec {
    /// The fuzzy controller with the ADVISOR efficiency rule base and the peak-efficiency line.
    fn default() -> Self {
        StrategySpec::Fuzzy(Box::default())
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStrategySpec {
    #[serde(
        default,
        deserialize_with = "present_or_default",
        skip_serializing_if = "Option::is_none"
    )]
    baseline: Option<BaselineSpec>,
    #[serde(
        default,
        deserialize_with = "present_or_default",
        skip_serializing_if = "Option::is_none"
    )]
    fuzzy: Option<FuzzySpec>,
}

impl TryFrom<RawStrategySpec> for StrategySpec {
    type Error = String;
    fn try_from(r: RawStrategySpec) -> std::result::Result<Self, String> {
        match (r.baseline, r.fuzzy) {
            (Some(b), None) => Ok(StrategySpec::Baseline(b)),
            (None, Some(f)) => Ok(StrategySpec::Fuzzy(Box::new(f))),
            (b, f) => Err(format!(
                "a strategy needs exactly one of the keys `fuzzy`, `baseline`, got {}",
                if b.is_some() && f.is_some() {
                    "both"
                } else {
                    "none"
                }
            )),
        }
    }
}

impl From<StrategySpec> for RawStrategySpec {
    fn from(s: StrategySpec) -> Self {
        match s {
            StrategySpec::Baseline(b) => RawStrategySpec {
                baseline: Some(b),
                fuzzy: None,
            },
            StrategySpec::Fuzzy(f) => RawStrategySpec {
                baseline: None,
                fuzzy: Some(*f),
            },
        }
    }
}

impl StrategySpec {
    /// Range checks; `field` relative to the `strategy` mapping (e.g. `baseline.soc_low`,
    /// `fuzzy.optimal_line.weights.nox`). A fuzzy rule base file is checked by [`StrategySpec::build`].
    pub fn validate(&self) -> std::result::Result<(), Invalid> {
        match self {
            StrategySpec::Baseline(b) => b.validate().map_err(|e| e.within("baseline")),
            StrategySpec::Fuzzy(f) => f.validate().map_err(|e| e.within("fuzzy")),
        }
    }

    /// [`StrategySpec::validate`], and the spec as checked for [`StrategySpec::build`].
    pub fn check(&self) -> std::result::Result<Checked<'_, Self>, Invalid> {
        Checked::after(self, self.validate())
    }

    /// Short name, e.g. `baseline` or `fuzzy fuzzy_efficiency`.
    pub fn describe(&self) -> String {
        match self {
            StrategySpec::Baseline(_) => "baseline".to_string(),
            StrategySpec::Fuzzy(f) => format!("fuzzy {}", f.rule_base),
        }
    }

    /// Build the manager for `engine` (idling at `idle_speed_rad_per_s`), once per run: the baseline's
    /// default charging torque comes from the engine's wide-open-throttle curve; the fuzzy strategy loads
    /// its rule base (a built-in, or a path relative to `base_dir`) and computes the optimal line. Errors
    /// as [`FuzzyStrategy::new`].
    pub fn build(
        spec: Checked<'_, Self>,
        engine: &EngineMap,
        idle_speed_rad_per_s: f64,
        base_dir: &Path,
    ) -> Result<Box<dyn EnergyManager>> {
        Ok(match spec.get() {
            StrategySpec::Baseline(b) => {
                let t_min_curve = engine
                    .torque_max_curve()
                    .y()
                    .iter()
                    .copied()
                    .fold(f64::INFINITY, f64::min);
                Box::new(BaselineStrategy::new(b, t_min_curve))
            }
            StrategySpec::Fuzzy(f) => Box::new(FuzzyStrategy::new(
                spec.part(&**f),
                engine,
                idle_speed_rad_per_s,
                base_dir,
            )?),
        })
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

#[cfg(test)]
mod tests;
