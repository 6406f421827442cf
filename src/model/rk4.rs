//! The classic fourth-order Runge–Kutta step with a fixed step size (every realisation of an
//! ensemble uses the same dt, so the GPU runs uniform control flow).

/// One RK4 step of `ẋ = f(t, x)` from (t, x) over dt:
/// `x₁ = x + dt/6 (k₁ + 2k₂ + 2k₃ + k₄)` with the stages at t, t + dt/2, t + dt/2, t + dt.
/// Stops at the first stage whose evaluation fails.
pub fn step<const N: usize, E>(
    x: &[f64; N],
    t: f64,
    dt: f64,
    mut f: impl FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
) -> Result<[f64; N], E> {
    let k1 = f(t, x)?;
    step_from(x, &k1, t, dt, f)
}

/// [`step`] with its first stage `k1 = f(t, x)` already evaluated (by a caller that needs
/// that evaluation for itself too, such as an output sample at (t, x)): the same step, to
/// the bit.
pub fn step_from<const N: usize, E>(
    x: &[f64; N],
    k1: &[f64; N],
    t: f64,
    dt: f64,
    mut f: impl FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
) -> Result<[f64; N], E> {
    let along = |k: &[f64; N], h: f64| std::array::from_fn(|i| x[i] + h * k[i]);
    let k2 = f(t + 0.5 * dt, &along(k1, 0.5 * dt))?;
    let k3 = f(t + 0.5 * dt, &along(&k2, 0.5 * dt))?;
    let k4 = f(t + dt, &along(&k3, dt))?;
    Ok(std::array::from_fn(|i| {
        x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fourth_order_on_an_oscillator() {
        // ẍ = −x from (1, 0): halving dt cuts the error at t = 10 by 2⁴ = 16 (to within 10 %).
        let error = |dt: f64| {
            let n = (10.0 / dt).round() as usize;
            let mut x = [1.0, 0.0];
            for i in 0..n {
                x = step(&x, i as f64 * dt, dt, |_, x| Ok::<_, ()>([x[1], -x[0]])).unwrap();
            }
            (x[0] - 10f64.cos()).abs()
        };
        let ratio = error(0.1) / error(0.05);
        assert!((ratio - 16.0).abs() < 1.6, "ratio {ratio}");
    }
}
