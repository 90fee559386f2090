//! What the user writes under `powertrain:` in a scenario, with the documented defaults (docs/MODEL.md §7, §8)
//! and the range checks.
//!
//! ```yaml
//! powertrain: {conventional: {}}                  # the study's conventional car
//! powertrain:
//!   conventional: {engine: fc_si41_emis, catalyst: ex_si_cc, gearbox: tx_5spd, thermal: {start: hot}}
//! powertrain:
//!   parallel_hev: {motor: mc_ac75, motor_power_kw: 13.5, battery: ess_pb25, modules: 14,
//!                  soc_initial: 0.65, strategy: {fuzzy: {rule_base: fuzzy_efficiency, soc_low: 0.6, soc_high: 0.7}}}
//! powertrain:
//!   parallel_hev: {strategy: {baseline: {}}}       # the baseline strategy, for comparison
//! ```
//!
//! The outer mapping has exactly one key. serde_yaml 0.9 cannot read externally tagged enums written as
//! maps, so it is read through a struct of options and checked by `try_from`; the inner mappings are plain
//! structs with `#[serde(default, deny_unknown_fields)]`, so type errors keep their field path and an
//! omitted key takes its default. Values are checked by [`PowertrainSpec::validate`], whose
//! [`Invalid::field`] is relative to the `powertrain` mapping (`conventional.idle_speed_rad_per_s`,
//! `parallel_hev.strategy.baseline.soc_high`, ...).

use serde::{Deserialize, Serialize};

use crate::error::Invalid;
use crate::powertrain::checked::{present_or_default, Checked};
use crate::powertrain::engine::thermal_spec::{StartCondition, ThermalSpec};

pub use crate::powertrain::cars::{ConventionalSpec, EngineSideSpec, HevSpec};
pub use crate::powertrain::driveline::{ShiftSpec, DEFAULT_UPSHIFT_KMH};

/// What the user writes under `powertrain:` (see the module docs). Every field has its default, so
/// `powertrain: {conventional: {}}` is the study's conventional car and `powertrain: {parallel_hev: {}}` its
/// HEV.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(try_from = "RawPowertrainSpec", into = "RawPowertrainSpec")]
pub enum PowertrainSpec {
    /// Engine-only car.
    Conventional(ConventionalSpec),
    /// Parallel hybrid.
    ParallelHev(HevSpec),
}

impl Default for PowertrainSpec {
    /// The study's conventional car.
    fn default() -> Self {
        PowertrainSpec::Conventional(ConventionalSpec::default())
    }
}

/// The YAML shape of [`PowertrainSpec`]: exactly one of the keys.
#[derive(Debug, Clone, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
struct RawPowertrainSpec {
    #[serde(
        default,
        deserialize_with = "present_or_default",
        skip_serializing_if = "Option::is_none"
    )]
    conventional: Option<ConventionalSpec>,
    #[serde(
        default,
        deserialize_with = "present_or_default",
        skip_serializing_if = "Option::is_none"
    )]
    parallel_hev: Option<HevSpec>,
}

impl TryFrom<RawPowertrainSpec> for PowertrainSpec {
    type Error = String;
    fn try_from(r: RawPowertrainSpec) -> Result<Self, String> {
        match (r.conventional, r.parallel_hev) {
            (Some(c), None) => Ok(PowertrainSpec::Conventional(c)),
            (None, Some(h)) => Ok(PowertrainSpec::ParallelHev(h)),
            (c, h) => Err(format!(
                "a powertrain needs exactly one of the keys `conventional`, `parallel_hev`, got {}",
                if c.is_some() && h.is_some() {
                    "both"
                } else {
                    "none"
                }
            )),
        }
    }
}

impl From<PowertrainSpec> for RawPowertrainSpec {
    fn from(s: PowertrainSpec) -> Self {
        match s {
            PowertrainSpec::Conventional(c) => RawPowertrainSpec {
                conventional: Some(c),
                parallel_hev: None,
            },
            PowertrainSpec::ParallelHev(h) => RawPowertrainSpec {
                conventional: None,
                parallel_hev: Some(h),
            },
        }
    }
}

impl PowertrainSpec {
    /// Range checks; [`Invalid::field`] is relative to the `powertrain` mapping, e.g.
    /// `conventional.engine_time_constant_s` or `parallel_hev.strategy.baseline.soc_low`.
    pub fn validate(&self) -> Result<(), Invalid> {
        match self {
            PowertrainSpec::Conventional(c) => c.validate().map_err(|e| e.within("conventional")),
            PowertrainSpec::ParallelHev(h) => h.validate().map_err(|e| e.within("parallel_hev")),
        }
    }

    /// [`PowertrainSpec::validate`], and the spec as checked for [`super::Powertrain::build`].
    pub fn check(&self) -> Result<Checked<'_, Self>, Invalid> {
        Checked::after(self, self.validate())
    }

    /// The engine side of either vehicle.
    pub fn engine_side(&self) -> &EngineSideSpec {
        match self {
            PowertrainSpec::Conventional(c) => &c.engine_side,
            PowertrainSpec::ParallelHev(h) => &h.engine_side,
        }
    }

    /// Short description for tables, e.g. `conventional fc_si41_emis, tx_5spd, cold start` or
    /// `parallel HEV fc_si41_emis + mc_ac75 13.5 kW, 14 × ess_pb25, fuzzy fuzzy_efficiency, hot start`.
    pub fn describe(&self) -> String {
        fn start(t: &ThermalSpec) -> &'static str {
            match t.start {
                StartCondition::Cold => "cold start",
                StartCondition::Hot => "hot start",
            }
        }
        fn engine(name: &str, kw: Option<f64>) -> String {
            match kw {
                Some(p) => format!("{name} scaled to {p} kW"),
                None => name.to_string(),
            }
        }
        let e = self.engine_side();
        match self {
            PowertrainSpec::Conventional(_) => format!(
                "conventional {}, {}, {}",
                engine(&e.engine, e.engine_power_kw),
                e.gearbox,
                start(&e.thermal)
            ),
            PowertrainSpec::ParallelHev(h) => format!(
                "parallel HEV {} + {} {} kW, {} × {}, {}, {}",
                engine(&e.engine, e.engine_power_kw),
                h.motor,
                h.motor_power_kw,
                h.modules,
                h.battery,
                h.strategy.describe(),
                start(&e.thermal)
            ),
        }
    }

    /// The thermal settings of either vehicle.
    pub fn thermal(&self) -> &ThermalSpec {
        &self.engine_side().thermal
    }

    /// `true` for the parallel HEV.
    pub fn is_hev(&self) -> bool {
        matches!(self, PowertrainSpec::ParallelHev(_))
    }
}
