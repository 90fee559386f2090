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
use crate::map_file::{self, check_each, MapInfo};
use crate::numerics::table::{Table1, Table2};
use crate::powertrain::engine::raw_map::{
    check_exhaust, check_thermal, exhaust_temperature_grid, map_pair,
};
use crate::powertrain::engine::species::Species;

pub use crate::powertrain::engine::raw_map::{
    g_per_kwh_to_g_per_s, EngineExhaust, EngineMassModel, EngineThermal, RawEngineMap,
};

/// A validated engine map. Built by [`EngineMap::new`] or deserialised from a map file
/// (see [`crate::map_file::load`]).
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

impl EngineMap {
    /// Check a raw engine map and build the validated one (derives missing g/s maps and the exhaust
    /// temperature map). Errors name the field with its index, e.g. `fuel_g_per_kwh[3][4]`.
    pub fn new(raw: RawEngineMap) -> Result<Self, Invalid> {
        let info = MapInfo::from_header(raw.header)?;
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
        let [hc, co, nox] = &self.emissions_g_per_kwh;
        let [hc_s, co_s, nox_s] = &self.emissions_g_per_s;
        RawEngineMap {
            header: self.info.header(),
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
        raw.header.notes.push(format!(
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
