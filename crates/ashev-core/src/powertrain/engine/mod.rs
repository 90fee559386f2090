//! The running engine: torque response within its limits, fuel and engine-out emissions from the maps
//! with the idle and fuel cut-off rules, and its lumped thermal model (engine and catalyst, tailpipe).
//!
//! # Torque
//! The demand is clamped to `[closed-throttle torque, wide-open-throttle torque]` at the step's engine
//! speed; the part above the maximum is a deficit at once (limit shortage). The delivered torque follows
//! the clamped demand with the exact first-order lag of [`crate::numerics::lag`] (τ default 0.2 s); the step's mean
//! delivered torque is what the engine gives the shaft and what it burns fuel for.
//!
//! # Fuel and emissions
//! - **Fuel cut-off**: when the mean delivered torque is ≤ 0 and the engine turns faster than idle (the car
//!   motors it, closed throttle), fuel and engine-out emissions are zero.
//! - **Idle and low load**: otherwise the rates come from the maps at the delivered torque, which hold
//!   their edge value below the lowest torque breakpoint (6.8 N·m for `FC_SI41_emis`): idle fuel is the
//!   lowest-torque column's value. Below the map's lowest speed (104.5 rad/s, above the 84 rad/s idle) the
//!   rate at the lowest speed is scaled by `ω/ω_min` (constant fuel per revolution): `FC_SI41_emis` idles
//!   on 0.124 g/s (≈ 0.59 L/h) at 84 rad/s with the 8.3 N·m of the 700 W accessories
//!   (635.7 g/kWh × 0.7 kW).
//! - Cold-start corrections of fuel or engine-out emissions are zero (ADVISOR's `fc_cold` maps are all
//!   zero for this engine): cold and hot runs differ only through the catalyst's conversion.

pub mod catalyst;
pub mod map;
mod node;
pub mod raw_map;
pub mod species;
pub mod thermal;
pub mod thermal_spec;

use crate::numerics::lag::FirstOrderLag;
use crate::powertrain::engine::catalyst::CatalystMap;
use crate::powertrain::engine::map::EngineMap;
use crate::powertrain::engine::species::{PerSpecies, Species};
use crate::powertrain::engine::thermal::{ThermalModel, ThermalSpec, ThermalStep};

/// What the engine did over one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EngineOp {
    /// Engine running (turning; it may be fuel-cut).
    pub on: bool,
    /// Engine speed, rad/s (0 when off).
    pub speed_rad_per_s: f64,
    /// Torque asked of the engine before its limits, N·m.
    pub demand_n_m: f64,
    /// Mean delivered torque, N·m.
    pub torque_n_m: f64,
    /// Wide-open-throttle torque at this speed, N·m.
    pub torque_max_n_m: f64,
    /// Fuel rate, g/s.
    pub fuel_g_per_s: f64,
    /// Engine-out rates, g/s.
    pub engine_out_g_per_s: PerSpecies,
    /// Thermal model output (tailpipe rates, conversion, temperatures at the end of the step).
    pub thermal: ThermalStep,
    /// `∫ max(demand − delivered, 0) ω dt` (the limit and the lag), J.
    pub deficit_j: f64,
    /// `∫ max(delivered − demand, 0) ω dt` (the lag on a falling demand), J.
    pub surplus_j: f64,
}

/// An engine with its response, fuel rules and thermal state (see the module docs).
#[derive(Debug, Clone)]
pub struct EngineUnit {
    map: EngineMap,
    idle_speed_rad_per_s: f64,
    lag: FirstOrderLag,
    thermal: ThermalModel,
    /// The fuel and engine-out maps share one grid: one search serves all four lookups.
    shared_grid: bool,
}

impl EngineUnit {
    /// An engine idling at `idle_speed_rad_per_s` (delivering 0 N·m) with time constant
    /// `time_constant_s`, thermal state from `thermal`.
    pub fn new(
        map: EngineMap,
        catalyst: &CatalystMap,
        thermal: &ThermalSpec,
        idle_speed_rad_per_s: f64,
        time_constant_s: f64,
    ) -> Self {
        let thermal = ThermalModel::new(&map, catalyst, thermal);
        let fuel = map.fuel_map_g_per_s();
        let shared_grid = Species::ALL
            .iter()
            .all(|&s| fuel.same_grid(map.emission_map_g_per_s(s)));
        Self {
            map,
            idle_speed_rad_per_s,
            lag: FirstOrderLag::new(time_constant_s, 0.0),
            thermal,
            shared_grid,
        }
    }

    /// The engine map.
    pub fn map(&self) -> &EngineMap {
        &self.map
    }

    /// Idle speed, rad/s.
    pub fn idle_speed_rad_per_s(&self) -> f64 {
        self.idle_speed_rad_per_s
    }

    /// The thermal model.
    pub fn thermal(&self) -> &ThermalModel {
        &self.thermal
    }

    /// Wide-open-throttle torque at `speed`, N·m.
    pub fn torque_max_n_m(&self, speed_rad_per_s: f64) -> f64 {
        self.map.torque_max_n_m(speed_rad_per_s)
    }

    /// Fuel and engine-out rates at `(speed, torque)` for a burning engine, g/s (see the module docs).
    pub fn rates(&self, speed_rad_per_s: f64, torque_n_m: f64) -> (f64, PerSpecies) {
        let w_min = self.map.speed_min_rad_per_s();
        let (w, scale) = if speed_rad_per_s < w_min {
            (w_min, (speed_rad_per_s / w_min).max(0.0))
        } else {
            (speed_rad_per_s, 1.0)
        };
        let t = torque_n_m.max(0.0);
        let mut eo = PerSpecies::ZERO;
        if self.shared_grid {
            // The same values as the four lookups below, for one search.
            let fuel_map = self.map.fuel_map_g_per_s();
            let cell = fuel_map.locate(w, t);
            for s in Species::ALL {
                eo[s] = self.map.emission_map_g_per_s(s).eval_at(cell) * scale;
            }
            return (fuel_map.eval_at(cell) * scale, eo);
        }
        let fuel = self.map.fuel_g_per_s(w, t) * scale;
        for s in Species::ALL {
            eo[s] = self.map.emission_g_per_s(s, w, t) * scale;
        }
        (fuel, eo)
    }

    /// Fuel and engine-out rates, g/s, of a running engine at `speed` (≥ 0) delivering `torque`: none in
    /// fuel cut (no positive torque above idle), else [`EngineUnit::rates`].
    pub fn burning_rates(&self, speed_rad_per_s: f64, torque_n_m: f64) -> (f64, PerSpecies) {
        if torque_n_m <= 0.0 && speed_rad_per_s > self.idle_speed_rad_per_s {
            (0.0, PerSpecies::ZERO)
        } else {
            self.rates(speed_rad_per_s, torque_n_m)
        }
    }

    /// Steady-state engine at `speed` asked for `demand_n_m` (no lag): (delivered torque within the map's
    /// range at that speed, N·m; fuel rate, g/s), as [`EngineUnit::run`] settles to. Does not change the
    /// engine.
    pub fn steady(&self, speed_rad_per_s: f64, demand_n_m: f64) -> (f64, f64) {
        let w = speed_rad_per_s.max(0.0);
        let (t_min, t_max) = self.map.torque_range_n_m(w);
        let torque = demand_n_m.clamp(t_min, t_max);
        (torque, self.burning_rates(w, torque).0)
    }

    /// Run over `dt_s` at `speed` with torque demand `demand_n_m` (see the module docs).
    pub fn run(&mut self, dt_s: f64, speed_rad_per_s: f64, demand_n_m: f64) -> EngineOp {
        let w = speed_rad_per_s.max(0.0);
        let (t_min, t_max) = self.map.torque_range_n_m(w);
        let target = demand_n_m.clamp(t_min, t_max);
        let limit_deficit = (demand_n_m - t_max).max(0.0);
        let lag = self.lag.advance(dt_s, target, t_min, t_max);
        let torque = lag.average;
        let (fuel, eo) = self.burning_rates(w, torque);
        let thermal = self.thermal.step(dt_s, true, w, torque, fuel, eo);
        EngineOp {
            on: true,
            speed_rad_per_s: w,
            demand_n_m,
            torque_n_m: torque,
            torque_max_n_m: t_max,
            fuel_g_per_s: fuel,
            engine_out_g_per_s: eo,
            thermal,
            deficit_j: (limit_deficit * dt_s + lag.deficit_integral) * w,
            surplus_j: lag.surplus_integral * w,
        }
    }

    /// The engine stands still for `dt_s` (HEV engine off): no torque, no fuel; it cools.
    pub fn off(&mut self, dt_s: f64) -> EngineOp {
        self.lag.reset(0.0);
        let thermal = self
            .thermal
            .step(dt_s, false, 0.0, 0.0, 0.0, PerSpecies::ZERO);
        EngineOp {
            thermal,
            ..EngineOp::default()
        }
    }
}

#[cfg(test)]
mod tests;
