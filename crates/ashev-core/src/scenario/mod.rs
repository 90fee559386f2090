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

pub mod locate;

use crate::check;
use crate::cycle::CycleSpec;
use crate::error::{Error, Invalid, Result};
use crate::powertrain::PowertrainSpec;
use crate::resources::{self, ResourceKind};
use crate::ride::{RideModel, SuspensionSpec};
use crate::road::RoadSpec;
use crate::scenario::locate::locate;
use crate::vehicle::Vehicle;
use serde::{Deserialize, Serialize};
use serde_yaml::{Mapping, Value};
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

/// A dotted field path split into keys and sequence indices.
#[derive(Debug, Clone, PartialEq)]
enum Seg {
    Key(String),
    Index(usize),
}

fn path_string(segs: &[Seg]) -> String {
    let mut s = String::new();
    for seg in segs {
        match seg {
            Seg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

fn parse_path(p: &str) -> Vec<Seg> {
    let mut out = Vec::new();
    for part in p.split('.').filter(|s| !s.is_empty()) {
        let (key, rest) = part.split_once('[').map_or((part, ""), |(k, r)| (k, r));
        if !key.is_empty() {
            out.push(Seg::Key(key.to_string()));
        }
        for idx in rest.split('[') {
            if let Ok(i) = idx.trim_end_matches(']').parse() {
                out.push(Seg::Index(i));
            }
        }
    }
    out
}

/// How many leading segments of `path` exist in `v`.
fn depth_in(v: &Value, path: &[Seg]) -> usize {
    let mut cur = v;
    for (n, seg) in path.iter().enumerate() {
        let next = match (seg, cur) {
            (Seg::Key(k), Value::Mapping(m)) => m.get(k.as_str()),
            (Seg::Index(i), Value::Sequence(s)) => s.get(*i),
            _ => None,
        };
        match next {
            Some(n2) => cur = n2,
            None => return n,
        }
    }
    path.len()
}

/// Keys of mappings where exactly one kind may be present: an override naming another kind replaces.
const ONE_OF: &[(&str, &[&str])] = &[
    ("road", &["flat", "bumps", "sine", "iso8608", "csv"]),
    ("cycle", &["builtin", "constant", "csv"]),
    ("powertrain", &["conventional", "parallel_hev"]),
];

/// Merge `over` into `base`, key by key for mappings; anything else replaces.
fn deep_merge(base: &mut Value, over: &Value, at: &str) {
    match (base, over) {
        (Value::Mapping(b), Value::Mapping(o)) => {
            if let Some((_, kinds)) = ONE_OF.iter().find(|(k, _)| *k == at) {
                let new_kind = o
                    .keys()
                    .filter_map(Value::as_str)
                    .find(|k| kinds.contains(k));
                if let Some(nk) = new_kind {
                    for k in kinds.iter().filter(|k| **k != nk) {
                        b.remove(*k);
                    }
                }
            }
            for (k, v) in o {
                let key = k.as_str().unwrap_or_default().to_string();
                let child = if at.is_empty() {
                    key
                } else {
                    format!("{at}.{key}")
                };
                match b.get_mut(k) {
                    Some(existing) => deep_merge(existing, v, &child),
                    None => {
                        b.insert(k.clone(), v.clone());
                    }
                }
            }
        }
        (b, o) => *b = o.clone(),
    }
}

/// Turn a serde_path_to_error failure into (field path, message).
fn serde_failure(e: serde_path_to_error::Error<serde_yaml::Error>) -> (Vec<Seg>, String) {
    let mut segs = Vec::new();
    for s in e.path().iter() {
        match s {
            serde_path_to_error::Segment::Seq { index } => segs.push(Seg::Index(*index)),
            serde_path_to_error::Segment::Map { key } => segs.push(Seg::Key(key.clone())),
            serde_path_to_error::Segment::Enum { variant } => segs.push(Seg::Key(variant.clone())),
            serde_path_to_error::Segment::Unknown => {}
        }
    }
    let inner = e.into_inner();
    let mut msg = inner.to_string();
    // serde_yaml appends " at line L column C" of the value it was reading; ours is better placed.
    if let Some(pos) = msg.find(" at line ") {
        msg.truncate(pos);
    }
    // The unknown (or missing) key itself is the field to point at.
    if let Some(rest) = msg
        .strip_prefix("unknown field `")
        .or_else(|| msg.strip_prefix("missing field `"))
    {
        if let Some(end) = rest.find('`') {
            let key = Seg::Key(rest[..end].to_string());
            // Paths through a `try_from` section already end at the key.
            if segs.last() != Some(&key) {
                segs.push(key);
            }
        }
    }
    (segs, msg)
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
    fn error(&self, variant: Option<usize>, field: &[Seg], message: String) -> Error {
        let mut in_variant = Vec::new();
        if let Some(i) = variant {
            in_variant = vec![Seg::Key("variants".into()), Seg::Index(i)];
            in_variant.extend_from_slice(field);
        }
        let d_var = if variant.is_some() {
            depth_in(self.root, &in_variant).saturating_sub(2)
        } else {
            0
        };
        let d_base = depth_in(self.root, field);
        let (loc_path, shown) = if variant.is_some() && d_var > 0 && d_var >= d_base {
            (path_string(&in_variant), path_string(&in_variant))
        } else {
            (path_string(field), path_string(field))
        };
        let loc = locate(self.text, &loc_path);
        Error::Scenario {
            path: self.path.to_path_buf(),
            line: loc.map(|l| l.0),
            column: loc.map(|l| l.1),
            field: shown,
            message,
        }
    }
}

/// Load, layer and check a scenario file.
pub fn load(path: impl AsRef<Path>) -> Result<Scenario> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    load_str(&text, path)
}

/// Load, layer and check scenario text that came from `path` (used for messages and relative paths).
pub fn load_str(text: &str, path: &Path) -> Result<Scenario> {
    let (scenario, mut failed) = load_str_lenient(text, path)?;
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
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    load_str_lenient(&text, path)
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
    let src = Source {
        path,
        text,
        root: &root,
    };
    let Value::Mapping(map) = &root else {
        return Err(src.error(
            None,
            &[],
            "a scenario must be a YAML mapping (key: value lines)".into(),
        ));
    };
    match map.get("version") {
        Some(Value::Number(n)) if n.as_u64() == Some(SCENARIO_VERSION as u64) => {}
        Some(v) => {
            return Err(src.error(
                None,
                &[Seg::Key("version".into())],
                format!("must be {SCENARIO_VERSION}, got {}", short(v)),
            ))
        }
        None => {
            return Err(src.error(
                None,
                &[],
                format!("missing field `version` (must be {SCENARIO_VERSION})"),
            ))
        }
    }
    let base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut base = map.clone();
    let overlays: Vec<(String, Value)> = match base.remove("variants") {
        None => vec![("base".to_string(), Value::Mapping(Mapping::new()))],
        Some(Value::Sequence(seq)) => {
            let mut out: Vec<(String, Value)> = Vec::new();
            if seq.is_empty() {
                return Err(src.error(
                    None,
                    &[Seg::Key("variants".into())],
                    "must list at least one variant".into(),
                ));
            }
            for (i, v) in seq.iter().enumerate() {
                let at = [Seg::Key("variants".into()), Seg::Index(i)];
                let Value::Mapping(m) = v else {
                    return Err(src.error(
                        None,
                        &at,
                        "each variant must be a mapping with a `name`".into(),
                    ));
                };
                let mut m = m.clone();
                let name = match m.remove("name") {
                    Some(Value::String(s)) if valid_name(&s) => s,
                    Some(other) => {
                        let mut f = at.to_vec();
                        f.push(Seg::Key("name".into()));
                        return Err(src.error(
                            None,
                            &f,
                            format!(
                                "must be a name of letters, digits, '_' or '-', got {}",
                                short(&other)
                            ),
                        ));
                    }
                    None => return Err(src.error(None, &at, "missing field `name`".into())),
                };
                if out.iter().any(|(n, _)| *n == name) {
                    let mut f = at.to_vec();
                    f.push(Seg::Key("name".into()));
                    return Err(src.error(
                        None,
                        &f,
                        format!("variant name `{name}` is used twice"),
                    ));
                }
                if m.contains_key("variants") || m.contains_key("version") {
                    return Err(src.error(
                        None,
                        &at,
                        "a variant cannot set `variants` or `version`".into(),
                    ));
                }
                out.push((name, Value::Mapping(m)));
            }
            out
        }
        Some(_) => {
            return Err(src.error(
                None,
                &[Seg::Key("variants".into())],
                "must be a list of mappings".into(),
            ));
        }
    };
    let has_variants = map.contains_key("variants");
    let mut variants = Vec::with_capacity(overlays.len());
    let mut failed = Vec::new();
    for (i, (name, overlay)) in overlays.iter().enumerate() {
        match load_variant(
            &src,
            &base,
            has_variants.then_some(i),
            name,
            overlay,
            &base_dir,
        ) {
            Ok(v) => variants.push(v),
            Err(e) => failed.push((name.clone(), e)),
        }
    }
    if variants.is_empty() {
        return Err(failed.remove(0).1);
    }
    let name = variants[0].spec.name.clone().unwrap_or_else(|| {
        path.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    });
    Ok((
        Scenario {
            path: path.to_path_buf(),
            base_dir,
            name,
            variants,
        },
        failed,
    ))
}

/// Layer, deserialise and check one variant.
fn load_variant(
    src: &Source<'_>,
    base: &Mapping,
    vi: Option<usize>,
    name: &str,
    overlay: &Value,
    base_dir: &Path,
) -> Result<Variant> {
    let mut doc = Value::Mapping(base.clone());
    deep_merge(&mut doc, overlay, "");
    let spec: ScenarioSpec = serde_path_to_error::deserialize(doc).map_err(|e| {
        let (segs, msg) = serde_failure(e);
        src.error(vi, &segs, msg)
    })?;
    let vehicle = resolve_vehicle(&spec.vehicle, base_dir, src, vi)?;
    let ride_model = check_spec(&spec, &vehicle)
        .map_err(|inv| src.error(vi, &parse_path(&inv.field), inv.message))?;
    Ok(Variant {
        name: name.to_string(),
        spec,
        vehicle,
        ride_model,
    })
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

fn strip_location(msg: &str) -> String {
    match msg.find(" at line ") {
        Some(p) => msg[..p].to_string(),
        None => msg.to_string(),
    }
}

/// The checks that span sections or need the model; returns the ride model (built here, once).
fn check_spec(spec: &ScenarioSpec, vehicle: &Vehicle) -> Result<Option<RideModel>, Invalid> {
    if let Some(n) = &spec.name {
        if !valid_name(n) {
            return Err(Invalid::new(
                "name",
                format!("must be letters, digits, '_' or '-', got `{n}`"),
            ));
        }
    }
    spec.suspension
        .validate()
        .map_err(|e| e.within("suspension"))?;
    if spec.road.is_none() && spec.powertrain.is_none() {
        return Err(Invalid::new(
            "road",
            "a scenario needs a `road` (to simulate the ride), a `powertrain`, or both; it has neither",
        ));
    }
    if let Some(road) = &spec.road {
        road.validate().map_err(|e| e.within("road"))?;
    }
    if let Some(p) = &spec.powertrain {
        p.validate().map_err(|e| e.within("powertrain"))?;
    }
    spec.cycle.validate().map_err(|e| e.within("cycle"))?;
    spec.simulation
        .validate()
        .map_err(|e| e.within("simulation"))?;
    if spec.road.is_some() {
        let model = RideModel::with_gravity(
            &vehicle.ride,
            &spec.suspension,
            vehicle.road_load.gravity_m_per_s2,
        );
        let max_dt = model.max_step_s();
        if spec.simulation.dt_s > max_dt {
            let f_max = model.max_eigen_rad_per_s() / (2.0 * std::f64::consts::PI);
            return Err(Invalid::new(
                "simulation.dt_s",
                format!(
                    "must be in (0, {max_dt:.6}] s to resolve the fastest (wheel-hop) mode at {f_max:.2} Hz, got {}",
                    spec.simulation.dt_s
                ),
            ));
        }
        crate::record::iso2631::WkFilter::new(spec.simulation.dt_s)
            .map_err(|e| e.within("simulation"))?;
        return Ok(Some(model));
    }
    Ok(None)
}

/// The vehicle named by `sel`, with the scenario's overrides merged in.
fn resolve_vehicle(
    sel: &VehicleSelection,
    base_dir: &Path,
    src: &Source<'_>,
    vi: Option<usize>,
) -> Result<Vehicle> {
    let (file_path, text) = match resources::find(ResourceKind::Vehicle, &sel.base) {
        Some(r) => (
            PathBuf::from(format!("<built-in vehicle {}>", sel.base)),
            r.text.to_string(),
        ),
        None => {
            let p = base_dir.join(&sel.base);
            if !p.is_file() {
                return Err(src.error(
                    vi,
                    &[Seg::Key("vehicle".into()), Seg::Key("base".into())],
                    format!(
                        "`{}` is neither a built-in vehicle ({}) nor a file ({} not found)",
                        sel.base,
                        resources::names(ResourceKind::Vehicle),
                        p.display()
                    ),
                ));
            }
            let t = std::fs::read_to_string(&p).map_err(|source| Error::Io {
                path: p.clone(),
                source,
            })?;
            (p, t)
        }
    };
    let file_err = |line: Option<usize>, column: Option<usize>, field: String, message: String| {
        Error::Scenario {
            path: file_path.clone(),
            line,
            column,
            field,
            message,
        }
    };
    let mut doc: Value = serde_yaml::from_str(&text).map_err(|e| {
        file_err(
            e.location().map(|l| l.line()),
            e.location().map(|l| l.column()),
            String::new(),
            strip_location(&e.to_string()),
        )
    })?;
    let mut over = Mapping::new();
    if let Some(r) = &sel.ride {
        over.insert("ride".into(), r.clone());
    }
    if let Some(r) = &sel.road_load {
        over.insert("road_load".into(), r.clone());
    }
    deep_merge(&mut doc, &Value::Mapping(over.clone()), "");
    let over = Value::Mapping(over);
    // A value the scenario overrides is reported in the scenario; any other in the vehicle file.
    let report = |segs: Vec<Seg>, msg: String| {
        if !segs.is_empty() && depth_in(&over, &segs) == segs.len() {
            let mut f = vec![Seg::Key("vehicle".into())];
            f.extend(segs);
            src.error(vi, &f, msg)
        } else {
            let loc = locate(&text, &path_string(&segs));
            file_err(loc.map(|l| l.0), loc.map(|l| l.1), path_string(&segs), msg)
        }
    };
    let vehicle = serde_path_to_error::deserialize::<_, Vehicle>(doc).map_err(|e| {
        let (segs, msg) = serde_failure(e);
        report(segs, msg)
    })?;
    vehicle
        .validate()
        .map_err(|inv| report(parse_path(&inv.field), inv.message))?;
    Ok(vehicle)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_round_trip() {
        let p = parse_path("variants[2].road.bumps.height_m");
        assert_eq!(
            p,
            vec![
                Seg::Key("variants".into()),
                Seg::Index(2),
                Seg::Key("road".into()),
                Seg::Key("bumps".into()),
                Seg::Key("height_m".into())
            ]
        );
        assert_eq!(path_string(&p), "variants[2].road.bumps.height_m");
    }

    #[test]
    fn merge_replaces_a_road_of_another_kind_and_merges_the_rest() {
        let mut base: Value = serde_yaml::from_str(
            "road: {bumps: {height_m: 0.05}}\nsuspension: {mode: passive, c_sky_n_s_per_m: 1}\n",
        )
        .unwrap();
        let over: Value =
            serde_yaml::from_str("road: {flat: {}}\nsuspension: {mode: skyhook}\n").unwrap();
        deep_merge(&mut base, &over, "");
        let want: Value = serde_yaml::from_str(
            "road: {flat: {}}\nsuspension: {mode: skyhook, c_sky_n_s_per_m: 1}\n",
        )
        .unwrap();
        assert_eq!(base, want);
    }
}
