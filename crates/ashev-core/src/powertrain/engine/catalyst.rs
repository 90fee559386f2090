//! Catalyst (exhaust aftertreatment) maps: HC/CO/NOx conversion against catalyst temperature, the
//! breakthrough limits, and the thermal data of ADVISOR's exhaust model.
//!
//! Tailpipe rate = engine-out rate × (1 − conversion(T_catalyst)) ([`CatalystMap::tailpipe_g_per_s`]).
//! Sizes (masses, areas) scale with the engine the catalyst serves: `s = P_engine / P_reference`, masses × s,
//! areas × s^[`CatalystThermal::area_exponent`]. ADVISOR uses the engine's peak power *before* any engine
//! scaling (`ex_scale = fc_max_pwr / fc_pwr_scale / 144`), so pass the unscaled engine's power to keep
//! ADVISOR's behaviour.

use serde::{Deserialize, Serialize};

use crate::check;
use crate::error::Invalid;
use crate::map_file::{self, check_each, MapHeader, MapInfo};
use crate::numerics::table::Table1;
use crate::powertrain::engine::species::{PerSpecies, Species};

/// Masses of the exhaust system parts at the reference engine size, kg (each ≥ 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatalystMasses {
    /// Ceramic monolith (the catalyst brick).
    pub monolith: f64,
    /// Internal shell around the monolith.
    pub internal_shell: f64,
    /// Pipes.
    pub pipes: f64,
    /// External heat shield.
    pub external_shield: f64,
    /// Exhaust manifold and down-pipe.
    pub manifold_downpipe: f64,
    /// Muffler, downstream of the catalyst.
    pub muffler: f64,
}

impl CatalystMasses {
    fn all(&self) -> [(&'static str, f64); 6] {
        [
            ("monolith", self.monolith),
            ("internal_shell", self.internal_shell),
            ("pipes", self.pipes),
            ("external_shield", self.external_shield),
            ("manifold_downpipe", self.manifold_downpipe),
            ("muffler", self.muffler),
        ]
    }
}

/// Specific heats of the exhaust system parts and gas, J/(kg·K) (each > 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatalystSpecificHeats {
    /// Ceramic monolith.
    pub monolith: f64,
    /// Internal shell.
    pub internal_shell: f64,
    /// Pipes.
    pub pipes: f64,
    /// External shield.
    pub external_shield: f64,
    /// Manifold and down-pipe.
    pub manifold_downpipe: f64,
    /// Exhaust gas.
    pub exhaust_gas: f64,
}

/// Heat-transfer areas at the reference engine size, m² (each ≥ 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatalystAreas {
    /// Outer surface of the monolith.
    pub monolith_outer: f64,
    /// Front face of the monolith.
    pub monolith_front_face: f64,
    /// Inner (honeycomb) surface of the monolith.
    pub monolith_inner_honeycomb: f64,
    /// Internal shell.
    pub internal_shell: f64,
    /// Pipes.
    pub pipes: f64,
    /// External shield.
    pub external_shield: f64,
}

/// Emissivities of the exhaust system surfaces (each in [0, 1]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatalystEmissivities {
    /// Monolith to pipes, times the view factor.
    pub monolith_to_pipes_times_view_factor: f64,
    /// Internal shell to external shield.
    pub internal_to_external: f64,
    /// Pipes.
    pub pipes: f64,
    /// External shield.
    pub external_shield: f64,
    /// Manifold.
    pub manifold: f64,
}

/// Monolith-to-internal-shell heat path against temperature: `G(T) = A_monolith,outer / (R_cell + R_mat)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MonolithToInternal {
    /// Temperature breakpoints, °C, strictly increasing.
    pub temperature_c: Vec<f64>,
    /// Thermal resistance of the monolith's outer cells per area, m²·K/W (> 0).
    pub monolith_cell_resistance_m2_k_per_w: Vec<f64>,
    /// Thermal resistance of the mounting mat per area, m²·K/W (≥ 0).
    pub mat_resistance_m2_k_per_w: Vec<f64>,
}

/// Conductances between the exhaust system parts, W/K (each ≥ 0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatalystConductances {
    /// Internal shell → external shield.
    pub internal_to_external: f64,
    /// Internal shell → pipes.
    pub internal_to_pipes: f64,
    /// Pipes → external shield.
    pub pipes_to_external: f64,
}

/// Thermal data of ADVISOR's exhaust system model, at the reference engine size (values reached through a
/// validated [`CatalystMap`] have been checked).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CatalystThermal {
    /// Peak power of the engine the masses and areas are given for, W (> 0; ADVISOR: 144 kW).
    pub reference_engine_max_power_w: f64,
    /// Areas scale with the size factor to this power (finite; ADVISOR: 0.67). Masses scale linearly.
    pub area_exponent: f64,
    /// Masses at the reference size.
    pub mass_kg: CatalystMasses,
    /// Specific heats.
    pub specific_heat_j_per_kg_k: CatalystSpecificHeats,
    /// Areas at the reference size.
    pub area_m2: CatalystAreas,
    /// Length of pipe between manifold and catalyst, m (≥ 0).
    pub manifold_to_catalyst_length_m: f64,
    /// Emissivities.
    pub emissivity: CatalystEmissivities,
    /// Monolith-to-internal-shell heat path.
    pub monolith_to_internal: MonolithToInternal,
    /// Conductances.
    pub conductance_w_per_k: CatalystConductances,
}

/// A catalyst map file as written, not yet checked (the raw twin of [`CatalystMap`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCatalystMap {
    /// The header every map file shares (version, name, description, provenance).
    #[serde(flatten)]
    pub header: MapHeader,
    /// Catalyst temperature breakpoints, °C, strictly increasing.
    pub temperature_c: Vec<f64>,
    /// HC conversion fraction at each temperature, in [0, 1].
    pub hc_conversion: Vec<f64>,
    /// CO conversion fraction at each temperature, in [0, 1].
    pub co_conversion: Vec<f64>,
    /// NOx conversion fraction at each temperature, in [0, 1].
    pub nox_conversion: Vec<f64>,
    /// Engine-out rate above which the converter breaks through, g/s (each > 0).
    pub breakthrough_limit_g_per_s: PerSpecies,
    /// Thermal data.
    pub thermal: CatalystThermal,
}

/// A validated catalyst map. Built by [`CatalystMap::new`] or deserialised from a map file
/// (see [`crate::map_file::load`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawCatalystMap", into = "RawCatalystMap")]
pub struct CatalystMap {
    info: MapInfo,
    conversion: [Table1; 3],
    breakthrough_limit_g_per_s: PerSpecies,
    thermal: CatalystThermal,
    monolith_cell_resistance: Table1,
    mat_resistance: Table1,
}

crate::map_file::component_map!(CatalystMap, RawCatalystMap, Catalyst);

fn check_thermal(t: &CatalystThermal) -> Result<(Table1, Table1), Invalid> {
    let w = |e: Invalid| e.within("thermal");
    check::positive(
        "reference_engine_max_power_w",
        t.reference_engine_max_power_w,
        "W",
    )
    .map_err(w)?;
    check::finite("area_exponent", t.area_exponent, "").map_err(w)?;
    for (f, v) in t.mass_kg.all() {
        check::non_negative(f, v, "kg").map_err(|e| w(e.within("mass_kg")))?;
    }
    let c = &t.specific_heat_j_per_kg_k;
    for (f, v) in [
        ("monolith", c.monolith),
        ("internal_shell", c.internal_shell),
        ("pipes", c.pipes),
        ("external_shield", c.external_shield),
        ("manifold_downpipe", c.manifold_downpipe),
        ("exhaust_gas", c.exhaust_gas),
    ] {
        check::positive(f, v, "J/(kg K)").map_err(|e| w(e.within("specific_heat_j_per_kg_k")))?;
    }
    let a = &t.area_m2;
    for (f, v) in [
        ("monolith_outer", a.monolith_outer),
        ("monolith_front_face", a.monolith_front_face),
        ("monolith_inner_honeycomb", a.monolith_inner_honeycomb),
        ("internal_shell", a.internal_shell),
        ("pipes", a.pipes),
        ("external_shield", a.external_shield),
    ] {
        check::non_negative(f, v, "m²").map_err(|e| w(e.within("area_m2")))?;
    }
    check::non_negative(
        "manifold_to_catalyst_length_m",
        t.manifold_to_catalyst_length_m,
        "m",
    )
    .map_err(w)?;
    let em = &t.emissivity;
    for (f, v) in [
        (
            "monolith_to_pipes_times_view_factor",
            em.monolith_to_pipes_times_view_factor,
        ),
        ("internal_to_external", em.internal_to_external),
        ("pipes", em.pipes),
        ("external_shield", em.external_shield),
        ("manifold", em.manifold),
    ] {
        check::in_range(f, v, 0.0, 1.0, "").map_err(|e| w(e.within("emissivity")))?;
    }
    let g = &t.conductance_w_per_k;
    for (f, v) in [
        ("internal_to_external", g.internal_to_external),
        ("internal_to_pipes", g.internal_to_pipes),
        ("pipes_to_external", g.pipes_to_external),
    ] {
        check::non_negative(f, v, "W/K").map_err(|e| w(e.within("conductance_w_per_k")))?;
    }
    let m = &t.monolith_to_internal;
    let within = |e: Invalid| w(e.within("monolith_to_internal"));
    let cell = map_file::curve(
        "temperature_c",
        &m.temperature_c,
        "monolith_cell_resistance_m2_k_per_w",
        m.monolith_cell_resistance_m2_k_per_w.clone(),
    )
    .map_err(within)?;
    check_each("monolith_cell_resistance_m2_k_per_w", cell.y(), |f, v| {
        check::positive(f, v, "m² K/W")
    })
    .map_err(within)?;
    let mat = map_file::curve(
        "temperature_c",
        &m.temperature_c,
        "mat_resistance_m2_k_per_w",
        m.mat_resistance_m2_k_per_w.clone(),
    )
    .map_err(within)?;
    check_each("mat_resistance_m2_k_per_w", mat.y(), |f, v| {
        check::non_negative(f, v, "m² K/W")
    })
    .map_err(within)?;
    Ok((cell, mat))
}

impl CatalystMap {
    /// Check a raw catalyst map and build the validated one. Errors name the field, e.g.
    /// `co_conversion[3]` or `thermal.mass_kg.monolith`.
    pub fn new(raw: RawCatalystMap) -> Result<Self, Invalid> {
        let info = MapInfo::from_header(raw.header)?;
        let temperature_c = &raw.temperature_c;
        let curve = |field: &str, values: Vec<f64>| -> Result<Table1, Invalid> {
            let t = map_file::curve("temperature_c", temperature_c, field, values)?;
            check_each(field, t.y(), |f, v| check::in_range(f, v, 0.0, 1.0, ""))?;
            Ok(t)
        };
        let conversion = [
            curve("hc_conversion", raw.hc_conversion)?,
            curve("co_conversion", raw.co_conversion)?,
            curve("nox_conversion", raw.nox_conversion)?,
        ];
        let l = &raw.breakthrough_limit_g_per_s;
        for (s, v) in l.iter() {
            check::positive(s.name(), v, "g/s")
                .map_err(|e| e.within("breakthrough_limit_g_per_s"))?;
        }
        let (monolith_cell_resistance, mat_resistance) = check_thermal(&raw.thermal)?;
        Ok(Self {
            info,
            conversion,
            breakthrough_limit_g_per_s: raw.breakthrough_limit_g_per_s,
            thermal: raw.thermal,
            monolith_cell_resistance,
            mat_resistance,
        })
    }

    /// The file form of this map.
    pub fn to_raw(&self) -> RawCatalystMap {
        let [hc, co, nox] = &self.conversion;
        RawCatalystMap {
            header: self.info.header(),
            temperature_c: hc.x().to_vec(),
            hc_conversion: hc.y().to_vec(),
            co_conversion: co.y().to_vec(),
            nox_conversion: nox.y().to_vec(),
            breakthrough_limit_g_per_s: self.breakthrough_limit_g_per_s,
            thermal: self.thermal.clone(),
        }
    }

    /// Name, description and provenance.
    pub fn info(&self) -> &MapInfo {
        &self.info
    }

    /// Conversion fraction of `species` at catalyst temperature `temperature_c` (°C), in [0, 1]: linear
    /// between breakpoints, edge value outside.
    pub fn conversion(&self, species: Species, temperature_c: f64) -> f64 {
        self.conversion[species.index()].eval(temperature_c)
    }

    /// The conversion curve of `species` (fraction over °C).
    pub fn conversion_curve(&self, species: Species) -> &Table1 {
        &self.conversion[species.index()]
    }

    /// Tailpipe rate, g/s: `engine_out_g_per_s × (1 − conversion(species, temperature_c))`. The
    /// breakthrough limit is not applied here (see [`CatalystMap::breakthrough_limit_g_per_s`]).
    pub fn tailpipe_g_per_s(
        &self,
        species: Species,
        engine_out_g_per_s: f64,
        temperature_c: f64,
    ) -> f64 {
        engine_out_g_per_s * (1.0 - self.conversion(species, temperature_c))
    }

    /// Engine-out rate above which the converter breaks through, g/s (ADVISOR's `ex_cat_lim`).
    pub fn breakthrough_limit_g_per_s(&self, species: Species) -> f64 {
        self.breakthrough_limit_g_per_s[species]
    }

    /// Thermal data at the reference size.
    pub fn thermal(&self) -> &CatalystThermal {
        &self.thermal
    }

    /// Size factor for an engine of peak power `engine_max_power_w` (W): `P / P_reference`.
    pub fn size_scale(&self, engine_max_power_w: f64) -> f64 {
        engine_max_power_w / self.thermal.reference_engine_max_power_w
    }

    /// Total mass of the exhaust system (monolith, shells, pipes, manifold, muffler) for an engine of peak
    /// power `engine_max_power_w`, kg.
    pub fn total_mass_kg(&self, engine_max_power_w: f64) -> f64 {
        let sum: f64 = self.thermal.mass_kg.all().iter().map(|(_, m)| m).sum();
        sum * self.size_scale(engine_max_power_w)
    }

    /// Monolith mass for an engine of peak power `engine_max_power_w`, kg.
    pub fn monolith_mass_kg(&self, engine_max_power_w: f64) -> f64 {
        self.thermal.mass_kg.monolith * self.size_scale(engine_max_power_w)
    }

    /// Outer surface area of the monolith for an engine of peak power `engine_max_power_w`, m².
    pub fn monolith_outer_area_m2(&self, engine_max_power_w: f64) -> f64 {
        self.thermal.area_m2.monolith_outer
            * self
                .size_scale(engine_max_power_w)
                .powf(self.thermal.area_exponent)
    }

    /// Conductance monolith → internal shell at `temperature_c` (°C) for an engine of peak power
    /// `engine_max_power_w`, W/K: `A_monolith,outer / (R_cell(T) + R_mat(T))`, resistances linear in T.
    pub fn monolith_to_internal_conductance_w_per_k(
        &self,
        temperature_c: f64,
        engine_max_power_w: f64,
    ) -> f64 {
        self.monolith_outer_area_m2(engine_max_power_w)
            / (self.monolith_cell_resistance.eval(temperature_c)
                + self.mat_resistance.eval(temperature_c))
    }

    /// Manifold surface area, m²: ADVISOR's `π · 0.06 · (6 · 0.15 + L_manifold→catalyst)` (not scaled).
    pub fn manifold_area_m2(&self) -> f64 {
        std::f64::consts::PI * 0.06 * (6.0 * 0.15 + self.thermal.manifold_to_catalyst_length_m)
    }
}
