//! Battery data: one module's internal-resistance ("R-int") model against state of charge and temperature,
//! and a pack of identical modules in series.
//!
//! Tables are rows = temperature, columns = state of charge, as ADVISOR stores them (`ESS_PB25`'s three
//! temperature rows are identical, the dimension is kept so that other modules can use it). Lookups are
//! bilinear and hold the edge value outside the table.
//!
//! A pack ([`BatteryPack`]) follows ADVISOR's scaling: `n` modules in series and a capacity scale `c`
//! (parallel strings or bigger cells): open-circuit voltage and voltage limits × n, resistances × n / c,
//! capacity × c, mass × n · c.

use serde::{Deserialize, Serialize};

use crate::check;
use crate::error::Invalid;
use crate::map_file::{self, check_each, check_grid, MapHeader, MapInfo};
use crate::numerics::table::{Cell1, Table1, Table2};

/// Thermal data of one module (values reached through a validated [`BatteryModule`] have been checked).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BatteryThermal {
    /// Specific heat of the module, J/(kg·K) (> 0).
    pub specific_heat_j_per_kg_k: f64,
    /// Temperature at which the cooling fan starts, °C (finite).
    pub fan_on_temperature_c: f64,
    /// Module surface area, m² (≥ 0).
    pub surface_area_m2: f64,
    /// Cooling air flow per module, kg/s (≥ 0).
    pub air_flow_kg_per_s: f64,
    /// Cooling air flow area per module, m² (> 0).
    pub flow_area_m2: f64,
    /// Case wall thickness, m (≥ 0).
    pub case_thickness_m: f64,
    /// Case thermal conductivity, W/(m·K) (> 0).
    pub case_thermal_conductivity_w_per_m_k: f64,
}

/// A battery module file as written, not yet checked (the raw twin of [`BatteryModule`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawBatteryModule {
    /// The header every map file shares (version, name, description, provenance).
    #[serde(flatten)]
    pub header: MapHeader,
    /// State-of-charge axis, fraction, strictly increasing within [0, 1].
    pub soc: Vec<f64>,
    /// Temperature axis, °C, strictly increasing.
    pub temperature_c: Vec<f64>,
    /// Open-circuit voltage, V, `[temperature][soc]` (> 0).
    pub open_circuit_voltage_v: Vec<Vec<f64>>,
    /// Internal resistance when discharging, Ω, `[temperature][soc]` (> 0).
    pub resistance_discharge_ohm: Vec<Vec<f64>>,
    /// Internal resistance when charging, Ω, `[temperature][soc]` (> 0).
    pub resistance_charge_ohm: Vec<Vec<f64>>,
    /// Capacity at each temperature, A·h (> 0).
    pub capacity_ah: Vec<f64>,
    /// Coulombic efficiency on charge at each temperature, in (0, 1].
    pub coulombic_efficiency: Vec<f64>,
    /// Lowest allowed terminal voltage, V (> 0).
    pub voltage_min_v: f64,
    /// Highest allowed terminal voltage, V (> `voltage_min_v`).
    pub voltage_max_v: f64,
    /// Module mass, kg (> 0).
    pub mass_kg: f64,
    /// Thermal data.
    pub thermal: BatteryThermal,
}

/// A validated battery module. Built by [`BatteryModule::new`] or deserialised from a map file
/// (see [`crate::map_file::load`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawBatteryModule", into = "RawBatteryModule")]
pub struct BatteryModule {
    info: MapInfo,
    open_circuit_voltage_v: Table2,
    resistance_discharge_ohm: Table2,
    resistance_charge_ohm: Table2,
    capacity_ah: Table1,
    coulombic_efficiency: Table1,
    voltage_min_v: f64,
    voltage_max_v: f64,
    mass_kg: f64,
    thermal: BatteryThermal,
}

crate::map_file::component_map!(BatteryModule, RawBatteryModule, Battery);

impl BatteryModule {
    /// Check a raw module and build the validated one. Errors name the field with its index, e.g.
    /// `resistance_charge_ohm[1][4]`.
    pub fn new(raw: RawBatteryModule) -> Result<Self, Invalid> {
        let info = MapInfo::from_header(raw.header)?;
        let (t, s) = (&raw.temperature_c, &raw.soc);
        let table = |field: &str, z: Vec<Vec<f64>>, unit: &str| -> Result<Table2, Invalid> {
            let tab = map_file::grid("temperature_c", t, "soc", s, field, z)?;
            check_grid(field, &tab, |f, v| check::positive(f, v, unit))?;
            Ok(tab)
        };
        let open_circuit_voltage_v =
            table("open_circuit_voltage_v", raw.open_circuit_voltage_v, "V")?;
        check_each("soc", s, |f, v| check::in_range(f, v, 0.0, 1.0, ""))?;
        let resistance_discharge_ohm = table(
            "resistance_discharge_ohm",
            raw.resistance_discharge_ohm,
            "Ω",
        )?;
        let resistance_charge_ohm = table("resistance_charge_ohm", raw.resistance_charge_ohm, "Ω")?;
        let capacity_ah = map_file::curve("temperature_c", t, "capacity_ah", raw.capacity_ah)?;
        check_each("capacity_ah", capacity_ah.y(), |f, v| {
            check::positive(f, v, "A·h")
        })?;
        let coulombic_efficiency = map_file::curve(
            "temperature_c",
            t,
            "coulombic_efficiency",
            raw.coulombic_efficiency,
        )?;
        check_each("coulombic_efficiency", coulombic_efficiency.y(), |f, v| {
            check::in_range_open_low(f, v, 0.0, 1.0, "")
        })?;
        check::positive("voltage_min_v", raw.voltage_min_v, "V")?;
        check::positive("voltage_max_v", raw.voltage_max_v, "V")?;
        if raw.voltage_max_v <= raw.voltage_min_v {
            return Err(Invalid::new(
                "voltage_max_v",
                format!(
                    "must be above voltage_min_v ({} V), got {} V",
                    raw.voltage_min_v, raw.voltage_max_v
                ),
            ));
        }
        check::positive("mass_kg", raw.mass_kg, "kg")?;
        let th = &raw.thermal;
        let w = |e: Invalid| e.within("thermal");
        check::positive(
            "specific_heat_j_per_kg_k",
            th.specific_heat_j_per_kg_k,
            "J/(kg K)",
        )
        .map_err(w)?;
        check::finite("fan_on_temperature_c", th.fan_on_temperature_c, "°C").map_err(w)?;
        check::non_negative("surface_area_m2", th.surface_area_m2, "m²").map_err(w)?;
        check::non_negative("air_flow_kg_per_s", th.air_flow_kg_per_s, "kg/s").map_err(w)?;
        check::positive("flow_area_m2", th.flow_area_m2, "m²").map_err(w)?;
        check::non_negative("case_thickness_m", th.case_thickness_m, "m").map_err(w)?;
        check::positive(
            "case_thermal_conductivity_w_per_m_k",
            th.case_thermal_conductivity_w_per_m_k,
            "W/(m K)",
        )
        .map_err(w)?;
        Ok(Self {
            info,
            open_circuit_voltage_v,
            resistance_discharge_ohm,
            resistance_charge_ohm,
            capacity_ah,
            coulombic_efficiency,
            voltage_min_v: raw.voltage_min_v,
            voltage_max_v: raw.voltage_max_v,
            mass_kg: raw.mass_kg,
            thermal: raw.thermal,
        })
    }

    /// The file form of this module.
    pub fn to_raw(&self) -> RawBatteryModule {
        RawBatteryModule {
            header: self.info.header(),
            soc: self.soc_axis().to_vec(),
            temperature_c: self.temperature_axis_c().to_vec(),
            open_circuit_voltage_v: map_file::rows(&self.open_circuit_voltage_v),
            resistance_discharge_ohm: map_file::rows(&self.resistance_discharge_ohm),
            resistance_charge_ohm: map_file::rows(&self.resistance_charge_ohm),
            capacity_ah: self.capacity_ah.y().to_vec(),
            coulombic_efficiency: self.coulombic_efficiency.y().to_vec(),
            voltage_min_v: self.voltage_min_v,
            voltage_max_v: self.voltage_max_v,
            mass_kg: self.mass_kg,
            thermal: self.thermal.clone(),
        }
    }

    /// Name, description and provenance.
    pub fn info(&self) -> &MapInfo {
        &self.info
    }

    /// State-of-charge breakpoints (fraction).
    pub fn soc_axis(&self) -> &[f64] {
        self.open_circuit_voltage_v.y()
    }

    /// Temperature breakpoints, °C.
    pub fn temperature_axis_c(&self) -> &[f64] {
        self.open_circuit_voltage_v.x()
    }

    /// Open-circuit voltage at `soc` (fraction) and `temperature_c` (°C), V.
    pub fn voc_v(&self, soc: f64, temperature_c: f64) -> f64 {
        self.open_circuit_voltage_v.eval(temperature_c, soc)
    }

    /// Internal resistance when discharging, Ω.
    pub fn resistance_discharge_ohm(&self, soc: f64, temperature_c: f64) -> f64 {
        self.resistance_discharge_ohm.eval(temperature_c, soc)
    }

    /// Internal resistance when charging, Ω.
    pub fn resistance_charge_ohm(&self, soc: f64, temperature_c: f64) -> f64 {
        self.resistance_charge_ohm.eval(temperature_c, soc)
    }

    /// Capacity at `temperature_c`, A·h.
    pub fn capacity_ah(&self, temperature_c: f64) -> f64 {
        self.capacity_ah.eval(temperature_c)
    }

    /// Coulombic efficiency on charge at `temperature_c`, in (0, 1].
    pub fn coulombic_efficiency(&self, temperature_c: f64) -> f64 {
        self.coulombic_efficiency.eval(temperature_c)
    }

    /// Lowest allowed terminal voltage, V.
    pub fn voltage_min_v(&self) -> f64 {
        self.voltage_min_v
    }

    /// Highest allowed terminal voltage, V.
    pub fn voltage_max_v(&self) -> f64 {
        self.voltage_max_v
    }

    /// Module mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }

    /// Thermal data.
    pub fn thermal(&self) -> &BatteryThermal {
        &self.thermal
    }

    /// A pack of `modules_in_series` of these modules (≥ 1) with capacity scale `capacity_scale` (> 0;
    /// 1 = one string of the module as it is).
    pub fn pack(
        &self,
        modules_in_series: u32,
        capacity_scale: f64,
    ) -> Result<BatteryPack, Invalid> {
        BatteryPack::new(self.clone(), modules_in_series, capacity_scale)
    }
}

/// A pack temperature located on the module's tables, for repeated lookups by SOC at that temperature
/// ([`BatteryPack::at_temperature`], [`BatteryPack::voc_and_resistances`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PackTemperature {
    temperature_c: f64,
    cell: Cell1,
    /// The three SOC tables share one grid: one search of the SOC axis serves all three.
    shared: bool,
    /// Pack resistance per module resistance, `n / capacity scale`.
    r_scale: f64,
}

/// A validated pack of identical modules in series, scaled as ADVISOR does (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct BatteryPack {
    module: BatteryModule,
    modules_in_series: u32,
    capacity_scale: f64,
}

impl BatteryPack {
    /// `modules_in_series` ≥ 1 modules; `capacity_scale` finite and > 0.
    pub fn new(
        module: BatteryModule,
        modules_in_series: u32,
        capacity_scale: f64,
    ) -> Result<Self, Invalid> {
        if modules_in_series == 0 {
            return Err(Invalid::new(
                "modules_in_series",
                "must be at least 1, got 0",
            ));
        }
        check::positive("capacity_scale", capacity_scale, "")?;
        Ok(Self {
            module,
            modules_in_series,
            capacity_scale,
        })
    }

    /// The module the pack is made of.
    pub fn module(&self) -> &BatteryModule {
        &self.module
    }

    /// Number of modules in series.
    pub fn modules_in_series(&self) -> u32 {
        self.modules_in_series
    }

    /// Capacity scale (ADVISOR's `ess_cap_scale`).
    pub fn capacity_scale(&self) -> f64 {
        self.capacity_scale
    }

    fn n(&self) -> f64 {
        f64::from(self.modules_in_series)
    }

    /// Pack open-circuit voltage, V.
    pub fn voc_v(&self, soc: f64, temperature_c: f64) -> f64 {
        self.n() * self.module.voc_v(soc, temperature_c)
    }

    /// Pack resistance when discharging, Ω.
    pub fn resistance_discharge_ohm(&self, soc: f64, temperature_c: f64) -> f64 {
        self.n() / self.capacity_scale * self.module.resistance_discharge_ohm(soc, temperature_c)
    }

    /// Pack resistance when charging, Ω.
    pub fn resistance_charge_ohm(&self, soc: f64, temperature_c: f64) -> f64 {
        self.n() / self.capacity_scale * self.module.resistance_charge_ohm(soc, temperature_c)
    }

    /// `temperature_c` located on the module's tables, for [`BatteryPack::voc_and_resistances`].
    pub fn at_temperature(&self, temperature_c: f64) -> PackTemperature {
        let m = &self.module;
        let voc = &m.open_circuit_voltage_v;
        PackTemperature {
            temperature_c,
            cell: voc.locate_x(temperature_c),
            shared: voc.same_grid(&m.resistance_discharge_ohm)
                && voc.same_grid(&m.resistance_charge_ohm),
            r_scale: self.n() / self.capacity_scale,
        }
    }

    /// (open-circuit voltage V, discharge resistance Ω, charge resistance Ω) at `soc` and the located
    /// temperature: the same numbers as [`BatteryPack::voc_v`], [`BatteryPack::resistance_discharge_ohm`]
    /// and [`BatteryPack::resistance_charge_ohm`], for one search of the SOC axis.
    #[inline]
    pub fn voc_and_resistances(&self, at: &PackTemperature, soc: f64) -> (f64, f64, f64) {
        self.voc_and_resistances_near(at, soc, 0).0
    }

    /// As [`BatteryPack::voc_and_resistances`] (the same numbers), trying the SOC interval `hint` first
    /// (the SOC moves little from one step to the next); returns the values and the SOC interval to try
    /// next.
    #[inline]
    pub fn voc_and_resistances_near(
        &self,
        at: &PackTemperature,
        soc: f64,
        hint: usize,
    ) -> ((f64, f64, f64), usize) {
        if !at.shared {
            let t = at.temperature_c;
            return (
                (
                    self.voc_v(soc, t),
                    self.resistance_discharge_ohm(soc, t),
                    self.resistance_charge_ohm(soc, t),
                ),
                hint,
            );
        }
        let m = &self.module;
        let (c, j) = m.open_circuit_voltage_v.locate_y_near(at.cell, soc, hint);
        let r_scale = at.r_scale;
        let values = (
            self.n() * m.open_circuit_voltage_v.eval_at(c),
            r_scale * m.resistance_discharge_ohm.eval_at(c),
            r_scale * m.resistance_charge_ohm.eval_at(c),
        );
        (values, j)
    }

    /// Pack capacity, A·h.
    pub fn capacity_ah(&self, temperature_c: f64) -> f64 {
        self.capacity_scale * self.module.capacity_ah(temperature_c)
    }

    /// Coulombic efficiency on charge (that of the module).
    pub fn coulombic_efficiency(&self, temperature_c: f64) -> f64 {
        self.module.coulombic_efficiency(temperature_c)
    }

    /// Lowest allowed pack terminal voltage, V.
    pub fn voltage_min_v(&self) -> f64 {
        self.n() * self.module.voltage_min_v()
    }

    /// Highest allowed pack terminal voltage, V.
    pub fn voltage_max_v(&self) -> f64 {
        self.n() * self.module.voltage_max_v()
    }

    /// Pack mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.n() * self.capacity_scale * self.module.mass_kg()
    }
}
