//! Scenario files: what the user wrote, layered, strictly deserialised and checked.
//!
//! A scenario is YAML with `version: 1`. Unknown keys are errors. It may declare `variants:`, a list of
//! mappings each with a `name` and any overrides of the base scenario (merged key by key; a `road` or
//! `cycle` of another kind replaces the base's). The `vehicle:` mapping names a `base` (a built-in vehicle
//! or a vehicle file relative to the scenario) and may override any of its `ride` / `road_load` values.
//!
//! Every mistake becomes [`Error::Scenario`] naming the file, the dotted field path, the line and column
//! of the field (in the scenario, or in the vehicle file when the value came from there) and the allowed
//! values. Checks that need the model (the step against the wheel-hop mode) run here too, so a scenario
//! that loads is one that can run.
//!
//! `mod.rs` reads a file and its variant list, `layer.rs` merges a variant over the base and resolves
//! its vehicle, `path.rs` is the one dotted field path, `locate.rs` finds a field's line and column and
//! `builder.rs` makes a scenario from Rust values through the same checks.

mod builder;
mod layer;
pub mod locate;
pub mod path;

pub use builder::ScenarioBuilder;

use crate::check;
use crate::cycle::CycleSpec;
use crate::error::{Error, Invalid, Result};
use crate::powertrain::PowertrainSpec;
use crate::ride::{RideModel, SuspensionSpec};
use crate::road::RoadSpec;
use crate::vehicle::Vehicle;
use locate::locate_path;
use path::{FieldPath, Segment};
use serde::{Deserialize, Serialize};
use serde_yaml::Value;
use std::path::{Path, PathBuf};

/// The only scenario format version so far.
pub const SCENARIO_VERSION: u32 = 1;

fn default_dt() -> f64 {
    1e-3
}
fn default_decimation() -> u32 {
    10
}

/// Time stepping and output rate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Suspension (ride) step, s (default 0.001). Must resolve the fastest (wheel-hop) mode.
    #[serde(default = "default_dt")]
    pub dt_s: f64,
    /// Simulated time, s (default: the drive cycle's duration, repeats included).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration_s: Option<f64>,
    /// Write every n-th step, and the last, to the channel outputs (default 10: 100 Hz at 1 ms).
    #[serde(default = "default_decimation")]
    pub output_decimation: u32,
    /// With a ride and a powertrain: the powertrain steps every n ride steps (default 1, the study's
    /// "fined" powertrain; n > 1 is multi-rate, the AS energy of the n steps handed over as mean power).
    #[serde(default = "default_pt_every")]
    pub powertrain_every_n_steps: u32,
}

fn default_pt_every() -> u32 {
    1
}

impl Default for SimulationSpec {
    fn default() -> Self {
        Self {
            dt_s: default_dt(),
            duration_s: None,
            output_decimation: default_decimation(),
            powertrain_every_n_steps: default_pt_every(),
        }
    }
}

impl SimulationSpec {
    /// Range checks; `Invalid.field` is relative to the `simulation` mapping.
    pub fn validate(&self) -> Result<(), Invalid> {
        check::in_range_open_low("dt_s", self.dt_s, 0.0, 1.0, "s")?;
        if let Some(d) = self.duration_s {
            check::in_range_open_low("duration_s", d, 0.0, 1e7, "s")?;
        }
        if self.output_decimation == 0 {
            return Err(Invalid::new(
                "output_decimation",
                "must be an integer >= 1, got 0",
            ));
        }
        if !(1..=100_000).contains(&self.powertrain_every_n_steps) {
            return Err(Invalid::new(
                "powertrain_every_n_steps",
                format!(
                    "must be an integer in [1, 100000], got {}",
                    self.powertrain_every_n_steps
                ),
            ));
        }
        Ok(())
    }
}

/// The `vehicle:` mapping of a scenario: a base vehicle and overrides of its values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSelection {
    /// A built-in vehicle name (see `ashev list`) or a vehicle YAML file relative to the scenario.
    pub base: String,
    /// Overrides of the base's `ride` values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ride: Option<Value>,
    /// Overrides of the base's `road_load` values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub road_load: Option<Value>,
}

/// One variant's scenario after layering, as deserialised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// Format version; must be 1.
    pub version: u32,
    /// Name used for the output folder and tables (default: the file's stem).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Free text.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The vehicle.
    pub vehicle: VehicleSelection,
    /// The suspension (default passive).
    #[serde(default)]
    pub suspension: SuspensionSpec,
    /// The road profile; without one the ride is not simulated (a powertrain-only run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub road: Option<RoadSpec>,
    /// The drive cycle the vehicle follows.
    pub cycle: CycleSpec,
    /// The powertrain; without one only the ride is simulated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub powertrain: Option<PowertrainSpec>,
    /// Time stepping and output.
    #[serde(default)]
    pub simulation: SimulationSpec,
}

/// One runnable variant: its name, its checked spec and its resolved vehicle.
#[derive(Debug, Clone)]
pub struct Variant {
    /// Variant name (`base` when the file declares no variants).
    pub name: String,
    /// The layered, checked scenario.
    pub spec: ScenarioSpec,
    /// The vehicle with the scenario's overrides applied.
    pub vehicle: Vehicle,
    /// The ride model of `vehicle.ride` and `spec.suspension`, built once when the variant was checked
    /// (None without a road). A caller that edits those fields afterwards builds it again.
    pub ride_model: Option<RideModel>,
}

/// A loaded scenario file.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file it came from.
    pub path: PathBuf,
    /// The folder relative paths in it are resolved against.
    pub base_dir: PathBuf,
    /// Scenario name (`name:` or the file stem).
    pub name: String,
    /// Its variants, in file order (one named `base` if none are declared).
    pub variants: Vec<Variant>,
}

impl VehicleSelection {
    /// The vehicle `base` (a built-in name or a file relative to the scenario) without overrides.
    pub fn new(base: impl Into<String>) -> Self {
        Self {
            base: base.into(),
            ride: None,
            road_load: None,
        }
    }
}

/// Turn a serde_path_to_error failure into (field path, message).
fn serde_failure(e: serde_path_to_error::Error<serde_yaml::Error>) -> (FieldPath, String) {
    let mut segs = Vec::new();
    for s in e.path().iter() {
        match s {
            serde_path_to_error::Segment::Seq { index } => segs.push(Segment::Index(*index)),
            serde_path_to_error::Segment::Map { key } => segs.push(Segment::Key(key.clone())),
            serde_path_to_error::Segment::Enum { variant } => {
                segs.push(Segment::Key(variant.clone()))
            }
            serde_path_to_error::Segment::Unknown => {}
        }
    }
    let msg = strip_location(&e.into_inner().to_string());
    // The unknown (or missing) key itself is the field to point at.
    if let Some(rest) = msg
        .strip_prefix("unknown field `")
        .or_else(|| msg.strip_prefix("missing field `"))
    {
        if let Some(end) = rest.find('`') {
            let key = Segment::Key(rest[..end].to_string());
            // Paths through a `try_from` section already end at the key.
            if segs.last() != Some(&key) {
                segs.push(key);
            }
        }
    }
    (segs.into(), msg)
}

/// The field an [`Invalid`] names, as a path (the root if it names none).
fn invalid_path(inv: &Invalid) -> FieldPath {
    FieldPath::parse(&inv.field).unwrap_or_default()
}

/// What the scenario's text is, for locating fields.
struct Source<'a> {
    path: &'a Path,
    text: &'a str,
    root: &'a Value,
}

impl Source<'_> {
    /// An error for `field` (path in the layered document of variant `variant`): pointed at the variant's
    /// override if the value came from there, else at the base scenario.
    fn error(&self, variant: Option<usize>, field: &FieldPath, message: String) -> Error {
        let in_variant = variant.map(|i| FieldPath::root().key("variants").index(i).join(field));
        let d_base = field.depth_in(self.root);
        let d_var = in_variant
            .as_ref()
            .map_or(0, |p| p.depth_in(self.root).saturating_sub(2));
        let shown = match in_variant {
            Some(p) if d_var > 0 && d_var >= d_base => p,
            _ => field.clone(),
        };
        let loc = locate_path(self.text, &shown);
        Error::Scenario {
            path: self.path.to_path_buf(),
            line: loc.map(|l| l.0),
            column: loc.map(|l| l.1),
            field: shown.to_string(),
            message,
        }
    }
}

/// Load, layer and check a scenario file.
pub fn load(path: impl AsRef<Path>) -> Result<Scenario> {
    let path = path.as_ref();
    load_str(&read(path)?, path)
}

/// Load, layer and check scenario text that came from `path` (used for messages and relative paths).
pub fn load_str(text: &str, path: &Path) -> Result<Scenario> {
    first_failure(load_str_lenient(text, path)?)
}

/// The scenario if every variant is valid, else the first variant's error.
fn first_failure((scenario, mut failed): (Scenario, Vec<(String, Error)>)) -> Result<Scenario> {
    match failed.is_empty() {
        true => Ok(scenario),
        false => Err(failed.remove(0).1),
    }
}

/// Load a scenario file keeping the variants that are valid: returns the scenario with those variants and
/// the (name, error) of each variant that is not. Fails as a whole when the file itself is unreadable or
/// malformed, or when no variant is valid.
pub fn load_lenient(path: impl AsRef<Path>) -> Result<(Scenario, Vec<(String, Error)>)> {
    let path = path.as_ref();
    load_str_lenient(&read(path)?, path)
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// As [`load_lenient`], for text that came from `path`.
pub fn load_str_lenient(text: &str, path: &Path) -> Result<(Scenario, Vec<(String, Error)>)> {
    let root: Value = serde_yaml::from_str(text).map_err(|e| Error::Scenario {
        path: path.to_path_buf(),
        line: e.location().map(|l| l.line()),
        column: e.location().map(|l| l.column()),
        field: String::new(),
        message: strip_location(&e.to_string()),
    })?;
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    load_document(
        &Source {
            path,
            text,
            root: &root,
        },
        base_dir,
    )
}

/// Layer and check every variant of the document `src.root`; relative paths resolve against `base_dir`.
fn load_document(src: &Source<'_>, base_dir: PathBuf) -> Result<(Scenario, Vec<(String, Error)>)> {
    let Value::Mapping(map) = src.root else {
        return Err(src.error(
            None,
            &FieldPath::root(),
            "a scenario must be a YAML mapping (key: value lines)".into(),
        ));
    };
    match map.get("version") {
        Some(Value::Number(n)) if n.as_u64() == Some(SCENARIO_VERSION as u64) => {}
        Some(v) => {
            return Err(src.error(
                None,
                &FieldPath::root().key("version"),
                format!("must be {SCENARIO_VERSION}, got {}", short(v)),
            ))
        }
        None => {
            return Err(src.error(
                None,
                &FieldPath::root(),
                format!("missing field `version` (must be {SCENARIO_VERSION})"),
            ))
        }
    }
    let (base, overlays) = layer::split_variants(src, map)?;
    let has_variants = map.contains_key("variants");
    let mut variants = Vec::with_capacity(overlays.len());
    let mut failed = Vec::new();
    for (i, (name, overlay)) in overlays.iter().enumerate() {
        let vi = has_variants.then_some(i);
        match layer::load_variant(src, &base, vi, name, overlay, &base_dir) {
            Ok(v) => variants.push(v),
            Err(e) => failed.push((name.clone(), e)),
        }
    }
    if variants.is_empty() {
        return Err(failed.remove(0).1);
    }
    let name = variants[0].spec.name.clone().unwrap_or_else(|| {
        src.path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    });
    Ok((
        Scenario {
            path: src.path.to_path_buf(),
            base_dir,
            name,
            variants,
        },
        failed,
    ))
}

fn valid_name(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

fn short(v: &Value) -> String {
    serde_yaml::to_string(v)
        .map(|s| s.trim().to_string())
        .unwrap_or_default()
}

/// serde_yaml appends " at line L column C" of the value it was reading; ours is better placed.
fn strip_location(msg: &str) -> String {
    match msg.find(" at line ") {
        Some(p) => msg[..p].to_string(),
        None => msg.to_string(),
    }
}

#[cfg(test)]
mod tests;
