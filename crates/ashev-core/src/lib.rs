//! # ashev-core
//!
//! Physics and numerics for the simultaneous simulation of a vehicle's active suspension and its
//! powertrain. SI units throughout; every field name carries its unit.
//!
//! Data flows one way: [`scenario`] (what the user wrote, checked) → [`sim`] prepares the models
//! ([`ride`], [`road`], [`cycle`], [`powertrain`]) and runs the loop → [`record`] (metrics, channels,
//! summary) → [`output`] (files). `docs/ARCHITECTURE.md` in the repository maps the rooms.
#![warn(missing_docs)]

pub mod batch;
#[cfg(test)]
pub(crate) mod build_count;
pub mod check;
pub(crate) mod csv_table;
pub mod cycle;
pub mod error;
pub mod fuzzy;
pub mod input;
pub mod map_file;
pub mod numerics;
pub mod output;
pub mod performance;
pub mod powertrain;
pub mod record;
pub mod report;
pub mod resources;
pub mod ride;
pub mod road;
pub mod scenario;
pub(crate) mod serde_message;
pub mod sim;
pub mod units;
pub mod vehicle;
pub mod yaml_gate;

pub use error::{BalanceEnd, Error, Invalid, Result};
