//! The physical actuator and the regeneration as the scenario sets them (`suspension.actuator`,
//! `suspension.regeneration`; docs/MODEL.md §4.3, §4.4).
//!
//! At each corner the force asked by the law is limited, `|F| ≤ F_max`, then delayed by a first-order lag
//! `τ dF/dt = F_limited - F` with `τ = 1 / (2π f_bw)` before it acts (no limit and no lag by default).
//! Its electrical power, W, positive when drawn:
//! - `ideal` (default, the study): `P_el = F (ż_b - ż_w)`; the supply delivers `max(P_el, 0) / η`;
//! - `electromagnetic`: `P_el = F (ż_b - ż_w) + (F / k_F)² R` (copper loss in the coils); the supply
//!   delivers `max(P_el, 0)`.
//!
//! Negative electrical power is returned with `η_regen` (`regeneration.efficiency`, default 0: all of it
//! dissipated, as the study).

use crate::check;
use crate::error::Invalid;
use serde::{Deserialize, Serialize};

/// `ideal: {efficiency}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct IdealActuatorSpec {
    /// Supply efficiency η: the supply delivers `max(P, 0) / η`, in (0, 1].
    pub efficiency: f64,
}

/// `electromagnetic: {force_constant_n_per_a, resistance_ohm}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ElectromagneticSpec {
    /// Force constant `k_F` (force per coil current), N/A, in (0, 1e5].
    pub force_constant_n_per_a: f64,
    /// Coil resistance `R`, Ω, in [0, 1e3], with `R / k_F²` at most
    /// `MAX_COPPER_COEFFICIENT_W_PER_N2` (0.1 W/N²).
    pub resistance_ohm: f64,
}

/// Largest copper-loss coefficient `R / k_F²` accepted, W/N²: 100 kW of coil loss per corner at 1 kN.
/// A real linear electromagnetic actuator (k_F of tens to hundreds of N/A, R of a few ohm) is four
/// orders of magnitude below; above it the "actuator" turns the car's energy budget into heat faster
/// than its engine can deliver.
pub const MAX_COPPER_COEFFICIENT_W_PER_N2: f64 = 0.1;

/// `suspension.actuator`: limit, lag and electrical model of the four actuators.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ActuatorSpec {
    /// Largest force per corner, N, in (0, 1e6] (default: unlimited).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force_max_n: Option<f64>,
    /// Bandwidth of the force response (first-order lag, `τ = 1/(2π f)`), Hz, in (0, 1e4] and at most
    /// `1 / (2π dt_s)` (default: no lag).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bandwidth_hz: Option<f64>,
    /// The ideal electrical model (the default; its efficiency may also be given as
    /// `suspension.actuator_efficiency`, not both).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ideal: Option<IdealActuatorSpec>,
    /// The electromagnetic model.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub electromagnetic: Option<ElectromagneticSpec>,
}

/// The electrical model's keys under `actuator`: at most one of them.
pub const ELECTRICAL_KINDS: [&str; 2] = ["ideal", "electromagnetic"];

impl ActuatorSpec {
    /// `true` if the scenario set anything here.
    pub fn is_set(&self) -> bool {
        *self != ActuatorSpec::default()
    }

    /// Range checks; `Invalid.field` is relative to the `actuator` mapping.
    pub fn validate(&self) -> Result<(), Invalid> {
        if let Some(f) = self.force_max_n {
            check::in_range_open_low("force_max_n", f, 0.0, 1e6, "N")?;
        }
        if let Some(b) = self.bandwidth_hz {
            check::in_range_open_low("bandwidth_hz", b, 0.0, 1e4, "Hz")?;
        }
        if self.ideal.is_some() && self.electromagnetic.is_some() {
            return Err(Invalid::new(
                "electromagnetic",
                format!(
                    "the actuator needs at most one electrical model, one of: {}; got both",
                    ELECTRICAL_KINDS.join(", ")
                ),
            ));
        }
        if let Some(i) = &self.ideal {
            check::in_range_open_low("ideal.efficiency", i.efficiency, 0.0, 1.0, "")?;
        }
        if let Some(e) = &self.electromagnetic {
            check::in_range_open_low(
                "electromagnetic.force_constant_n_per_a",
                e.force_constant_n_per_a,
                0.0,
                1e5,
                "N/A",
            )?;
            check::in_range(
                "electromagnetic.resistance_ohm",
                e.resistance_ohm,
                0.0,
                1e3,
                "ohm",
            )?;
            let coeff = self.copper_coefficient();
            if coeff > MAX_COPPER_COEFFICIENT_W_PER_N2 {
                return Err(Invalid::new(
                    "electromagnetic.resistance_ohm",
                    format!(
                        "R / k_F² = {} W/N² must be at most {} W/N² (a copper loss of at most {} kW \
                         per corner at a force of 1 kN): with k_F = {} N/A, R must be at most {} ohm \
                         (or k_F at least {} N/A with R = {} ohm)",
                        check::sig(coeff),
                        check::sig(MAX_COPPER_COEFFICIENT_W_PER_N2),
                        check::sig(MAX_COPPER_COEFFICIENT_W_PER_N2 * 1e6 / 1e3),
                        check::sig(e.force_constant_n_per_a),
                        check::sig(MAX_COPPER_COEFFICIENT_W_PER_N2 * e.force_constant_n_per_a.powi(2)),
                        check::sig((e.resistance_ohm / MAX_COPPER_COEFFICIENT_W_PER_N2).sqrt()),
                        check::sig(e.resistance_ohm),
                    ),
                ));
            }
        }
        Ok(())
    }

    /// `R / k_F²`, Ω A²/N² (0 for the ideal model): the copper loss is this times `F²`, W.
    pub fn copper_coefficient(&self) -> f64 {
        self.electromagnetic.as_ref().map_or(0.0, |e| {
            e.resistance_ohm / (e.force_constant_n_per_a * e.force_constant_n_per_a)
        })
    }

    /// Time constant of the lag, s (None without one).
    pub fn time_constant_s(&self) -> Option<f64> {
        self.bandwidth_hz
            .map(|f| 1.0 / (2.0 * std::f64::consts::PI * f))
    }
}

/// `suspension.regeneration: {efficiency}`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RegenerationSpec {
    /// Share of the actuators' negative electrical power returned, in [0, 1] (default 0).
    #[serde(default)]
    pub efficiency: f64,
}

impl RegenerationSpec {
    /// Range checks; `Invalid.field` is relative to the `regeneration` mapping.
    pub fn validate(&self) -> Result<(), Invalid> {
        check::in_range("efficiency", self.efficiency, 0.0, 1.0, "")
    }
}
