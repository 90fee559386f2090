//! The text being loaded and how an error points into it: a field path from a serde failure or a check,
//! the field's line and column (in the variant's override when the value came from there), and the small
//! text helpers of the messages.

use super::locate::Positions;
use super::path::{FieldPath, Segment};
use crate::error::{Error, Invalid};
use serde_yaml::Value;
use std::path::PathBuf;
use std::sync::Arc;

/// Turn a serde_path_to_error failure into (field path, message).
pub(super) fn serde_failure(
    e: serde_path_to_error::Error<serde_yaml::Error>,
) -> (FieldPath, String) {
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
    let msg = plain(&strip_location(&e.into_inner().to_string()));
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
pub(super) fn invalid_path(inv: &Invalid) -> FieldPath {
    FieldPath::parse(&inv.field).unwrap_or_default()
}

/// The scenario's text as loaded, kept with its variants (through [`super::origin::Origin`]) so that a
/// refusal found when a variant is built is located as one found when it is loaded.
#[derive(Debug)]
pub(crate) struct Document {
    pub(super) path: PathBuf,
    /// Where each field of the text is (one pass over the text, for every error).
    pub(super) positions: Positions,
    /// The document as parsed (before layering).
    pub(super) root: Value,
}

/// What the scenario's text is, for locating fields.
pub(super) struct Source<'a> {
    pub(super) kept: &'a Arc<Document>,
}

impl std::ops::Deref for Source<'_> {
    type Target = Document;
    fn deref(&self) -> &Document {
        self.kept
    }
}

impl Source<'_> {
    /// An error for `field` (path in the layered document of variant `variant`): pointed at the variant's
    /// override if the value came from there, else at the base scenario.
    pub(super) fn error(
        &self,
        variant: Option<usize>,
        field: &FieldPath,
        message: String,
    ) -> Error {
        // A variant's own `name` is its name, not an override of the scenario's `name`.
        let scenario_name = *field == FieldPath::root().key("name");
        let in_variant = variant
            .filter(|_| !scenario_name)
            .map(|i| FieldPath::root().key("variants").index(i).join(field));
        let d_base = field.depth_in(&self.root);
        let d_var = in_variant
            .as_ref()
            .map_or(0, |p| p.depth_in(&self.root).saturating_sub(2));
        let shown = match in_variant {
            Some(p) if d_var > 0 && d_var >= d_base => p,
            _ => field.clone(),
        };
        // An error about the document as a whole points at its start.
        let loc = match shown.is_empty() {
            true => Some((1, 1)),
            false => self.positions.find(&shown),
        };
        Error::Scenario {
            path: self.path.to_path_buf(),
            line: loc.map(|l| l.0),
            column: loc.map(|l| l.1),
            field: shown.to_string(),
            message,
        }
    }
}

pub(super) fn valid_name(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

pub(super) fn short(v: &Value) -> String {
    serde_yaml::to_string(v)
        .map(|s| s.trim().to_string())
        .unwrap_or_default()
}

/// serde_yaml appends " at line L column C" of the value it was reading; ours is better placed.
pub(super) fn strip_location(msg: &str) -> String {
    match msg.find(" at line ") {
        Some(p) => msg[..p].to_string(),
        None => msg.to_string(),
    }
}

/// serde's wording without the Rust internals it leaks (type names, `u128`, `Value::Tagged`), in terms
/// of the YAML the user wrote.
pub(super) fn plain(msg: &str) -> String {
    // serde_yaml may put the node's path in front (`simulation.dt_s: invalid type: ...`).
    if let Some((path, rest)) = msg.split_once(": ") {
        if !path.is_empty()
            && path
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "_.[]".contains(c))
        {
            return format!("{path}: {}", plain_message(rest));
        }
    }
    plain_message(msg)
}

fn plain_message(msg: &str) -> String {
    // `invalid type: integer `1e30...` as u128, expected any YAML value`: too large for any number.
    if let Some(rest) = msg.strip_prefix("invalid type: integer `") {
        if let Some((n, _)) = rest.split_once("` as u128") {
            return format!("the integer {n} is out of range (integers up to 2^64 - 1 are read)");
        }
    }
    // `invalid type: string "1e400", expected f64`: a number beyond the largest f64 reads as text.
    if let Some(rest) = msg.strip_prefix("invalid type: string \"") {
        if let Some((text, expected)) = rest.split_once("\", expected ") {
            if text.parse::<f64>().is_ok_and(f64::is_infinite) {
                return format!(
                    "the number {text} is out of range (a number must be at most 1.8e308 in magnitude)"
                );
            }
            if let Some(what) = expected_in_yaml(expected) {
                return format!("invalid type: string \"{text}\", expected {what}");
            }
        }
    }
    // `..., expected struct RawRoadSpec` / `expected a Value::Tagged enum` / `expected f64`.
    if let Some((head, expected)) = msg.rsplit_once(", expected ") {
        if let Some(what) = expected_in_yaml(expected) {
            return format!("{head}, expected {what}");
        }
    }
    msg.to_string()
}

/// What serde's `expected ...` of a Rust type means in YAML; None when it already reads as YAML.
fn expected_in_yaml(expected: &str) -> Option<&'static str> {
    if expected.starts_with("struct ") || expected == "a map" {
        Some("a mapping (key: value)")
    } else if expected.contains("Value::Tagged") || expected.starts_with("enum ") {
        Some("one of the allowed names")
    } else if expected == "f64" || expected == "f32" {
        Some("a number")
    } else if ["u8", "u16", "u32", "u64", "usize"].contains(&expected) {
        Some("a non-negative integer")
    } else if ["i8", "i16", "i32", "i64", "isize"].contains(&expected) {
        Some("an integer")
    } else {
        None
    }
}
