//! Numerical building blocks with no physics of their own: validated lookup tables, the RK4 stepper and
//! the exact first-order lag.

pub mod bracket;
pub mod lag;
pub mod rk4;
pub mod table;

#[cfg(test)]
mod tests;
