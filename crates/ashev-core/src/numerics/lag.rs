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
