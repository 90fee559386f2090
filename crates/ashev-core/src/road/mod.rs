//! Road profiles (DESIGN §4): a spatial height z(x) per track, read by the front wheels at x and the rear
//! wheels at x - wheelbase. Every kind is exactly 0 m at x <= 0 and continuous there, so a car that starts
//! at rest on a level road is in equilibrium.
//!
//! A [`RoadSpec`] is what the user writes (checked by [`RoadSpec::validate`]); [`Road::build`] turns it
//! into a [`Road`] whose [`Road::height_m`] is allocation-free.
//!
//! `spec.rs` is what the user writes, `profile.rs` the built road, `iso8608.rs` the random road's
//! synthesis and `csv.rs` the CSV reader (shared with the drive cycles) and the measured profile.

pub(crate) mod csv;
mod iso8608;
mod profile;
mod spec;

pub use profile::Road;
pub use spec::{
    BumpTracks, BumpsSpec, CsvRoadSpec, FlatSpec, Iso8608Spec, IsoClass, IsoTracks, RawRoadSpec,
    RoadSpec, SineSpec, ROAD_KINDS,
};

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
fn ramp(x: f64, len: f64) -> f64 {
    if x < len {
        0.5 * (1.0 - (PI * x / len).cos())
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests;
