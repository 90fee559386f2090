//! The suspension as the scenario sets it: the control law ([`ControlSpec`]; none: passive), the spring
//! scale of a fully active law, the actuator ([`ActuatorSpec`]) and the regeneration
//! ([`RegenerationSpec`]).
//!
//! A file may write the skyhook law as the paper's shorthand, `mode: skyhook` with `c_sky_n_s_per_m`.
//! It is read in one place, `impl From<RawSuspensionSpec> for SuspensionSpec`: the shorthand becomes `control: {skyhook: {c_sky_n_s_per_m}}`, so the law has one form after the
//! parse ([`SuspensionSpec::control`]). [`Shorthand`] keeps what the file wrote of the shorthand's keys,
//! for what only the file's form needs: writing the suspension back as written, the fields a check
//! names, and the table label.

use super::actuator::{ActuatorSpec, RegenerationSpec};
use super::control::{ControlSpec, SkyhookSpec, CONTROL_KINDS};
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
    /// Fully active skyhook actuator at each corner, beside the passive damper (docs/MODEL.md §4.1).
    Skyhook,
}

/// The shorthand's skyhook gain when the file gives none, N s/m (docs/MODEL.md §4.1).
const DEFAULT_C_SKY_N_S_PER_M: f64 = 2500.0;

fn default_c_sky() -> f64 {
    DEFAULT_C_SKY_N_S_PER_M
}
fn default_spring_scale() -> f64 {
    0.75
}
fn one() -> f64 {
    1.0
}

/// The suspension as the file writes it (the form of `suspension:` in YAML, the shorthand's keys
/// included); read into a [`SuspensionSpec`] and written back from one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawSuspensionSpec {
    /// `passive` (default) or `skyhook`.
    #[serde(default)]
    pub mode: SuspensionMode,
    /// Skyhook gain per corner, N s/m (default 2500; docs/MODEL.md §4.1). Used in `skyhook` mode.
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
    /// Run the law sampled: evaluated once per control period on the state at the period's start, its
    /// force held over the period (zero-order hold), the actuator's limit and lag after (default
    /// false: the law acts continuously). The period is `control_period_s`, else the simulation step.
    #[serde(default, skip_serializing_if = "is_false")]
    pub sampled: bool,
    /// The control period of a sampled law, s, in (0, 1] and a whole multiple of `simulation.dt_s`;
    /// giving it makes the law sampled.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control_period_s: Option<f64>,
}

fn is_false(b: &bool) -> bool {
    !*b
}

fn is_default_actuator(a: &ActuatorSpec) -> bool {
    !a.is_set()
}
fn is_default_regeneration(r: &RegenerationSpec) -> bool {
    *r == RegenerationSpec::default()
}

/// The suspension as the scenario sets it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(from = "RawSuspensionSpec", into = "RawSuspensionSpec")]
pub struct SuspensionSpec {
    /// The control law in force; `None`: passive (springs and dampers only). The shorthand
    /// `mode: skyhook` is the `skyhook` law here.
    pub control: Option<ControlSpec>,
    /// Factor on the spring rates under a fully active law (every law but `semi_active`; default 0.75,
    /// the study's ¾ springs; range in [`SuspensionSpec::validate`]).
    pub active_spring_scale: f64,
    /// Supply efficiency η of the ideal actuator: the supply delivers `max(P, 0) / η` (default 1, as
    /// the study).
    pub actuator_efficiency: f64,
    /// Force limit, lag and electrical model of the actuators.
    pub actuator: ActuatorSpec,
    /// Regeneration of the actuators' negative electrical power.
    pub regeneration: RegenerationSpec,
    /// What the file wrote of the shorthand's keys (no physics reads it).
    pub shorthand: Shorthand,
    /// `sampled` as written (see [`RawSuspensionSpec::sampled`]; [`SuspensionSpec::sampled`] is the
    /// law's mode).
    pub sampled: bool,
    /// The control period of a sampled law, s (see [`RawSuspensionSpec::control_period_s`]).
    pub control_period_s: Option<f64>,
}

/// The paper's shorthand keys `mode` and `c_sky_n_s_per_m` as the file wrote them, beside the law in
/// force ([`SuspensionSpec::control`]). Read to write the suspension back in the file's form (a sweep
/// point and Python's `get` are layered over that), to name the field a check refuses as the file has
/// it, and for the table label; the law itself is `control`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shorthand {
    /// `mode: passive` (or no `mode`): the law is `control`, or none. `c_sky_n_s_per_m` is the gain as
    /// written (default 2500), read by no law.
    Passive {
        /// N s/m.
        c_sky_n_s_per_m: f64,
    },
    /// `mode: skyhook` without `control`: the law is the skyhook law of the file's `c_sky_n_s_per_m`
    /// (`control` holds it). Spells only a skyhook law: beside any other `control` (set in code) the
    /// suspension is written back as that law.
    Skyhook,
    /// `mode: skyhook` beside a `control` law: the law given twice, refused by
    /// [`SuspensionSpec::validate`]; `c_sky_n_s_per_m` as written.
    Twice {
        /// N s/m.
        c_sky_n_s_per_m: f64,
    },
}

impl From<RawSuspensionSpec> for SuspensionSpec {
    fn from(raw: RawSuspensionSpec) -> Self {
        let RawSuspensionSpec {
            mode,
            c_sky_n_s_per_m,
            active_spring_scale,
            actuator_efficiency,
            control,
            actuator,
            regeneration,
            sampled,
            control_period_s,
        } = raw;
        let (control, shorthand) = match (mode, control) {
            (SuspensionMode::Passive, control) => (control, Shorthand::Passive { c_sky_n_s_per_m }),
            (SuspensionMode::Skyhook, None) => (
                Some(ControlSpec::Skyhook(SkyhookSpec { c_sky_n_s_per_m })),
                Shorthand::Skyhook,
            ),
            (SuspensionMode::Skyhook, Some(c)) => (Some(c), Shorthand::Twice { c_sky_n_s_per_m }),
        };
        Self {
            control,
            active_spring_scale,
            actuator_efficiency,
            actuator,
            regeneration,
            shorthand,
            sampled,
            control_period_s,
        }
    }
}

impl From<SuspensionSpec> for RawSuspensionSpec {
    fn from(s: SuspensionSpec) -> Self {
        Self {
            mode: s.mode_as_written(),
            c_sky_n_s_per_m: s.c_sky_as_written(),
            active_spring_scale: s.active_spring_scale,
            actuator_efficiency: s.actuator_efficiency,
            control: match s.shorthand_gain() {
                Some(_) => None,
                None => s.control,
            },
            actuator: s.actuator,
            regeneration: s.regeneration,
            sampled: s.sampled,
            control_period_s: s.control_period_s,
        }
    }
}

impl Default for SuspensionSpec {
    fn default() -> Self {
        Self {
            control: None,
            active_spring_scale: default_spring_scale(),
            actuator_efficiency: one(),
            actuator: ActuatorSpec::default(),
            regeneration: RegenerationSpec::default(),
            shorthand: Shorthand::Passive {
                c_sky_n_s_per_m: default_c_sky(),
            },
            sampled: false,
            control_period_s: None,
        }
    }
}

impl SuspensionSpec {
    /// The paper's shorthand skyhook suspension, as `mode: skyhook` with `c_sky_n_s_per_m` (N s/m)
    /// writes it; everything else at its default.
    pub fn skyhook(c_sky_n_s_per_m: f64) -> Self {
        Self {
            control: Some(ControlSpec::Skyhook(SkyhookSpec { c_sky_n_s_per_m })),
            shorthand: Shorthand::Skyhook,
            ..Self::default()
        }
    }

    /// The law's skyhook gain when the law is spelled as the shorthand (`mode: skyhook`), N s/m.
    fn shorthand_gain(&self) -> Option<f64> {
        match (self.shorthand, &self.control) {
            (Shorthand::Skyhook, Some(ControlSpec::Skyhook(s))) => Some(s.c_sky_n_s_per_m),
            _ => None,
        }
    }

    /// `c_sky_n_s_per_m` as the file has it, N s/m: the shorthand law's gain, else the value written
    /// beside the law in force (read by no law; default 2500).
    pub fn c_sky_as_written(&self) -> f64 {
        match (self.shorthand_gain(), self.shorthand) {
            (Some(c), _) => c,
            (
                None,
                Shorthand::Passive { c_sky_n_s_per_m } | Shorthand::Twice { c_sky_n_s_per_m },
            ) => c_sky_n_s_per_m,
            (None, Shorthand::Skyhook) => default_c_sky(),
        }
    }

    /// `mode` as the file has it: `skyhook` for the shorthand law and beside a `control` law given
    /// twice, else `passive`.
    pub fn mode_as_written(&self) -> SuspensionMode {
        let twice = matches!(self.shorthand, Shorthand::Twice { .. }) && self.control.is_some();
        match self.shorthand_gain().is_some() || twice {
            true => SuspensionMode::Skyhook,
            false => SuspensionMode::Passive,
        }
    }

    /// Range checks; `Invalid.field` is relative to the `suspension` mapping, and names the key the
    /// file wrote (the shorthand's gain is `c_sky_n_s_per_m`, a `control` law's under `control`).
    pub fn validate(&self) -> Result<(), Invalid> {
        super::control::gain("c_sky_n_s_per_m", self.c_sky_as_written())?;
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
        if let (None, Some(c)) = (self.shorthand_gain(), &self.control) {
            if self.mode_as_written() == SuspensionMode::Skyhook {
                return Err(Invalid::new(
                    "control",
                    format!(
                        "a law is given twice: `mode: skyhook` and `control`; give one (`mode: skyhook` is the shorthand for `control: {{skyhook: ...}}`; control kinds: {})",
                        CONTROL_KINDS.join(", ")
                    ),
                ));
            }
            c.validate().map_err(|e| e.within("control"))?;
        }
        self.actuator.validate().map_err(|e| e.within("actuator"))?;
        self.regeneration
            .validate()
            .map_err(|e| e.within("regeneration"))?;
        if let Some(p) = self.control_period_s {
            check::in_range_open_low("control_period_s", p, 0.0, 1.0, "s")?;
        }
        let regen = self.regeneration.efficiency > 0.0;
        match &self.control {
            None if self.actuator.is_set() || regen || self.sampled() => {
                return Err(Invalid::new(
                    if self.actuator.is_set() {
                        "actuator"
                    } else if regen {
                        "regeneration.efficiency"
                    } else if self.sampled {
                        "sampled"
                    } else {
                        "control_period_s"
                    },
                    "the passive suspension has no actuator; set `mode: skyhook` or a `control` law, or remove this",
                ));
            }
            None => {}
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
            Some(
                ControlSpec::Skyhook(_)
                | ControlSpec::Groundhook(_)
                | ControlSpec::Hybrid(_)
                | ControlSpec::Lqr(_)
                | ControlSpec::StateFeedback(_),
            ) => {}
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

    /// `true` if the law runs sampled (`sampled: true` or a `control_period_s`).
    pub fn sampled(&self) -> bool {
        self.sampled || self.control_period_s.is_some()
    }

    /// The control period in steps of `dt_s` (s) of a sampled law (`None`: the law acts
    /// continuously): `control_period_s / dt_s`, refused at `control_period_s` unless a whole number
    /// (to 1e-9 of the period).
    pub fn control_steps(&self, dt_s: f64) -> Result<Option<u64>, Invalid> {
        if !self.sampled() {
            return Ok(None);
        }
        let Some(p) = self.control_period_s else {
            return Ok(Some(1));
        };
        let n = (p / dt_s).round();
        if n < 1.0 || (n * dt_s - p).abs() > 1e-9 * p {
            return Err(Invalid::new(
                "control_period_s",
                format!(
                    "must be a whole multiple of simulation.dt_s = {dt_s} s, got {p} s ({} steps)",
                    p / dt_s
                ),
            ));
        }
        Ok(Some(n as u64))
    }

    /// The control law in force (`control`; `None`: passive).
    pub fn law(&self) -> Option<&ControlSpec> {
        self.control.as_ref()
    }

    /// `true` for a fully active law (the springs are scaled by `active_spring_scale`); the passive and
    /// the semi-active suspension keep the full springs.
    pub fn fully_active(&self) -> bool {
        self.control.as_ref().is_some_and(ControlSpec::fully_active)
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

    /// The keys of `suspension:` that this suspension does not read (a setting there takes no effect,
    /// and a sweep over one is refused): passive has no actuator, so no gain, spring scale, actuator or
    /// regeneration; a `control` law takes its gains from its own section, so the shorthand's `mode`
    /// and `c_sky_n_s_per_m` are read by none; the semi-active damper keeps the full springs; the
    /// electromagnetic actuator has no supply efficiency (its loss is the copper loss).
    pub fn unused_fields(&self) -> Vec<&'static str> {
        let Some(law) = &self.control else {
            return vec![
                "c_sky_n_s_per_m",
                "active_spring_scale",
                "actuator_efficiency",
                "actuator",
                "regeneration",
                "sampled",
                "control_period_s",
            ];
        };
        let mut unused = Vec::new();
        if self.shorthand_gain().is_none() {
            unused.extend(["mode", "c_sky_n_s_per_m"]);
        }
        if !law.fully_active() {
            unused.push("active_spring_scale");
        }
        if self.actuator.electromagnetic.is_some() {
            unused.push("actuator_efficiency");
        }
        unused
    }

    /// Where the law in force takes the value the shorthand's key `field` would set, relative to
    /// `suspension` (`control.skyhook.c_sky_n_s_per_m` for `c_sky_n_s_per_m` under a `control` law
    /// with a skyhook gain); `None` when it has none, or the shorthand spells the law.
    pub fn law_key_for(&self, field: &str) -> Option<String> {
        if field != "c_sky_n_s_per_m" || self.shorthand_gain().is_some() {
            return None;
        }
        let law = self.control.as_ref()?;
        law.has_skyhook_gain()
            .then(|| format!("control.{}.c_sky_n_s_per_m", law.kind()))
    }

    /// Short description for tables.
    pub fn describe(&self) -> String {
        let Some(law) = &self.control else {
            return "passive".to_string();
        };
        let mut s = law.describe();
        if self.shorthand_gain().is_some() {
            // The paper's shorthand is labelled with its springs, as the study's tables are.
            s.push_str(&format!(", springs x{}", self.active_spring_scale));
        }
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
        match (self.sampled(), self.control_period_s) {
            (true, Some(p)) => s.push_str(&format!(", sampled every {p} s")),
            (true, None) => s.push_str(", sampled every step"),
            (false, _) => {}
        }
        s
    }
}
