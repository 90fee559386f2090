//! What every road kind shares: the two tracks and the raised-cosine lead-in ramp.

use std::f64::consts::PI;

/// Side of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// Left track.
    Left,
    /// Right track.
    Right,
}

/// Raised-cosine ramp from 0 at x = 0 to 1 at x = `len` (1 beyond), zero slope at both ends.
#[inline]
pub(super) fn ramp(x: f64, len: f64) -> f64 {
    if x < len {
        0.5 * (1.0 - (PI * x / len).cos())
    } else {
        1.0
    }
}
