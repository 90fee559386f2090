//! Numerical building blocks with no physics of their own: validated lookup tables, the RK4 stepper and
//! the exact first-order lag, the bracketed zero search and dynamic programming over a known horizon.

pub mod bracket;
pub mod dp;
pub mod lag;
pub mod rk4;
pub mod table;

#[cfg(test)]
mod tests;
