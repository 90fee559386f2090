//! Numerical building blocks with no physics of their own: validated lookup tables, the RK4 stepper,
//! the exact first-order lag, Welch's PSD, the bracketed zero search and dynamic programming over a
//! known horizon.

pub mod bracket;
pub mod dp;
pub mod lag;
pub mod rk4;
pub mod table;
pub mod welch;

#[cfg(test)]
mod tests;
