//! The simulation loop: one variant's ride model driven along its drive cycle over its road, stepped by
//! RK4, and its powertrain stepped every n ride steps with the active suspension's supply energy of those
//! steps as its load (docs/MODEL.md §9). Every step is recorded into the metrics and every n-th step streamed to
//! a [`Sink`](crate::record::Sink). Either part may be absent: a ride-only or a powertrain-only run.
//!
//! The flow is one way: a loaded [`Variant`](crate::scenario::Variant) (checked, nothing built) is built
//! into a [`Prepared`] run (`build`: cycle, road, ride model and powertrain, each once, its refusals
//! located by the variant's origin in the scenario file; `run_length`: the run's steps; `prepare`: the
//! run's parts together), which the loop (`run`) steps, handing each step to the recorder
//! ([`crate::record`]). `modes` is the eigen-analysis of a variant's ride model, built for it.
//! `balance` is the zero-ΔSOC iteration of an HEV (docs/MODEL.md §11): runs of the loop from other initial
//! SOCs until the SOC ends where it started. `observe` is how another thread follows a run and cancels it.

mod balance;
mod build;
mod finite;
pub mod modes;
mod observe;
mod prepare;
mod run;
mod run_length;
mod sampler;

pub use observe::{Observer, CHECK_EVERY};
pub use prepare::Prepared;
