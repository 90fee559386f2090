//! What the user writes under `road:`: one kind per road, checked by [`RoadSpec::validate`].

use super::measured::{PastEnd, RoadColumns};
use crate::check;
use crate::check::num;
use crate::error::Invalid;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// What the user writes under `road:`: a mapping with exactly one key naming the kind, e.g.
/// `{bumps: {height_m: 0.05}}`, `{sine: {amplitude_m: 0.01, wavelength_m: 10.0}}`,
/// `{iso8608: {class: C, seed: 1}}`, `{csv: {path: profile.csv}}` or `{flat: {}}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
    /// A profile's points written in the scenario (or set from arrays in Python).
    Samples(RoadSamples),
}

/// `flat:` takes no fields (`flat: {}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FlatSpec {}

/// The raw one-key-per-kind form of [`RoadSpec`] as it appears in YAML.
#[derive(Debug, Clone, Default, Serialize, Deserialize, schemars::JsonSchema)]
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
    /// `samples: {...}`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<RoadSamples>,
}

/// The keys naming a road's kind: `road:` holds exactly one of them (the fields of [`RawRoadSpec`]).
pub const ROAD_KINDS: [&str; 6] = ["flat", "bumps", "sine", "iso8608", "csv", "samples"];

impl TryFrom<RawRoadSpec> for RoadSpec {
    type Error = String;
    fn try_from(raw: RawRoadSpec) -> Result<Self, String> {
        let RawRoadSpec {
            flat,
            bumps,
            sine,
            iso8608,
            csv,
            samples,
        } = raw;
        let kinds: Vec<(&str, RoadSpec)> = [
            flat.map(|_| ("flat", RoadSpec::Flat)),
            bumps.map(|b| ("bumps", RoadSpec::Bumps(b))),
            sine.map(|s| ("sine", RoadSpec::Sine(s))),
            iso8608.map(|i| ("iso8608", RoadSpec::Iso8608(i))),
            csv.map(|c| ("csv", RoadSpec::Csv(c))),
            samples.map(|p| ("samples", RoadSpec::Samples(p))),
        ]
        .into_iter()
        .flatten()
        .collect();
        crate::check::exactly_one("road", "kind", &ROAD_KINDS, kinds)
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
            RoadSpec::Samples(p) => raw.samples = Some(p),
        }
        raw
    }
}

/// Which tracks carry the bumps; the other track is flat.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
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
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum IsoTracks {
    /// Left and right from different random streams (uncorrelated).
    #[default]
    Independent,
    /// The same profile on both tracks (no roll input).
    Identical,
}

/// Random road with G_d(n) = G_d(n0) (n/n0)^-2, n0 = 0.1 cycle/m, synthesised as a sum of cosines with
/// amplitudes √(2 G_d(n_k) Δn) and seeded random phases on a periodic grid (see [`super::Road::build`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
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
/// `right_m` (or the columns and units `columns` names); `#` starts a comment line. Distances strictly
/// increasing. The road is 0 m before the first point (and at x <= 0) and linear between points; a
/// non-zero first height is therefore a step, so start a profile at 0 m height. A profile shorter than
/// the distance the cycle drives is refused unless `past_end` says what the road is past its last point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CsvRoadSpec {
    /// The file, relative to the scenario file's folder (or absolute). Required.
    pub path: PathBuf,
    /// The columns and their units, for a header other than `distance_m`, `height_m` (or `left_m`,
    /// `right_m`) in metres. Omitted: those names, in metres.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub columns: Option<RoadColumns>,
    /// The field separator, one character: `,` (default), `;`, `"\t"` (tab), `|`, ...
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub separator: Option<char>,
    /// What the road is past its last point: `repeat`, `hold` or `flat`. Omitted: a profile shorter
    /// than the distance the cycle drives is refused.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub past_end: Option<PastEnd>,
}

impl CsvRoadSpec {
    /// A CSV road at `path` with the default columns, separator and no `past_end`.
    pub fn at(path: impl Into<PathBuf>) -> Self {
        Self {
            path: path.into(),
            columns: None,
            separator: None,
            past_end: None,
        }
    }
}

/// A road profile's points written in the scenario: the columns of a road CSV ([`CsvRoadSpec`]), as
/// lists of equal length (at least 2, at most [`MAX_POINTS`]), checked point by point as a CSV's rows
/// are: `distance_m` with `height_m` (both tracks), or with `left_m` and `right_m`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RoadSamples {
    /// Distances along the road, m: strictly increasing, within ±1e7.
    pub distance_m: Vec<f64>,
    /// Heights of both tracks, m, within ±0.5.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height_m: Option<Vec<f64>>,
    /// Heights of the left track, m (with `right_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub left_m: Option<Vec<f64>>,
    /// Heights of the right track, m (with `left_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub right_m: Option<Vec<f64>>,
    /// What the road is past its last point: `repeat`, `hold` or `flat`. Omitted: a profile shorter
    /// than the distance the cycle drives is refused.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub past_end: Option<PastEnd>,
}

/// Most points a road written in the scenario may hold (`road: {samples: ...}`); a longer measured
/// profile belongs in a CSV file.
pub const MAX_POINTS: usize = 1_000_000;

impl RoadSamples {
    /// The tracks given (`height_m`, or `left_m` and `right_m`) by name; else why not (field relative
    /// to `samples`).
    pub(super) fn tracks(&self) -> Result<Vec<(&'static str, &[f64])>, Invalid> {
        match (&self.height_m, &self.left_m, &self.right_m) {
            (Some(h), None, None) => Ok(vec![("height_m", h)]),
            (None, Some(l), Some(r)) => Ok(vec![("left_m", l), ("right_m", r)]),
            _ => Err(Invalid::new(
                "height_m",
                "needs height_m (both tracks), or left_m and right_m",
            )),
        }
    }

    /// Every point checked as a road CSV's rows are; errors name the point relative to `samples`,
    /// e.g. `height_m[3]`.
    pub fn check(&self) -> Result<(), Invalid> {
        let tracks = self.tracks()?;
        let n = self.distance_m.len();
        if !(2..=MAX_POINTS).contains(&n) {
            return Err(Invalid::new(
                "distance_m",
                format!("needs 2 to {MAX_POINTS} points, got {n}"),
            ));
        }
        let mut prev = None;
        for (i, &x) in self.distance_m.iter().enumerate() {
            super::csv::check_distance(prev, x)
                .map_err(|m| Invalid::new(format!("distance_m[{i}]"), m))?;
            prev = Some(x);
        }
        for (name, z) in &tracks {
            if z.len() != n {
                return Err(Invalid::new(
                    *name,
                    format!("needs as many points as distance_m ({n}), got {}", z.len()),
                ));
            }
            for (i, &h) in z.iter().enumerate() {
                super::csv::check_height(h).map_err(|m| Invalid::new(format!("{name}[{i}]"), m))?;
            }
        }
        Ok(())
    }
}

/// Largest ISO 8608 grid (points per track, 4 MiB): 26.2 km at the default 0.05 m spacing. A longer
/// road repeats this tile, so memory stays bounded however long the run (a 10 h run at 80 km/h is 800 km).
/// The tile's lowest line, 1/26.2 km, lies far below the 0.01 cycle/m the spectrum starts at, so the PSD
/// is the same.
impl RoadSpec {
    /// Range checks of every field; the returned Invalid's `field` is a dotted path relative to the road
    /// mapping, e.g. "bumps.height_m" or "iso8608.class".
    pub fn validate(&self) -> Result<(), Invalid> {
        match self {
            RoadSpec::Flat => Ok(()),
            RoadSpec::Csv(c) => validate_csv(c).map_err(|e| e.within("csv")),
            RoadSpec::Samples(p) => p.check().map_err(|e| e.within("samples")),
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
                let size = format!("{} m / {} m", num(b.height_m), num(b.length_m));
                let mut s = match b.count {
                    Some(1) => format!("single bump {size} at {} m", num(b.first_at_m)),
                    Some(n) => format!("{n} bumps {size} every {} m", num(b.spacing_m)),
                    None => format!("bumps {size} every {} m", num(b.spacing_m)),
                };
                match b.tracks {
                    BumpTracks::Both => {}
                    BumpTracks::Left => s.push_str(", left track"),
                    BumpTracks::Right => s.push_str(", right track"),
                }
                s
            }
            RoadSpec::Sine(s) if s.phase_right_rad == 0.0 => {
                format!("sine {} m / {} m", num(s.amplitude_m), num(s.wavelength_m))
            }
            RoadSpec::Sine(s) => format!(
                "sine {} m / {} m, right {} rad",
                num(s.amplitude_m),
                num(s.wavelength_m),
                num(s.phase_right_rad)
            ),
            RoadSpec::Iso8608(i) => {
                let mut s = match (i.class, i.g_d_n0_m3) {
                    (_, Some(g)) => format!("ISO 8608 G_d(n0) = {} m^3", num(g)),
                    (c, None) => format!("ISO 8608 class {:?}", c.unwrap_or(IsoClass::C)),
                };
                if i.tracks == IsoTracks::Identical {
                    s.push_str(", identical tracks");
                }
                s
            }
            RoadSpec::Csv(c) => with_past_end(format!("CSV {}", c.path.display()), c.past_end),
            RoadSpec::Samples(p) => with_past_end(
                format!(
                    "{} points over {} m",
                    p.distance_m.len(),
                    num(p.distance_m.last().copied().unwrap_or(0.0))
                ),
                p.past_end,
            ),
        }
    }

    /// What a measured road (CSV or samples) is past its last point, if the spec says; None for the
    /// other kinds and for a measured road that does not say.
    pub fn past_end(&self) -> Option<PastEnd> {
        match self {
            RoadSpec::Csv(c) => c.past_end,
            RoadSpec::Samples(p) => p.past_end,
            _ => None,
        }
    }
}

/// A measured road's description with what it is past its end, if given (e.g. "CSV a.csv, past its
/// end: repeat"): the run's summary names it.
fn with_past_end(desc: String, past_end: Option<PastEnd>) -> String {
    match past_end {
        Some(p) => format!("{desc}, past its end: {}", p.name()),
        None => desc,
    }
}

fn validate_csv(c: &CsvRoadSpec) -> Result<(), Invalid> {
    if let Some(cols) = &c.columns {
        cols.check().map_err(|e| e.within("columns"))?;
    }
    if let Some(sep) = c.separator {
        super::measured::separator_byte(sep)?;
    }
    Ok(())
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
        // The roughest class the standard names (H) bounds it, as the class list does.
        let h = IsoClass::H.g_d_n0_m3();
        check::in_range_open_low("g_d_n0_m3", g, 0.0, h, "m^3 (class H's)")?;
    }
    check::in_range_open_low("spacing_m", i.spacing_m, 0.0, 1.0, "m")?;
    check::positive("n_min_cycles_per_m", i.n_min_cycles_per_m, "cycle/m")?;
    let (lo, hi) = (i.n_min_cycles_per_m, 0.5 / i.spacing_m);
    let unit = "cycle/m (above n_min_cycles_per_m, at most 1/(2 spacing_m))";
    check::in_range_open_low("n_max_cycles_per_m", i.n_max_cycles_per_m, lo, hi, unit)?;
    check::non_negative("fade_in_m", i.fade_in_m, "m")
}
