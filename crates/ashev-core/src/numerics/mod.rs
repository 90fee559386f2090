//! Numerical building blocks with no physics of their own: validated lookup tables, the RK4 stepper,
//! the exact first-order lag and Welch's PSD.

pub mod bracket;
pub mod lag;
pub mod rk4;
pub mod table;
pub mod welch;

#[cfg(test)]
mod tests;
