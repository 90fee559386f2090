//! The HEV's fuzzy energy manager (docs/MODEL.md §8.6), after ADVISOR 2003's fuzzy parallel strategy
//! (`PTC_FUZZY_*` + `mfuzzy_*`): a Mamdani rule base (data under `maps/controllers/`, or the user's file)
//! maps the scaled engine-torque request and the scaled SOC to the scaled engine torque, around the
//! optimal operating line T_opt(ω) of the study's Eq. (6) ([`crate::powertrain::strategy::optimal_line`]).
//!
//! ```yaml
//! strategy:
//!   fuzzy:
//!     rule_base: fuzzy_efficiency     # or fuzzy_fuel, fuzzy_emissions, or a path (my_rules.yaml)
//!     soc_low: 0.6
//!     soc_high: 0.7
//!     optimal_line: {weights: {fuel: 1, hc: 0, co: 0, nox: 0}, targets: {nox_g_per_kwh: 8}}
//!     engine_on_torque_fraction: 0.3
//!     engine_off_torque_fraction: 0.2
//! ```
//!
//! # Built once
//! [`FuzzyStrategy::new`] (called from [`crate::powertrain::Powertrain::new`]) loads and checks the rule
//! base and computes T_opt(ω) once per run; a step only interpolates T_opt and evaluates the rule base
//! (`eval2`, no allocation).
//!
//! # One step ([`FuzzyStrategy::decide`])
//! With `T_req` the torque the shaft needs, ω_e = max(shaft speed, idle) the speed the engine would run
//! at, `T_max` its wide-open-throttle torque there and `T_opt = min(T_opt(ω_e), T_max)`:
//! 1. **Inputs** (ADVISOR's scaling, `documentation/fuzzy_logic.md`): torque `0..T_opt → 1..6`,
//!    `T_opt..T_max → 6..11`, clamped to `[1, 11]`; SOC `soc_low..soc_high → 1..11`, clamped.
//! 2. **Output** `u` back to engine torque, piecewise linear: `u ≤ 1 → 0`, `1..6 → 0..T_opt`,
//!    `6..11 → T_opt..T_max`, `u ≥ 11 → T_max`.
//! 3. **Below the band** (ADVISOR's `cs_charge_trq`): while "charging" is latched (the SOC fell below
//!    `soc_low`, until it is back at mid-band) the engine makes at least `T_req + charge_torque_n_m` (no
//!    assist) and never stops while the car moves.
//! 4. **Engine on/off**: off when braking (the motor regenerates up to its limit, the friction brakes take
//!    the rest, as the baseline). Otherwise, unless charging, the engine is off (the motor drives alone)
//!    when the motor can cover the request and the demand is low: a stopped engine stays off while
//!    `T_req ≤ f_on · s · T_opt`; a running engine stops once `T_req ≤ f_off · s · T_opt`, or when the fuzzy
//!    command is `≤ f_off · T_opt` (the controller asks ~nothing). `f_on ≥ f_off`
//!    (`engine_on_torque_fraction`, `engine_off_torque_fraction`) is the hysteresis that keeps the engine
//!    from chattering; `s` is the SOC feedback (`soc_feedback`): 0 at `soc_low` and below, 1 at mid-band,
//!    2 at `soc_high`, linear in the SOC and rising on above the band (3 at half a band above it), so a
//!    steady cruise that the rule base would go on charging at (it commands more than the request at
//!    every SOC on a constant 80 km/h) drives electrically once the SOC is far enough above the band, and
//!    the SOC cycles there instead of climbing to the end of its range. At a standstill the powertrain
//!    stops the engine whatever the manager says.
//! 5. The powertrain then moves the engine torque into `[T_req − motor max, T_req − motor min]` (the
//!    engine covers what the motor cannot, the motor's and the battery's limits hold) and the motor
//!    supplies `T_req − T_engine`: positive = assist, negative = charging.
//!
//! # Charge sustaining
//! The rule bases alone do not hold the band: they command T_opt-class torque even at a small request
//! (ADVISOR's efficiency table gives 0.6 T_opt for a zero request at the top of the band), so with the
//! engine running whenever the car drives the SOC climbs out of the band (10 × ECE-15: 0.65 → 0.84, see
//! `docs/VALIDATION.md`). Electric driving at low demand (step 4) is what discharges the battery; with
//! fixed thresholds the SOC stays in the band but settles where the cycle's demand levels put it
//! (10 × ECE-15 ends 0.015 above its start). The two documented corrections, both outside the rule
//! tables, are the SOC feedback `s` on the electric-drive thresholds, which gives a stable equilibrium
//! near mid-band, and the below-band charging torque of step 3, a safety net that the default controller
//! does not reach on ECE-15, NEDC or UDDS.
//!
//! The torque scaling uses the Eq. (6) line for every rule base (ADVISOR's fuel-use mode instead targets
//! a fixed fuel-rate line); pair `fuzzy_emissions` with emission weights in `optimal_line` for an
//! emissions-oriented controller.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::check;
use crate::error::{Error, Invalid, Result};
use crate::fuzzy::FuzzySystem;
use crate::powertrain::checked::Checked;
use crate::powertrain::engine::map::EngineMap;
use crate::powertrain::strategy::manager::{EnergyManager, SplitDecision, SplitRequest};
use crate::powertrain::strategy::optimal_line::{OptimalLine, OptimalLineSpec};

/// Where a strategy's rule base is named, for error messages.
const RULE_BASE_FIELD: &str = "parallel_hev.strategy.fuzzy.rule_base";

/// Parameters of [`FuzzyStrategy`] (`strategy: {fuzzy: {...}}`); every key has its default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct FuzzySpec {
    /// Rule base: a built-in name (`fuzzy_efficiency`, `fuzzy_fuel`, `fuzzy_emissions`; default
    /// `fuzzy_efficiency`) or a path to the user's file (contains `/` or ends in `.yaml`/`.yml`, relative to
    /// the scenario's folder), in the format of [`crate::fuzzy`]. It must have two inputs (scaled torque
    /// request, scaled SOC, in that order) and one output (scaled engine torque), in ADVISOR's universe
    /// conventions (inputs 1..11, output 1 = zero torque, 6 = T_opt, 11 = T_max).
    pub rule_base: String,
    /// Lower edge of the SOC band (scaled input 1), in [0, 1) (default 0.6, ADVISOR `cs_lo_soc`).
    pub soc_low: f64,
    /// Upper edge of the SOC band (scaled input 11), in (soc_low, 1] (default 0.7, `cs_hi_soc`).
    pub soc_high: f64,
    /// The Eq. (6) optimal line the torques are scaled around (default: weights fuel 1, HC/CO/NOx 0, i.e.
    /// the peak-efficiency line; targets the map's best values; see [`OptimalLineSpec`]).
    pub optimal_line: OptimalLineSpec,
    /// A stopped engine starts when the request exceeds this fraction of T_opt(ω) (at mid-band; scaled by
    /// the SOC feedback), or the motor cannot cover the request, or the battery is charging, in [0, 1]
    /// (default 0.3). 0 with `engine_off_torque_fraction` 0: no electric driving (the rule base alone).
    pub engine_on_torque_fraction: f64,
    /// A running engine stops when the request is at most this fraction of T_opt(ω) (at mid-band; scaled by
    /// the SOC feedback) or the fuzzy command is at most this fraction of T_opt(ω), provided the motor can
    /// cover the request and the battery is not charging, in [0, engine_on_torque_fraction] (default 0.2).
    pub engine_off_torque_fraction: f64,
    /// Below-band charging torque, N·m, in [0, 1000]: while charging is latched (SOC below `soc_low`, until
    /// back at mid-band) the engine makes at least the request plus this torque. Default `0.25 × min(engine T_max curve)`,
    /// 15.25 N·m for `FC_SI41_emis` (ADVISOR `cs_charge_trq`); 0 leaves the rule base alone.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub charge_torque_n_m: Option<f64>,
    /// Scale the two electric-drive thresholds with the SOC's place in the band: × 0 at `soc_low` (no
    /// electric driving), × 1 at mid-band, × 2 at `soc_high`, linear in the SOC and rising on above it
    /// (default `true`; `false` keeps the fractions fixed). Without it the rule bases let the SOC drift
    /// (see the module docs).
    pub soc_feedback: bool,
}

impl Default for FuzzySpec {
    fn default() -> Self {
        Self {
            rule_base: "fuzzy_efficiency".to_string(),
            soc_low: 0.6,
            soc_high: 0.7,
            optimal_line: OptimalLineSpec::default(),
            engine_on_torque_fraction: 0.3,
            engine_off_torque_fraction: 0.2,
            charge_torque_n_m: None,
            soc_feedback: true,
        }
    }
}

impl FuzzySpec {
    /// Range checks; `field` relative to the `fuzzy` mapping (the rule base file is checked when the
    /// strategy is built).
    pub fn validate(&self) -> std::result::Result<(), Invalid> {
        if self.rule_base.trim().is_empty() {
            return Err(Invalid::new(
                "rule_base",
                "must name a built-in rule base (fuzzy_efficiency, fuzzy_fuel, fuzzy_emissions) or a file",
            ));
        }
        super::spec::check_soc_band(self.soc_low, self.soc_high)?;
        self.optimal_line
            .validate()
            .map_err(|e| e.within("optimal_line"))?;
        check::in_range(
            "engine_on_torque_fraction",
            self.engine_on_torque_fraction,
            0.0,
            1.0,
            "",
        )?;
        check::in_range(
            "engine_off_torque_fraction",
            self.engine_off_torque_fraction,
            0.0,
            self.engine_on_torque_fraction,
            "(at most engine_on_torque_fraction)",
        )?;
        if let Some(t) = self.charge_torque_n_m {
            check::in_range("charge_torque_n_m", t, 0.0, 1000.0, "N·m")?;
        }
        Ok(())
    }

    /// [`FuzzySpec::validate`], and the spec as checked for [`FuzzyStrategy::new`].
    pub fn check(&self) -> std::result::Result<Checked<'_, Self>, Invalid> {
        Checked::after(self, self.validate())
    }
}

/// The fuzzy energy manager (see the [module documentation](self)). Its parameters are fixed by
/// [`FuzzyStrategy::new`]; between steps it remembers only whether charging is latched (whether the
/// engine ran comes with each [`SplitRequest`]).
#[derive(Debug, Clone)]
pub struct FuzzyStrategy {
    rule_base_name: String,
    fis: FuzzySystem,
    line: OptimalLine,
    idle_speed_rad_per_s: f64,
    soc_low: f64,
    soc_mid: f64,
    /// 10 / (soc_high − soc_low).
    soc_gain: f64,
    on_fraction: f64,
    off_fraction: f64,
    charge_torque_n_m: f64,
    soc_feedback_gain: f64,
    /// Charging is latched: the SOC fell below `soc_low` and is not yet back at mid-band.
    charging: bool,
}

impl FuzzyStrategy {
    /// Load the rule base (built-in or relative to `base_dir`) and compute the optimal line for `engine`.
    /// `idle_speed_rad_per_s` is the speed a running engine holds at least; the spec is checked
    /// ([`FuzzySpec::check`]). Errors: a rule base that cannot be read or fails its checks (file = the rule
    /// base, field inside it, the message names `parallel_hev.strategy.fuzzy.rule_base`) or has not
    /// exactly two inputs.
    pub fn new(
        spec: Checked<'_, FuzzySpec>,
        engine: &EngineMap,
        idle_speed_rad_per_s: f64,
        base_dir: &Path,
    ) -> Result<Self> {
        let spec = spec.get();
        let fis = FuzzySystem::load(&spec.rule_base, base_dir).map_err(|e| match e {
            Error::Data {
                file,
                field,
                message,
            } => Error::Data {
                file,
                field,
                message: format!("{message} (rule base named by `{RULE_BASE_FIELD}`)"),
            },
            other => other,
        })?;
        let line = OptimalLine::compute(engine, &spec.optimal_line).map_err(|e| {
            e.within("parallel_hev.strategy.fuzzy.optimal_line")
                .in_file("powertrain")
        })?;
        let t_min_curve = engine
            .torque_max_curve()
            .y()
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
            .max(0.0);
        Ok(Self {
            rule_base_name: spec.rule_base.clone(),
            fis,
            line,
            idle_speed_rad_per_s,
            soc_low: spec.soc_low,
            soc_mid: 0.5 * (spec.soc_low + spec.soc_high),
            soc_gain: 10.0 / (spec.soc_high - spec.soc_low),
            on_fraction: spec.engine_on_torque_fraction,
            off_fraction: spec.engine_off_torque_fraction,
            charge_torque_n_m: spec.charge_torque_n_m.unwrap_or(0.25 * t_min_curve),
            soc_feedback_gain: if spec.soc_feedback {
                2.0 / (spec.soc_high - spec.soc_low)
            } else {
                0.0
            },
            charging: false,
        })
    }

    /// Charging is latched (the SOC fell below `soc_low` and is not yet back at mid-band).
    pub fn charging(&self) -> bool {
        self.charging
    }

    /// The optimal line in use.
    pub fn optimal_line(&self) -> &OptimalLine {
        &self.line
    }

    /// The rule base in use.
    pub fn rule_base(&self) -> &FuzzySystem {
        &self.fis
    }

    /// The rule base as named in the spec.
    pub fn rule_base_name(&self) -> &str {
        &self.rule_base_name
    }

    /// The SOC-feedback charging torque, N·m.
    pub fn charge_torque_n_m(&self) -> f64 {
        self.charge_torque_n_m
    }

    /// Scaled SOC input, `[1, 11]`.
    #[inline]
    pub fn soc_scaled(&self, soc: f64) -> f64 {
        (1.0 + (soc - self.soc_low) * self.soc_gain).clamp(1.0, 11.0)
    }

    /// The rule base's engine torque (before the SOC correction and the on/off logic) for a torque
    /// request at engine speed `engine_speed_rad_per_s` with wide-open-throttle torque `t_max`, N·m.
    #[inline]
    pub fn command_n_m(
        &self,
        request_n_m: f64,
        soc: f64,
        engine_speed_rad_per_s: f64,
        t_max: f64,
    ) -> f64 {
        let t_opt = self
            .line
            .torque_n_m(engine_speed_rad_per_s)
            .clamp(0.0, t_max);
        self.command_at(request_n_m, soc, t_opt, t_max)
    }

    #[inline]
    fn command_at(&self, request: f64, soc: f64, t_opt: f64, t_max: f64) -> f64 {
        let x_t = scale_torque(request, t_opt, t_max);
        let u = self.fis.eval2(x_t, self.soc_scaled(soc));
        unscale_torque(u, t_opt, t_max)
    }
}

/// Torque request → scaled input: `≤ 0 → 1`, `T_opt → 6`, `≥ T_max → 11`, piecewise linear.
#[inline]
pub fn scale_torque(t: f64, t_opt: f64, t_max: f64) -> f64 {
    let x = if t <= 0.0 {
        1.0
    } else if t < t_opt {
        1.0 + 5.0 * t / t_opt
    } else if t_max > t_opt {
        6.0 + 5.0 * (t - t_opt) / (t_max - t_opt)
    } else {
        11.0
    };
    x.clamp(1.0, 11.0)
}

/// Scaled output → engine torque: `≤ 1 → 0`, `6 → T_opt`, `≥ 11 → T_max`, piecewise linear.
#[inline]
pub fn unscale_torque(u: f64, t_opt: f64, t_max: f64) -> f64 {
    if u.is_nan() {
        return u;
    }
    if u <= 1.0 {
        0.0
    } else if u <= 6.0 {
        t_opt * (u - 1.0) / 5.0
    } else if u < 11.0 {
        t_opt + (t_max - t_opt) * (u - 6.0) / 5.0
    } else {
        t_max
    }
}

impl EnergyManager for FuzzyStrategy {
    fn decide(&mut self, r: &SplitRequest) -> SplitDecision {
        if r.soc < self.soc_low {
            self.charging = true;
        } else if r.soc >= self.soc_mid {
            self.charging = false;
        }
        let charging = self.charging;
        let request = r.shaft_torque_request_n_m;
        let t_max = r.engine_torque_max_n_m.max(0.0);
        const OFF: SplitDecision = SplitDecision {
            engine_on: false,
            engine_torque_n_m: 0.0,
        };
        if request < 0.0 || t_max <= 0.0 {
            return OFF;
        }
        let w_e = r.shaft_speed_rad_per_s.max(self.idle_speed_rad_per_s);
        let t_opt = self.line.torque_n_m(w_e).clamp(0.0, t_max);
        let electric_ok = !charging && request <= r.motor_torque_max_n_m;
        // SOC feedback on the electric-drive thresholds: 0 at soc_low, 1 at mid-band, 2 at soc_high, rising
        // on above the band (a steady cruise above it then drives electrically and discharges).
        let soc_factor = if self.soc_feedback_gain > 0.0 {
            ((r.soc - self.soc_low) * self.soc_feedback_gain).max(0.0)
        } else {
            1.0
        };
        let request_limit = if r.engine_was_on {
            self.off_fraction
        } else {
            self.on_fraction
        } * t_opt
            * soc_factor;
        // The rule base is consulted only where its command decides: electric drive below the request
        // threshold needs none (the same decision as evaluating it first).
        let electric_by_request = electric_ok && request <= request_limit;
        let mut t_e = 0.0;
        if !electric_by_request {
            t_e = self.command_at(request, r.soc, t_opt, t_max);
            if charging {
                t_e = t_e.max(request + self.charge_torque_n_m);
            }
        }
        let off = electric_by_request || (electric_ok && t_e <= self.off_fraction * t_opt);
        if off {
            OFF
        } else {
            SplitDecision {
                engine_on: true,
                engine_torque_n_m: t_e.clamp(0.0, t_max),
            }
        }
    }

    fn name(&self) -> &'static str {
        "fuzzy"
    }

    fn clone_box(&self) -> Box<dyn EnergyManager> {
        Box::new(self.clone())
    }
}
