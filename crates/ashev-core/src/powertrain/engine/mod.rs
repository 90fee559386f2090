//! The running engine: torque response within its limits, fuel and engine-out emissions from the maps
//! with the idle and fuel cut-off rules, and its lumped thermal model (engine and catalyst, tailpipe).
//!
//! # Torque
//! The demand is clamped to `[closed-throttle torque, wide-open-throttle torque]` at the step's engine
//! speed; the part above the maximum is a deficit at once (limit shortage). The delivered torque follows
//! the clamped demand with the exact first-order lag of [`super::lag`] (τ default 0.2 s); the step's mean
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
pub mod thermal;

use crate::numerics::lag::FirstOrderLag;
use crate::powertrain::engine::catalyst::CatalystMap;
use crate::powertrain::engine::map::{EngineMap, Species};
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
    /// Engine-out rates [HC, CO, NOx], g/s.
    pub engine_out_g_per_s: [f64; 3],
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
    pub fn rates(&self, speed_rad_per_s: f64, torque_n_m: f64) -> (f64, [f64; 3]) {
        let w_min = self.map.speed_min_rad_per_s();
        let (w, scale) = if speed_rad_per_s < w_min {
            (w_min, (speed_rad_per_s / w_min).max(0.0))
        } else {
            (speed_rad_per_s, 1.0)
        };
        let t = torque_n_m.max(0.0);
        let mut eo = [0.0; 3];
        if self.shared_grid {
            // The same values as the four lookups below, for one search.
            let fuel_map = self.map.fuel_map_g_per_s();
            let cell = fuel_map.locate(w, t);
            for s in Species::ALL {
                eo[s.index()] = self.map.emission_map_g_per_s(s).eval_at(cell) * scale;
            }
            return (fuel_map.eval_at(cell) * scale, eo);
        }
        let fuel = self.map.fuel_g_per_s(w, t) * scale;
        for s in Species::ALL {
            eo[s.index()] = self.map.emission_g_per_s(s, w, t) * scale;
        }
        (fuel, eo)
    }

    /// Run over `dt_s` at `speed` with torque demand `demand_n_m` (see the module docs).
    pub fn run(&mut self, dt_s: f64, speed_rad_per_s: f64, demand_n_m: f64) -> EngineOp {
        let w = speed_rad_per_s.max(0.0);
        let (t_min, t_max) = self.map.torque_range_n_m(w);
        let target = demand_n_m.clamp(t_min, t_max);
        let limit_deficit = (demand_n_m - t_max).max(0.0);
        let lag = self.lag.advance(dt_s, target, t_min, t_max);
        let torque = lag.average;
        let fuel_cut = torque <= 0.0 && w > self.idle_speed_rad_per_s;
        let (fuel, eo) = if fuel_cut {
            (0.0, [0.0; 3])
        } else {
            self.rates(w, torque)
        };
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
        let thermal = self.thermal.step(dt_s, false, 0.0, 0.0, 0.0, [0.0; 3]);
        EngineOp {
            thermal,
            ..EngineOp::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn unit(tau: f64) -> EngineUnit {
        let e = crate::map_file::load::<crate::powertrain::engine::map::EngineMap>(
            "fc_si41_emis",
            Path::new("."),
        )
        .unwrap();
        let c = crate::map_file::load::<crate::powertrain::engine::catalyst::CatalystMap>(
            "ex_si_cc",
            Path::new("."),
        )
        .unwrap();
        EngineUnit::new(e, &c, &ThermalSpec::default(), 84.0, tau)
    }

    #[test]
    fn idle_fuel_is_the_lowest_torque_column_per_revolution() {
        // Truth: fc_si41_emis fuel_g_per_s[0][0] = 635.7 g/kWh × 0.7106 kW / 3600 at 104.5 rad/s, 6.8 N·m.
        let u = unit(0.0);
        let at_grid = 635.7 * (6.8 * 104.5 / 1000.0) / 3600.0;
        let (fuel, _) = u.rates(84.0, 700.0 / 84.0);
        // 8.33 N·m lies between the 6.8 and 13.6 N·m columns (bsfc 635.7 both): g/s linear in torque.
        let want = at_grid * (700.0 / 84.0) / 6.8 * 84.0 / 104.5;
        assert!((fuel - want).abs() < 1e-9, "{fuel} vs {want}");
        assert!((fuel - 635.7 * 0.7 / 3600.0).abs() < 1e-9);
        let (f0, _) = u.rates(84.0, 0.0);
        assert!((f0 - at_grid * 84.0 / 104.5).abs() < 1e-12);
    }

    #[test]
    fn fuel_is_cut_when_motored_above_idle_but_not_at_idle() {
        let mut u = unit(0.0);
        let op = u.run(1.0, 300.0, -10.0);
        assert_eq!(op.fuel_g_per_s, 0.0);
        assert_eq!(op.engine_out_g_per_s, [0.0; 3]);
        assert_eq!(op.torque_n_m, -10.0);
        let op = u.run(1.0, 84.0, 0.0);
        assert!(op.fuel_g_per_s > 0.09);
        // Demand beyond wide-open throttle: delivered at the limit, the rest is a deficit.
        let op = u.run(1.0, 364.1, 100.0);
        assert_eq!(op.torque_n_m, 80.9);
        assert!((op.deficit_j - (100.0 - 80.9) * 364.1).abs() < 1e-9);
        // Below closed throttle: held at closed throttle, no deficit (the brakes take the rest).
        let op = u.run(1.0, 364.1, -500.0);
        assert!((op.torque_n_m - u.map().closed_throttle_torque_n_m(364.1)).abs() < 1e-12);
        assert_eq!(op.deficit_j, 0.0);
    }

    #[test]
    fn lagged_response_deficit_is_the_analytic_integral() {
        let mut u = unit(0.2);
        u.run(1.0, 200.0, 0.0);
        let mut deficit = 0.0;
        for _ in 0..100 {
            deficit += u.run(0.01, 200.0, 40.0).deficit_j;
        }
        let want = 40.0 * 0.2 * (1.0 - (-5.0f64).exp()) * 200.0;
        assert!((deficit - want).abs() < 1e-9 * want, "{deficit} vs {want}");
        let off = u.off(1.0);
        assert!(!off.on && off.fuel_g_per_s == 0.0);
    }
}
