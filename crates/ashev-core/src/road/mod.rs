//! Road profiles (docs/MODEL.md §5): a spatial height z(x) per track, read by the front wheels at x and the rear
//! wheels at x - wheelbase. Every kind is exactly 0 m at x <= 0 and continuous there, so a car that starts
//! at rest on a level road is in equilibrium.
//!
//! A [`RoadSpec`] is what the user writes (checked by [`RoadSpec::validate`]); [`Road::build`] turns it
//! into a [`Road`] whose [`Road::height_m`] is allocation-free.
//!
//! `spec.rs` is what the user writes, `profile.rs` the built road, `iso8608.rs` the random road's
//! synthesis and `csv.rs` the measured profile, `measured.rs` what a measured profile's spec adds (column map, units,
//! separator, what the road is past its end), `classify.rs` the ISO 8608 class of any
//! profile (Welch PSD, fitted G_d(n0) and waviness), `shape.rs` what every kind shares (the sides, the lead-in ramp).

mod classify;
mod csv;
mod iso8608;
mod measured;
mod profile;
mod shape;
mod spec;

pub use classify::{
    class_of, classify, classify_road, Classification, ISO_BAND_CYCLES_PER_M, N0_CYCLES_PER_M,
};
pub use profile::Road;
pub use spec::{
    BumpTracks, BumpsSpec, CsvRoadSpec, FlatSpec, Iso8608Spec, IsoClass, IsoTracks, RawRoadSpec,
    RoadSamples, RoadSpec, SineSpec, MAX_POINTS, ROAD_KINDS,
};

pub use measured::{PastEnd, RoadColumn, RoadColumns};
pub use shape::Side;

#[cfg(test)]
mod tests;
