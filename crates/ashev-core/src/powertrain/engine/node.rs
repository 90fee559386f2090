//! The exact update of a lumped first-order thermal node `C dT/dt = a − g T` over a step with constant
//! inputs, `T₁ = T₀ + (a − g T₀) · φ`, `φ = (1 − e^{−g·dt/C}) / g`, and the time it takes to reach a
//! temperature: what the engine and catalyst nodes of [`super::thermal`] advance with.

/// `1/g · (1 − e^{−g·dt/C})`, the factor of the exact update; `dt/C` when `g = 0`.
pub(super) fn phi(dt_s: f64, c: f64, g: f64) -> f64 {
    if g > 0.0 {
        -(-g * dt_s / c).exp_m1() / g
    } else {
        dt_s / c
    }
}

/// [`phi`] remembered for its last arguments: the steps of a run mostly repeat them (the same step, the
/// engine node's two fixed conductances, the catalyst's while the fuel rate holds), so the exponential is
/// evaluated only when they change. The same numbers as `phi`.
#[derive(Debug, Clone, Copy)]
pub(super) struct PhiMemo {
    dt_s: f64,
    c: f64,
    g: f64,
    value: f64,
}

impl PhiMemo {
    pub(super) const EMPTY: PhiMemo = PhiMemo {
        dt_s: f64::NAN,
        c: f64::NAN,
        g: f64::NAN,
        value: f64::NAN,
    };

    #[inline]
    fn phi(&mut self, dt_s: f64, c: f64, g: f64) -> f64 {
        if !(dt_s == self.dt_s && g == self.g && c == self.c) {
            *self = PhiMemo {
                dt_s,
                c,
                g,
                value: phi(dt_s, c, g),
            };
        }
        self.value
    }

    /// Exact solution of `C dT/dt = a − g T` after `dt_s` from `t0`, with the factor from this memo.
    #[inline]
    pub(super) fn advance(&mut self, t0: f64, dt_s: f64, c: f64, a: f64, g: f64) -> f64 {
        t0 + (a - g * t0) * self.phi(dt_s, c, g)
    }
}

/// Time for `C dT/dt = a − g T` to go from `t0` to `target`, s, if it ever does.
pub(super) fn time_to_reach(t0: f64, target: f64, c: f64, a: f64, g: f64) -> Option<f64> {
    let d0 = a - g * t0;
    if target == t0 {
        return Some(0.0);
    }
    if d0 == 0.0 || (target - t0).signum() != d0.signum() {
        return None;
    }
    if g > 0.0 {
        let d1 = a - g * target;
        // d decays towards 0 along the trajectory; the target is reached if d1 has the same sign, smaller.
        if d1 == 0.0 || d1.signum() != d0.signum() || d1.abs() > d0.abs() {
            return None;
        }
        Some(c / g * (d0 / d1).ln())
    } else {
        Some(c * (target - t0) / a)
    }
}
