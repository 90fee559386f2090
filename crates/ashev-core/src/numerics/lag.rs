//! First-order torque response, stepped exactly for a demand held over the step.
//!
//! With the target `u` held over a step of length `h` and time constant `τ`, the delivered torque is
//! `y(t) = u + (y₀ − u) e^{−t/τ}`. The step returns the end value, the exact step average
//! `ȳ = u + (y₀ − u) (τ/h)(1 − e^{−h/τ})` and the exact integral of the gap
//! `∫₀ʰ (u − y) dt = (u − y₀) τ (1 − e^{−h/τ})`. The gap keeps its sign over the step (the response
//! approaches the target monotonically), so deficit and surplus are exact too. Hence one step of 1 s and
//! a thousand steps of 1 ms with the same held target give the same end value, the same work and the same
//! shortage (to rounding). `τ = 0` is an instantaneous response.

/// A first-order lag with its current output.
#[derive(Debug, Clone, Copy)]
pub struct FirstOrderLag {
    tau_s: f64,
    value: f64,
    /// `1 − e^{−dt/τ}` for the step `rise_dt_s` (steps are usually all the same length: computed once).
    rise_dt_s: f64,
    rise: f64,
}

/// Lags are equal when their time constants and outputs are (the cached factor is not state).
impl PartialEq for FirstOrderLag {
    fn eq(&self, other: &Self) -> bool {
        self.tau_s == other.tau_s && self.value == other.value
    }
}

/// What one [`FirstOrderLag::advance`] produced.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LagStep {
    /// Output at the end of the step.
    pub end: f64,
    /// Exact mean output over the step.
    pub average: f64,
    /// `∫ max(target − output, 0) dt` over the step (output units × s).
    pub deficit_integral: f64,
    /// `∫ max(output − target, 0) dt` over the step (output units × s).
    pub surplus_integral: f64,
}

impl FirstOrderLag {
    /// A lag with time constant `tau_s` (≥ 0; a negative or non-finite value is taken as 0) starting at
    /// `initial`.
    pub fn new(tau_s: f64, initial: f64) -> Self {
        let tau_s = if tau_s.is_finite() && tau_s > 0.0 {
            tau_s
        } else {
            0.0
        };
        Self {
            tau_s,
            value: initial,
            rise_dt_s: f64::NAN,
            rise: f64::NAN,
        }
    }

    /// Time constant, s.
    pub fn tau_s(&self) -> f64 {
        self.tau_s
    }

    /// Current output.
    pub fn value(&self) -> f64 {
        self.value
    }

    /// Set the output (e.g. 0 when the engine stops).
    pub fn reset(&mut self, value: f64) {
        self.value = value;
    }

    /// Advance `dt_s` (> 0) towards `target` held over the step. The starting value is first clamped into
    /// `[lo, hi]` (the limits at this step's speed), `target` should lie within them.
    pub fn advance(&mut self, dt_s: f64, target: f64, lo: f64, hi: f64) -> LagStep {
        let y0 = self.value.max(lo).min(hi);
        let step = if self.tau_s == 0.0 || dt_s <= 0.0 {
            LagStep {
                end: if dt_s > 0.0 { target } else { y0 },
                average: target,
                deficit_integral: 0.0,
                surplus_integral: 0.0,
            }
        } else {
            if dt_s != self.rise_dt_s {
                // 1 − e^{−x}, accurate for small x.
                self.rise = -(-(dt_s / self.tau_s)).exp_m1();
                self.rise_dt_s = dt_s;
            }
            let rise = self.rise;
            let gap_integral = (target - y0) * self.tau_s * rise;
            LagStep {
                end: target + (y0 - target) * (1.0 - rise),
                average: target - gap_integral / dt_s,
                deficit_integral: gap_integral.max(0.0),
                surplus_integral: (-gap_integral).max(0.0),
            }
        };
        self.value = step.end;
        step
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_in_demand_gives_the_exact_first_order_response() {
        // Truth: y(t) = u (1 − e^{−t/τ}) from 0; ∫(u − y) = u τ (1 − e^{−t/τ}).
        let (tau, u) = (0.2, 50.0);
        for dt in [1e-3f64, 0.01, 0.1, 1.0] {
            let mut lag = FirstOrderLag::new(tau, 0.0);
            let n = (1.0 / dt).round() as usize;
            let (mut deficit, mut work) = (0.0, 0.0);
            for k in 1..=n {
                let s = lag.advance(dt, u, -100.0, 100.0);
                let t = k as f64 * dt;
                assert!(
                    (s.end - u * (1.0 - (-t / tau).exp())).abs() < 1e-9,
                    "dt {dt}"
                );
                deficit += s.deficit_integral;
                work += s.average * dt;
                assert_eq!(s.surplus_integral, 0.0);
            }
            let want = u * tau * (1.0 - (-1.0f64 / tau).exp());
            assert!(
                (deficit - want).abs() < 1e-9,
                "dt {dt}: {deficit} vs {want}"
            );
            // ∫y dt = u t − deficit.
            assert!((work - (u - want)).abs() < 1e-9, "dt {dt}");
        }
    }

    #[test]
    fn falling_demand_is_a_surplus_and_zero_tau_is_instantaneous() {
        let mut lag = FirstOrderLag::new(0.5, 10.0);
        let s = lag.advance(0.5, 0.0, -5.0, 20.0);
        let want = 10.0 * 0.5 * (1.0 - (-1.0f64).exp());
        assert!((s.surplus_integral - want).abs() < 1e-12);
        assert_eq!(s.deficit_integral, 0.0);
        assert!((s.average - want / 0.5).abs() < 1e-12);
        let mut fast = FirstOrderLag::new(0.0, 3.0);
        let s = fast.advance(0.1, 7.0, 0.0, 10.0);
        assert_eq!((s.end, s.average, s.deficit_integral), (7.0, 7.0, 0.0));
        // The start is clamped into the limits of the step.
        let mut l = FirstOrderLag::new(0.2, 90.0);
        let s = l.advance(1e-9, 60.0, 0.0, 60.0);
        assert!((s.average - 60.0).abs() < 1e-6);
        assert!(FirstOrderLag::new(f64::NAN, 0.0).tau_s() == 0.0);
    }
}
