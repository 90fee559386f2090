//! The engine map file as written ([`RawEngineMap`] and its parts), and the checks and derivations of its
//! fields that [`super::map::EngineMap::new`] applies: the brake-specific and rate map pairs, the thermal
//! and exhaust data, the exhaust temperature map.

use serde::{Deserialize, Serialize};

use crate::check;
use crate::error::Invalid;
use crate::map_file::{self, check_grid, MapHeader};
use crate::numerics::table::Table2;

/// ADVISOR's brake-specific → rate conversion at one grid point: `g_per_kwh × (T·ω / 1000) / 3600`, g/s.
///
/// Written in the same operation order as ADVISOR (`fc_map_kW = T.*w/1000; map_gpkWh.*fc_map_kW/3600`) and
/// `maps/convert_advisor_components.py`, so the stored g/s maps are reproduced bit for bit.
pub fn g_per_kwh_to_g_per_s(g_per_kwh: f64, speed_rad_per_s: f64, torque_n_m: f64) -> f64 {
    g_per_kwh * (torque_n_m * speed_rad_per_s / 1000.0) / 3600.0
}

/// Relative tolerance between a stored g/s map and its g/kWh map.
const RATE_MAP_RELATIVE_TOLERANCE: f64 = 1e-6;

/// ADVISOR's mass model: mass per kW of peak power (1994 OTA report, Table 3), multiplied by the engine's
/// peak power in kW.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineMassModel {
    /// Bare engine, kg per kW (≥ 0).
    pub base_engine_kg_per_kw: f64,
    /// Engine accessories, kg per kW (≥ 0).
    pub accessories_kg_per_kw: f64,
    /// Fuel and tank, kg per kW (≥ 0).
    pub fuel_and_tank_kg_per_kw: f64,
}

/// Thermal data of ADVISOR's lumped engine thermal model (values reached through a validated
/// [`super::map::EngineMap`] have been checked).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineThermal {
    /// Thermostat opening temperature, °C.
    pub thermostat_c: f64,
    /// Specific heat of the engine material, J/(kg·K) (> 0).
    pub engine_specific_heat_j_per_kg_k: f64,
    /// Specific heat of the hood, J/(kg·K) (> 0).
    pub hood_specific_heat_j_per_kg_k: f64,
    /// Hood surface area, m² (≥ 0).
    pub hood_surface_area_m2: f64,
    /// Emissivity of the engine surface, in [0, 1].
    pub engine_emissivity: f64,
    /// Emissivity of the hood, in [0, 1].
    pub hood_emissivity: f64,
    /// Air flow through the cabin heater, kg/s (≥ 0).
    pub heater_air_flow_kg_per_s: f64,
    /// Cabin heater heat-exchanger effectiveness, in [0, 1].
    pub cabin_heater_effectiveness: f64,
    /// Conductance cylinder → engine interior, W/K (≥ 0).
    pub cylinder_to_interior_conductance_w_per_k: f64,
    /// Conductance engine interior → exterior, W/K (≥ 0).
    pub interior_to_exterior_conductance_w_per_k: f64,
    /// Conductance engine → engine compartment, W/K (≥ 0).
    pub engine_to_compartment_conductance_w_per_k: f64,
    /// Exterior surface area coefficient `c` in `A = c · (P_max / 100 kW)^e`, m² (≥ 0).
    pub exterior_area_coefficient_m2: f64,
    /// Exponent `e` of the exterior surface area law (finite).
    pub exterior_area_exponent: f64,
}

/// Inputs of ADVISOR's engine-out exhaust temperature map (see [`super::map::EngineMap::exhaust_temperature_c`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineExhaust {
    /// Share of the waste heat leaving with the exhaust at the map's lowest speed, in [0, 1].
    pub waste_heat_to_exhaust_fraction_at_speed_min: f64,
    /// Share of the waste heat leaving with the exhaust at the map's highest speed, in [0, 1]
    /// (linear in speed in between).
    pub waste_heat_to_exhaust_fraction_at_speed_max: f64,
    /// Air/fuel mass ratio (> 0): exhaust flow = fuel flow × (1 + ratio).
    pub air_fuel_ratio: f64,
    /// Specific heat of the exhaust gas, J/(kg·K) (> 0).
    pub exhaust_gas_specific_heat_j_per_kg_k: f64,
    /// Ambient temperature of the engine test, °C (the exhaust temperature is ambient + rise).
    pub test_ambient_c: f64,
}

/// An engine map file as written, not yet checked (the raw twin of [`super::map::EngineMap`]).
///
/// Maps are rows = `speed_rad_per_s`, columns = `torque_n_m`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEngineMap {
    /// The header every map file shares (version, name, description, provenance).
    #[serde(flatten)]
    pub header: MapHeader,
    /// Speed axis, rad/s, strictly increasing, ≥ 0.
    pub speed_rad_per_s: Vec<f64>,
    /// Torque axis, N·m, strictly increasing, ≥ 0.
    pub torque_n_m: Vec<f64>,
    /// Brake-specific fuel consumption, g/kWh (> 0).
    pub fuel_g_per_kwh: Vec<Vec<f64>>,
    /// Brake-specific engine-out HC, g/kWh (≥ 0).
    pub hc_g_per_kwh: Vec<Vec<f64>>,
    /// Brake-specific engine-out CO, g/kWh (≥ 0).
    pub co_g_per_kwh: Vec<Vec<f64>>,
    /// Brake-specific engine-out NOx, g/kWh (≥ 0).
    pub nox_g_per_kwh: Vec<Vec<f64>>,
    /// Fuel rate, g/s; derived from `fuel_g_per_kwh` if omitted, else checked against it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fuel_g_per_s: Option<Vec<Vec<f64>>>,
    /// Engine-out HC rate, g/s (as `fuel_g_per_s`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hc_g_per_s: Option<Vec<Vec<f64>>>,
    /// Engine-out CO rate, g/s (as `fuel_g_per_s`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub co_g_per_s: Option<Vec<Vec<f64>>>,
    /// Engine-out NOx rate, g/s (as `fuel_g_per_s`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nox_g_per_s: Option<Vec<Vec<f64>>>,
    /// Wide-open-throttle torque at each speed of the axis, N·m (> 0, ≤ the largest torque breakpoint).
    pub torque_max_n_m: Vec<f64>,
    /// Closed-throttle (motoring) torque at each speed of the axis, N·m (≤ 0).
    pub closed_throttle_torque_n_m: Vec<f64>,
    /// Rotating inertia, kg·m² (≥ 0).
    pub inertia_kg_m2: f64,
    /// Displacement, litres (> 0).
    pub displacement_l: f64,
    /// Fuel lower heating value, J/g (> 0).
    pub fuel_lower_heating_value_j_per_g: f64,
    /// Fuel density, g/L (> 0).
    pub fuel_density_g_per_l: f64,
    /// Mass model.
    pub mass: EngineMassModel,
    /// Thermal data.
    pub thermal: EngineThermal,
    /// Exhaust temperature model inputs.
    pub exhaust: EngineExhaust,
}

/// The brake-specific map `g_per_kwh_field` and its rate map (given and checked, or derived).
pub(super) fn map_pair(
    speed: &[f64],
    torque: &[f64],
    g_per_kwh_field: &str,
    g_per_kwh: Vec<Vec<f64>>,
    g_per_s_field: &str,
    g_per_s: Option<Vec<Vec<f64>>>,
    strictly_positive: bool,
) -> Result<(Table2, Table2), Invalid> {
    let bs = map_file::grid(
        "speed_rad_per_s",
        speed,
        "torque_n_m",
        torque,
        g_per_kwh_field,
        g_per_kwh,
    )?;
    check_grid(g_per_kwh_field, &bs, |f, v| {
        if strictly_positive {
            check::positive(f, v, "g/kWh")
        } else {
            check::non_negative(f, v, "g/kWh")
        }
    })?;
    let derived = map_file::derived_grid(g_per_s_field, &bs, |i, j| {
        g_per_kwh_to_g_per_s(bs.at(i, j), speed[i], torque[j])
    })?;
    let Some(given) = g_per_s else {
        return Ok((bs, derived));
    };
    let given = map_file::grid(
        "speed_rad_per_s",
        speed,
        "torque_n_m",
        torque,
        g_per_s_field,
        given,
    )?;
    for i in 0..speed.len() {
        for j in 0..torque.len() {
            let (g, d) = (given.at(i, j), derived.at(i, j));
            if (g - d).abs() > RATE_MAP_RELATIVE_TOLERANCE * d.abs() + 1e-15 {
                return Err(Invalid::new(
                    format!("{g_per_s_field}[{i}][{j}]"),
                    format!(
                        "must equal {g_per_kwh_field}[{i}][{j}] × (T·ω/1000) / 3600 = {d} g/s \
                         (within {RATE_MAP_RELATIVE_TOLERANCE} relative), got {g}; \
                         omit {g_per_s_field} to have it derived"
                    ),
                ));
            }
        }
    }
    Ok((bs, given))
}

pub(super) fn check_thermal(t: &EngineThermal) -> Result<(), Invalid> {
    let w = |e: Invalid| e.within("thermal");
    check::finite("thermostat_c", t.thermostat_c, "°C").map_err(w)?;
    check::positive(
        "engine_specific_heat_j_per_kg_k",
        t.engine_specific_heat_j_per_kg_k,
        "J/(kg K)",
    )
    .map_err(w)?;
    check::positive(
        "hood_specific_heat_j_per_kg_k",
        t.hood_specific_heat_j_per_kg_k,
        "J/(kg K)",
    )
    .map_err(w)?;
    check::non_negative("hood_surface_area_m2", t.hood_surface_area_m2, "m²").map_err(w)?;
    check::in_range("engine_emissivity", t.engine_emissivity, 0.0, 1.0, "").map_err(w)?;
    check::in_range("hood_emissivity", t.hood_emissivity, 0.0, 1.0, "").map_err(w)?;
    check::non_negative(
        "heater_air_flow_kg_per_s",
        t.heater_air_flow_kg_per_s,
        "kg/s",
    )
    .map_err(w)?;
    check::in_range(
        "cabin_heater_effectiveness",
        t.cabin_heater_effectiveness,
        0.0,
        1.0,
        "",
    )
    .map_err(w)?;
    for (f, v) in [
        (
            "cylinder_to_interior_conductance_w_per_k",
            t.cylinder_to_interior_conductance_w_per_k,
        ),
        (
            "interior_to_exterior_conductance_w_per_k",
            t.interior_to_exterior_conductance_w_per_k,
        ),
        (
            "engine_to_compartment_conductance_w_per_k",
            t.engine_to_compartment_conductance_w_per_k,
        ),
    ] {
        check::non_negative(f, v, "W/K").map_err(w)?;
    }
    check::non_negative(
        "exterior_area_coefficient_m2",
        t.exterior_area_coefficient_m2,
        "m²",
    )
    .map_err(w)?;
    check::finite("exterior_area_exponent", t.exterior_area_exponent, "").map_err(w)
}

pub(super) fn check_exhaust(x: &EngineExhaust) -> Result<(), Invalid> {
    let w = |e: Invalid| e.within("exhaust");
    check::in_range(
        "waste_heat_to_exhaust_fraction_at_speed_min",
        x.waste_heat_to_exhaust_fraction_at_speed_min,
        0.0,
        1.0,
        "",
    )
    .map_err(w)?;
    check::in_range(
        "waste_heat_to_exhaust_fraction_at_speed_max",
        x.waste_heat_to_exhaust_fraction_at_speed_max,
        0.0,
        1.0,
        "",
    )
    .map_err(w)?;
    check::positive("air_fuel_ratio", x.air_fuel_ratio, "").map_err(w)?;
    check::positive(
        "exhaust_gas_specific_heat_j_per_kg_k",
        x.exhaust_gas_specific_heat_j_per_kg_k,
        "J/(kg K)",
    )
    .map_err(w)?;
    check::finite("test_ambient_c", x.test_ambient_c, "°C").map_err(w)
}

/// ADVISOR's engine-out exhaust temperature map at the grid points of `fuel` (g/s).
pub(super) fn exhaust_temperature_grid(
    fuel: &Table2,
    lhv_j_per_g: f64,
    x: &EngineExhaust,
) -> Result<Table2, Invalid> {
    let speed = fuel.x();
    let torque = fuel.y();
    let (w_lo, w_hi) = (speed[0], speed[speed.len() - 1]);
    map_file::derived_grid("exhaust_temperature_c", fuel, |i, j| {
        let w = speed[i];
        let share = x.waste_heat_to_exhaust_fraction_at_speed_min
            + (x.waste_heat_to_exhaust_fraction_at_speed_max
                - x.waste_heat_to_exhaust_fraction_at_speed_min)
                * (w - w_lo)
                / (w_hi - w_lo);
        let f = fuel.at(i, j);
        let flow_heat_capacity_w_per_k =
            f * (1.0 + x.air_fuel_ratio) * x.exhaust_gas_specific_heat_j_per_kg_k / 1000.0;
        if flow_heat_capacity_w_per_k > 0.0 {
            (f * lhv_j_per_g - torque[j] * w) * share / flow_heat_capacity_w_per_k
                + x.test_ambient_c
        } else {
            x.test_ambient_c
        }
    })
}
