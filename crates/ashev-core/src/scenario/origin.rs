//! Where a variant came from, kept after loading: the scenario's document and the positions of its
//! fields, and where in it the variant is (a declared variant, or a run of a sweep). A refusal found
//! when the variant is built ([`Refused`], a field path of the variant's layered document) is located
//! from it exactly as one found when the variant is loaded: at the variant's override when the value
//! came from there, else in the base; a sweep run's at the axis that set the value.

use super::axes::at;
use super::path::FieldPath;
use super::refused::{dt_s, Refused, StepLimit};
use super::source::{Document, Source};
use crate::error::Error;
use std::sync::Arc;

/// Where a variant came from (see the module docs).
#[derive(Clone)]
pub struct Origin {
    kept: Arc<Document>,
    place: Place,
}

impl std::fmt::Debug for Origin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Origin")
            .field("path", &self.kept.path)
            .field("place", &self.place)
            .finish()
    }
}

/// Where in the document a variant is.
#[derive(Debug, Clone)]
pub(super) enum Place {
    /// A declared variant: its index in `variants:` (None when the file declares none; the base).
    Declared(Option<usize>),
    /// A run of a sweep: the declared variant, the point's name and the swept keys (axis order).
    SweepRun {
        variant: String,
        point: String,
        keys: Arc<[String]>,
    },
}

impl Place {
    /// The index of the declared variant whose overrides may hold a value (None for a sweep run, whose
    /// values are reported at the axes).
    pub(super) fn declared(&self) -> Option<usize> {
        match self {
            Place::Declared(i) => *i,
            Place::SweepRun { .. } => None,
        }
    }
}

impl Origin {
    pub(super) fn new(kept: Arc<Document>, place: Place) -> Self {
        Self { kept, place }
    }

    /// `refused` located in the file the variant came from.
    pub(crate) fn locate(&self, refused: Refused) -> Error {
        locate(&Source { kept: &self.kept }, &self.place, refused)
    }
}

/// `refused`, of the variant at `place` of `src`, as an error at the file's line and column.
pub(super) fn locate(src: &Source<'_>, place: &Place, refused: Refused) -> Error {
    match place {
        Place::Declared(vi) => match refused {
            Refused::At(field, msg) => src.error(*vi, &field, msg),
            Refused::StepTooLarge { message, limit } => {
                match step_limit_from_override(src, *vi, limit) {
                    // The base's dt_s is fine for the base; the variant's override is what needs a smaller step.
                    Some(cause) => src.error(
                        *vi,
                        &cause,
                        format!("with this variant's `{cause}`, simulation.dt_s {message}"),
                    ),
                    None => src.error(*vi, &dt_s(), message),
                }
            }
            Refused::Located(e) => e,
        },
        Place::SweepRun {
            variant,
            point,
            keys,
        } => {
            let (field, msg) = match refused.at_field() {
                Ok((field, msg)) => {
                    let shown = match field.is_empty() {
                        true => msg,
                        false => format!("{field}: {msg}"),
                    };
                    (field, shown)
                }
                Err(e) => (FieldPath::root().key("vehicle"), e.to_string()),
            };
            let axis = keys
                .iter()
                .filter_map(|k| FieldPath::parse(k).ok().map(|p| (k, p)))
                .find(|(_, p)| !field.is_empty() && (field.starts_with(p) || p.starts_with(&field)))
                .map_or_else(|| keys[0].as_str(), |(k, _)| k.as_str());
            src.error(
                None,
                &at(&["axes", axis]),
                format!("variant `{variant}` at point `{point}`: {msg}"),
            )
        }
    }
}

/// The variant's `suspension` override, when it set the control-law mode that makes
/// `simulation.dt_s` too large (a mode faster than the car's wheel hop) and the variant does not set
/// dt_s itself: that override, not the base's dt_s, is what needs the smaller step.
fn step_limit_from_override(
    src: &Source<'_>,
    vi: Option<usize>,
    limit: StepLimit,
) -> Option<FieldPath> {
    let overlay = FieldPath::root()
        .key("variants")
        .index(vi?)
        .get(&src.root)?;
    let suspension = FieldPath::root().key("suspension");
    (limit == StepLimit::ControlLaw
        && dt_s().get(overlay).is_none()
        && suspension.get(overlay).is_some())
    .then_some(suspension)
}
