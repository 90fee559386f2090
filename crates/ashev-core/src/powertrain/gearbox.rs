//! Gearbox with final drive: overall ratios (input speed / wheel speed, final drive included), a constant
//! efficiency, inertia and mass. The shift schedule is control, not gearbox data.

use serde::{Deserialize, Serialize};

use crate::check;
use crate::error::Invalid;
use crate::map_file::{self, MapHeader, MapInfo};

/// A gearbox file as written, not yet checked (the raw twin of [`Gearbox`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGearbox {
    /// The header every map file shares (version, name, description, provenance).
    #[serde(flatten)]
    pub header: MapHeader,
    /// Overall ratio of each gear (gearbox × final drive), input speed / output speed, first gear first:
    /// positive and strictly decreasing.
    pub ratios: Vec<f64>,
    /// Power efficiency, the same in every gear and both directions, in (0, 1].
    pub efficiency: f64,
    /// Rotating inertia referred to the input shaft, kg·m² (≥ 0).
    pub inertia_kg_m2: f64,
    /// Mass of gearbox and final drive, kg (≥ 0).
    pub mass_kg: f64,
}

/// A validated gearbox. Built by [`Gearbox::new`] or deserialised from a map file
/// (see [`crate::map_file::load`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawGearbox", into = "RawGearbox")]
pub struct Gearbox {
    info: MapInfo,
    ratios: Vec<f64>,
    efficiency: f64,
    inertia_kg_m2: f64,
    mass_kg: f64,
}

crate::map_file::component_map!(Gearbox, RawGearbox, Gearbox);

impl Gearbox {
    /// Check a raw gearbox and build the validated one.
    pub fn new(raw: RawGearbox) -> Result<Self, Invalid> {
        let info = MapInfo::from_header(raw.header)?;
        if raw.ratios.is_empty() {
            return Err(Invalid::new("ratios", "needs at least one gear, got none"));
        }
        map_file::check_each("ratios", &raw.ratios, |f, v| check::positive(f, v, ""))?;
        for i in 1..raw.ratios.len() {
            if raw.ratios[i] >= raw.ratios[i - 1] {
                return Err(Invalid::new(
                    format!("ratios[{i}]"),
                    format!(
                        "ratios must be strictly decreasing (first gear first), but {} follows {}",
                        raw.ratios[i],
                        raw.ratios[i - 1]
                    ),
                ));
            }
        }
        check::in_range_open_low("efficiency", raw.efficiency, 0.0, 1.0, "")?;
        check::non_negative("inertia_kg_m2", raw.inertia_kg_m2, "kg·m²")?;
        check::non_negative("mass_kg", raw.mass_kg, "kg")?;
        Ok(Self {
            info,
            ratios: raw.ratios,
            efficiency: raw.efficiency,
            inertia_kg_m2: raw.inertia_kg_m2,
            mass_kg: raw.mass_kg,
        })
    }

    /// The file form of this gearbox.
    pub fn to_raw(&self) -> RawGearbox {
        RawGearbox {
            header: self.info.header(),
            ratios: self.ratios.clone(),
            efficiency: self.efficiency,
            inertia_kg_m2: self.inertia_kg_m2,
            mass_kg: self.mass_kg,
        }
    }

    /// Name, description and provenance.
    pub fn info(&self) -> &MapInfo {
        &self.info
    }

    /// Overall ratios, first gear first (`ratios()[0]` is first gear).
    pub fn ratios(&self) -> &[f64] {
        &self.ratios
    }

    /// Number of gears.
    pub fn gear_count(&self) -> usize {
        self.ratios.len()
    }

    /// Power efficiency, in (0, 1].
    pub fn efficiency(&self) -> f64 {
        self.efficiency
    }

    /// Rotating inertia referred to the input shaft, kg·m².
    pub fn inertia_kg_m2(&self) -> f64 {
        self.inertia_kg_m2
    }

    /// Mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.mass_kg
    }
}
