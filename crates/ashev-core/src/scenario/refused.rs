//! Why a variant is refused, as a value to be located in the file: what the variant's checks at load
//! (`layer`) and its build (`sim`) hand back, turned into an [`Error`] with the file's line and column
//! by the variant's [`Origin`](super::origin::Origin).

use super::path::FieldPath;
use crate::error::Error;

/// Why a layered document is not a variant, or a variant cannot be built.
#[derive(Debug)]
pub(crate) enum Refused {
    /// A field of the variant's layered document (path) and the message.
    At(FieldPath, String),
    /// `simulation.dt_s` is larger than the ride model's step limit: the message about it (what follows
    /// "simulation.dt_s: ") and which mode of the model sets the limit.
    StepTooLarge {
        /// The range dt_s must be in, the mode it must resolve and the value given.
        message: String,
        /// The mode that sets the limit.
        limit: StepLimit,
    },
    /// An error already located: the vehicle's (its file, or the scenario's overrides of it), or a
    /// data file's (road or cycle CSV, a component map: file, line, column).
    Located(Error),
}

/// Which mode of the ride model sets the largest step `simulation.dt_s` may take.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StepLimit {
    /// The passive car's fastest mode, a wheel hop: the vehicle's (and the base step's) business.
    WheelHop,
    /// A mode of the suspension's control law, faster than the passive car's wheel hop: set by the
    /// suspension settings.
    ControlLaw,
}

impl Refused {
    /// The field the refusal names (the root for an error already located) and its message.
    pub(super) fn at_field(self) -> Result<(FieldPath, String), Error> {
        match self {
            Refused::At(field, message) => Ok((field, message)),
            Refused::StepTooLarge { message, .. } => Ok((dt_s(), message)),
            Refused::Located(e) => Err(e),
        }
    }
}

/// `simulation.dt_s`.
pub(super) fn dt_s() -> FieldPath {
    FieldPath::root().key("simulation").key("dt_s")
}
