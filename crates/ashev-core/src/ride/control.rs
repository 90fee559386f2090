//! The control laws of the active suspension as the scenario sets them (`suspension.control`, exactly one
//! kind; docs/MODEL.md §4.2). Conventions of [`crate::ride`]: z up, the actuator force acts on the body up
//! positive and on the wheel with the opposite sign; `ż_b,i` is the absolute velocity of body corner `i`,
//! `ż_w,i` that of its wheel.
//!
//! | kind | force asked at corner `i`, N |
//! |---|---|
//! | `skyhook` | `F = -C_sky ż_b,i` |
//! | `groundhook` | `F = +C_gnd ż_w,i` (a force `-C_gnd ż_w,i` on the wheel) |
//! | `hybrid` | `F = α (-C_sky ż_b,i) + (1 - α) (C_gnd ż_w,i)` |
//! | `semi_active` | the desired law's force clipped to the dissipative band of a variable damper that replaces the passive one |
//! | `lqr` | `u = -K x`, `K` from the continuous algebraic Riccati equation of the linear 7-DOF model ([`super::lqr`]) |
//! | `state_feedback` | `F_i = Σ_j G_ij s_j` over named states `s_j` ([`super::feedback`]) |

pub use super::feedback::StateFeedbackSpec;
use crate::check;
use crate::error::Invalid;
use serde::{Deserialize, Serialize};

/// The keys naming a control law: `control:` holds exactly one of them.
pub const CONTROL_KINDS: [&str; 6] = [
    "skyhook",
    "groundhook",
    "hybrid",
    "semi_active",
    "lqr",
    "state_feedback",
];

/// How a semi-active damper's description begins ([`ControlSpec::describe`], `summary.json`'s
/// `run.suspension`): the report and the command line's table read it to note that the damper's valve
/// power is not modelled.
pub const SEMI_ACTIVE_DESCRIPTION: &str = "semi-active ";

/// Largest gain accepted for any law, N s/m (the shorthand's `c_sky_n_s_per_m` too).
const GAIN_MAX: f64 = 1e6;

/// Hardest damping a semi-active damper may be given, N s/m (its `c_min` and `c_max`).
const DAMPING_MAX_N_S_PER_M: f64 = 1e5;

/// The control law under `suspension.control`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(try_from = "RawControlSpec", into = "RawControlSpec")]
pub enum ControlSpec {
    /// Fully active skyhook.
    Skyhook(SkyhookSpec),
    /// Fully active groundhook.
    Groundhook(GroundhookSpec),
    /// Fully active skyhook-groundhook blend.
    Hybrid(HybridSpec),
    /// A continuously variable damper in place of the passive one.
    SemiActive(SemiActiveSpec),
    /// Full-state feedback from the linear 7-DOF model.
    Lqr(LqrSpec),
    /// A gain matrix over named states, from the file.
    StateFeedback(StateFeedbackSpec),
}

/// `skyhook: {c_sky_n_s_per_m}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SkyhookSpec {
    /// Skyhook gain per corner, N s/m, in [0, 1e6].
    pub c_sky_n_s_per_m: f64,
}

/// `groundhook: {c_gnd_n_s_per_m}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct GroundhookSpec {
    /// Groundhook gain per corner, N s/m, in [0, 1e6].
    pub c_gnd_n_s_per_m: f64,
}

/// `hybrid: {c_sky_n_s_per_m, c_gnd_n_s_per_m, alpha}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HybridSpec {
    /// Skyhook gain per corner, N s/m, in [0, 1e6].
    pub c_sky_n_s_per_m: f64,
    /// Groundhook gain per corner, N s/m, in [0, 1e6].
    pub c_gnd_n_s_per_m: f64,
    /// Share of skyhook, in [0, 1] (1 = pure skyhook, 0 = pure groundhook).
    pub alpha: f64,
}

/// The law a semi-active damper tries to follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum DesiredLaw {
    /// `-C_sky ż_b`.
    Skyhook,
    /// `+C_gnd ż_w`.
    Groundhook,
    /// `α (-C_sky ż_b) + (1 - α) C_gnd ż_w`.
    Hybrid,
}

/// `semi_active: {law, c_sky_n_s_per_m | c_gnd_n_s_per_m | alpha (as the law needs), c_min_n_s_per_m,
/// c_max_n_s_per_m}`: the damper's force is `-c (ż_b - ż_w)` with `c` in `[c_min, c_max]`, the value
/// nearest to the desired force; it never supplies energy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SemiActiveSpec {
    /// The desired law.
    pub law: DesiredLaw,
    /// Skyhook gain, N s/m, in [0, 1e6] (`skyhook` and `hybrid` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c_sky_n_s_per_m: Option<f64>,
    /// Groundhook gain, N s/m, in [0, 1e6] (`groundhook` and `hybrid` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c_gnd_n_s_per_m: Option<f64>,
    /// Share of skyhook, in [0, 1] (`hybrid` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// Softest damping the damper can give, N s/m, in [0, 1e5].
    pub c_min_n_s_per_m: f64,
    /// Hardest damping, N s/m, in [c_min_n_s_per_m, 1e5] and > 0.
    pub c_max_n_s_per_m: f64,
}

fn w_bounce() -> f64 {
    1.0
}
fn w_pitch() -> f64 {
    1.0
}
fn w_roll() -> f64 {
    1.0
}
fn w_travel() -> f64 {
    1e3
}
fn w_tyre() -> f64 {
    1e4
}
fn w_force() -> f64 {
    1e-7
}

/// Weights of the LQR cost `J = ∫ (Σ w_k y_k² + w_force Σ F_i²) dt`, each in 1 / (its output's unit)²:
/// body accelerations at the CG (bounce per (m/s²)², pitch and roll per (rad/s²)²), suspension travel
/// and tyre deflection at each corner (per m²), actuator force at each corner (per N²).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LqrWeights {
    /// On the bounce acceleration, s⁴/m², in [0, 1e12] (default 1).
    #[serde(default = "w_bounce")]
    pub bounce_acc: f64,
    /// On the pitch acceleration, s⁴/rad², in [0, 1e12] (default 1).
    #[serde(default = "w_pitch")]
    pub pitch_acc: f64,
    /// On the roll acceleration, s⁴/rad², in [0, 1e12] (default 1).
    #[serde(default = "w_roll")]
    pub roll_acc: f64,
    /// On each corner's suspension travel, 1/m², in [0, 1e12] (default 1e3).
    #[serde(default = "w_travel")]
    pub travel: f64,
    /// On each tyre's deflection, 1/m², in [0, 1e12] (default 1e4).
    #[serde(default = "w_tyre")]
    pub tyre_deflection: f64,
    /// On each actuator force, 1/N², in (0, 1e6] (default 1e-7).
    #[serde(default = "w_force")]
    pub force: f64,
}

impl Default for LqrWeights {
    fn default() -> Self {
        Self {
            bounce_acc: w_bounce(),
            pitch_acc: w_pitch(),
            roll_acc: w_roll(),
            travel: w_travel(),
            tyre_deflection: w_tyre(),
            force: w_force(),
        }
    }
}

/// `lqr: {weights: {...}}`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LqrSpec {
    /// The cost's weights (defaults: see [`LqrWeights`]).
    #[serde(default)]
    pub weights: LqrWeights,
}

/// The raw one-key-per-kind form of [`ControlSpec`] as it appears in YAML.
#[derive(Debug, Clone, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawControlSpec {
    /// `skyhook: {...}`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skyhook: Option<SkyhookSpec>,
    /// `groundhook: {...}`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub groundhook: Option<GroundhookSpec>,
    /// `hybrid: {...}`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hybrid: Option<HybridSpec>,
    /// `semi_active: {...}`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub semi_active: Option<SemiActiveSpec>,
    /// `lqr: {...}` (`lqr: {}` takes the default weights).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lqr: Option<LqrSpec>,
    /// `state_feedback: {states, gain}`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub state_feedback: Option<StateFeedbackSpec>,
}

impl TryFrom<RawControlSpec> for ControlSpec {
    type Error = String;
    fn try_from(raw: RawControlSpec) -> Result<Self, String> {
        let RawControlSpec {
            skyhook,
            groundhook,
            hybrid,
            semi_active,
            lqr,
            state_feedback,
        } = raw;
        let kinds: Vec<(&str, ControlSpec)> = [
            skyhook.map(|s| ("skyhook", ControlSpec::Skyhook(s))),
            groundhook.map(|s| ("groundhook", ControlSpec::Groundhook(s))),
            hybrid.map(|s| ("hybrid", ControlSpec::Hybrid(s))),
            semi_active.map(|s| ("semi_active", ControlSpec::SemiActive(s))),
            lqr.map(|s| ("lqr", ControlSpec::Lqr(s))),
            state_feedback.map(|s| ("state_feedback", ControlSpec::StateFeedback(s))),
        ]
        .into_iter()
        .flatten()
        .collect();
        crate::check::exactly_one("control", "law", &CONTROL_KINDS, kinds)
    }
}

impl From<ControlSpec> for RawControlSpec {
    fn from(spec: ControlSpec) -> Self {
        let mut raw = RawControlSpec::default();
        match spec {
            ControlSpec::Skyhook(s) => raw.skyhook = Some(s),
            ControlSpec::Groundhook(s) => raw.groundhook = Some(s),
            ControlSpec::Hybrid(s) => raw.hybrid = Some(s),
            ControlSpec::SemiActive(s) => raw.semi_active = Some(s),
            ControlSpec::Lqr(s) => raw.lqr = Some(s),
            ControlSpec::StateFeedback(s) => raw.state_feedback = Some(s),
        }
        raw
    }
}

/// A gain checked against [0, [`GAIN_MAX`]] N s/m as the key `field`.
pub(super) fn gain(field: &str, v: f64) -> Result<(), Invalid> {
    check::in_range(field, v, 0.0, GAIN_MAX, "N s/m")
}

/// A gain the desired law needs (`Some`) or must not be given (`None`).
fn needed(field: &str, v: Option<f64>, law: &str) -> Result<f64, Invalid> {
    v.ok_or_else(|| Invalid::new(field, format!("is needed by the `{law}` law")))
}

fn unused(field: &str, v: Option<f64>, law: &str) -> Result<(), Invalid> {
    match v {
        Some(_) => Err(Invalid::new(
            field,
            format!("is not used by the `{law}` law; remove it"),
        )),
        None => Ok(()),
    }
}

impl SemiActiveSpec {
    /// The desired law as `(a, b)` of `F* = -a ż_b + b ż_w`, N s/m (checked by
    /// [`ControlSpec::validate`]).
    pub fn desired_gains(&self) -> (f64, f64) {
        let sky = self.c_sky_n_s_per_m.unwrap_or(0.0);
        let gnd = self.c_gnd_n_s_per_m.unwrap_or(0.0);
        match self.law {
            DesiredLaw::Skyhook => (sky, 0.0),
            DesiredLaw::Groundhook => (0.0, gnd),
            DesiredLaw::Hybrid => {
                let a = self.alpha.unwrap_or(1.0);
                (a * sky, (1.0 - a) * gnd)
            }
        }
    }

    fn validate(&self) -> Result<(), Invalid> {
        let name = match self.law {
            DesiredLaw::Skyhook => "skyhook",
            DesiredLaw::Groundhook => "groundhook",
            DesiredLaw::Hybrid => "hybrid",
        };
        let (sky, gnd, alpha) = (self.c_sky_n_s_per_m, self.c_gnd_n_s_per_m, self.alpha);
        match self.law {
            DesiredLaw::Skyhook => {
                gain("c_sky_n_s_per_m", needed("c_sky_n_s_per_m", sky, name)?)?;
                unused("c_gnd_n_s_per_m", gnd, name)?;
                unused("alpha", alpha, name)?;
            }
            DesiredLaw::Groundhook => {
                unused("c_sky_n_s_per_m", sky, name)?;
                gain("c_gnd_n_s_per_m", needed("c_gnd_n_s_per_m", gnd, name)?)?;
                unused("alpha", alpha, name)?;
            }
            DesiredLaw::Hybrid => {
                gain("c_sky_n_s_per_m", needed("c_sky_n_s_per_m", sky, name)?)?;
                gain("c_gnd_n_s_per_m", needed("c_gnd_n_s_per_m", gnd, name)?)?;
                check::in_range("alpha", needed("alpha", alpha, name)?, 0.0, 1.0, "")?;
            }
        }
        let hi = DAMPING_MAX_N_S_PER_M;
        check::in_range("c_min_n_s_per_m", self.c_min_n_s_per_m, 0.0, hi, "N s/m")?;
        let lo = self.c_min_n_s_per_m;
        if !(self.c_max_n_s_per_m.is_finite()
            && self.c_max_n_s_per_m >= lo
            && self.c_max_n_s_per_m > 0.0
            && self.c_max_n_s_per_m <= hi)
        {
            return Err(Invalid::new(
                "c_max_n_s_per_m",
                format!(
                    "must be in [c_min_n_s_per_m = {lo}, {}] N s/m and > 0, got {}",
                    check::num(hi),
                    check::num(self.c_max_n_s_per_m)
                ),
            ));
        }
        Ok(())
    }
}

impl LqrWeights {
    fn validate(&self) -> Result<(), Invalid> {
        for (f, v) in [
            ("bounce_acc", self.bounce_acc),
            ("pitch_acc", self.pitch_acc),
            ("roll_acc", self.roll_acc),
            ("travel", self.travel),
            ("tyre_deflection", self.tyre_deflection),
        ] {
            check::in_range(f, v, 0.0, 1e12, "")?;
        }
        check::in_range_open_low("force", self.force, 0.0, 1e6, "1/N^2")
    }
}

impl ControlSpec {
    /// The kind's key.
    pub fn kind(&self) -> &'static str {
        match self {
            ControlSpec::Skyhook(_) => "skyhook",
            ControlSpec::Groundhook(_) => "groundhook",
            ControlSpec::Hybrid(_) => "hybrid",
            ControlSpec::SemiActive(_) => "semi_active",
            ControlSpec::Lqr(_) => "lqr",
            ControlSpec::StateFeedback(_) => "state_feedback",
        }
    }

    /// Range checks; `Invalid.field` is relative to the `control` mapping (e.g. `hybrid.alpha`).
    pub fn validate(&self) -> Result<(), Invalid> {
        let r = match self {
            ControlSpec::Skyhook(s) => gain("c_sky_n_s_per_m", s.c_sky_n_s_per_m),
            ControlSpec::Groundhook(s) => gain("c_gnd_n_s_per_m", s.c_gnd_n_s_per_m),
            ControlSpec::Hybrid(s) => gain("c_sky_n_s_per_m", s.c_sky_n_s_per_m)
                .and_then(|_| gain("c_gnd_n_s_per_m", s.c_gnd_n_s_per_m))
                .and_then(|_| check::in_range("alpha", s.alpha, 0.0, 1.0, "")),
            ControlSpec::SemiActive(s) => s.validate(),
            ControlSpec::Lqr(s) => s.weights.validate().map_err(|e| e.within("weights")),
            ControlSpec::StateFeedback(s) => s.validate(),
        };
        r.map_err(|e| e.within(self.kind()))
    }

    /// `true` for a fully active law (an actuator beside the passive damper, the springs scaled by
    /// `active_spring_scale`); `false` for the semi-active damper, which replaces the passive one.
    pub fn fully_active(&self) -> bool {
        match self {
            ControlSpec::Skyhook(_)
            | ControlSpec::Groundhook(_)
            | ControlSpec::Hybrid(_)
            | ControlSpec::Lqr(_)
            | ControlSpec::StateFeedback(_) => true,
            ControlSpec::SemiActive(_) => false,
        }
    }

    /// `true` if the law's section has a skyhook gain `c_sky_n_s_per_m`.
    pub fn has_skyhook_gain(&self) -> bool {
        match self {
            ControlSpec::Skyhook(_) | ControlSpec::Hybrid(_) => true,
            ControlSpec::SemiActive(s) => s.c_sky_n_s_per_m.is_some(),
            ControlSpec::Groundhook(_) | ControlSpec::Lqr(_) | ControlSpec::StateFeedback(_) => {
                false
            }
        }
    }

    /// Short description for tables (`summary.json`'s `run.suspension`; a semi-active damper's starts
    /// with [`SEMI_ACTIVE_DESCRIPTION`]).
    pub fn describe(&self) -> String {
        match self {
            ControlSpec::Skyhook(s) => format!("skyhook C_sky {} N s/m", s.c_sky_n_s_per_m),
            ControlSpec::Groundhook(s) => format!("groundhook C_gnd {} N s/m", s.c_gnd_n_s_per_m),
            ControlSpec::Hybrid(s) => format!(
                "hybrid C_sky {} C_gnd {} N s/m alpha {}",
                s.c_sky_n_s_per_m, s.c_gnd_n_s_per_m, s.alpha
            ),
            ControlSpec::SemiActive(s) => format!(
                "{SEMI_ACTIVE_DESCRIPTION}{} damper [{}, {}] N s/m",
                format!("{:?}", s.law).to_lowercase(),
                s.c_min_n_s_per_m,
                s.c_max_n_s_per_m
            ),
            ControlSpec::Lqr(_) => "lqr".to_string(),
            ControlSpec::StateFeedback(s) => format!("state feedback on {}", s.states.join(", ")),
        }
    }
}
