//! The pollutants the engine maps and the catalyst curves are kept for, and one value per pollutant
//! ([`PerSpecies`], indexed by [`Species`]): shared by the engine map, the catalyst and the thermal model,
//! so none of them takes it from another.

use std::ops::{Index, IndexMut};

use serde::{Deserialize, Serialize};

/// An engine-out pollutant with a map in the engine file and a conversion curve in the catalyst file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Species {
    /// Unburnt hydrocarbons.
    Hc,
    /// Carbon monoxide.
    Co,
    /// Nitrogen oxides.
    Nox,
}

impl Species {
    /// All species, in file order.
    pub const ALL: [Species; 3] = [Species::Hc, Species::Co, Species::Nox];

    /// Lower-case name as used in file keys (`hc`, `co`, `nox`).
    pub fn name(self) -> &'static str {
        match self {
            Species::Hc => "hc",
            Species::Co => "co",
            Species::Nox => "nox",
        }
    }

    /// Position in [`Species::ALL`] (and in a [`PerSpecies`]).
    pub(crate) fn index(self) -> usize {
        match self {
            Species::Hc => 0,
            Species::Co => 1,
            Species::Nox => 2,
        }
    }
}

/// One value per species (a rate in g/s, a mass in g, a fraction, a limit: the unit is the holder's),
/// indexed by [`Species`]: `rates[Species::Nox]`. In a file it is the mapping `{hc: .., co: .., nox: ..}`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(from = "PerSpeciesFile", into = "PerSpeciesFile")]
pub struct PerSpecies([f64; 3]);

impl PerSpecies {
    /// Zero for every species.
    pub const ZERO: PerSpecies = PerSpecies([0.0; 3]);

    /// The value of each species from `f`.
    #[inline]
    pub fn from_fn(mut f: impl FnMut(Species) -> f64) -> Self {
        PerSpecies(Species::ALL.map(&mut f))
    }

    /// The value for `species` (as `self[species]`).
    #[inline]
    pub fn get(&self, species: Species) -> f64 {
        self[species]
    }

    /// `(species, value)` in file order.
    pub fn iter(&self) -> impl Iterator<Item = (Species, f64)> + '_ {
        Species::ALL.into_iter().map(|s| (s, self[s]))
    }
}

impl From<[f64; 3]> for PerSpecies {
    /// From `[HC, CO, NOx]`.
    fn from(v: [f64; 3]) -> Self {
        PerSpecies(v)
    }
}

impl Index<Species> for PerSpecies {
    type Output = f64;
    #[inline]
    fn index(&self, s: Species) -> &f64 {
        &self.0[s.index()]
    }
}

impl IndexMut<Species> for PerSpecies {
    #[inline]
    fn index_mut(&mut self, s: Species) -> &mut f64 {
        &mut self.0[s.index()]
    }
}

/// The file form of [`PerSpecies`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, expecting = "struct PerSpecies")]
struct PerSpeciesFile {
    hc: f64,
    co: f64,
    nox: f64,
}

impl From<PerSpeciesFile> for PerSpecies {
    fn from(f: PerSpeciesFile) -> Self {
        PerSpecies([f.hc, f.co, f.nox])
    }
}

impl From<PerSpecies> for PerSpeciesFile {
    fn from(p: PerSpecies) -> Self {
        PerSpeciesFile {
            hc: p[Species::Hc],
            co: p[Species::Co],
            nox: p[Species::Nox],
        }
    }
}
