//! The text being loaded and how an error points into it: a field path from a serde failure or a check,
//! the field's line and column (in the variant's override when the value came from there), and the small
//! text helpers of the messages (serde's own wording is read in [`crate::serde_message`]).

use super::locate::Positions;
use super::path::{FieldPath, Segment};
use crate::error::{Error, Invalid};
pub(super) use crate::serde_message::{plain, strip_location};
use crate::serde_message::{split_path, SerdeMessage};
use serde_yaml::Value;
use std::path::PathBuf;
use std::sync::Arc;

/// Turn a serde_path_to_error failure into (field path, message).
pub(super) fn serde_failure(
    e: serde_path_to_error::Error<serde_yaml::Error>,
) -> (FieldPath, String) {
    let (segs, msg, _) = read_serde_failure(e);
    (segs, msg)
}

/// A serde_path_to_error failure as (field path, message in the YAML's terms, the message's kind).
pub(super) fn read_serde_failure(
    e: serde_path_to_error::Error<serde_yaml::Error>,
) -> (FieldPath, String, SerdeMessage) {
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
    let text = strip_location(&e.into_inner().to_string());
    let (node, body) = split_path(&text);
    let kind = SerdeMessage::read(body);
    // The unknown (or missing) key itself is the field to point at.
    if let (None, SerdeMessage::UnknownField { key } | SerdeMessage::MissingField { key }) =
        (node, &kind)
    {
        let key = Segment::Key(key.clone());
        // Paths through a `try_from` section already end at the key.
        if segs.last() != Some(&key) {
            segs.push(key);
        }
    }
    (segs.into(), plain(&text), kind)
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
        && s.len() <= NAME_MAX_BYTES
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

/// The longest scenario, variant or sweep-run name, bytes: each becomes a folder name, and a file name
/// is at most 255 bytes on Linux and macOS.
pub(super) const NAME_MAX_BYTES: usize = 255;

/// What a name must be, for messages.
pub(super) const NAME_RULE: &str =
    "letters, digits, '_' or '-', at most 255 of them (a name becomes a folder name)";

/// A text for a message: whole if short, else its start and its length (a 3 MiB name is not echoed).
pub(super) fn abbreviated(s: &str) -> String {
    const SHOWN: usize = 40;
    match s.char_indices().nth(SHOWN) {
        None => s.to_string(),
        Some((cut, _)) => format!("{}... ({} bytes)", &s[..cut], s.len()),
    }
}

pub(super) fn short(v: &Value) -> String {
    serde_yaml::to_string(v)
        .map(|s| s.trim().to_string())
        .unwrap_or_default()
}
