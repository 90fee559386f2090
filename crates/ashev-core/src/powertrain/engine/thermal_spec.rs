//! What the user writes under `thermal:` in a powertrain spec: cold or hot start, ambient temperature,
//! the catalyst's heat-exchange effectiveness and the exotherm (the model is [`super::thermal`]).

use serde::{Deserialize, Serialize};

use crate::check;
use crate::error::Invalid;

/// Allowed ambient temperatures, °C.
pub const AMBIENT_RANGE_C: (f64, f64) = (-40.0, 50.0);

pub(super) fn default_ambient_c() -> f64 {
    20.0
}

pub(super) fn default_effectiveness() -> f64 {
    0.9
}

fn default_true() -> bool {
    true
}

/// Cold (nodes at ambient) or hot (warmed-up) start.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum StartCondition {
    /// Engine and catalyst at ambient.
    #[default]
    Cold,
    /// Engine at the thermostat, catalyst at its fully converting temperature.
    Hot,
}

/// Under `thermal:` in a powertrain spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ThermalSpec {
    /// Cold or hot start (default cold).
    #[serde(default)]
    pub start: StartCondition,
    /// Ambient temperature, °C, in [−40, 50] (default 20).
    #[serde(default = "default_ambient_c")]
    pub ambient_c: f64,
    /// Exhaust-to-catalyst heat exchanger effectiveness, in (0, 1] (default 0.9).
    #[serde(default = "default_effectiveness")]
    pub catalyst_effectiveness: f64,
    /// Heat the catalyst with the oxidation of the converted HC and CO (default true).
    #[serde(default = "default_true")]
    pub exotherm: bool,
}

impl Default for ThermalSpec {
    fn default() -> Self {
        Self {
            start: StartCondition::Cold,
            ambient_c: default_ambient_c(),
            catalyst_effectiveness: default_effectiveness(),
            exotherm: true,
        }
    }
}

impl ThermalSpec {
    /// Check the ranges: `ambient_c` in [−40, 50] °C, `catalyst_effectiveness` in (0, 1].
    pub fn validate(&self) -> Result<(), Invalid> {
        check::in_range(
            "ambient_c",
            self.ambient_c,
            AMBIENT_RANGE_C.0,
            AMBIENT_RANGE_C.1,
            "°C",
        )?;
        check::in_range_open_low(
            "catalyst_effectiveness",
            self.catalyst_effectiveness,
            0.0,
            1.0,
            "",
        )
    }
}
