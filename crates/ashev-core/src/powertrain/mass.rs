//! The test mass built from the parts (docs/MODEL.md §2.5), as ADVISOR's `veh_mass` does it: the glider
//! and cargo from the vehicle's `mass:` section, and each powertrain part's mass from its own map file as
//! scaled for the run: the engine by its per-kW rule (base engine, accessories, fuel system, each kg per
//! kW of peak power), the exhaust system with the engine's size, the gearbox as written, the motor and
//! controller with their power, the pack as modules × module mass. With `mass.mode: fixed` (or a vehicle
//! with no `mass:` section) the test mass is the ride section's masses as written; the parts are still
//! reported.

use serde::Serialize;

use crate::error::Invalid;
use crate::powertrain::electric::battery::BatteryPack;
use crate::powertrain::electric::motor::MotorMap;
use crate::powertrain::engine::catalyst::CatalystMap;
use crate::powertrain::engine::map::EngineMap;
use crate::powertrain::gearbox::Gearbox;
use crate::vehicle::{MassMode, Vehicle};

/// Each part's mass, kg (the HEV's motor and battery are 0 for the conventional car; glider and cargo
/// are 0 for a vehicle with no `mass:` section).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, schemars::JsonSchema)]
pub struct MassParts {
    /// Glider: body, chassis, wheels, interior (the vehicle's `mass.glider_kg`), kg.
    pub glider_kg: f64,
    /// Engine with its accessories and fuel system: the map's kg per kW × its peak power as run, kg.
    pub engine_kg: f64,
    /// Exhaust system (catalyst, pipes, muffler), sized with the engine's peak power, kg.
    pub exhaust_kg: f64,
    /// Gearbox and final drive, kg.
    pub gearbox_kg: f64,
    /// Motor and controller, scaled with the motor's power, kg.
    pub motor_kg: f64,
    /// Battery pack: modules × module mass, kg.
    pub battery_kg: f64,
    /// Cargo and driver (the vehicle's `mass.cargo_kg`), kg.
    pub cargo_kg: f64,
}

impl MassParts {
    /// The sum of the parts, kg.
    pub fn total_kg(&self) -> f64 {
        self.glider_kg
            + self.engine_kg
            + self.exhaust_kg
            + self.gearbox_kg
            + self.motor_kg
            + self.battery_kg
            + self.cargo_kg
    }
}

/// The test mass a run used and what it is made of (the summary's `powertrain.mass`).
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct TestMass {
    /// `built_up` (the sum of the parts) or `fixed` (the ride section's masses as written).
    pub mode: MassMode,
    /// The mass the road load and the ride model use, kg.
    pub test_mass_kg: f64,
    /// Of it, the sprung (body) mass: the test mass less the four wheels' unsprung masses, kg.
    pub sprung_mass_kg: f64,
    /// Each part's mass as scaled for the run, kg (in `fixed` mode reported, not summed).
    pub parts: MassParts,
}

/// The parts of a powertrain whose masses count (the HEV's motor and pack as built for the run).
pub struct MassSources<'a> {
    /// The engine as run (after any `engine_power_kw` scaling).
    pub engine: &'a EngineMap,
    /// The catalyst map, sized with the engine.
    pub catalyst: &'a CatalystMap,
    /// The gearbox.
    pub gearbox: &'a Gearbox,
    /// The HEV's motor (scaled to its power) and pack; `None` for the conventional car.
    pub electric: Option<(&'a MotorMap, &'a BatteryPack)>,
}

impl TestMass {
    /// The test mass of `vehicle` with the parts of `sources`, and the vehicle at that mass
    /// ([`Vehicle::with_test_mass`] for `built_up`; `vehicle` itself for `fixed`). `Invalid` at `mass`
    /// if the built-up mass leaves too little or too much sprung mass.
    pub fn build(
        vehicle: &Vehicle,
        sources: &MassSources<'_>,
    ) -> Result<(TestMass, Vehicle), Invalid> {
        let engine_max_power_w = sources.engine.max_power_w();
        let (glider_kg, cargo_kg) = vehicle
            .mass
            .as_ref()
            .map_or((0.0, 0.0), |m| (m.glider_kg.unwrap_or(0.0), m.cargo_kg));
        let (motor_kg, battery_kg) = sources
            .electric
            .map_or((0.0, 0.0), |(m, p)| (m.mass_kg(), p.mass_kg()));
        let parts = MassParts {
            glider_kg,
            engine_kg: sources.engine.mass_kg(),
            exhaust_kg: sources.catalyst.total_mass_kg(engine_max_power_w),
            gearbox_kg: sources.gearbox.mass_kg(),
            motor_kg,
            battery_kg,
            cargo_kg,
        };
        let mode = vehicle.mass_mode();
        let at_mass = match mode {
            MassMode::BuiltUp => vehicle.with_test_mass(parts.total_kg())?,
            MassMode::Fixed => vehicle.clone(),
        };
        let test = TestMass {
            mode,
            test_mass_kg: at_mass.total_mass_kg(),
            sprung_mass_kg: at_mass.ride.sprung_mass_kg,
            parts,
        };
        Ok((test, at_mass))
    }
}
