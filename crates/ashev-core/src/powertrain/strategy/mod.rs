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
//! can deliver is shortage. A manager must be deterministic (the same request and state give the same
//! decision); what it remembers between steps lives in [`ManagerState`].

pub mod fuzzy;
pub mod optimal_line;

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::check;
use crate::error::{Invalid, Result};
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
    /// Vehicle speed (step mean), m/s.
    pub vehicle_speed_m_per_s: f64,
}

/// The manager's answer.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SplitDecision {
    /// Run the engine this step.
    pub engine_on: bool,
    /// Engine torque wanted at the shaft, N·m (ignored when the engine is off).
    pub engine_torque_n_m: f64,
}

/// What a manager remembers between steps (hysteresis, filters). Owned by the powertrain, reset at the
/// start of a run; its meaning is the manager's.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ManagerState {
    /// The engine was on in the previous step.
    pub engine_on: bool,
    /// A latched mode, e.g. the baseline's "charging" after the SOC fell below the band.
    pub latched: bool,
    /// Free slots for filters and timers of other managers.
    pub memory: [f64; 4],
}

/// An HEV energy-management strategy. Object safe; implementations must be deterministic.
pub trait EnergyManager: Send + Sync + std::fmt::Debug {
    /// The engine decision for this step; `state` is this manager's memory.
    fn decide(&self, request: &SplitRequest, state: &mut ManagerState) -> SplitDecision;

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
        deserialize_with = "crate::powertrain::spec::present_or_default",
        skip_serializing_if = "Option::is_none"
    )]
    baseline: Option<BaselineSpec>,
    #[serde(
        default,
        deserialize_with = "crate::powertrain::spec::present_or_default",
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
        &self,
        engine: &EngineMap,
        idle_speed_rad_per_s: f64,
        base_dir: &Path,
    ) -> Result<Box<dyn EnergyManager>> {
        Ok(match self {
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
                f,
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
        }
    }

    /// The charging torque at the bottom of the band, N·m.
    pub fn charge_torque_n_m(&self) -> f64 {
        self.charge_torque_n_m
    }
}

impl EnergyManager for BaselineStrategy {
    fn decide(&self, r: &SplitRequest, state: &mut ManagerState) -> SplitDecision {
        let mid = 0.5 * (self.soc_low + self.soc_high);
        if r.soc < self.soc_low {
            state.latched = true;
        } else if r.soc >= mid {
            state.latched = false;
        }
        let charging = state.latched;
        let t_max = r.engine_torque_max_n_m.max(0.0);
        let request = r.shaft_torque_request_n_m;
        let off = request < 0.0
            || (!charging && request <= self.off_torque_fraction * t_max)
            || (!charging
                && r.vehicle_speed_m_per_s <= self.electric_launch_speed_m_per_s
                && request <= r.motor_torque_max_n_m);
        let decision = if off {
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
        };
        state.engine_on = decision.engine_on;
        decision
    }

    fn name(&self) -> &'static str {
        "baseline"
    }

    fn clone_box(&self) -> Box<dyn EnergyManager> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn request(soc: f64, torque: f64) -> SplitRequest {
        SplitRequest {
            dt_s: 1.0,
            shaft_speed_rad_per_s: 200.0,
            shaft_torque_request_n_m: torque,
            soc,
            engine_torque_max_n_m: 75.0,
            motor_torque_max_n_m: 60.0,
            motor_torque_min_n_m: -60.0,
            vehicle_speed_m_per_s: 10.0,
        }
    }

    #[test]
    fn baseline_sustains_charge_around_mid_band() {
        let s = BaselineStrategy::new(&BaselineSpec::default(), 61.0);
        assert_eq!(s.charge_torque_n_m(), 15.25);
        let mut st = ManagerState::default();
        // At mid-band the engine makes the request.
        let d = s.decide(&request(0.65, 30.0), &mut st);
        assert!(d.engine_on);
        assert!((d.engine_torque_n_m - 30.0).abs() < 1e-12);
        // At the bottom of the band it adds half the charging torque, at the top it gives half away.
        let d = s.decide(&request(0.6, 30.0), &mut st);
        assert!((d.engine_torque_n_m - (30.0 + 0.5 * 15.25)).abs() < 1e-9);
        let d = s.decide(&request(0.7, 30.0), &mut st);
        assert!((d.engine_torque_n_m - (30.0 - 0.5 * 15.25)).abs() < 1e-9);
        // Braking and coasting: engine off.
        assert!(!s.decide(&request(0.65, -20.0), &mut st).engine_on);
        assert!(!s.decide(&request(0.65, 0.0), &mut st).engine_on);
        // Never beyond the engine's maximum.
        assert_eq!(
            s.decide(&request(0.65, 200.0), &mut st).engine_torque_n_m,
            75.0
        );
    }

    #[test]
    fn low_soc_latches_charging_until_mid_band() {
        let s = BaselineStrategy::new(&BaselineSpec::default(), 61.0);
        let mut st = ManagerState::default();
        let d = s.decide(&request(0.55, 5.0), &mut st);
        assert!(st.latched);
        assert!((d.engine_torque_n_m - 0.4 * 75.0).abs() < 1e-12);
        // Still latched inside the band below mid: even a zero request keeps the engine on.
        let d = s.decide(&request(0.62, 0.0), &mut st);
        assert!(d.engine_on && st.latched);
        let d = s.decide(&request(0.651, 0.0), &mut st);
        assert!(!d.engine_on && !st.latched);
    }

    #[test]
    fn strategy_spec_needs_one_key_and_defaults_to_fuzzy() {
        let s: StrategySpec = serde_yaml::from_str("baseline: {soc_low: 0.5}").unwrap();
        s.validate().unwrap();
        assert!(serde_yaml::from_str::<StrategySpec>("{}").is_err());
        let both = serde_yaml::from_str::<StrategySpec>("{baseline: {}, fuzzy: {}}").unwrap_err();
        assert!(both.to_string().contains("both"), "{both}");
        assert_eq!(
            serde_yaml::from_str::<StrategySpec>("baseline:").unwrap(),
            StrategySpec::Baseline(BaselineSpec::default())
        );
        assert_eq!(
            serde_yaml::from_str::<StrategySpec>("fuzzy:").unwrap(),
            StrategySpec::default()
        );
        assert!(matches!(StrategySpec::default(), StrategySpec::Fuzzy(_)));
        let engine = crate::map_file::load::<crate::powertrain::engine::map::EngineMap>(
            "fc_si41_emis",
            Path::new("."),
        )
        .unwrap();
        let m = s.build(&engine, 84.0, Path::new(".")).unwrap();
        assert_eq!(m.name(), "baseline");
        let m = StrategySpec::default()
            .build(&engine, 84.0, Path::new("."))
            .unwrap();
        assert_eq!(m.name(), "fuzzy");
        // Round trip through YAML.
        let f: StrategySpec =
            serde_yaml::from_str("fuzzy: {rule_base: fuzzy_fuel, soc_low: 0.55}").unwrap();
        let back: StrategySpec = serde_yaml::from_str(&serde_yaml::to_string(&f).unwrap()).unwrap();
        assert_eq!(f, back);
        assert_eq!(f.describe(), "fuzzy fuzzy_fuel");
    }
}
