//! The equivalent consumption minimisation strategy (ECMS): each step, the engine torque (or the engine
//! off) that minimises the equivalent power `P_fuel + s · P_battery`, over a set of candidate splits,
//! each evaluated by the powertrain's own engine, motor and battery models ([`SplitCost`]). Its
//! parameters ([`EcmsSpec`], `strategy: {ecms: {...}}`) and the manager ([`EcmsStrategy`]).
//!
//! `P_fuel` is the fuel rate times the fuel's lower heating value, W; `P_battery` the battery's chemical
//! power, W (> 0 discharging, `V_oc I`, times the coulombic efficiency when charging), for the whole bus
//! load of the split (motor, electrical accessories and the active suspension's supply). The equivalence
//! factor `s` (dimensionless) prices a joule of battery energy in joules of fuel: a large `s` makes the
//! battery dear (the engine charges it), `s → 0` makes it free (the motor drives as much as it can).
//! Charge-sustaining behaviour depends on `s`; nothing here corrects it by the SOC.

use serde::{Deserialize, Serialize};

use crate::check;
use crate::error::Invalid;
use crate::powertrain::strategy::manager::{
    EnergyManager, SplitCost, SplitDecision, SplitPowers, SplitRequest,
};

/// Shaft shortages closer than this to the least one are the same, N·m (candidates that deliver the
/// request are preferred to ones that do not; among those the cost decides).
const SHORTAGE_TIE_N_M: f64 = 1e-9;

/// Parameters of [`EcmsStrategy`] (`strategy: {ecms: {...}}`); every key has its default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct EcmsSpec {
    /// Equivalence factor `s`, dimensionless, in (0, 10] (default 2.5): the cost of a step is
    /// `P_fuel + s · P_battery_chemical`.
    pub equivalence_factor: f64,
    /// Candidate engine torques at the shaft, evenly spaced from 0 to the engine's wide-open-throttle torque
    /// at the speed it would run, in [2, 1001] (default 41); the engine off is always a candidate too.
    pub torque_candidates: u32,
    /// Lower edge of the nominal SOC band, in [0, 1) (default 0.6): ECMS does not use it; the band's
    /// middle is where runs that need a starting SOC (the full-load performance runs) start.
    pub soc_low: f64,
    /// Upper edge of the nominal band, in (soc_low, 1] (default 0.7).
    pub soc_high: f64,
}

impl Default for EcmsSpec {
    fn default() -> Self {
        Self {
            equivalence_factor: 2.5,
            torque_candidates: 41,
            soc_low: 0.6,
            soc_high: 0.7,
        }
    }
}

impl EcmsSpec {
    /// Range checks; `field` relative to the `ecms` mapping.
    pub fn validate(&self) -> std::result::Result<(), Invalid> {
        check::in_range_open_low("equivalence_factor", self.equivalence_factor, 0.0, 10.0, "")?;
        check::in_range(
            "torque_candidates",
            f64::from(self.torque_candidates),
            2.0,
            1001.0,
            "",
        )?;
        super::spec::check_soc_band(self.soc_low, self.soc_high)?;
        Ok(())
    }
}

/// ECMS with a fixed equivalence factor (see the module docs). Memoryless. Each step it evaluates the
/// engine off and `n` engine torques `T_max · i/(n − 1)`, `i = 0..n−1`, through the step's [`SplitCost`]
/// (the powertrain's feasibility rules applied), keeps those with the least shaft shortage, and answers
/// the one of least `P_fuel + s · P_battery` (the first such, engine off before engine on, lower torque
/// before higher, on ties).
#[derive(Debug, Clone, PartialEq)]
pub struct EcmsStrategy {
    equivalence_factor: f64,
    torque_candidates: u32,
}

impl EcmsStrategy {
    /// From its (checked) parameters.
    pub fn new(spec: &EcmsSpec) -> Self {
        Self {
            equivalence_factor: spec.equivalence_factor,
            torque_candidates: spec.torque_candidates,
        }
    }

    /// The equivalence factor `s`.
    pub fn equivalence_factor(&self) -> f64 {
        self.equivalence_factor
    }

    /// The equivalent power of a split, W: `P_fuel + s · P_battery_chemical`.
    pub fn equivalent_power_w(&self, p: &SplitPowers) -> f64 {
        p.fuel_w + self.equivalence_factor * p.battery_chemical_w
    }

    /// The candidate decisions of a step, in tie-break order.
    fn candidates(&self, request: &SplitRequest) -> impl Iterator<Item = SplitDecision> {
        let n = self.torque_candidates.max(2);
        let t_max = request.engine_torque_max_n_m.max(0.0);
        std::iter::once(SplitDecision {
            engine_on: false,
            engine_torque_n_m: 0.0,
        })
        .chain((0..n).map(move |i| SplitDecision {
            engine_on: true,
            engine_torque_n_m: t_max * f64::from(i) / f64::from(n - 1),
        }))
    }
}

impl EnergyManager for EcmsStrategy {
    /// Without a split evaluator (never the case in the HEV, which calls
    /// [`EnergyManager::decide_costed`]): the engine alone meets the request.
    fn decide(&mut self, request: &SplitRequest) -> SplitDecision {
        SplitDecision {
            engine_on: true,
            engine_torque_n_m: request
                .shaft_torque_request_n_m
                .clamp(0.0, request.engine_torque_max_n_m.max(0.0)),
        }
    }

    fn decide_costed(&mut self, request: &SplitRequest, cost: &dyn SplitCost) -> SplitDecision {
        let evaluated: Vec<(SplitDecision, SplitPowers)> = self
            .candidates(request)
            .map(|d| (d, cost.powers(d.engine_on, d.engine_torque_n_m)))
            .collect();
        let least_shortage = evaluated
            .iter()
            .map(|(_, p)| p.shaft_shortage_n_m)
            .fold(f64::INFINITY, f64::min);
        let mut best: Option<(SplitDecision, f64)> = None;
        for (d, p) in &evaluated {
            if p.shaft_shortage_n_m > least_shortage + SHORTAGE_TIE_N_M {
                continue;
            }
            let j = self.equivalent_power_w(p);
            if best.is_none_or(|(_, jb)| j < jb) {
                best = Some((*d, j));
            }
        }
        best.map_or_else(|| self.decide(request), |(d, _)| d)
    }

    fn name(&self) -> &'static str {
        "ecms"
    }

    fn clone_box(&self) -> Box<dyn EnergyManager> {
        Box::new(self.clone())
    }
}
