//! The built road: [`Road::build`] from a checked spec, [`Road::height_m`] per track.

use super::csv::{read_profile, table, Table};
use super::iso8608::Grid;
use super::shape::{ramp, Side};
use super::spec::{BumpTracks, BumpsSpec, RoadSpec, SineSpec};
use crate::check;
use crate::error::{Error, Invalid, Result};
use std::f64::consts::PI;
use std::path::Path;

/// A built road, cheap to evaluate.
#[derive(Debug, Clone)]
pub struct Road {
    pub(crate) profile: Profile,
    /// Both tracks are the same profile: [`Road::heights_m`] computes one.
    same_tracks: bool,
}

#[derive(Debug, Clone)]
pub(crate) enum Profile {
    Flat,
    Bumps(BumpsSpec, BumpShape),
    Sine(SineSpec),
    Grid(Grid),
    Table(Table),
}

/// Constants of the 1-cos bump shape, from its spec.
#[derive(Debug, Clone)]
pub(crate) struct BumpShape {
    /// h / 2, m.
    half_height_m: f64,
    /// 2π / λ, rad/m.
    rad_per_m: f64,
}

impl Road {
    /// Build from a checked spec. `length_m` is the longest distance the front wheels will reach (the sim
    /// passes the drive cycle distance + margin); `base_dir` resolves relative CSV paths (the scenario
    /// file's folder). Errors: `Error::Data{file, field, message}` for a bad CSV (naming the line and
    /// column), `Error::Io` for a missing file, and for a spec that did not come through the scenario
    /// loader and fails [`RoadSpec::validate`] (API misuse) `Error::Argument` naming the field.
    ///
    /// ISO 8608: the grid has N = 2^m >= max(2^16, length_m/spacing_m + 1) points (period L = N·spacing_m,
    /// Δn = 1/L) and holds z_j = Re Σ_k A_k e^{i(2π jk/N + φ_k)}, computed with one scalar inverse FFT
    /// per track, over the lines n_k = k/L in [n_min, n_max] below the grid's Nyquist frequency. Each
    /// k = 1..N/2-1 draws one phase φ_k = 2π u_k (u_k from ChaCha8, stream 0 left, stream 1 right), so
    /// the band limits do not move the phases. The profile repeats with period L beyond L; it depends on
    /// the seed, the spacing and N (so on `length_m` only through its power-of-two bracket). N is at most
    /// 2^19 (26.2 km at 0.05 m spacing): a longer road is that tile repeated, in bounded memory. Linear
    /// interpolation scales the PSD by sinc⁴(n·spacing_m) (-6 % at 2 cycle/m with 0.05 m).
    pub fn build(spec: &RoadSpec, length_m: f64, base_dir: &Path) -> Result<Road> {
        #[cfg(test)]
        crate::build_count::note(crate::build_count::Build::Road);
        spec.validate().map_err(|inv: Invalid| {
            let inv = inv.within("road");
            Error::argument(&inv.field, spec.describe(), inv.message)
        })?;
        check::non_negative("length_m", length_m, "m")
            .map_err(|inv| Error::argument("length_m", length_m, inv.message))?;
        let profile = match spec {
            RoadSpec::Flat => Profile::Flat,
            RoadSpec::Bumps(b) => Profile::Bumps(
                b.clone(),
                BumpShape {
                    half_height_m: 0.5 * b.height_m,
                    rad_per_m: 2.0 * PI / b.length_m,
                },
            ),
            RoadSpec::Sine(s) => Profile::Sine(s.clone()),
            RoadSpec::Iso8608(i) => Profile::Grid(Grid::new(i, length_m)),
            RoadSpec::Csv(c) => Profile::Table(read_profile(&base_dir.join(&c.path), c)?),
            RoadSpec::Samples(p) => {
                let misuse = |inv: Invalid| {
                    let inv = inv.within("samples").within("road");
                    Error::argument(&inv.field, spec.describe(), inv.message)
                };
                // Checked by `validate` above: only the tracks are looked up again.
                let z = p.tracks().map_err(misuse)?;
                let z = z.into_iter().map(|(_, z)| z.to_vec()).collect();
                Profile::Table(table(p.distance_m.clone(), z, p.past_end).map_err(misuse)?)
            }
        };
        let same_tracks = match &profile {
            Profile::Flat => true,
            Profile::Bumps(b, _) => b.tracks == BumpTracks::Both,
            Profile::Sine(s) => s.phase_right_rad == 0.0,
            Profile::Grid(g) => g.right.is_none(),
            Profile::Table(t) => t.same_tracks(),
        };
        Ok(Road {
            profile,
            same_tracks,
        })
    }

    /// Whether one profile serves both tracks (no roll input).
    pub fn same_tracks(&self) -> bool {
        self.same_tracks
    }

    /// Where a measured road (CSV or samples) ends, m: its last point's distance; None for the other
    /// kinds, which go on (the ISO 8608 road repeats its grid, documented in docs/MODEL.md §5.4).
    pub fn end_m(&self) -> Option<f64> {
        match &self.profile {
            Profile::Table(t) => Some(t.end_m()),
            _ => None,
        }
    }

    /// Heights of both tracks `[left, right]` at `x_m`, m: `[height_m(Left, x_m), height_m(Right, x_m)]`,
    /// computed once where the tracks are the same profile.
    #[inline]
    pub fn heights_m(&self, x_m: f64) -> [f64; 2] {
        let left = self.height_m(Side::Left, x_m);
        if self.same_tracks {
            [left, left]
        } else {
            [left, self.height_m(Side::Right, x_m)]
        }
    }

    /// Road height of track `side` at longitudinal position `x_m`, m. Exactly 0.0 for x_m <= 0. O(1) (a
    /// CSV profile: a binary search over its points).
    #[inline]
    pub fn height_m(&self, side: Side, x_m: f64) -> f64 {
        if x_m <= 0.0 {
            return 0.0;
        }
        match &self.profile {
            Profile::Flat => 0.0,
            Profile::Bumps(b, shape) => {
                let on_track = match b.tracks {
                    BumpTracks::Both => true,
                    BumpTracks::Left => side == Side::Left,
                    BumpTracks::Right => side == Side::Right,
                };
                let s = x_m - b.first_at_m;
                if !on_track || s < 0.0 {
                    return 0.0;
                }
                // s >= 0 here, so truncation is the floor (a conversion, not a libm call).
                let i = (s / b.spacing_m) as i64 as f64;
                let s = s - i * b.spacing_m;
                if b.count.is_some_and(|c| i >= f64::from(c)) || s >= b.length_m {
                    return 0.0;
                }
                shape.half_height_m * (1.0 - (shape.rad_per_m * s).cos())
            }
            Profile::Sine(s) => {
                let phase = if side == Side::Left {
                    0.0
                } else {
                    s.phase_right_rad
                };
                let wave = (2.0 * PI * x_m / s.wavelength_m + phase).sin();
                s.amplitude_m * ramp(x_m, s.wavelength_m) * wave
            }
            Profile::Grid(g) => g.height_m(side, x_m),
            Profile::Table(t) => t.height_m(side, x_m),
        }
    }
}
