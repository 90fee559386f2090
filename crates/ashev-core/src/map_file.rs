//! Component data files: the header every map file shares, and the loaders that take a built-in name (see
//! [`crate::resources`]) or a path to a user's own file.
//!
//! A map file is YAML with `version: 1`, a `name`, a one-line `description`, optional `source` (a block),
//! `licence` (the notice, verbatim) and `notes` (provenance, never used in computation), and its data with
//! the unit in every key (`speed_rad_per_s`, `fuel_g_per_s`, ...). Unknown keys are refused. The built-in files live in the
//! repository's `maps/` folder (`maps/engines/`, `maps/catalysts/`, `maps/motors/`, `maps/batteries/`,
//! `maps/gearboxes/`); they were produced from NREL ADVISOR 2003 data by `maps/convert_advisor_components.py`
//! and are embedded with `include_str!`, so nothing is read from disk for them at run time.
//!
//! Each component type implements [`ComponentMap`]; [`load`], [`load_builtin`] and [`parse`] work for all
//! of them (`map_file::load::<EngineMap>("fc_si41_emis", dir)`). The header is written once, as
//! [`MapHeader`], which each file form takes in with `#[serde(flatten)]`.

use std::path::Path;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::check::Check;
use crate::error::{Error, Invalid, Result};
use crate::numerics::table::{Extrapolation, Table1, Table2};
use crate::resources::{self, ResourceKind};
use crate::serde_message::{split_path, strip_location, SerdeMessage};

/// The map file format version this crate reads and writes.
pub const FORMAT_VERSION: u32 = 1;

/// The serde and loader glue every component map shares: `TryFrom<Raw>` (the checking constructor
/// `new`), `From<Map> for Raw` (`to_raw`) and [`ComponentMap`].
macro_rules! component_map {
    ($map:ident, $raw:ident, $kind:ident) => {
        impl TryFrom<$raw> for $map {
            type Error = $crate::error::Invalid;
            fn try_from(raw: $raw) -> Result<Self, $crate::error::Invalid> {
                $map::new(raw)
            }
        }

        impl From<$map> for $raw {
            fn from(m: $map) -> Self {
                m.to_raw()
            }
        }

        impl $crate::map_file::ComponentMap for $map {
            const KIND: $crate::resources::ResourceKind = $crate::resources::ResourceKind::$kind;
            type Raw = $raw;
            fn from_raw(raw: $raw) -> Result<Self, $crate::error::Invalid> {
                $map::new(raw)
            }
        }
    };
}
pub(crate) use component_map;

/// A component type that has a map file: its kind, its unchecked file form and the checking constructor.
pub trait ComponentMap: Sized + Clone + Send + Sync + 'static {
    /// Which kind of map this is.
    const KIND: ResourceKind;
    /// The file form, deserialised as written and not yet checked.
    type Raw: DeserializeOwned;
    /// Check the file form and build the validated map.
    fn from_raw(raw: Self::Raw) -> Result<Self, Invalid>;
}

// ------------------------------------------------------------------------------------------------
// Provenance blocks

/// Where a map's numbers come from (the `source:` block). Provenance only: never used in computation.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Source {
    /// The original data file, e.g. `FC_SI41_emis.m`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub advisor_file: Option<String>,
    /// The original file's own description line.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub advisor_description: Option<String>,
    /// Public repository holding the original file (`owner/name`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub repository: Option<String>,
    /// Path of the original file in that repository.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<String>,
    /// Commit that added the file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub commit_added: Option<String>,
    /// Latest commit at which the file was checked unchanged.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub commit_checked_head: Option<String>,
    /// Git blob id of the original file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub git_blob: Option<String>,
    /// Release of the software the file belongs to.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub advisor_release: Option<String>,
    /// An independent copy the file was compared with.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cross_check: Option<CrossCheck>,
    /// Who measured the data, and how.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub data_source: Option<String>,
    /// The tool that converted the data into this file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub converted_by: Option<String>,
}

/// A second copy of the original file that was compared with the first (`source.cross_check`).
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrossCheck {
    /// Repository of the second copy.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub repository: Option<String>,
    /// Path in that repository.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path: Option<String>,
    /// Commit that added it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub commit_added: Option<String>,
    /// Latest commit checked.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub commit_checked_head: Option<String>,
    /// Outcome of the comparison.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub result: Option<String>,
}

/// The header every map file starts with, as written (the raw twin of [`MapInfo`]). A file form takes it in
/// with `#[serde(flatten)] pub header: MapHeader`, so the six keys are declared once.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapHeader {
    /// File format version, must be [`FORMAT_VERSION`].
    pub version: u32,
    /// Map name.
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Provenance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<Source>,
    /// Licence notice of the data, verbatim.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub licence: Option<String>,
    /// Notes on conversions and choices.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

/// Name, description and provenance of a validated map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapInfo {
    pub(crate) name: String,
    pub(crate) description: String,
    pub(crate) source: Option<Source>,
    pub(crate) licence: Option<String>,
    pub(crate) notes: Vec<String>,
}

impl MapInfo {
    /// Check a file's header: `version` must be [`FORMAT_VERSION`], `name` not empty.
    pub fn from_header(h: MapHeader) -> Result<Self, Invalid> {
        if h.version != FORMAT_VERSION {
            return Err(Invalid::new(
                "version",
                format!(
                    "must be {FORMAT_VERSION} (the only map format version), got {}",
                    h.version
                ),
            ));
        }
        if h.name.trim().is_empty() {
            return Err(Invalid::new("name", "must not be empty"));
        }
        Ok(Self {
            name: h.name,
            description: h.description,
            source: h.source,
            licence: h.licence,
            notes: h.notes,
        })
    }

    /// The file form of this header.
    pub fn header(&self) -> MapHeader {
        MapHeader {
            version: FORMAT_VERSION,
            name: self.name.clone(),
            description: self.description.clone(),
            source: self.source.clone(),
            licence: self.licence.clone(),
            notes: self.notes.clone(),
        }
    }

    /// The map's name, e.g. `fc_si41_emis`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// One-line description.
    pub fn description(&self) -> &str {
        &self.description
    }

    /// Where the numbers come from.
    pub fn source(&self) -> Option<&Source> {
        self.source.as_ref()
    }

    /// The data's licence notice, verbatim.
    pub fn licence(&self) -> Option<&str> {
        self.licence.as_deref()
    }

    /// Free-text notes on conversions and choices.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }
}

// ------------------------------------------------------------------------------------------------
// Checking helpers shared by the component modules

/// Rename the field of a table error from the table's own names (`x`, `y`, `z`) to the file's keys.
fn rename_field(mut e: Invalid, names: &[(&str, &str)]) -> Invalid {
    for &(from, to) in names {
        if e.field == from {
            e.field = to.to_string();
            break;
        }
        if let Some(rest) = e.field.strip_prefix(from) {
            if rest.starts_with('[') {
                e.field = format!("{to}{rest}");
                break;
            }
        }
    }
    e
}

/// A clamped piecewise-linear curve `y(x)`, errors named after the file's keys.
pub(crate) fn curve(
    x_field: &str,
    x: &[f64],
    y_field: &str,
    y: Vec<f64>,
) -> Result<Table1, Invalid> {
    Table1::new(x.to_vec(), y, Extrapolation::Clamp)
        .map_err(|e| rename_field(e, &[("x", x_field), ("y", y_field)]))
}

/// A clamped bilinear map `z[i][j]` at `(x[i], y[j])`, errors named after the file's keys.
pub(crate) fn grid(
    x_field: &str,
    x: &[f64],
    y_field: &str,
    y: &[f64],
    z_field: &str,
    z: Vec<Vec<f64>>,
) -> Result<Table2, Invalid> {
    Table2::new(x.to_vec(), y.to_vec(), z, Extrapolation::Clamp)
        .map_err(|e| rename_field(e, &[("x", x_field), ("y", y_field), ("z", z_field)]))
}

/// Apply `check` to every element of `values`, naming the element `field[i]`.
pub(crate) fn check_each(field: &str, values: &[f64], check: impl Fn(&str, f64) -> Check) -> Check {
    values
        .iter()
        .enumerate()
        .try_for_each(|(i, &v)| check(&format!("{field}[{i}]"), v))
}

/// Apply `check` to every grid value of `table`, naming it `field[i][j]`.
pub(crate) fn check_grid(field: &str, table: &Table2, check: impl Fn(&str, f64) -> Check) -> Check {
    for i in 0..table.x().len() {
        for j in 0..table.y().len() {
            check(&format!("{field}[{i}][{j}]"), table.at(i, j))?;
        }
    }
    Ok(())
}

/// The rows of a table's grid, `z[i][j]`.
pub(crate) fn rows(table: &Table2) -> Vec<Vec<f64>> {
    (0..table.x().len())
        .map(|i| (0..table.y().len()).map(|j| table.at(i, j)).collect())
        .collect()
}

/// A table with the same axes as `like` and grid values `f(i, j)`; fails only if `f` gives a non-finite
/// value, reported under `field[i][j]`.
pub(crate) fn derived_grid(
    field: &str,
    like: &Table2,
    f: impl Fn(usize, usize) -> f64,
) -> Result<Table2, Invalid> {
    let z = (0..like.x().len())
        .map(|i| (0..like.y().len()).map(|j| f(i, j)).collect())
        .collect();
    Table2::new(
        like.x().to_vec(),
        like.y().to_vec(),
        z,
        Extrapolation::Clamp,
    )
    .map_err(|e| rename_field(e, &[("z", field)]))
}

/// `value` must be finite and ≤ 0.
pub(crate) fn non_positive(field: &str, value: f64, unit: &str) -> Check {
    if value.is_finite() && value <= 0.0 {
        Ok(())
    } else {
        Err(Invalid::new(
            field,
            format!("must be in (-inf, 0] {unit}, got {value}"),
        ))
    }
}

// ------------------------------------------------------------------------------------------------
// Built-in maps

fn unknown_builtin(kind: ResourceKind, name: &str, tried: Option<&Path>) -> Error {
    let also = tried
        .map(|p| format!(", and there is no file {}", p.display()))
        .unwrap_or_default();
    Error::Data {
        file: name.to_string(),
        field: kind.name().to_string(),
        message: format!(
            "no built-in {kind} named `{name}` (built-in: {}){also}",
            resources::names(kind)
        ),
    }
}

// ------------------------------------------------------------------------------------------------
// Loading

/// A string names a file (rather than a built-in) if it has a path separator or a YAML extension.
fn looks_like_path(s: &str) -> bool {
    s.contains('/') || s.contains('\\') || s.ends_with(".yaml") || s.ends_with(".yml")
}

/// Where a map named `name_or_path` is: a built-in, or a file (which may not exist when the name looks
/// like a path).
enum Found {
    Builtin(&'static resources::Resource),
    File(std::path::PathBuf),
}

/// The one resolution rule of [`load`] and [`check_named`]: `name_or_path` is looked up among the
/// built-ins of `kind` unless it looks like a path; a bare name that is neither a built-in nor an
/// existing file is [`Error::Data`] listing the built-ins.
fn resolve(kind: ResourceKind, name_or_path: &str, base_dir: &Path) -> Result<Found> {
    let path = base_dir.join(name_or_path);
    if !looks_like_path(name_or_path) {
        if let Some(r) = resources::find(kind, name_or_path) {
            return Ok(Found::Builtin(r));
        }
        if !path.is_file() {
            return Err(unknown_builtin(kind, name_or_path, Some(&path)));
        }
    }
    Ok(Found::File(path))
}

/// The file a map or rule base named `name_or_path` is read from, relative paths joined to `base_dir`;
/// `None` for a built-in (or a name that is neither). The one resolution rule of [`load`].
pub fn file_of(
    kind: ResourceKind,
    name_or_path: &str,
    base_dir: &Path,
) -> Option<std::path::PathBuf> {
    match resolve(kind, name_or_path, base_dir) {
        Ok(Found::File(path)) => Some(path),
        _ => None,
    }
}

/// Whether [`load`] would find `name_or_path` for a map of `kind` (a built-in, or an existing file relative
/// to `base_dir`), checked without reading it: the message [`load`] would give otherwise. The scenario
/// loader asks this so that an unknown map is refused at its line, not when the variant is built.
pub fn check_named(
    kind: ResourceKind,
    name_or_path: &str,
    base_dir: &Path,
) -> std::result::Result<(), String> {
    match resolve(kind, name_or_path, base_dir) {
        Ok(Found::Builtin(_)) => Ok(()),
        Ok(Found::File(path)) if path.is_file() => Ok(()),
        Ok(Found::File(path)) => Err(format!("there is no {kind} file {}", path.display())),
        Err(Error::Data { message, .. }) => Err(message),
        Err(other) => Err(other.to_string()),
    }
}

/// Load a map of type `T` from a built-in name or a file.
///
/// `name_or_path` is looked up among the built-ins of `T`'s kind unless it looks like a path (contains
/// `/` or `\`, or ends in `.yaml`/`.yml`); otherwise it is a path, relative to `base_dir` unless absolute.
/// Write `./name.yaml` to read a file whose name is also a built-in's. A missing file is [`Error::Io`];
/// a bare name that is neither a built-in nor an existing file is [`Error::Data`] listing the built-ins;
/// bad content is [`Error::Data`] naming the file and the field.
pub fn load<T: ComponentMap>(name_or_path: &str, base_dir: &Path) -> Result<T> {
    #[cfg(test)]
    if T::KIND == ResourceKind::Gearbox {
        crate::build_count::note(crate::build_count::Build::GearboxMap);
    }
    match resolve(T::KIND, name_or_path, base_dir)? {
        Found::Builtin(r) => parse_builtin(r),
        Found::File(path) => {
            let text = crate::input::read_text(&path, crate::input::FileKind::Map)?;
            parse(&text, &path.display().to_string())
        }
    }
}

/// Load the built-in map of type `T` named `name` (ignoring ASCII case).
pub fn load_builtin<T: ComponentMap>(name: &str) -> Result<T> {
    let r = resources::find(T::KIND, name).ok_or_else(|| unknown_builtin(T::KIND, name, None))?;
    parse_builtin(r)
}

/// A built-in map, parsed once per process ([`resources::parsed`]).
fn parse_builtin<T: ComponentMap>(r: &'static resources::Resource) -> Result<T> {
    resources::parsed(r, |r| parse(r.text, r.path))
}

/// Parse and check a map of type `T` from YAML text; `file` names it in errors.
pub fn parse<T: ComponentMap>(text: &str, file: &str) -> Result<T> {
    if let Err(r) = crate::yaml_gate::check(text) {
        let (line, column) = r.position();
        return Err(Error::Data {
            file: file.to_string(),
            field: format!("line {line}, column {column}"),
            message: r.message("a map file"),
        });
    }
    let raw: T::Raw = serde_yaml::from_str(text).map_err(|e| {
        let mut err = yaml_error(file, &e);
        point_at_top_level_key(text, &mut err);
        err
    })?;
    T::from_raw(raw).map_err(|e| e.in_file(file))
}

/// An unknown key at the top of a map file is reported by serde (through the flattened header) at the
/// start of the mapping; point the message at the key's own line instead.
fn point_at_top_level_key(text: &str, err: &mut Error) {
    let Error::Data { field, message, .. } = err else {
        return;
    };
    let head = strip_location(message);
    let top_level = !field.contains(['.', '[']);
    if !top_level || !matches!(SerdeMessage::read(&head), SerdeMessage::UnknownField { .. }) {
        return;
    }
    let key = format!("{field}:");
    if let Some(line) = text.lines().position(|l| l.starts_with(&key)) {
        *message = format!("{head} at line {} column 1", line + 1);
    }
}

/// A YAML/serde error as [`Error::Data`]: serde_yaml prefixes nested errors with the dotted path
/// (`thermal.x: unknown field ...`); the key of an unknown or missing field is appended to it.
pub(crate) fn yaml_error(file: &str, e: &serde_yaml::Error) -> Error {
    let text = e.to_string();
    let (path, message) = split_path(&text);
    let mut field = path.unwrap_or_default().to_string();
    match SerdeMessage::read(&strip_location(message)) {
        SerdeMessage::UnknownField { key } | SerdeMessage::MissingField { key } => {
            field = crate::error::join_field(&field, &key);
        }
        SerdeMessage::UnknownVariant { .. }
        | SerdeMessage::IntegerOutOfRange { .. }
        | SerdeMessage::StringFor { .. }
        | SerdeMessage::Expected { .. }
        | SerdeMessage::Other => {}
    }
    if field.is_empty() {
        field = "(document)".to_string();
    }
    Error::Data {
        file: file.to_string(),
        field,
        message: message.to_string(),
    }
}

/// The text of a built-in map of `kind`; `name` is matched ignoring ASCII case (`FC_SI41_emis` works).
pub fn builtin(kind: ResourceKind, name: &str) -> Result<&'static str> {
    resources::find(kind, name)
        .map(|r| r.text)
        .ok_or_else(|| unknown_builtin(kind, name, None))
}
