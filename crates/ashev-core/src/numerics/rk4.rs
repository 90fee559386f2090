//! The classical fixed-step 4th-order Runge-Kutta stepper on fixed-size nalgebra vectors.

use nalgebra::SVector;

/// One RK4 step of `dx/dt = f(t, x)` from `(t, x)` over `h`, returned as the new state.
///
/// `f` is called four times; the state type is stack-allocated, so a step allocates nothing.
#[inline]
pub fn step<const N: usize, F>(f: &mut F, t: f64, x: &SVector<f64, N>, h: f64) -> SVector<f64, N>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let k1 = f(t, x);
    step_with_k1(f, t, x, &k1, h)
}

/// As [`step`], with the derivative at the start of the step already known (`k1 = f(t, x)`), so a caller
/// that needs `f(t, x)` anyway (for outputs) does not pay for it twice.
#[inline]
pub fn step_with_k1<const N: usize, F>(
    f: &mut F,
    t: f64,
    x: &SVector<f64, N>,
    k1: &SVector<f64, N>,
    h: f64,
) -> SVector<f64, N>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    // Element by element, in the order of `x + k1 * half` ... `x + (k1 + (k2 + k3) * 2 + k4) * (h / 6)`
    // (the same numbers), into stack vectors without temporaries.
    let half = 0.5 * h;
    let stage = |k: &SVector<f64, N>, c: f64| SVector::<f64, N>::from_fn(|i, _| x[i] + k[i] * c);
    let k2 = f(t + half, &stage(k1, half));
    let k3 = f(t + half, &stage(&k2, half));
    let k4 = f(t + h, &stage(&k3, h));
    let sixth = h / 6.0;
    SVector::<f64, N>::from_fn(|i, _| x[i] + (k1[i] + (k2[i] + k3[i]) * 2.0 + k4[i]) * sixth)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn exponential_decay_is_accurate() {
        let mut f = |_t: f64, x: &Vector2<f64>| Vector2::new(-x[0], -2.0 * x[1]);
        let mut x = Vector2::new(1.0, 1.0);
        let h = 0.01;
        for i in 0..100 {
            x = step(&mut f, i as f64 * h, &x, h);
        }
        assert!((x[0] - (-1.0f64).exp()).abs() < 1e-9);
        assert!((x[1] - (-2.0f64).exp()).abs() < 1e-8);
    }
}
