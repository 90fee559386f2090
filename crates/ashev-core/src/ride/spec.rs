//! The suspension as the scenario sets it: the paper's shorthand (mode, skyhook gain, spring scale,
//! actuator efficiency), or a control law ([`ControlSpec`]), the actuator ([`ActuatorSpec`]) and the
//! regeneration ([`RegenerationSpec`]).

use super::actuator::{ActuatorSpec, RegenerationSpec};
use super::control::{ControlSpec, SkyhookSpec};
use crate::check;
use crate::error::Invalid;
use serde::{Deserialize, Serialize};

/// How the suspension is controlled.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum SuspensionMode {
    /// Springs and dampers only.
    #[default]
    Passive,
    /// Fully active skyhook actuator at each corner, beside the passive damper (DESIGN §3).
    Skyhook,
}

fn default_c_sky() -> f64 {
    2500.0
}
fn default_spring_scale() -> f64 {
    0.75
}
fn one() -> f64 {
    1.0
}

/// The suspension as the scenario sets it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SuspensionSpec {
    /// `passive` (default) or `skyhook`.
    #[serde(default)]
    pub mode: SuspensionMode,
    /// Skyhook gain per corner, N s/m (default 2500; DESIGN §3). Used in `skyhook` mode.
    #[serde(default = "default_c_sky")]
    pub c_sky_n_s_per_m: f64,
    /// Factor on the spring rates in `skyhook` mode (default 0.75, the study's ¾ springs).
    #[serde(default = "default_spring_scale")]
    pub active_spring_scale: f64,
    /// Actuator efficiency: the supply delivers `max(P, 0) / η` (default 1, as the study).
    #[serde(default = "one")]
    pub actuator_efficiency: f64,
    /// The control law (exactly one kind; see [`ControlSpec`]). Not together with `mode: skyhook`, its
    /// shorthand; without it `mode` decides.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control: Option<ControlSpec>,
    /// Force limit, lag and electrical model of the actuators (default: unlimited, instantaneous, ideal).
    #[serde(default, skip_serializing_if = "is_default_actuator")]
    pub actuator: ActuatorSpec,
    /// Regeneration of the actuators' negative electrical power (default efficiency 0).
    #[serde(default, skip_serializing_if = "is_default_regeneration")]
    pub regeneration: RegenerationSpec,
}

fn is_default_actuator(a: &ActuatorSpec) -> bool {
    !a.is_set()
}
fn is_default_regeneration(r: &RegenerationSpec) -> bool {
    *r == RegenerationSpec::default()
}

impl Default for SuspensionSpec {
    fn default() -> Self {
        Self {
            mode: SuspensionMode::Passive,
            c_sky_n_s_per_m: default_c_sky(),
            active_spring_scale: default_spring_scale(),
            actuator_efficiency: 1.0,
            control: None,
            actuator: ActuatorSpec::default(),
            regeneration: RegenerationSpec::default(),
        }
    }
}

impl SuspensionSpec {
    /// Range checks; `Invalid.field` is relative to the `suspension` mapping.
    pub fn validate(&self) -> Result<(), Invalid> {
        check::in_range("c_sky_n_s_per_m", self.c_sky_n_s_per_m, 0.0, 1e6, "N s/m")?;
        check::in_range_open_low(
            "active_spring_scale",
            self.active_spring_scale,
            0.0,
            2.0,
            "",
        )?;
        check::in_range_open_low(
            "actuator_efficiency",
            self.actuator_efficiency,
            0.0,
            1.0,
            "",
        )?;
        if let Some(c) = &self.control {
            if self.mode == SuspensionMode::Skyhook {
                return Err(Invalid::new(
                    "control",
                    format!(
                        "a law is given twice: `mode: skyhook` and `control`; give one (`mode: skyhook` is the shorthand for `control: {{skyhook: ...}}`; control kinds: {})",
                        super::control::CONTROL_KINDS.join(", ")
                    ),
                ));
            }
            c.validate().map_err(|e| e.within("control"))?;
        }
        self.actuator.validate().map_err(|e| e.within("actuator"))?;
        self.regeneration
            .validate()
            .map_err(|e| e.within("regeneration"))?;
        let law = self.law();
        let regen = self.regeneration.efficiency > 0.0;
        match &law {
            None if self.actuator.is_set() || regen => {
                return Err(Invalid::new(
                    if self.actuator.is_set() {
                        "actuator"
                    } else {
                        "regeneration.efficiency"
                    },
                    "the passive suspension has no actuator; set `mode: skyhook` or a `control` law, or remove this",
                ));
            }
            Some(ControlSpec::SemiActive(_)) => {
                let a = &self.actuator;
                let bad = [
                    ("actuator.bandwidth_hz", a.bandwidth_hz.is_some()),
                    ("actuator.ideal", a.ideal.is_some()),
                    ("actuator.electromagnetic", a.electromagnetic.is_some()),
                    ("regeneration.efficiency", regen),
                    ("actuator_efficiency", self.actuator_efficiency != 1.0),
                ];
                if let Some((f, _)) = bad.iter().find(|(_, b)| *b) {
                    return Err(Invalid::new(
                        *f,
                        "is not modelled for the semi_active damper (it draws no supply energy and returns none; only actuator.force_max_n applies); remove it",
                    ));
                }
            }
            _ => {}
        }
        if self.actuator_efficiency != 1.0 {
            if self.actuator.ideal.is_some() {
                return Err(Invalid::new(
                    "actuator.ideal.efficiency",
                    "the ideal actuator's efficiency is given twice (also as `actuator_efficiency`); give one",
                ));
            }
            if self.actuator.electromagnetic.is_some() {
                return Err(Invalid::new(
                    "actuator_efficiency",
                    "is not used by the electromagnetic actuator (its loss is the copper loss); remove it",
                ));
            }
        }
        Ok(())
    }

    /// The control law in force: `control`, else `mode: skyhook` with `c_sky_n_s_per_m`, else none
    /// (passive).
    pub fn law(&self) -> Option<ControlSpec> {
        match (&self.control, self.mode) {
            (Some(c), _) => Some(c.clone()),
            (None, SuspensionMode::Skyhook) => Some(ControlSpec::Skyhook(SkyhookSpec {
                c_sky_n_s_per_m: self.c_sky_n_s_per_m,
            })),
            (None, SuspensionMode::Passive) => None,
        }
    }

    /// `true` for a fully active law (the springs are scaled by `active_spring_scale`); the passive and
    /// the semi-active suspension keep the full springs.
    pub fn fully_active(&self) -> bool {
        !matches!(self.law(), None | Some(ControlSpec::SemiActive(_)))
    }

    /// Supply efficiency η of the ideal actuator (`actuator.ideal.efficiency` or `actuator_efficiency`);
    /// 1 for the electromagnetic one (its loss is the copper loss).
    pub fn supply_efficiency(&self) -> f64 {
        match (&self.actuator.ideal, &self.actuator.electromagnetic) {
            (Some(i), _) => i.efficiency,
            (None, Some(_)) => 1.0,
            (None, None) => self.actuator_efficiency,
        }
    }

    /// The fields of `suspension:` that this suspension does not use (a sweep over one of them is
    /// refused): passive has no actuator, so no gain, spring scale, actuator or regeneration; a
    /// `control` law takes its gains from its own section, so the shorthand's `c_sky_n_s_per_m` is
    /// not read; the semi-active damper keeps the full springs; the electromagnetic actuator has no
    /// supply efficiency (its loss is the copper loss).
    pub fn unused_fields(&self) -> Vec<&'static str> {
        let mut unused = Vec::new();
        match (&self.control, self.mode) {
            (None, SuspensionMode::Passive) => {
                return vec![
                    "c_sky_n_s_per_m",
                    "active_spring_scale",
                    "actuator_efficiency",
                    "actuator",
                    "regeneration",
                ]
            }
            (None, SuspensionMode::Skyhook) => {}
            (Some(c), _) => {
                unused.push("c_sky_n_s_per_m");
                if matches!(c, ControlSpec::SemiActive(_)) {
                    unused.push("active_spring_scale");
                }
            }
        }
        if self.actuator.electromagnetic.is_some() {
            unused.push("actuator_efficiency");
        }
        unused
    }

    /// Short description for tables.
    pub fn describe(&self) -> String {
        let mut s = match (&self.control, self.mode) {
            (None, SuspensionMode::Passive) => return "passive".to_string(),
            (None, SuspensionMode::Skyhook) => format!(
                "skyhook C_sky {} N s/m, springs x{}",
                self.c_sky_n_s_per_m, self.active_spring_scale
            ),
            (Some(c), _) => c.describe(),
        };
        let a = &self.actuator;
        if let Some(f) = a.force_max_n {
            s.push_str(&format!(", F_max {f} N"));
        }
        if let Some(b) = a.bandwidth_hz {
            s.push_str(&format!(", {b} Hz"));
        }
        if let Some(e) = &a.electromagnetic {
            s.push_str(&format!(
                ", electromagnetic k_F {} N/A R {} ohm",
                e.force_constant_n_per_a, e.resistance_ohm
            ));
        }
        if self.regeneration.efficiency > 0.0 {
            s.push_str(&format!(", regen {}", self.regeneration.efficiency));
        }
        s
    }
}
