//! Engine (fuel converter) maps: fuel and engine-out HC/CO/NOx over a speed × torque grid, the torque limits,
//! and the mass, thermal and exhaust data ADVISOR keeps with them.
//!
//! # Brake-specific and rate maps
//! A file stores the brake-specific maps in g/kWh (`fuel_g_per_kwh`, ...; the form ADVISOR stores and the
//! HEV optimiser's Eq. (6) needs) and, optionally, the rate maps in g/s (`fuel_g_per_s`, ...). The rate at
//! each grid point is ADVISOR's conversion [`g_per_kwh_to_g_per_s`]: g/s = g/kWh × (T·ω/1000 kW) / 3600.
//! When a g/s map is given it must agree with its g/kWh map to 1e-6 (relative); when omitted it is derived.
//! Lookups between grid points are bilinear in each map separately, so `fuel_g_per_s(ω, T)` and
//! `fuel_g_per_kwh(ω, T) × T·ω / 3.6e6` agree at grid points only.
//!
//! # Outside the grid
//! All lookups hold the edge value outside the grid (no extrapolation). `FC_SI41_emis` has no zero-torque
//! column (its lowest torque is 6.8 N·m) and its lowest speed, 104.5 rad/s, is above an 84 rad/s idle: a
//! lookup at idle or at zero torque returns the value at the nearest grid edge. What the engine burns at zero
//! or negative torque (fuel cut-off, idle fuel) is the simulation's decision, not the map's.
//!
//! # Scaling
//! [`EngineMap::scaled_by_torque`] scales the torque axis, both torque curves and the inertia by one factor
//! at the same speeds (ADVISOR's `fc_trq_scale`; ADVISOR's inertia is `0.1 · fc_pwr_scale`), and the
//! displacement with them (ashev's choice, for a consistent closed-throttle correlation); the g/kWh maps
//! are unchanged at the scaled torques, so the g/s maps scale by the same factor. Mass and exterior area
//! follow from the new peak power through their laws. [`EngineMap::scaled_to_max_power`] picks
//! the factor that gives a target peak power.

use serde::{Deserialize, Serialize};

use crate::check;
use crate::error::Invalid;
use crate::map_file::{self, check_each, check_grid, MapInfo, Source};
use crate::numerics::table::{Table1, Table2};
use crate::powertrain::engine::species::Species;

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
/// [`EngineMap`] have been checked).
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

/// Inputs of ADVISOR's engine-out exhaust temperature map (see [`EngineMap::exhaust_temperature_c`]).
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

/// An engine map file as written, not yet checked (the raw twin of [`EngineMap`]).
///
/// Maps are rows = `speed_rad_per_s`, columns = `torque_n_m`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEngineMap {
    /// File format version, must be 1.
    pub version: u32,
    /// Map name.
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Provenance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<Source>,
    /// Licence notice of the data, verbatim.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub licence: Option<String>,
    /// Notes on conversions and choices.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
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

/// A validated engine map. Built by [`EngineMap::new`] or deserialised from a map file
/// (see [`crate::map_file::engine`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawEngineMap", into = "RawEngineMap")]
pub struct EngineMap {
    info: MapInfo,
    fuel_g_per_kwh: Table2,
    fuel_g_per_s: Table2,
    emissions_g_per_kwh: [Table2; 3],
    emissions_g_per_s: [Table2; 3],
    exhaust_temperature_c: Table2,
    torque_max_n_m: Table1,
    closed_throttle_torque_n_m: Table1,
    /// The two torque curves share their speed axis (one search serves both).
    limits_share_axis: bool,
    inertia_kg_m2: f64,
    displacement_l: f64,
    fuel_lower_heating_value_j_per_g: f64,
    fuel_density_g_per_l: f64,
    mass: EngineMassModel,
    thermal: EngineThermal,
    exhaust: EngineExhaust,
}

crate::map_file::component_map!(EngineMap, RawEngineMap, Engine);

/// The brake-specific map `g_per_kwh_field` and its rate map (given and checked, or derived).
fn map_pair(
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

fn check_thermal(t: &EngineThermal) -> Result<(), Invalid> {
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

fn check_exhaust(x: &EngineExhaust) -> Result<(), Invalid> {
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

impl EngineMap {
    /// Check a raw engine map and build the validated one (derives missing g/s maps and the exhaust
    /// temperature map). Errors name the field with its index, e.g. `fuel_g_per_kwh[3][4]`.
    pub fn new(raw: RawEngineMap) -> Result<Self, Invalid> {
        let info = MapInfo::new(
            raw.version,
            raw.name,
            raw.description,
            raw.source,
            raw.licence,
            raw.notes,
        )?;
        let speed = raw.speed_rad_per_s;
        let torque = raw.torque_n_m;
        let (fuel_bs, fuel_rate) = map_pair(
            &speed,
            &torque,
            "fuel_g_per_kwh",
            raw.fuel_g_per_kwh,
            "fuel_g_per_s",
            raw.fuel_g_per_s,
            true,
        )?;
        // Axes are checked by the first map; now their ranges.
        check_each("speed_rad_per_s", &speed, |f, v| {
            check::non_negative(f, v, "rad/s")
        })?;
        check_each("torque_n_m", &torque, |f, v| {
            check::non_negative(f, v, "N·m")
        })?;
        let (hc_bs, hc_rate) = map_pair(
            &speed,
            &torque,
            "hc_g_per_kwh",
            raw.hc_g_per_kwh,
            "hc_g_per_s",
            raw.hc_g_per_s,
            false,
        )?;
        let (co_bs, co_rate) = map_pair(
            &speed,
            &torque,
            "co_g_per_kwh",
            raw.co_g_per_kwh,
            "co_g_per_s",
            raw.co_g_per_s,
            false,
        )?;
        let (nox_bs, nox_rate) = map_pair(
            &speed,
            &torque,
            "nox_g_per_kwh",
            raw.nox_g_per_kwh,
            "nox_g_per_s",
            raw.nox_g_per_s,
            false,
        )?;

        let torque_top = torque[torque.len() - 1];
        let torque_max_n_m = map_file::curve(
            "speed_rad_per_s",
            &speed,
            "torque_max_n_m",
            raw.torque_max_n_m,
        )?;
        check_each("torque_max_n_m", torque_max_n_m.y(), |f, v| {
            check::in_range_open_low(f, v, 0.0, torque_top, "N·m (up to the largest torque_n_m)")
        })?;
        let closed_throttle_torque_n_m = map_file::curve(
            "speed_rad_per_s",
            &speed,
            "closed_throttle_torque_n_m",
            raw.closed_throttle_torque_n_m,
        )?;
        check_each(
            "closed_throttle_torque_n_m",
            closed_throttle_torque_n_m.y(),
            |f, v| map_file::non_positive(f, v, "N·m"),
        )?;

        check::non_negative("inertia_kg_m2", raw.inertia_kg_m2, "kg·m²")?;
        check::positive("displacement_l", raw.displacement_l, "L")?;
        check::positive(
            "fuel_lower_heating_value_j_per_g",
            raw.fuel_lower_heating_value_j_per_g,
            "J/g",
        )?;
        check::positive("fuel_density_g_per_l", raw.fuel_density_g_per_l, "g/L")?;
        for (f, v) in [
            ("base_engine_kg_per_kw", raw.mass.base_engine_kg_per_kw),
            ("accessories_kg_per_kw", raw.mass.accessories_kg_per_kw),
            ("fuel_and_tank_kg_per_kw", raw.mass.fuel_and_tank_kg_per_kw),
        ] {
            check::non_negative(f, v, "kg/kW").map_err(|e| e.within("mass"))?;
        }
        check_thermal(&raw.thermal)?;
        check_exhaust(&raw.exhaust)?;

        let exhaust_temperature_c = exhaust_temperature_grid(
            &fuel_rate,
            raw.fuel_lower_heating_value_j_per_g,
            &raw.exhaust,
        )?;

        let limits_share_axis = torque_max_n_m.same_axis(&closed_throttle_torque_n_m);
        Ok(Self {
            limits_share_axis,
            info,
            fuel_g_per_kwh: fuel_bs,
            fuel_g_per_s: fuel_rate,
            emissions_g_per_kwh: [hc_bs, co_bs, nox_bs],
            emissions_g_per_s: [hc_rate, co_rate, nox_rate],
            exhaust_temperature_c,
            torque_max_n_m,
            closed_throttle_torque_n_m,
            inertia_kg_m2: raw.inertia_kg_m2,
            displacement_l: raw.displacement_l,
            fuel_lower_heating_value_j_per_g: raw.fuel_lower_heating_value_j_per_g,
            fuel_density_g_per_l: raw.fuel_density_g_per_l,
            mass: raw.mass,
            thermal: raw.thermal,
            exhaust: raw.exhaust,
        })
    }

    /// The file form of this map, with the g/s maps written out.
    pub fn to_raw(&self) -> RawEngineMap {
        let i = &self.info;
        let [hc, co, nox] = &self.emissions_g_per_kwh;
        let [hc_s, co_s, nox_s] = &self.emissions_g_per_s;
        RawEngineMap {
            version: map_file::FORMAT_VERSION,
            name: i.name.clone(),
            description: i.description.clone(),
            source: i.source.clone(),
            licence: i.licence.clone(),
            notes: i.notes.clone(),
            speed_rad_per_s: self.speed_axis_rad_per_s().to_vec(),
            torque_n_m: self.torque_axis_n_m().to_vec(),
            fuel_g_per_kwh: map_file::rows(&self.fuel_g_per_kwh),
            hc_g_per_kwh: map_file::rows(hc),
            co_g_per_kwh: map_file::rows(co),
            nox_g_per_kwh: map_file::rows(nox),
            fuel_g_per_s: Some(map_file::rows(&self.fuel_g_per_s)),
            hc_g_per_s: Some(map_file::rows(hc_s)),
            co_g_per_s: Some(map_file::rows(co_s)),
            nox_g_per_s: Some(map_file::rows(nox_s)),
            torque_max_n_m: self.torque_max_n_m.y().to_vec(),
            closed_throttle_torque_n_m: self.closed_throttle_torque_n_m.y().to_vec(),
            inertia_kg_m2: self.inertia_kg_m2,
            displacement_l: self.displacement_l,
            fuel_lower_heating_value_j_per_g: self.fuel_lower_heating_value_j_per_g,
            fuel_density_g_per_l: self.fuel_density_g_per_l,
            mass: self.mass.clone(),
            thermal: self.thermal.clone(),
            exhaust: self.exhaust.clone(),
        }
    }

    /// Name, description and provenance.
    pub fn info(&self) -> &MapInfo {
        &self.info
    }

    /// Speed breakpoints of the maps, rad/s.
    pub fn speed_axis_rad_per_s(&self) -> &[f64] {
        self.fuel_g_per_s.x()
    }

    /// Torque breakpoints of the maps, N·m.
    pub fn torque_axis_n_m(&self) -> &[f64] {
        self.fuel_g_per_s.y()
    }

    /// Lowest speed of the maps, rad/s.
    pub fn speed_min_rad_per_s(&self) -> f64 {
        self.speed_axis_rad_per_s()[0]
    }

    /// Highest speed of the maps, rad/s.
    pub fn speed_max_rad_per_s(&self) -> f64 {
        let s = self.speed_axis_rad_per_s();
        s[s.len() - 1]
    }

    /// Fuel rate at `(speed, torque)`, g/s: bilinear in the g/s map, edge value outside it.
    pub fn fuel_g_per_s(&self, speed_rad_per_s: f64, torque_n_m: f64) -> f64 {
        self.fuel_g_per_s.eval(speed_rad_per_s, torque_n_m)
    }

    /// Brake-specific fuel consumption at `(speed, torque)`, g/kWh: bilinear in the g/kWh map.
    pub fn fuel_g_per_kwh(&self, speed_rad_per_s: f64, torque_n_m: f64) -> f64 {
        self.fuel_g_per_kwh.eval(speed_rad_per_s, torque_n_m)
    }

    /// Engine-out rate of `species` at `(speed, torque)`, g/s (bilinear, edge value outside).
    pub fn emission_g_per_s(&self, species: Species, speed_rad_per_s: f64, torque_n_m: f64) -> f64 {
        self.emissions_g_per_s[species.index()].eval(speed_rad_per_s, torque_n_m)
    }

    /// Brake-specific engine-out `species` at `(speed, torque)`, g/kWh (bilinear, edge value outside).
    pub fn emission_g_per_kwh(
        &self,
        species: Species,
        speed_rad_per_s: f64,
        torque_n_m: f64,
    ) -> f64 {
        self.emissions_g_per_kwh[species.index()].eval(speed_rad_per_s, torque_n_m)
    }

    /// Brake thermal efficiency at `(speed, torque)`: `3.6e6 / (g/kWh × LHV)`, from the g/kWh map.
    pub fn brake_efficiency(&self, speed_rad_per_s: f64, torque_n_m: f64) -> f64 {
        3.6e6
            / (self.fuel_g_per_kwh(speed_rad_per_s, torque_n_m)
                * self.fuel_lower_heating_value_j_per_g)
    }

    /// The fuel rate map, g/s (rows speed, columns torque).
    pub fn fuel_map_g_per_s(&self) -> &Table2 {
        &self.fuel_g_per_s
    }

    /// The brake-specific fuel map, g/kWh.
    pub fn fuel_map_g_per_kwh(&self) -> &Table2 {
        &self.fuel_g_per_kwh
    }

    /// The engine-out rate map of `species`, g/s.
    pub fn emission_map_g_per_s(&self, species: Species) -> &Table2 {
        &self.emissions_g_per_s[species.index()]
    }

    /// The brake-specific engine-out map of `species`, g/kWh.
    pub fn emission_map_g_per_kwh(&self, species: Species) -> &Table2 {
        &self.emissions_g_per_kwh[species.index()]
    }

    /// Wide-open-throttle torque at `speed`, N·m (linear in speed, edge value outside the axis).
    pub fn torque_max_n_m(&self, speed_rad_per_s: f64) -> f64 {
        self.torque_max_n_m.eval(speed_rad_per_s)
    }

    /// (closed-throttle torque, wide-open-throttle torque) at `speed`, N·m: the same values as
    /// [`EngineMap::closed_throttle_torque_n_m`] and [`EngineMap::torque_max_n_m`], for one search of the
    /// speed axis when the two curves share it.
    #[inline]
    pub fn torque_range_n_m(&self, speed_rad_per_s: f64) -> (f64, f64) {
        let (lo, hi) = (&self.closed_throttle_torque_n_m, &self.torque_max_n_m);
        if self.limits_share_axis {
            let c = hi.locate(speed_rad_per_s);
            (lo.eval_at(c), hi.eval_at(c))
        } else {
            (lo.eval(speed_rad_per_s), hi.eval(speed_rad_per_s))
        }
    }

    /// Closed-throttle (motoring) torque at `speed`, N·m, ≤ 0 (linear in speed, edge value outside).
    pub fn closed_throttle_torque_n_m(&self, speed_rad_per_s: f64) -> f64 {
        self.closed_throttle_torque_n_m.eval(speed_rad_per_s)
    }

    /// The wide-open-throttle curve, N·m over rad/s.
    pub fn torque_max_curve(&self) -> &Table1 {
        &self.torque_max_n_m
    }

    /// The closed-throttle curve, N·m over rad/s.
    pub fn closed_throttle_curve(&self) -> &Table1 {
        &self.closed_throttle_torque_n_m
    }

    /// Peak power, W: the largest `ω · T_max(ω)` over the speed breakpoints (ADVISOR's `fc_max_pwr`).
    pub fn max_power_w(&self) -> f64 {
        let t = &self.torque_max_n_m;
        t.x()
            .iter()
            .zip(t.y())
            .map(|(w, tq)| w * tq)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Exhaust mass flow at `(speed, torque)`, g/s: fuel rate × (1 + air/fuel ratio).
    pub fn exhaust_mass_flow_g_per_s(&self, speed_rad_per_s: f64, torque_n_m: f64) -> f64 {
        self.fuel_g_per_s(speed_rad_per_s, torque_n_m) * (1.0 + self.exhaust.air_fuel_ratio)
    }

    /// Warm engine-out exhaust temperature at `(speed, torque)`, °C: bilinear in ADVISOR's `fc_extmp_map`,
    /// computed at each grid point as `f(ω)·(fuel·LHV − T·ω) / (fuel·(1 + AFR)·c_p/1000) + T_ambient,test`
    /// with `f` the waste-heat share, linear in speed between the map's lowest and highest speed. Where the
    /// fuel rate is zero (a zero-torque or zero-speed grid point) the test ambient is used.
    pub fn exhaust_temperature_c(&self, speed_rad_per_s: f64, torque_n_m: f64) -> f64 {
        self.exhaust_temperature_c.eval(speed_rad_per_s, torque_n_m)
    }

    /// The exhaust temperature map, °C.
    pub fn exhaust_temperature_map_c(&self) -> &Table2 {
        &self.exhaust_temperature_c
    }

    /// Rotating inertia, kg·m².
    pub fn inertia_kg_m2(&self) -> f64 {
        self.inertia_kg_m2
    }

    /// Displacement, litres.
    pub fn displacement_l(&self) -> f64 {
        self.displacement_l
    }

    /// Fuel lower heating value, J/g.
    pub fn fuel_lower_heating_value_j_per_g(&self) -> f64 {
        self.fuel_lower_heating_value_j_per_g
    }

    /// Fuel density, g/L.
    pub fn fuel_density_g_per_l(&self) -> f64 {
        self.fuel_density_g_per_l
    }

    /// Mass model coefficients.
    pub fn mass_model(&self) -> &EngineMassModel {
        &self.mass
    }

    /// Engine mass including accessories, fuel and tank, kg: the mass model times the peak power in kW.
    pub fn mass_kg(&self) -> f64 {
        let m = &self.mass;
        (m.base_engine_kg_per_kw + m.accessories_kg_per_kw + m.fuel_and_tank_kg_per_kw)
            * self.max_power_w()
            / 1000.0
    }

    /// Bare engine mass (without accessories, fuel and tank), kg.
    pub fn base_mass_kg(&self) -> f64 {
        self.mass.base_engine_kg_per_kw * self.max_power_w() / 1000.0
    }

    /// Exterior surface area, m²: `c · (P_max / 100 kW)^e` (ADVISOR's `fc_ext_sarea`).
    pub fn exterior_surface_area_m2(&self) -> f64 {
        let t = &self.thermal;
        t.exterior_area_coefficient_m2
            * (self.max_power_w() / 100_000.0).powf(t.exterior_area_exponent)
    }

    /// Thermal data.
    pub fn thermal(&self) -> &EngineThermal {
        &self.thermal
    }

    /// Exhaust model inputs.
    pub fn exhaust(&self) -> &EngineExhaust {
        &self.exhaust
    }

    /// The same engine scaled by torque at the same speeds (ADVISOR's `fc_trq_scale`): torque axis, both
    /// torque curves, inertia and displacement × `factor`; g/kWh maps unchanged at the scaled torques, so
    /// g/s maps, peak power and mass × `factor`. `factor` must be finite and > 0.
    pub fn scaled_by_torque(&self, factor: f64) -> Result<Self, Invalid> {
        check::positive("torque_scale", factor, "")?;
        let mut raw = self.to_raw();
        raw.notes.push(format!(
            "scaled by torque: factor {factor} at the same speeds (peak power {:.1} W → {:.1} W)",
            self.max_power_w(),
            self.max_power_w() * factor
        ));
        raw.torque_n_m.iter_mut().for_each(|t| *t *= factor);
        raw.torque_max_n_m.iter_mut().for_each(|t| *t *= factor);
        raw.closed_throttle_torque_n_m
            .iter_mut()
            .for_each(|t| *t *= factor);
        raw.inertia_kg_m2 *= factor;
        raw.displacement_l *= factor;
        // Re-derived from the unchanged g/kWh maps at the scaled torques.
        raw.fuel_g_per_s = None;
        raw.hc_g_per_s = None;
        raw.co_g_per_s = None;
        raw.nox_g_per_s = None;
        EngineMap::new(raw)
    }

    /// The same engine scaled by torque so that its peak power ([`EngineMap::max_power_w`]) is
    /// `target_w` (> 0).
    pub fn scaled_to_max_power(&self, target_w: f64) -> Result<Self, Invalid> {
        check::positive("max_power_w", target_w, "W")?;
        self.scaled_by_torque(target_w / self.max_power_w())
    }
}

/// ADVISOR's engine-out exhaust temperature map at the grid points of `fuel` (g/s).
fn exhaust_temperature_grid(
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
