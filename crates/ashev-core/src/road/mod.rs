//! Road profiles (DESIGN §4): a spatial height z(x) per track, read by the front wheels at x and the rear
//! wheels at x - wheelbase. Every kind is exactly 0 m at x <= 0 and continuous there, so a car that starts
//! at rest on a level road is in equilibrium.
//!
//! A [`RoadSpec`] is what the user writes (checked by [`RoadSpec::validate`]); [`Road::build`] turns it
//! into a [`Road`] whose [`Road::height_m`] is O(1) and allocation-free.

use crate::check;
use crate::error::{Error, Invalid, Result};
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rustfft::num_complex::Complex;
use rustfft::FftPlannerScalar;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// Side of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// Left track.
    Left,
    /// Right track.
    Right,
}

/// What the user writes under `road:`: a mapping with exactly one key naming the kind, e.g.
/// `{bumps: {height_m: 0.05}}`, `{sine: {amplitude_m: 0.01, wavelength_m: 10.0}}`,
/// `{iso8608: {class: C, seed: 1}}`, `{csv: {path: profile.csv}}` or `{flat: {}}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawRoadSpec", into = "RawRoadSpec")]
pub enum RoadSpec {
    /// Level road, 0 m everywhere.
    Flat,
    /// Repeated (or a given number of) 1-cos bumps.
    Bumps(BumpsSpec),
    /// Sinusoidal road.
    Sine(SineSpec),
    /// Random road with an ISO 8608 displacement PSD.
    Iso8608(Iso8608Spec),
    /// Measured or hand-made profile from a CSV file.
    Csv(CsvRoadSpec),
}

/// `flat:` takes no fields (`flat: {}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlatSpec {}

/// The raw one-key-per-kind form of [`RoadSpec`] as it appears in YAML.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRoadSpec {
    /// `flat: {}`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flat: Option<FlatSpec>,
    /// `bumps: {...}`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bumps: Option<BumpsSpec>,
    /// `sine: {...}`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sine: Option<SineSpec>,
    /// `iso8608: {...}`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub iso8608: Option<Iso8608Spec>,
    /// `csv: {...}`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub csv: Option<CsvRoadSpec>,
}

const KINDS: &str = "flat, bumps, sine, iso8608, csv";

impl TryFrom<RawRoadSpec> for RoadSpec {
    type Error = String;
    fn try_from(raw: RawRoadSpec) -> Result<Self, String> {
        let RawRoadSpec {
            flat,
            bumps,
            sine,
            iso8608,
            csv,
        } = raw;
        let kinds: Vec<(&str, RoadSpec)> = [
            flat.map(|_| ("flat", RoadSpec::Flat)),
            bumps.map(|b| ("bumps", RoadSpec::Bumps(b))),
            sine.map(|s| ("sine", RoadSpec::Sine(s))),
            iso8608.map(|i| ("iso8608", RoadSpec::Iso8608(i))),
            csv.map(|c| ("csv", RoadSpec::Csv(c))),
        ]
        .into_iter()
        .flatten()
        .collect();
        let given: Vec<&str> = kinds.iter().map(|(name, _)| *name).collect();
        match <[_; 1]>::try_from(kinds) {
            Ok([(_, spec)]) => Ok(spec),
            Err(_) => Err(format!(
                "road needs exactly one kind, one of: {KINDS}; got {}",
                if given.is_empty() {
                    "none".to_string()
                } else {
                    given.join(", ")
                }
            )),
        }
    }
}

impl From<RoadSpec> for RawRoadSpec {
    fn from(spec: RoadSpec) -> Self {
        let mut raw = RawRoadSpec::default();
        match spec {
            RoadSpec::Flat => raw.flat = Some(FlatSpec {}),
            RoadSpec::Bumps(b) => raw.bumps = Some(b),
            RoadSpec::Sine(s) => raw.sine = Some(s),
            RoadSpec::Iso8608(i) => raw.iso8608 = Some(i),
            RoadSpec::Csv(c) => raw.csv = Some(c),
        }
        raw
    }
}

/// Which tracks carry the bumps; the other track is flat.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BumpTracks {
    /// Both tracks (pure heave and pitch).
    #[default]
    Both,
    /// Left track only.
    Left,
    /// Right track only.
    Right,
}

/// 1-cos bumps: z = h/2 (1 - cos 2π s/λ) for s in [0, λ] from each bump start, 0 between bumps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BumpsSpec {
    /// Bump height h, m, in (0, 0.5]. Default 0.05 m.
    pub height_m: f64,
    /// Bump length λ along the road, m, > 0 and <= `spacing_m`. Default 5 m.
    pub length_m: f64,
    /// Distance from one bump start to the next, m, > 0. Default 25 m.
    pub spacing_m: f64,
    /// Position of the first bump start, m, >= 0. Default 25 m.
    pub first_at_m: f64,
    /// Number of bumps, >= 1; omitted (default) = repeated to the end of the road; 1 = a single bump.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub count: Option<u32>,
    /// Tracks carrying the bumps: `both` (default), `left` or `right`.
    pub tracks: BumpTracks,
}

impl Default for BumpsSpec {
    fn default() -> Self {
        Self {
            height_m: 0.05,
            length_m: 5.0,
            spacing_m: 25.0,
            first_at_m: 25.0,
            count: None,
            tracks: BumpTracks::Both,
        }
    }
}

/// Sine road: z = A w(x) sin(2π x/λ + φ), φ = 0 on the left and `phase_right_rad` on the right track.
/// The ramp w(x) = (1 - cos(π x/λ))/2 over the first wavelength (1 beyond) keeps z and dz/dx zero at x = 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineSpec {
    /// Amplitude A, m, in (0, 0.5] (peak-to-peak is 2A). Required.
    pub amplitude_m: f64,
    /// Wavelength λ, m, > 0. Required.
    pub wavelength_m: f64,
    /// Phase of the right track against the left, rad, finite. Default 0 (tracks in phase).
    #[serde(default)]
    pub phase_right_rad: f64,
}

/// ISO 8608 road class; the class's geometric-mean G_d(n0) is 16·4^k × 10⁻⁶ m³ for A (k = 0) .. H (k = 7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum IsoClass {
    /// G_d(n0) = 16e-6 m³ (very good).
    A,
    /// G_d(n0) = 64e-6 m³ (good).
    B,
    /// G_d(n0) = 256e-6 m³ (average).
    C,
    /// G_d(n0) = 1024e-6 m³ (poor).
    D,
    /// G_d(n0) = 4096e-6 m³ (very poor).
    E,
    /// G_d(n0) = 16384e-6 m³.
    F,
    /// G_d(n0) = 65536e-6 m³.
    G,
    /// G_d(n0) = 262144e-6 m³.
    H,
}

impl IsoClass {
    /// The class's displacement PSD at n0 = 0.1 cycle/m, G_d(n0), m³.
    pub fn g_d_n0_m3(self) -> f64 {
        16e-6 * 4f64.powi(self as i32)
    }
}

/// Left/right relation of an ISO 8608 road.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum IsoTracks {
    /// Left and right from different random streams (uncorrelated).
    #[default]
    Independent,
    /// The same profile on both tracks (no roll input).
    Identical,
}

/// Random road with G_d(n) = G_d(n0) (n/n0)^-2, n0 = 0.1 cycle/m, synthesised as a sum of cosines with
/// amplitudes √(2 G_d(n_k) Δn) and seeded random phases on a periodic grid (see [`Road::build`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Iso8608Spec {
    /// Road class `A`..`H`. Give at most one of `class` and `g_d_n0_m3`; if neither, class C.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub class: Option<IsoClass>,
    /// G_d(n0) in m³ (> 0), instead of a class.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub g_d_n0_m3: Option<f64>,
    /// Random seed. Default 1.
    pub seed: u64,
    /// `independent` (default) or `identical` left and right tracks.
    pub tracks: IsoTracks,
    /// Lowest spatial frequency synthesised, cycle/m, > 0. Default 0.01 cycle/m.
    pub n_min_cycles_per_m: f64,
    /// Highest spatial frequency, cycle/m, in (n_min, 1/(2 spacing_m)]. Default 10 cycle/m.
    pub n_max_cycles_per_m: f64,
    /// Grid spacing, m, in (0, 1]; heights between grid points are interpolated linearly. Default 0.05 m.
    pub spacing_m: f64,
    /// Length of the raised-cosine fade-in from x = 0, m, >= 0. Default 20 m.
    pub fade_in_m: f64,
}

impl Default for Iso8608Spec {
    fn default() -> Self {
        Self {
            class: None,
            g_d_n0_m3: None,
            seed: 1,
            tracks: IsoTracks::Independent,
            n_min_cycles_per_m: 0.01,
            n_max_cycles_per_m: 10.0,
            spacing_m: 0.05,
            fade_in_m: 20.0,
        }
    }
}

impl Iso8608Spec {
    /// The G_d(n0) in use, m³: the override, else the class's value (class C if neither is given).
    pub fn g_d_n0_m3(&self) -> f64 {
        self.g_d_n0_m3
            .unwrap_or_else(|| self.class.unwrap_or(IsoClass::C).g_d_n0_m3())
    }
}

/// Profile from a CSV file with columns `distance_m` and either `height_m` (both tracks) or `left_m` and
/// `right_m`; `#` starts a comment line. Distances strictly increasing. The road is 0 m before the first
/// point (and at x <= 0), linear between points, and holds the last value beyond the last point; a
/// non-zero first height is therefore a step, so start a profile at 0 m height.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CsvRoadSpec {
    /// The file, relative to the scenario file's folder (or absolute). Required.
    pub path: PathBuf,
}

/// Largest ISO 8608 grid (points per track, 4 MiB): 26.2 km at the default 0.05 m spacing. A longer
/// road repeats this tile, so memory stays bounded however long the run (a 10 h run at 80 km/h is 800 km).
/// The tile's lowest line, 1/26.2 km, lies far below the 0.01 cycle/m the spectrum starts at, so the PSD
/// is the same.
const MAX_GRID: usize = 1 << 19;
/// Smallest ISO 8608 grid, so short drive cycles share one realisation per seed (3.3 km at 0.05 m).
const MIN_GRID: usize = 1 << 16;

impl RoadSpec {
    /// Range checks of every field; the returned Invalid's `field` is a dotted path relative to the road
    /// mapping, e.g. "bumps.height_m" or "iso8608.class".
    pub fn validate(&self) -> Result<(), Invalid> {
        match self {
            RoadSpec::Flat | RoadSpec::Csv(_) => Ok(()),
            RoadSpec::Bumps(b) => validate_bumps(b).map_err(|e| e.within("bumps")),
            RoadSpec::Sine(s) => validate_sine(s).map_err(|e| e.within("sine")),
            RoadSpec::Iso8608(i) => validate_iso(i).map_err(|e| e.within("iso8608")),
        }
    }

    /// Short name for tables, e.g. "bumps 0.05 m / 5 m every 25 m", "ISO 8608 class C".
    pub fn describe(&self) -> String {
        match self {
            RoadSpec::Flat => "flat".to_string(),
            RoadSpec::Bumps(b) => {
                let size = format!("{} m / {} m", b.height_m, b.length_m);
                let mut s = match b.count {
                    Some(1) => format!("single bump {size} at {} m", b.first_at_m),
                    Some(n) => format!("{n} bumps {size} every {} m", b.spacing_m),
                    None => format!("bumps {size} every {} m", b.spacing_m),
                };
                match b.tracks {
                    BumpTracks::Both => {}
                    BumpTracks::Left => s.push_str(", left track"),
                    BumpTracks::Right => s.push_str(", right track"),
                }
                s
            }
            RoadSpec::Sine(s) if s.phase_right_rad == 0.0 => {
                format!("sine {} m / {} m", s.amplitude_m, s.wavelength_m)
            }
            RoadSpec::Sine(s) => format!(
                "sine {} m / {} m, right {} rad",
                s.amplitude_m, s.wavelength_m, s.phase_right_rad
            ),
            RoadSpec::Iso8608(i) => {
                let mut s = match (i.class, i.g_d_n0_m3) {
                    (_, Some(g)) => format!("ISO 8608 G_d(n0) = {g} m^3"),
                    (c, None) => format!("ISO 8608 class {:?}", c.unwrap_or(IsoClass::C)),
                };
                if i.tracks == IsoTracks::Identical {
                    s.push_str(", identical tracks");
                }
                s
            }
            RoadSpec::Csv(c) => format!("CSV {}", c.path.display()),
        }
    }
}

fn validate_bumps(b: &BumpsSpec) -> Result<(), Invalid> {
    check::in_range_open_low("height_m", b.height_m, 0.0, 0.5, "m")?;
    check::positive("length_m", b.length_m, "m")?;
    check::positive("spacing_m", b.spacing_m, "m")?;
    check::non_negative("first_at_m", b.first_at_m, "m")?;
    if b.count == Some(0) {
        return Err(Invalid::new(
            "count",
            "must be >= 1 (omit it for bumps to the end of the road)",
        ));
    }
    if b.count != Some(1) && b.length_m > b.spacing_m {
        let msg = format!(
            "bumps overlap: must be <= spacing_m = {} m, got {}",
            b.spacing_m, b.length_m
        );
        return Err(Invalid::new("length_m", msg));
    }
    Ok(())
}

fn validate_sine(s: &SineSpec) -> Result<(), Invalid> {
    check::in_range_open_low("amplitude_m", s.amplitude_m, 0.0, 0.5, "m")?;
    check::positive("wavelength_m", s.wavelength_m, "m")?;
    check::finite("phase_right_rad", s.phase_right_rad, "rad")
}

fn validate_iso(i: &Iso8608Spec) -> Result<(), Invalid> {
    if i.class.is_some() && i.g_d_n0_m3.is_some() {
        return Err(Invalid::new(
            "class",
            "give either class or g_d_n0_m3, not both",
        ));
    }
    if let Some(g) = i.g_d_n0_m3 {
        check::positive("g_d_n0_m3", g, "m^3")?;
    }
    check::in_range_open_low("spacing_m", i.spacing_m, 0.0, 1.0, "m")?;
    check::positive("n_min_cycles_per_m", i.n_min_cycles_per_m, "cycle/m")?;
    let (lo, hi) = (i.n_min_cycles_per_m, 0.5 / i.spacing_m);
    let unit = "cycle/m (above n_min_cycles_per_m, at most 1/(2 spacing_m))";
    check::in_range_open_low("n_max_cycles_per_m", i.n_max_cycles_per_m, lo, hi, unit)?;
    check::non_negative("fade_in_m", i.fade_in_m, "m")
}

/// A built road, cheap to evaluate.
#[derive(Debug, Clone)]
pub struct Road {
    profile: Profile,
    /// Both tracks are the same profile: [`Road::heights_m`] computes one.
    same_tracks: bool,
}

#[derive(Debug, Clone)]
enum Profile {
    Flat,
    Bumps(BumpsSpec, BumpShape),
    Sine(SineSpec),
    Grid(Grid),
    Table(Table),
}

/// Constants of the 1-cos bump shape, from its spec.
#[derive(Debug, Clone)]
struct BumpShape {
    /// h / 2, m.
    half_height_m: f64,
    /// 2π / λ, rad/m.
    rad_per_m: f64,
}

/// ISO 8608 profile on a periodic uniform grid; `right` is None for identical tracks.
#[derive(Debug, Clone)]
struct Grid {
    left: Vec<f64>,
    right: Option<Vec<f64>>,
    dx_m: f64,
    period_m: f64,
    fade_in_m: f64,
}

/// Piecewise-linear CSV profile; `bucket[b]` is the interval holding `x[0] + b / inv_width`, so a
/// lookup only searches the few points inside one bucket.
#[derive(Debug, Clone)]
struct Table {
    x: Vec<f64>,
    left: Vec<f64>,
    right: Option<Vec<f64>>,
    bucket: Vec<usize>,
    inv_width: f64,
}

/// The left track, or the right one if it differs.
#[inline]
fn track<'a>(left: &'a [f64], right: &'a Option<Vec<f64>>, side: Side) -> &'a [f64] {
    match (side, right) {
        (Side::Right, Some(r)) => r,
        _ => left,
    }
}

/// Raised-cosine ramp from 0 at x = 0 to 1 at x = `len` (1 beyond), zero slope at both ends.
#[inline]
fn ramp(x: f64, len: f64) -> f64 {
    if x < len {
        0.5 * (1.0 - (PI * x / len).cos())
    } else {
        1.0
    }
}

impl Road {
    /// Build from a checked spec. `length_m` is the longest distance the front wheels will reach (the sim
    /// passes the drive cycle distance + margin); `base_dir` resolves relative CSV paths (the scenario
    /// file's folder). Errors: `Error::Data{file, field, message}` for a bad CSV (naming the line and
    /// column) or a spec that fails [`RoadSpec::validate`] (file "road"), `Error::Io` for a missing file.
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
        let bad = |inv: Invalid| inv.in_file("road");
        spec.validate().map_err(bad)?;
        check::non_negative("length_m", length_m, "m").map_err(bad)?;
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
            RoadSpec::Iso8608(i) => {
                let points = (length_m / i.spacing_m).ceil() + 1.0;
                let n = if points >= MAX_GRID as f64 {
                    MAX_GRID
                } else {
                    (points as usize)
                        .next_power_of_two()
                        .clamp(MIN_GRID, MAX_GRID)
                };
                Profile::Grid(Grid {
                    left: iso_track(i, n, 0),
                    right: (i.tracks == IsoTracks::Independent).then(|| iso_track(i, n, 1)),
                    dx_m: i.spacing_m,
                    period_m: n as f64 * i.spacing_m,
                    fade_in_m: i.fade_in_m,
                })
            }
            RoadSpec::Csv(c) => Profile::Table(read_csv(&base_dir.join(&c.path))?),
        };
        let same_tracks = match &profile {
            Profile::Flat => true,
            Profile::Bumps(b, _) => b.tracks == BumpTracks::Both,
            Profile::Sine(s) => s.phase_right_rad == 0.0,
            Profile::Grid(g) => g.right.is_none(),
            Profile::Table(t) => t.right.is_none(),
        };
        Ok(Road {
            profile,
            same_tracks,
        })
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

    /// Road height of track `side` at longitudinal position `x_m`, m. Exactly 0.0 for x_m <= 0. O(1).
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
            Profile::Grid(g) => {
                let z = track(&g.left, &g.right, side);
                let pos = if x_m < g.period_m {
                    x_m
                } else {
                    x_m % g.period_m
                } / g.dx_m;
                let j = (pos as usize).min(z.len() - 1);
                let j1 = if j + 1 == z.len() { 0 } else { j + 1 };
                let h = z[j] + (pos - j as f64) * (z[j1] - z[j]);
                h * ramp(x_m, g.fade_in_m)
            }
            Profile::Table(t) => {
                let (x, z, n) = (&t.x, track(&t.left, &t.right, side), t.x.len());
                if x_m < x[0] {
                    return 0.0;
                }
                if x_m >= x[n - 1] {
                    return z[n - 1];
                }
                let b = (((x_m - x[0]) * t.inv_width) as usize).min(t.bucket.len() - 2);
                let (lo, hi) = (t.bucket[b], t.bucket[b + 1]);
                let p = lo + x[lo..=hi].partition_point(|&v| v <= x_m);
                let i = p.saturating_sub(1).min(n - 2);
                let w = ((x_m - x[i]) / (x[i + 1] - x[i])).clamp(0.0, 1.0);
                z[i] + w * (z[i + 1] - z[i])
            }
        }
    }
}

/// One ISO 8608 track on an N-point periodic grid from ChaCha8 stream `stream` of the spec's seed.
fn iso_track(spec: &Iso8608Spec, n: usize, stream: u64) -> Vec<f64> {
    const N0: f64 = 0.1;
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    rng.set_stream(stream);
    let dn = 1.0 / (n as f64 * spec.spacing_m);
    let g0 = spec.g_d_n0_m3();
    let mut coef = vec![Complex::new(0.0, 0.0); n];
    for (k, c) in coef.iter_mut().enumerate().take(n / 2).skip(1) {
        let u = (rng.next_u64() >> 11) as f64 * 2f64.powi(-53);
        let n_k = k as f64 * dn;
        if n_k >= spec.n_min_cycles_per_m && n_k <= spec.n_max_cycles_per_m {
            let amp = (2.0 * g0 * (n_k / N0).powi(-2) * dn).sqrt();
            *c = Complex::from_polar(amp, 2.0 * PI * u);
        }
    }
    FftPlannerScalar::new()
        .plan_fft_inverse(n)
        .process(&mut coef);
    coef.iter().map(|c| c.re).collect()
}

/// Reads a CSV road profile.
fn read_csv(path: &Path) -> Result<Table> {
    let file = path.display().to_string();
    let err = |field: String, message: String| Error::Data {
        file: file.clone(),
        field,
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    // Drop comment and blank lines ourselves, remembering the original line numbers: the csv crate's
    // positions do not count the lines it skips.
    let kept: Vec<(usize, &str)> = (1..)
        .zip(text.trim_start_matches('\u{feff}').lines())
        .filter(|(_, l)| !(l.trim().is_empty() || l.trim_start().starts_with('#')))
        .collect();
    let filtered = kept.iter().map(|(_, l)| *l).collect::<Vec<_>>().join("\n");
    let line_of = |p: Option<&csv::Position>| {
        p.and_then(|p| kept.get((p.line() as usize).checked_sub(1)?))
            .map_or(0, |k| k.0)
    };
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(filtered.as_bytes());
    let at = |e: &csv::Error| format!("line {}", line_of(e.position()));
    let header = rdr
        .headers()
        .map_err(|e| err(at(&e), e.to_string()))?
        .clone();
    let wanted = "columns distance_m and either height_m or left_m, right_m";
    if let Some(u) = header
        .iter()
        .find(|h| !["distance_m", "height_m", "left_m", "right_m"].contains(h))
    {
        return Err(err(
            "header".into(),
            format!("unknown column '{u}'; allowed: {wanted}"),
        ));
    }
    let col = |name: &str| header.iter().position(|h| h == name);
    let cols: Vec<(usize, &str)> = match (
        col("distance_m"),
        col("height_m"),
        col("left_m"),
        col("right_m"),
    ) {
        (Some(d), Some(h), None, None) => vec![(d, "distance_m"), (h, "height_m")],
        (Some(d), None, Some(l), Some(r)) => vec![(d, "distance_m"), (l, "left_m"), (r, "right_m")],
        _ => {
            return Err(err(
                "header".into(),
                format!(
                    "needs {wanted}, got: {}",
                    header.iter().collect::<Vec<_>>().join(", ")
                ),
            ))
        }
    };
    let mut data: Vec<Vec<f64>> = vec![Vec::new(); cols.len()];
    for rec in rdr.records() {
        let rec = rec.map_err(|e| err(at(&e), e.to_string()))?;
        let line = line_of(rec.position());
        for (k, (&(c, name), column)) in cols.iter().zip(data.iter_mut()).enumerate() {
            let text = rec.get(c).unwrap_or("");
            let v = match text.parse::<f64>() {
                Ok(v) if v.is_finite() => v,
                _ => {
                    return Err(err(
                        format!("line {line}, column {name}"),
                        format!("must be a finite number, got '{text}'"),
                    ))
                }
            };
            if let (0, Some(&prev)) = (k, column.last()) {
                if v <= prev {
                    return Err(err(
                        format!("line {line}, column {name}"),
                        format!("distance must be strictly increasing, but {v} follows {prev}"),
                    ));
                }
            }
            column.push(v);
        }
    }
    let n = data[0].len();
    if n < 2 {
        return Err(err(
            "rows".into(),
            format!("needs at least 2 data rows, got {n}"),
        ));
    }
    let right = if data.len() == 3 { data.pop() } else { None };
    let left = data.pop().unwrap_or_default();
    let x = data.pop().unwrap_or_default();
    // n buckets over [x0, x_last]; bucket[b] = interval containing x0 + b·width.
    let width = (x[n - 1] - x[0]) / n as f64;
    let bucket = (0..=n)
        .map(|b| {
            x.partition_point(|&v| v <= x[0] + b as f64 * width)
                .saturating_sub(1)
                .min(n - 2)
        })
        .collect();
    let inv_width = 1.0 / width;
    Ok(Table {
        x,
        left,
        right,
        bucket,
        inv_width,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rustfft::FftPlanner;

    fn yaml(s: &str) -> Result<RoadSpec, serde_yaml::Error> {
        serde_yaml::from_str(s)
    }

    fn build(s: &str, length_m: f64) -> Road {
        Road::build(&yaml(s).unwrap(), length_m, Path::new(".")).unwrap()
    }

    fn iso(class: &str, seed: u64, tracks: &str, length_m: f64) -> Road {
        build(
            &format!("iso8608: {{class: {class}, seed: {seed}, tracks: {tracks}}}"),
            length_m,
        )
    }

    /// A CSV file under the temp dir with a name unique to this test and process.
    fn temp_csv(name: &str, text: &str) -> PathBuf {
        let p = std::env::temp_dir().join(format!("ashev-road-{}-{name}.csv", std::process::id()));
        std::fs::write(&p, text).unwrap();
        p
    }

    fn build_csv(path: &str, base_dir: &Path) -> Road {
        let spec = RoadSpec::Csv(CsvRoadSpec { path: path.into() });
        Road::build(&spec, 1.0, base_dir).unwrap()
    }

    /// One-sided PSD by Welch's method: Hann window, 50 % overlap, mean removed per segment.
    fn welch(z: &[f64], dx_m: f64, nseg: usize) -> Vec<(f64, f64)> {
        let w: Vec<f64> = (0..nseg)
            .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / nseg as f64).cos())
            .collect();
        let u: f64 = w.iter().map(|v| v * v).sum();
        let fft = FftPlanner::new().plan_fft_forward(nseg);
        let mut acc = vec![0.0; nseg / 2 + 1];
        let mut count = 0;
        for start in (0..=z.len() - nseg).step_by(nseg / 2) {
            let seg = &z[start..start + nseg];
            let mean = seg.iter().sum::<f64>() / nseg as f64;
            let mut buf: Vec<Complex<f64>> = seg
                .iter()
                .zip(&w)
                .map(|(v, wi)| Complex::new((v - mean) * wi, 0.0))
                .collect();
            fft.process(&mut buf);
            acc.iter_mut()
                .zip(&buf)
                .for_each(|(a, c)| *a += c.norm_sqr());
            count += 1;
        }
        let df = 1.0 / (nseg as f64 * dx_m);
        acc.iter()
            .enumerate()
            .map(|(j, a)| (j as f64 * df, 2.0 * a * dx_m / (u * count as f64)))
            .collect()
    }

    #[test]
    fn iso8608_psd_matches_class_formula() {
        // 4 km of class C after the fade-in, sampled at 0.037 m (not a multiple of the 0.05 m grid).
        let road = iso("C", 7, "independent", 4100.0);
        let dx = 0.037;
        let z: Vec<f64> = (0..108_000)
            .map(|i| road.height_m(Side::Left, 25.0 + i as f64 * dx))
            .collect();
        let g = |n: f64| 256e-6 * (n / 0.1f64).powi(-2);
        let psd = welch(&z, dx, 4096);
        let in_band = |lo: f64, hi: f64| psd.iter().filter(move |(n, _)| *n >= lo && *n < hi);
        let ratios: Vec<f64> = in_band(0.05, 2.0).map(|&(n, s)| s / g(n)).collect();
        let mean_ratio = ratios.iter().sum::<f64>() / ratios.len() as f64;
        assert!(
            (mean_ratio - 1.0).abs() < 0.15,
            "mean PSD ratio {mean_ratio}"
        );
        for (lo, hi) in [(0.05, 0.2), (0.2, 0.5), (0.5, 1.0), (1.0, 2.0)] {
            let (est, formula): (f64, f64) =
                in_band(lo, hi).fold((0.0, 0.0), |(e, f), &(n, s)| (e + s, f + g(n)));
            assert!(
                (est / formula - 1.0).abs() < 0.15,
                "band {lo}-{hi}: ratio {}",
                est / formula
            );
        }
        // Class D has 4x the PSD of class C: same phases, twice the amplitude.
        let d = iso("D", 7, "independent", 4100.0);
        for x in [0.3, 19.0, 123.456, 3000.0] {
            let (c, dd) = (road.height_m(Side::Right, x), d.height_m(Side::Right, x));
            assert!(
                (dd - 2.0 * c).abs() <= 1e-12 * c.abs().max(1e-3),
                "x {x}: {dd} vs 2 x {c}"
            );
        }
        assert_eq!(IsoClass::D.g_d_n0_m3(), 4.0 * IsoClass::C.g_d_n0_m3());
        assert_eq!(IsoClass::A.g_d_n0_m3(), 16e-6);
        assert!((IsoClass::H.g_d_n0_m3() - 262_144e-6).abs() < 1e-15);
    }

    fn correlation(a: &[f64], b: &[f64]) -> f64 {
        let dot = |p: &[f64], q: &[f64]| p.iter().zip(q).map(|(x, y)| x * y).sum::<f64>();
        dot(a, b) / (dot(a, a) * dot(b, b)).sqrt()
    }

    #[test]
    fn iso8608_long_roads_repeat_one_bounded_tile() {
        // 800 km (a 10 h run at 80 km/h) is built as the largest tile, repeated: bounded memory, and the
        // same road as any other length in the top bracket.
        let long = iso("C", 5, "independent", 800e3);
        let Profile::Grid(g) = &long.profile else {
            panic!("not a grid")
        };
        assert_eq!(g.left.len(), MAX_GRID);
        let period = g.period_m;
        assert!((period - MAX_GRID as f64 * 0.05).abs() < 1e-6);
        let bracket = iso("C", 5, "independent", 0.75 * period);
        for x in [30.0, 1234.5, 40_000.0] {
            for side in [Side::Left, Side::Right] {
                assert_eq!(long.height_m(side, x), bracket.height_m(side, x));
                let again = long.height_m(side, x + 7.0 * period);
                assert!(
                    (again - long.height_m(side, x)).abs() < 1e-12,
                    "{x}: {again}"
                );
            }
        }
    }

    #[test]
    fn iso8608_tracks_and_seeds() {
        let xs: Vec<f64> = (0..60_000).map(|i| 20.0 + i as f64 * 0.05).collect();
        let sample = |r: &Road, side| {
            xs.iter()
                .map(|&x| r.height_m(side, x))
                .collect::<Vec<f64>>()
        };
        let slope = |z: &[f64]| z.windows(2).map(|w| w[1] - w[0]).collect::<Vec<f64>>();
        let ind = iso("C", 3, "independent", 3000.0);
        let (l, r) = (sample(&ind, Side::Left), sample(&ind, Side::Right));
        // Slopes have a white spectrum, so their sample correlation is tight around 0 for independent tracks.
        let rho = correlation(&slope(&l), &slope(&r));
        assert!(rho.abs() < 0.05, "slope correlation {rho}");
        assert!(correlation(&l, &r).abs() < 0.3);
        let same = iso("C", 3, "identical", 3000.0);
        assert_eq!(sample(&same, Side::Left), sample(&same, Side::Right));
        assert_eq!(
            sample(&same, Side::Left),
            l,
            "identical tracks are the left stream"
        );
        assert_eq!(sample(&iso("C", 3, "independent", 3000.0), Side::Right), r);
        let other = sample(&iso("C", 4, "independent", 3000.0), Side::Left);
        let max_diff = l
            .iter()
            .zip(&other)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            max_diff > 0.005,
            "seeds 3 and 4 differ by at most {max_diff} m"
        );
    }

    #[test]
    fn zero_at_and_before_start_for_every_kind() {
        let csv = temp_csv("start", "distance_m,height_m\n-5,0.1\n0,0\n10,0.02\n");
        let kinds = [
            "flat: {}".to_string(),
            "bumps: {first_at_m: 0.0}".into(),
            "sine: {amplitude_m: 0.01, wavelength_m: 10.0, phase_right_rad: 1.0}".into(),
            "iso8608: {class: H}".into(),
            format!("csv: {{path: {}}}", csv.display()),
        ];
        for k in &kinds {
            let road = build(k, 500.0);
            for side in [Side::Left, Side::Right] {
                for x in [0.0, -0.0, -1e-12, -2.7, -1e9, f64::NEG_INFINITY] {
                    assert_eq!(road.height_m(side, x), 0.0, "{k} at {x}");
                }
                assert!(road.height_m(side, 1e-6).abs() < 1e-8, "{k} jumps at 0+");
            }
        }
        std::fs::remove_file(csv).ok();
    }

    #[test]
    fn bumps_have_analytic_shape_and_count() {
        let road = build("bumps: {height_m: 0.08, length_m: 4.0, spacing_m: 30.0, first_at_m: 10.0, count: 3, tracks: left}", 500.0);
        let z = |x| road.height_m(Side::Left, x);
        for i in 0..3 {
            let start = 10.0 + 30.0 * i as f64;
            assert!((z(start + 2.0) - 0.08).abs() < 1e-15, "peak of bump {i}");
            assert!((z(start + 1.0) - 0.04).abs() < 1e-15, "quarter of bump {i}");
            assert!(z(start + 1.99) < z(start + 2.0) && z(start + 2.01) < z(start + 2.0));
            assert_eq!(z(start + 4.5), 0.0);
            assert_eq!(z(start - 0.5), 0.0);
            assert_eq!(
                road.height_m(Side::Right, start + 2.0),
                0.0,
                "right track is flat"
            );
        }
        assert_eq!(z(100.0 + 2.0), 0.0, "a 4th bump despite count 3");
        let endless = build("bumps: {}", 1e5);
        assert!((endless.height_m(Side::Right, 25.0 + 25.0 * 3000.0 + 2.5) - 0.05).abs() < 1e-12);
        let single = build("bumps: {count: 1}", 1e3);
        assert!((single.height_m(Side::Left, 27.5) - 0.05).abs() < 1e-15);
        assert_eq!(single.height_m(Side::Left, 52.5), 0.0);
    }

    #[test]
    fn sine_values() {
        let road = build(
            "sine: {amplitude_m: 0.01, wavelength_m: 8.0, phase_right_rad: 1.5707963267948966}",
            500.0,
        );
        assert!((road.height_m(Side::Left, 8.0 * 10.25) - 0.01).abs() < 1e-15);
        assert!((road.height_m(Side::Left, 8.0 * 10.75) + 0.01).abs() < 1e-15);
        assert!((road.height_m(Side::Right, 8.0 * 30.0) - 0.01).abs() < 1e-15);
        // Inside the ramp-in wavelength: w(λ/4) = (1 - cos π/4)/2.
        let w = 0.5 * (1.0 - (PI / 4.0).cos());
        assert!((road.height_m(Side::Left, 2.0) - 0.01 * w).abs() < 1e-15);
    }

    #[test]
    fn yaml_kinds_round_trip_and_errors() {
        let examples = [
            "flat: {}",
            "bumps: {height_m: 0.05, length_m: 5.0, spacing_m: 25.0, first_at_m: 20.0, count: 3, tracks: both}",
            "sine: {amplitude_m: 0.01, wavelength_m: 10.0}",
            "iso8608: {class: C, seed: 1, tracks: independent}",
            "iso8608: {g_d_n0_m3: 3.0e-4, tracks: identical, spacing_m: 0.1, n_max_cycles_per_m: 5.0}",
            "csv: {path: profile.csv}",
        ];
        for e in examples {
            let spec = yaml(e).unwrap_or_else(|err| panic!("{e}: {err}"));
            spec.validate().unwrap();
            let text = serde_yaml::to_string(&spec).unwrap();
            assert_eq!(yaml(&text).unwrap(), spec, "round trip of {e} via\n{text}");
        }
        assert_eq!(yaml("flat: {}").unwrap(), RoadSpec::Flat);
        let RoadSpec::Bumps(b) = yaml("bumps: {}").unwrap() else {
            panic!()
        };
        assert_eq!(
            (b.height_m, b.length_m, b.spacing_m, b.first_at_m, b.count),
            (0.05, 5.0, 25.0, 25.0, None)
        );
        assert_eq!(
            yaml("bumps: {count: 3}").unwrap().describe(),
            "3 bumps 0.05 m / 5 m every 25 m"
        );
        assert_eq!(yaml("iso8608: {}").unwrap().describe(), "ISO 8608 class C");
        let msg = |s: &str| yaml(s).unwrap_err().to_string();
        assert!(msg("bumps: {hieght_m: 0.1}").contains("hieght_m"));
        assert!(msg("gravel: {}").contains("gravel"));
        assert!(msg("flat: {extra: 1}").contains("extra"));
        assert!(
            msg("iso8608: {class: Z}").contains("Z"),
            "{}",
            msg("iso8608: {class: Z}")
        );
        for two in [
            "{flat: {}, sine: {amplitude_m: 0.01, wavelength_m: 10.0}}",
            "{}",
        ] {
            assert!(msg(two).contains(KINDS), "{}", msg(two));
            assert!(msg(two).ends_with(if two == "{}" {
                "none"
            } else {
                "got flat, sine"
            }));
        }
        let field = |s: &str| yaml(s).unwrap().validate().unwrap_err().field;
        assert_eq!(field("bumps: {height_m: -0.05}"), "bumps.height_m");
        assert_eq!(field("bumps: {spacing_m: 0.0}"), "bumps.spacing_m");
        assert_eq!(field("bumps: {count: 0}"), "bumps.count");
        assert_eq!(field("bumps: {length_m: 30.0}"), "bumps.length_m");
        assert_eq!(
            field("sine: {amplitude_m: 0.01, wavelength_m: 0.0}"),
            "sine.wavelength_m"
        );
        assert_eq!(
            field("iso8608: {class: A, g_d_n0_m3: 1e-5}"),
            "iso8608.class"
        );
        assert_eq!(field("iso8608: {spacing_m: 0.0}"), "iso8608.spacing_m");
        assert_eq!(
            field("iso8608: {spacing_m: 0.2}"),
            "iso8608.n_max_cycles_per_m"
        );
        let err = Road::build(
            &yaml("bumps: {height_m: -1.0}").unwrap(),
            10.0,
            Path::new("."),
        )
        .unwrap_err();
        assert!(
            matches!(err, Error::Data { ref field, .. } if field == "bumps.height_m"),
            "{err}"
        );
    }

    #[test]
    fn csv_profiles_read_interpolate_and_report_rows() {
        let text = "# measured test profile\nright_m, distance_m, left_m\n0, 0, 0\n# a comment row\n0.02, 10, 0.01\n0.02, 20, -0.01\n";
        let path = temp_csv("good", text);
        let dir = path.parent().unwrap();
        let name = path.file_name().unwrap().to_str().unwrap();
        let road = build(&format!("csv: {{path: {}}}", path.display()), 1.0);
        assert!((road.height_m(Side::Left, 5.0) - 0.005).abs() < 1e-15);
        assert!((road.height_m(Side::Right, 15.0) - 0.02).abs() < 1e-15);
        assert!((road.height_m(Side::Left, 12.5) - 0.005).abs() < 1e-15);
        assert_eq!(
            road.height_m(Side::Left, 1e6),
            -0.01,
            "holds the last value"
        );
        // Relative path resolved against base_dir.
        let rel = build_csv(name, dir);
        assert_eq!(
            rel.height_m(Side::Left, 12.5),
            road.height_m(Side::Left, 12.5)
        );
        std::fs::remove_file(&path).ok();

        let cases = [
            (
                "dup",
                "distance_m,height_m\n0,0\n5,0.01\n# c\n5,0.02\n",
                "line 5, column distance_m",
                "strictly increasing",
            ),
            (
                "nan",
                "distance_m,height_m\n0,0\n5,abc\n",
                "line 3, column height_m",
                "abc",
            ),
            ("cols", "distance_m,left_m\n0,0\n", "header", "height_m"),
            ("short", "distance_m,height_m\n0,0\n", "rows", "2 data rows"),
        ];
        for (tag, text, want_field, want_msg) in cases {
            let path = temp_csv(tag, text);
            let spec = RoadSpec::Csv(CsvRoadSpec { path: path.clone() });
            match Road::build(&spec, 1.0, Path::new("/nonexistent")) {
                Err(Error::Data {
                    file,
                    field,
                    message,
                }) => {
                    assert_eq!(file, path.display().to_string());
                    assert_eq!(field, want_field, "{tag}: {message}");
                    assert!(message.contains(want_msg), "{tag}: {message}");
                }
                other => panic!("{tag}: expected a data error, got {other:?}"),
            }
            std::fs::remove_file(path).ok();
        }
        // The shipped example: a 75 mm speed table with 1.5 m ramps from 30 m.
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/roads");
        let example = build_csv("speed_table.csv", &dir);
        assert_eq!(example.height_m(Side::Left, 33.0), 0.075);
        assert!((example.height_m(Side::Right, 30.75) - 0.0375).abs() < 1e-15);
        let missing = RoadSpec::Csv(CsvRoadSpec {
            path: "no-such-road.csv".into(),
        });
        assert!(matches!(
            Road::build(&missing, 1.0, &dir),
            Err(Error::Io { .. })
        ));
    }
}
