//! The engine's optimal operating line T_opt(ω) of the study's Eq. (6) (docs/MODEL.md §8.5).
//!
//! At each speed of the engine map the optimal torque minimises the weighted, normalised brake-specific
//! cost over the feasible torques:
//!
//! `J(ω, T) = w_fuel · bsfc(ω,T)/bsfc_t + w_hc · bsHC/HC_t + w_co · bsCO/CO_t + w_nox · bsNOx/NOx_t`
//!
//! with the brake-specific values in g/kWh from the engine maps and the targets (`*_t`, g/kWh) from the
//! scenario. The study writes three weights; ashev names one weight per quantity so no reading of the
//! paper's order is built in. Default weights (1, 0, 0, 0) give the peak-efficiency line; default targets
//! are each quantity's best (smallest) brake-specific value anywhere on the map, so every normalised term
//! is ≥ 1 and comparable. The line is computed once per run and read by linear interpolation in speed.

use crate::check;
use crate::error::Invalid;
use crate::numerics::table::{Extrapolation, Table1};
use crate::powertrain::engine::map::EngineMap;
use crate::powertrain::engine::species::Species;
use serde::{Deserialize, Serialize};

/// Weights of Eq. (6), one per quantity (dimensionless, ≥ 0, not all zero).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CostWeights {
    /// Weight of brake-specific fuel consumption (default 1).
    #[serde(default = "one")]
    pub fuel: f64,
    /// Weight of brake-specific HC (default 0).
    #[serde(default)]
    pub hc: f64,
    /// Weight of brake-specific CO (default 0).
    #[serde(default)]
    pub co: f64,
    /// Weight of brake-specific NOx (default 0).
    #[serde(default)]
    pub nox: f64,
}

fn one() -> f64 {
    1.0
}

impl Default for CostWeights {
    fn default() -> Self {
        Self {
            fuel: 1.0,
            hc: 0.0,
            co: 0.0,
            nox: 0.0,
        }
    }
}

/// Normalisation targets of Eq. (6), g/kWh; `None` = the map's best value of that quantity.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CostTargets {
    /// Target brake-specific fuel consumption, g/kWh.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fuel_g_per_kwh: Option<f64>,
    /// Target brake-specific HC, g/kWh.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hc_g_per_kwh: Option<f64>,
    /// Target brake-specific CO, g/kWh.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub co_g_per_kwh: Option<f64>,
    /// Target brake-specific NOx, g/kWh.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nox_g_per_kwh: Option<f64>,
}

fn default_samples() -> u32 {
    400
}

/// How the optimal line is computed (under `optimal_line:` in an HEV strategy).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct OptimalLineSpec {
    /// Weights of Eq. (6).
    #[serde(default)]
    pub weights: CostWeights,
    /// Normalisation targets of Eq. (6).
    #[serde(default)]
    pub targets: CostTargets,
    /// Torques tried per map speed, evenly spaced over the feasible range (default 400).
    #[serde(default = "default_samples")]
    pub torque_samples: u32,
}

impl Default for OptimalLineSpec {
    fn default() -> Self {
        Self {
            weights: CostWeights::default(),
            targets: CostTargets::default(),
            torque_samples: default_samples(),
        }
    }
}

impl OptimalLineSpec {
    /// Range checks; `Invalid.field` is relative to the `optimal_line` mapping.
    pub fn validate(&self) -> Result<(), Invalid> {
        let w = &self.weights;
        for (f, v) in [
            ("weights.fuel", w.fuel),
            ("weights.hc", w.hc),
            ("weights.co", w.co),
            ("weights.nox", w.nox),
        ] {
            check::in_range(f, v, 0.0, 1e6, "")?;
        }
        if w.fuel + w.hc + w.co + w.nox <= 0.0 {
            return Err(Invalid::new(
                "weights",
                "at least one weight must be > 0, all are 0",
            ));
        }
        let t = &self.targets;
        for (f, v) in [
            ("targets.fuel_g_per_kwh", t.fuel_g_per_kwh),
            ("targets.hc_g_per_kwh", t.hc_g_per_kwh),
            ("targets.co_g_per_kwh", t.co_g_per_kwh),
            ("targets.nox_g_per_kwh", t.nox_g_per_kwh),
        ] {
            if let Some(v) = v {
                check::positive(f, v, "g/kWh")?;
            }
        }
        if !(10..=100_000).contains(&self.torque_samples) {
            return Err(Invalid::new(
                "torque_samples",
                format!("must be in [10, 100000], got {}", self.torque_samples),
            ));
        }
        Ok(())
    }
}

/// The computed line: optimal torque against engine speed.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimalLine {
    line: Table1,
    targets_g_per_kwh: [f64; 4],
}

/// Smallest value of a brake-specific map over its grid, floored at a tiny positive number.
fn best_on_map(engine: &EngineMap, f: &dyn Fn(f64, f64) -> f64) -> f64 {
    let mut best = f64::INFINITY;
    for &w in engine.speed_axis_rad_per_s() {
        for &t in engine.torque_axis_n_m() {
            if t <= engine.torque_max_n_m(w) {
                best = best.min(f(w, t));
            }
        }
    }
    best.max(1e-9)
}

impl OptimalLine {
    /// Compute T_opt at every speed of the engine map.
    pub fn compute(engine: &EngineMap, spec: &OptimalLineSpec) -> Result<Self, Invalid> {
        spec.validate()?;
        let bs: [&dyn Fn(f64, f64) -> f64; 4] = [
            &|w, t| engine.fuel_g_per_kwh(w, t),
            &|w, t| engine.emission_g_per_kwh(Species::Hc, w, t),
            &|w, t| engine.emission_g_per_kwh(Species::Co, w, t),
            &|w, t| engine.emission_g_per_kwh(Species::Nox, w, t),
        ];
        let tg = &spec.targets;
        let given = [
            tg.fuel_g_per_kwh,
            tg.hc_g_per_kwh,
            tg.co_g_per_kwh,
            tg.nox_g_per_kwh,
        ];
        let targets: [f64; 4] =
            std::array::from_fn(|k| given[k].unwrap_or_else(|| best_on_map(engine, bs[k])));
        let w = &spec.weights;
        let weights = [w.fuel, w.hc, w.co, w.nox];
        let t_lo = engine
            .torque_axis_n_m()
            .iter()
            .copied()
            .find(|t| *t > 0.0)
            .unwrap_or(1e-3);
        let n = spec.torque_samples as usize;
        let speeds = engine.speed_axis_rad_per_s().to_vec();
        let mut t_opt = Vec::with_capacity(speeds.len());
        for &speed in &speeds {
            let t_hi = engine.torque_max_n_m(speed).max(t_lo);
            let (mut best_t, mut best_j) = (t_hi, f64::INFINITY);
            for i in 0..n {
                let t = t_lo + (t_hi - t_lo) * i as f64 / (n - 1) as f64;
                let j: f64 = (0..4)
                    .filter(|&k| weights[k] > 0.0)
                    .map(|k| weights[k] * bs[k](speed, t) / targets[k])
                    .sum();
                if j < best_j {
                    best_j = j;
                    best_t = t;
                }
            }
            t_opt.push(best_t);
        }
        let line = Table1::new(speeds, t_opt, Extrapolation::Clamp)
            .map_err(|e| e.within("optimal_line"))?;
        Ok(Self {
            line,
            targets_g_per_kwh: targets,
        })
    }

    /// Optimal engine torque at `speed_rad_per_s`, N m (clamped to the map's speed range).
    #[inline]
    pub fn torque_n_m(&self, speed_rad_per_s: f64) -> f64 {
        self.line.eval(speed_rad_per_s)
    }

    /// The line's points: (speeds rad/s, torques N m).
    pub fn points(&self) -> (&[f64], &[f64]) {
        (self.line.x(), self.line.y())
    }

    /// The targets used (fuel, HC, CO, NOx), g/kWh.
    pub fn targets_g_per_kwh(&self) -> [f64; 4] {
        self.targets_g_per_kwh
    }
}
