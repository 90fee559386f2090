//! Why a layered document is not a variant: what the variant's checks (`layer`, `run_length`) hand back
//! to be located in the file.

use super::path::FieldPath;
use crate::error::Error;

/// Why a layered document is not a variant.
pub(super) enum Refused {
    /// A field of the document (path) and the message.
    At(FieldPath, String),
    /// An error already located: the vehicle's (its file, or the scenario's overrides of it), or a
    /// data file's (road or cycle CSV: file, line, column).
    Vehicle(Error),
}
