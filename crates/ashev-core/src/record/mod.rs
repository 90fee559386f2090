//! What a run records: ride metrics and the ISO 2631-1 comfort weighting.

pub mod iso2631;
pub mod metrics;
