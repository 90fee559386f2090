//! HEV energy management: the interface a strategy implements ([`EnergyManager`]), the scenario's choice
//! of strategy ([`StrategySpec`]: the fuzzy controller of docs/MODEL.md §8.6 by default,
//! [`crate::powertrain::strategy::fuzzy`]) and the simple charge-sustaining electric-assist baseline
//! ([`BaselineStrategy`]), after ADVISOR's `PTC_PAR`, kept for comparison, and ECMS ([`EcmsStrategy`]), which
//! minimises fuel power plus equivalence factor × battery power over candidate splits each step, evaluated
//! through the HEV's own models ([`SplitCost`]).
//!
//! Each powertrain step the HEV asks its manager for the engine's state and torque at the shaft
//! ([`SplitRequest`] → [`SplitDecision`]). The powertrain then makes the decision feasible: the engine
//! torque is moved into the range where the motor can cover the rest (the engine covers what the motor
//! cannot), into the engine's own limits, and the engine is off at a standstill whatever the manager says.
//! The motor takes `request − delivered engine torque` within its and the battery's limits; what neither
//! can deliver is shortage. A manager must be deterministic (the same requests in the same order give the
//! same decisions); what it remembers between steps (hysteresis, latches, filters) are its own fields.

pub mod baseline;
pub mod ecms;
pub mod fuzzy;
pub mod manager;
pub mod optimal_line;
pub mod spec;

pub use baseline::{BaselineSpec, BaselineStrategy};
pub use ecms::{EcmsSpec, EcmsStrategy};
pub use manager::{EnergyManager, SplitCost, SplitDecision, SplitPowers, SplitRequest};
pub use spec::StrategySpec;

#[cfg(test)]
mod tests;
