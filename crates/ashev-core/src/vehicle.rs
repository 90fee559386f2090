//! The vehicle: ride (7-DOF body and wheels) and road-load parameters, one "unified" vehicle for both
//! models (docs/MODEL.md §2). Built-in vehicles live in `maps/vehicles/` and are embedded in the binary.

use crate::check;
use crate::error::Invalid;
use serde::{Deserialize, Serialize};

/// Standard gravity used for static loads unless the vehicle says otherwise, m/s².
pub const DEFAULT_GRAVITY_M_PER_S2: f64 = 9.81;

/// The lightest sprung mass a vehicle may have, kg (see [`Vehicle::validate`]).
const SPRUNG_MASS_MIN_KG: f64 = 50.0;
/// The heaviest sprung mass a vehicle may have, kg.
const SPRUNG_MASS_MAX_KG: f64 = 1e5;

/// Parameters of the 7-DOF ride model (per-corner values are per wheel).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RideParams {
    /// Sprung (body) mass, kg.
    pub sprung_mass_kg: f64,
    /// Body roll moment of inertia about the CG's longitudinal axis, kg m².
    pub roll_inertia_kg_m2: f64,
    /// Body pitch moment of inertia about the CG's lateral axis, kg m².
    pub pitch_inertia_kg_m2: f64,
    /// Unsprung mass of one front wheel, kg.
    pub unsprung_mass_front_kg: f64,
    /// Unsprung mass of one rear wheel, kg.
    pub unsprung_mass_rear_kg: f64,
    /// Vertical tyre stiffness of one front tyre, N/m.
    pub tyre_stiffness_front_n_per_m: f64,
    /// Vertical tyre stiffness of one rear tyre, N/m.
    pub tyre_stiffness_rear_n_per_m: f64,
    /// Suspension spring rate at one front wheel (passive value), N/m.
    pub spring_stiffness_front_n_per_m: f64,
    /// Suspension spring rate at one rear wheel (passive value), N/m.
    pub spring_stiffness_rear_n_per_m: f64,
    /// Passive damper rate at one front wheel, N s/m.
    pub damper_front_n_s_per_m: f64,
    /// Passive damper rate at one rear wheel, N s/m.
    pub damper_rear_n_s_per_m: f64,
    /// Longitudinal distance from the CG to the front axle, m.
    pub cg_to_front_axle_m: f64,
    /// Longitudinal distance from the CG to the rear axle, m.
    pub cg_to_rear_axle_m: f64,
    /// Track width (both axles), m.
    pub track_width_m: f64,
}

/// Road-load (glider and wheel) parameters for the powertrain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadLoadParams {
    /// Aerodynamic drag coefficient, dimensionless.
    pub drag_coefficient: f64,
    /// Frontal area, m².
    pub frontal_area_m2: f64,
    /// Air density, kg/m³.
    pub air_density_kg_per_m3: f64,
    /// Tyre rolling radius, m.
    pub wheel_radius_m: f64,
    /// Rolling-resistance coefficient (force / weight), dimensionless.
    pub rolling_resistance_coefficient: f64,
    /// Rotational inertia of one wheel with its tyre, kg m².
    pub wheel_inertia_kg_m2: f64,
    /// Gravitational acceleration, m/s².
    pub gravity_m_per_s2: f64,
}

/// How the test mass is found (docs/MODEL.md §2.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum MassMode {
    /// The test mass is built from the parts, as ADVISOR's `veh_mass`: glider, engine (with its
    /// accessories and fuel system), exhaust, gearbox, motor and controller, pack, cargo; the ride's sprung
    /// mass and inertias follow it ([`Vehicle::with_test_mass`]).
    BuiltUp,
    /// The ride section's masses as written, whatever the powertrain (the study's "unified" vehicle:
    /// Table 1's masses for both cars).
    Fixed,
}

/// The `mass:` section of a vehicle: what its test mass is made of besides the powertrain's parts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleMass {
    /// `built_up` (default) or `fixed`.
    #[serde(default = "default_mass_mode")]
    pub mode: MassMode,
    /// The glider: body, chassis, wheels, interior; everything but the powertrain's parts and the
    /// cargo (ADVISOR `veh_glider_mass`), kg, in [50, 1e5]; needed by `built_up`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub glider_kg: Option<f64>,
    /// Cargo and driver (ADVISOR `veh_cargo_mass`), kg, in [0, 1e5].
    #[serde(default)]
    pub cargo_kg: f64,
}

fn default_mass_mode() -> MassMode {
    MassMode::BuiltUp
}

impl VehicleMass {
    /// Range checks; `field` relative to the `mass` mapping.
    pub fn validate(&self) -> Result<(), Invalid> {
        match (self.glider_kg, self.mode) {
            (Some(g), _) => check::in_range("glider_kg", g, 50.0, 1e5, "kg")?,
            (None, MassMode::BuiltUp) => {
                return Err(Invalid::new(
                    "glider_kg",
                    "is needed to build the test mass from the parts (mode built_up); give the \
                     glider's mass in kg, in [50, 1e5], or write mode: fixed",
                ))
            }
            (None, MassMode::Fixed) => {}
        }
        check::in_range("cargo_kg", self.cargo_kg, 0.0, 1e5, "kg")
    }
}

/// A vehicle file (`maps/vehicles/*.yaml` or a user file), as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// File format version; must be 1.
    pub version: u32,
    /// Short name.
    pub name: String,
    /// One line saying what the vehicle is.
    #[serde(default)]
    pub description: String,
    /// Where the numbers come from.
    #[serde(default, skip_serializing_if = "serde_yaml::Value::is_null")]
    pub source: serde_yaml::Value,
    /// Licence notice of the data.
    #[serde(default, skip_serializing_if = "serde_yaml::Value::is_null")]
    pub licence: serde_yaml::Value,
    /// Ride-model parameters.
    pub ride: RideParams,
    /// Road-load parameters.
    pub road_load: RoadLoadParams,
    /// What the test mass is made of (without it, the mass is fixed: the ride section's masses).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<VehicleMass>,
}

impl Vehicle {
    /// Total mass: sprung mass plus four wheels, kg (docs/MODEL.md §2.3: one mass serves ride and powertrain).
    pub fn total_mass_kg(&self) -> f64 {
        let r = &self.ride;
        r.sprung_mass_kg + 2.0 * (r.unsprung_mass_front_kg + r.unsprung_mass_rear_kg)
    }

    /// How the test mass is found: the `mass:` section's mode, [`MassMode::Fixed`] without one.
    pub fn mass_mode(&self) -> MassMode {
        self.mass.as_ref().map_or(MassMode::Fixed, |m| m.mode)
    }

    /// The same vehicle at the test mass `test_mass_kg` (> 0): the unsprung masses kept, the rest sprung,
    /// added (or taken) at the CG, so the CG's position stays and the body's radii of gyration are kept
    /// (roll and pitch inertias × the sprung-mass ratio). `Invalid` at `mass` if less than 50 kg would be
    /// left sprung (the floor of [`Vehicle::validate`]).
    pub fn with_test_mass(&self, test_mass_kg: f64) -> Result<Vehicle, Invalid> {
        let r = &self.ride;
        let unsprung_kg = 2.0 * (r.unsprung_mass_front_kg + r.unsprung_mass_rear_kg);
        let sprung_kg = test_mass_kg - unsprung_kg;
        if !(SPRUNG_MASS_MIN_KG..=SPRUNG_MASS_MAX_KG).contains(&sprung_kg) {
            return Err(Invalid::new(
                "mass",
                format!(
                    "the test mass built from the parts, {} kg, less the four wheels' unsprung {} kg \
                     leaves {} kg sprung; it must be in [{SPRUNG_MASS_MIN_KG}, {SPRUNG_MASS_MAX_KG}] kg",
                    check::sig(test_mass_kg),
                    check::sig(unsprung_kg),
                    check::sig(sprung_kg)
                ),
            ));
        }
        let ratio = sprung_kg / r.sprung_mass_kg;
        let mut v = self.clone();
        v.ride.sprung_mass_kg = sprung_kg;
        v.ride.roll_inertia_kg_m2 *= ratio;
        v.ride.pitch_inertia_kg_m2 *= ratio;
        Ok(v)
    }

    /// Wheelbase, m.
    pub fn wheelbase_m(&self) -> f64 {
        self.ride.cg_to_front_axle_m + self.ride.cg_to_rear_axle_m
    }

    /// Range checks of every parameter; `Invalid.field` is relative to the vehicle (e.g. `ride.sprung_mass_kg`).
    pub fn validate(&self) -> Result<(), Invalid> {
        if self.version != 1 {
            return Err(Invalid::new(
                "version",
                format!("must be 1, got {}", self.version),
            ));
        }
        if let Some(m) = &self.mass {
            m.validate().map_err(|e| e.within("mass"))?;
        }
        let r = &self.ride;
        // Floors keep the model a road vehicle's (a 5-nanogram car passed every PNGV target with an
        // 11 111 % grade): the lightest four-wheeled road vehicles (quadricycles) carry some 200 kg of
        // body and driver, so 50 kg of sprung mass and 1 kg per wheel are far below any real car and
        // far above the nonsense. Upper limits keep the eigen-analysis and the step check meaningful.
        let floored = [
            (
                "sprung_mass_kg",
                r.sprung_mass_kg,
                SPRUNG_MASS_MIN_KG,
                SPRUNG_MASS_MAX_KG,
                "kg",
            ),
            (
                "roll_inertia_kg_m2",
                r.roll_inertia_kg_m2,
                1.0,
                1e6,
                "kg m^2",
            ),
            (
                "pitch_inertia_kg_m2",
                r.pitch_inertia_kg_m2,
                1.0,
                1e6,
                "kg m^2",
            ),
            (
                "unsprung_mass_front_kg",
                r.unsprung_mass_front_kg,
                1.0,
                1e4,
                "kg",
            ),
            (
                "unsprung_mass_rear_kg",
                r.unsprung_mass_rear_kg,
                1.0,
                1e4,
                "kg",
            ),
        ];
        for (f, v, lo, hi, u) in floored {
            check::in_range(f, v, lo, hi, u).map_err(|e| e.within("ride"))?;
        }
        let bounded = [
            (
                "tyre_stiffness_front_n_per_m",
                r.tyre_stiffness_front_n_per_m,
                1e8,
                "N/m",
            ),
            (
                "tyre_stiffness_rear_n_per_m",
                r.tyre_stiffness_rear_n_per_m,
                1e8,
                "N/m",
            ),
            (
                "spring_stiffness_front_n_per_m",
                r.spring_stiffness_front_n_per_m,
                1e8,
                "N/m",
            ),
            (
                "spring_stiffness_rear_n_per_m",
                r.spring_stiffness_rear_n_per_m,
                1e8,
                "N/m",
            ),
            ("cg_to_front_axle_m", r.cg_to_front_axle_m, 20.0, "m"),
            ("cg_to_rear_axle_m", r.cg_to_rear_axle_m, 20.0, "m"),
            ("track_width_m", r.track_width_m, 10.0, "m"),
        ];
        for (f, v, hi, u) in bounded {
            check::in_range_open_low(f, v, 0.0, hi, u).map_err(|e| e.within("ride"))?;
        }
        check::in_range(
            "damper_front_n_s_per_m",
            r.damper_front_n_s_per_m,
            0.0,
            1e6,
            "N s/m",
        )
        .map_err(|e| e.within("ride"))?;
        check::in_range(
            "damper_rear_n_s_per_m",
            r.damper_rear_n_s_per_m,
            0.0,
            1e6,
            "N s/m",
        )
        .map_err(|e| e.within("ride"))?;
        let l = &self.road_load;
        // A flat plate square to the flow has a drag coefficient near 1.2; 2 bounds any road vehicle's.
        // The largest road vehicles' frontal areas are some 10 m²; air at sea level is 1.2 kg/m³ and
        // at -40 °C 1.5 kg/m³. Zero is allowed for each (no aerodynamic drag).
        check::in_range("drag_coefficient", l.drag_coefficient, 0.0, 2.0, "")
            .map_err(|e| e.within("road_load"))?;
        check::in_range("frontal_area_m2", l.frontal_area_m2, 0.0, 20.0, "m^2")
            .map_err(|e| e.within("road_load"))?;
        check::in_range(
            "air_density_kg_per_m3",
            l.air_density_kg_per_m3,
            0.0,
            2.0,
            "kg/m^3",
        )
        .map_err(|e| e.within("road_load"))?;
        check::positive("wheel_radius_m", l.wheel_radius_m, "m")
            .map_err(|e| e.within("road_load"))?;
        check::in_range(
            "rolling_resistance_coefficient",
            l.rolling_resistance_coefficient,
            0.0,
            0.1,
            "",
        )
        .map_err(|e| e.within("road_load"))?;
        check::non_negative("wheel_inertia_kg_m2", l.wheel_inertia_kg_m2, "kg m^2")
            .map_err(|e| e.within("road_load"))?;
        check::in_range("gravity_m_per_s2", l.gravity_m_per_s2, 1.0, 30.0, "m/s^2")
            .map_err(|e| e.within("road_load"))?;
        Ok(())
    }
}
