//! The actuators' energy accounting (docs/MODEL.md §4.4): what the supply delivers for the actuators'
//! electrical power, what the regeneration returns of it, their copper loss, and how long the force
//! limit acts. The ride step integrates the raw energies in its state (`E_el+`, `E_el-`, `W_act`,
//! `E_cu`: [`I_ACT_POS_J`] .. [`I_COPPER_J`]); [`ActuatorAccounting`] applies the supply and
//! regeneration efficiencies to them, here and nowhere else, so the powertrain (the energies handed
//! over) and the recorder (the metrics and the supply-power channels) read the same numbers.
//!
//! - Supply: `E_supply = E_el+ / η`, `P_supply = Σ max(P_el,i, 0) / η` (η the ideal actuator's
//!   efficiency, 1 for the electromagnetic one: its loss is the copper loss, already in `P_el`).
//! - Regeneration: `E_regen = η_regen E_el-`, `P_regen = η_regen Σ max(-P_el,i, 0)`.
//! - Limited: at least one corner's asked force at or beyond the force limit at the end of a step
//!   ([`super::law::at_limit`], the one test of it); the time limited sums the steps that end so.

use super::law::at_limit;
use super::layout::{State, I_ACT_NEG_J, I_ACT_NET_J, I_ACT_POS_J, I_COPPER_J};
use super::model::{CornerOutputs, RideModel};
use super::spec::SuspensionSpec;

/// How the actuators' electrical power meets their supply, and their force limit: built once per
/// variant, read at every ride step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorAccounting {
    /// Supply efficiency η, in (0, 1]: the supply delivers `max(P_el, 0) / η`.
    supply_efficiency: f64,
    /// Regeneration efficiency η_regen, in [0, 1]: the share of the negative electrical power returned.
    regeneration_efficiency: f64,
    /// Force limit per corner, N (infinite without one).
    force_max_n: f64,
}

/// The actuators' energies from the start of the run to a state, J.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ActuatorEnergy {
    /// Energy drawn from the supply, `∫ Σ max(P_el,i, 0) dt / η`, J (≥ 0).
    pub supply_energy_j: f64,
    /// Energy returned by the actuators, `η_regen ∫ Σ max(-P_el,i, 0) dt`, J (≥ 0).
    pub regenerated_energy_j: f64,
    /// Copper loss in the coils, `∫ Σ (F_i / k_F)² R dt`, J (≥ 0; 0 for the ideal actuator).
    pub copper_loss_j: f64,
    /// Net mechanical actuator work `∫ Σ P_i dt`, J (negative: the actuators absorbed more than they
    /// put in).
    pub net_work_j: f64,
    /// Positive electrical energy `∫ Σ max(P_el,i, 0) dt` (before the supply efficiency), J (≥ 0).
    pub positive_electrical_energy_j: f64,
}

/// The actuators at the end of a ride step: the supply's powers and the force limit.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ActuatorStep {
    /// Supply power `Σ max(P_el,i, 0) / η`, W (≥ 0).
    pub supply_power_w: f64,
    /// Power the actuators return, `η_regen Σ max(-P_el,i, 0)`, W (≥ 0).
    pub regenerated_power_w: f64,
    /// At least one corner's asked force is at or beyond the force limit.
    pub limited: bool,
    /// Time from the start of the run with a step ending `limited`, s.
    pub limited_s: f64,
}

impl ActuatorAccounting {
    /// The accounting of `model`'s actuators (its force limit) as `suspension` sets their supply
    /// efficiency and regeneration (the spec `model` was built from).
    pub fn new(model: &RideModel, suspension: &SuspensionSpec) -> Self {
        Self::from_parts(
            suspension.supply_efficiency(),
            suspension.regeneration.efficiency,
            model.force_max_n(),
        )
    }

    /// The accounting of a supply efficiency η in (0, 1], a regeneration efficiency in [0, 1] and a
    /// force limit per corner, N (infinite without one); the ranges are the scenario loader's to check.
    pub fn from_parts(
        supply_efficiency: f64,
        regeneration_efficiency: f64,
        force_max_n: f64,
    ) -> Self {
        Self {
            supply_efficiency,
            regeneration_efficiency,
            force_max_n,
        }
    }

    /// The energies from the start of the run to state `x` (a state of the ride model, its energy
    /// integrals counted from zero at the start), J.
    #[inline]
    pub fn energy(&self, x: &State) -> ActuatorEnergy {
        ActuatorEnergy {
            supply_energy_j: x[I_ACT_POS_J] / self.supply_efficiency,
            regenerated_energy_j: x[I_ACT_NEG_J] * self.regeneration_efficiency,
            copper_loss_j: x[I_COPPER_J],
            net_work_j: x[I_ACT_NET_J],
            positive_electrical_energy_j: x[I_ACT_POS_J],
        }
    }

    /// The actuators at the end of a step of `h_s` (s) that ended on a state whose derivative is `d`
    /// and whose corner outputs are `corners`; `last` is what the previous step ended with
    /// ([`ActuatorStep::default`] at the start of the run).
    #[inline]
    pub fn step(
        &self,
        last: &ActuatorStep,
        d: &State,
        corners: &[CornerOutputs; 4],
        h_s: f64,
    ) -> ActuatorStep {
        // The derivative's positive and negative electrical entries are Σ max(±P_el,i, 0) at the
        // end of the step.
        let limited = corners
            .iter()
            .any(|c| at_limit(c.actuator_force_asked_n, self.force_max_n));
        ActuatorStep {
            supply_power_w: d[I_ACT_POS_J] / self.supply_efficiency,
            regenerated_power_w: d[I_ACT_NEG_J] * self.regeneration_efficiency,
            limited,
            limited_s: if limited {
                last.limited_s + h_s
            } else {
                last.limited_s
            },
        }
    }
}
