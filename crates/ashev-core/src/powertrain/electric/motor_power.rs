//! The motor's electrical power at one shaft speed, located once on its power map: the power for any
//! torque at that speed, and its exact inverse where the battery's headroom limits the torque (see
//! [`super::Electric::motor_limits_at_shaft`]).

use crate::numerics::table::{Cell1, Table2};

/// Torques below this are "off" for the inverter, N·m.
pub(super) const MOTOR_OFF_N_M: f64 = 1e-9;

/// A motor speed located on the motor's maps ([`super::Electric::motor_speed`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorSpeed {
    pub(super) motor_speed_rad_per_s: f64,
    pub(super) at_speed: Cell1,
}

/// The motor's electrical power at one speed as a function of the shaft torque: the speed located once on
/// the power map, [`super::Electric::motor_power_w`] for any torque at that speed, and the exact inverse where the
/// battery limits the torque.
pub(super) struct PowerAtSpeed<'a> {
    pub map: &'a Table2,
    pub at_speed: Cell1,
    /// Coupler ratio (shaft torque = `k` × motor torque).
    pub k: f64,
}

impl PowerAtSpeed<'_> {
    /// Electrical power at shaft torque `t`, W: the same number as [`super::Electric::motor_power_w`].
    #[inline]
    pub(super) fn power(&self, shaft_torque_n_m: f64) -> f64 {
        let t = shaft_torque_n_m / self.k;
        if t.abs() < MOTOR_OFF_N_M {
            0.0
        } else {
            self.map.eval_at(self.map.locate_y(self.at_speed, t))
        }
    }

    /// Power at torque breakpoint `j` at this speed (exactly the lookup at that torque).
    #[inline]
    fn node(&self, j: usize) -> f64 {
        self.map.eval_on_column(self.at_speed, j)
    }

    /// Motor torque in interval `[y[j], y[j+1]]` where the power (linear there, `v0` → `v1`) is `p`.
    /// A flat interval (`v0 == v1`) gives its end `flat` (0: lower, 1: upper).
    #[inline]
    fn solve_in(&self, j: usize, v0: f64, v1: f64, p: f64, flat: f64) -> f64 {
        let y = self.map.y();
        let s = if v1 != v0 {
            ((p - v0) / (v1 - v0)).clamp(0.0, 1.0)
        } else {
            flat
        };
        y[j] + s * (y[j + 1] - y[j])
    }

    /// Index of the first torque breakpoint ≥ 0 (the map's torque axis contains zero).
    fn zero_index(&self) -> usize {
        self.map.y().partition_point(|&t| t < 0.0)
    }

    /// Largest shaft torque in `[0, t_hi]` whose power with `other` on the bus is ≤ the discharge limit
    /// `p_dis` (headroom `p_dis − other` > 0), given that `t_hi` exceeds it.
    pub(super) fn motoring_limit(&self, t_hi: f64, other: f64, p_dis: f64) -> f64 {
        let avail = p_dis - other;
        let y = self.map.y();
        let tau_hi = t_hi / self.k;
        let mut j = self.zero_index();
        let mut v0 = self.node(j);
        let mut tau = 0.0;
        // The power just above zero torque is the zero-torque column's; if that alone is too much, only
        // the inverter off (0 N·m) fits.
        if v0 <= avail {
            tau = tau_hi;
            while j + 1 < y.len() {
                let v1 = self.node(j + 1);
                if v1 > avail || y[j + 1] >= tau_hi {
                    tau = self
                        .solve_in(j, v0, v1, avail, 1.0)
                        .clamp(y[j].max(0.0), tau_hi);
                    break;
                }
                j += 1;
                v0 = v1;
            }
        }
        // Round-off in the solve may land a hair beyond the headroom: step back towards zero until the
        // bus demand the battery will see (this lookup plus the other loads) is within its limit.
        let mut t = self.k * tau;
        let mut step = f64::EPSILON * t.abs();
        while t > 0.0 && self.power(t) + other > p_dis {
            t = (t - step).max(0.0);
            step *= 2.0;
        }
        t
    }

    /// Most negative shaft torque in `[t_lo, 0]` whose power with `other` on the bus is ≥ the charge
    /// limit `p_chg` (headroom `p_chg − other` < 0), given that `t_lo` exceeds it.
    pub(super) fn generating_limit(&self, t_lo: f64, other: f64, p_chg: f64) -> f64 {
        let avail_chg = p_chg - other;
        let y = self.map.y();
        let tau_lo = t_lo / self.k;
        // Walk down from the interval just below zero torque.
        let mut j = self.zero_index();
        let mut v1 = self.node(j);
        let mut tau = 0.0;
        if v1 >= avail_chg {
            tau = tau_lo;
            while j > 0 {
                let v0 = self.node(j - 1);
                if v0 < avail_chg || y[j - 1] <= tau_lo {
                    tau = self
                        .solve_in(j - 1, v0, v1, avail_chg, 0.0)
                        .clamp(tau_lo, y[j].min(0.0));
                    break;
                }
                j -= 1;
                v1 = v0;
            }
        }
        let mut t = self.k * tau;
        let mut step = f64::EPSILON * t.abs();
        while t < 0.0 && self.power(t) + other < p_chg {
            t = (t + step).min(0.0);
            step *= 2.0;
        }
        t
    }
}
