//! Which strategy drives the HEV (`strategy:` under `parallel_hev:`), its checks, and building the
//! manager it names once per run.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Invalid, Result};
use crate::powertrain::checked::{present_or_default, Checked};
use crate::powertrain::engine::map::EngineMap;
use crate::powertrain::strategy::baseline::{BaselineSpec, BaselineStrategy};
use crate::powertrain::strategy::ecms::{EcmsSpec, EcmsStrategy};
use crate::powertrain::strategy::fuzzy::{FuzzySpec, FuzzyStrategy};
use crate::powertrain::strategy::manager::EnergyManager;

/// Which strategy drives the HEV: `strategy:` is a mapping with exactly one key, `fuzzy` (the default,
/// [`FuzzyStrategy`], docs/MODEL.md §8.6), `baseline` ([`BaselineStrategy`], for comparison) or `ecms`
/// ([`EcmsStrategy`]). A key with no value takes that strategy's defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(try_from = "RawStrategySpec", into = "RawStrategySpec")]
pub enum StrategySpec {
    /// [`BaselineStrategy`].
    Baseline(BaselineSpec),
    /// [`FuzzyStrategy`] (boxed: its spec is much larger than the baseline's).
    Fuzzy(Box<FuzzySpec>),
    /// [`EcmsStrategy`].
    Ecms(EcmsSpec),
}

impl Default for StrategySpec {
    /// The fuzzy controller with the ADVISOR efficiency rule base and the peak-efficiency line.
    fn default() -> Self {
        StrategySpec::Fuzzy(Box::default())
    }
}

#[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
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
    #[serde(
        default,
        deserialize_with = "present_or_default",
        skip_serializing_if = "Option::is_none"
    )]
    ecms: Option<EcmsSpec>,
}

impl TryFrom<RawStrategySpec> for StrategySpec {
    type Error = String;
    fn try_from(r: RawStrategySpec) -> std::result::Result<Self, String> {
        match (r.baseline, r.fuzzy, r.ecms) {
            (Some(b), None, None) => Ok(StrategySpec::Baseline(b)),
            (None, Some(f), None) => Ok(StrategySpec::Fuzzy(Box::new(f))),
            (None, None, Some(e)) => Ok(StrategySpec::Ecms(e)),
            (b, f, e) => Err(format!(
                "a strategy needs exactly one of the keys `fuzzy`, `baseline`, `ecms`, got {}",
                if b.is_some() || f.is_some() || e.is_some() {
                    "more than one"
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
                ecms: None,
            },
            StrategySpec::Fuzzy(f) => RawStrategySpec {
                baseline: None,
                fuzzy: Some(*f),
                ecms: None,
            },
            StrategySpec::Ecms(e) => RawStrategySpec {
                baseline: None,
                fuzzy: None,
                ecms: Some(e),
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
            StrategySpec::Ecms(e) => e.validate().map_err(|err| err.within("ecms")),
        }
    }

    /// [`StrategySpec::validate`], and the spec as checked for [`StrategySpec::build`].
    pub fn check(&self) -> std::result::Result<Checked<'_, Self>, Invalid> {
        Checked::after(self, self.validate())
    }

    /// The charge-sustaining SOC band, (low, high), fractions: the band the strategy keeps the battery
    /// in (its mid-band is where the full-load runs hold the battery, docs/MODEL.md §12).
    pub fn soc_band(&self) -> (f64, f64) {
        match self {
            StrategySpec::Baseline(b) => (b.soc_low, b.soc_high),
            StrategySpec::Fuzzy(f) => (f.soc_low, f.soc_high),
            StrategySpec::Ecms(e) => (e.soc_low, e.soc_high),
        }
    }

    /// Short name, e.g. `baseline` or `fuzzy fuzzy_efficiency`.
    pub fn describe(&self) -> String {
        match self {
            StrategySpec::Baseline(_) => "baseline".to_string(),
            StrategySpec::Fuzzy(f) => format!("fuzzy {}", f.rule_base),
            StrategySpec::Ecms(e) => format!("ecms s {}", e.equivalence_factor),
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
            StrategySpec::Ecms(e) => Box::new(EcmsStrategy::new(e)),
        })
    }
}

/// The SOC band of a manager: `soc_low` and `soc_high` each in [0, 1], `soc_high` above `soc_low`;
/// `Invalid.field` relative to the manager's mapping.
pub(super) fn check_soc_band(soc_low: f64, soc_high: f64) -> std::result::Result<(), Invalid> {
    crate::check::in_range("soc_low", soc_low, 0.0, 1.0, "")?;
    crate::check::in_range("soc_high", soc_high, 0.0, 1.0, "")?;
    if soc_high <= soc_low {
        return Err(Invalid::new(
            "soc_high",
            format!("must be above soc_low ({soc_low}), got {soc_high}"),
        ));
    }
    Ok(())
}
