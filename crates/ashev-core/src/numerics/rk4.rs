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
    // Element by element (`zip_map`: no index checks, so the loops vectorise), in the order of
    // `x + k1 * half` ... `x + (k1 + (k2 + k3) * 2 + k4) * (h / 6)` (the same numbers).
    let half = 0.5 * h;
    let stage = |k: &SVector<f64, N>, c: f64| x.zip_map(k, |x, k| x + k * c);
    let k2 = f(t + half, &stage(k1, half));
    let k3 = f(t + half, &stage(&k2, half));
    let k4 = f(t + h, &stage(&k3, h));
    let sixth = h / 6.0;
    let slope = k1.zip_zip_map(&k2, &k3, |k1, k2, k3| k1 + (k2 + k3) * 2.0);
    x.zip_zip_map(&slope, &k4, |x, s, k4| x + (s + k4) * sixth)
}
