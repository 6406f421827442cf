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
    f: impl FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
) -> Result<[f64; N], E> {
    step_from_exponential(x, k1, t, dt, &[0.0; N], f)
}

/// [`step_from`] with exponential time differencing on the components whose decay rate
/// `rates[i]` (λ, 1/s) is not zero. Each such component's equation is split as
/// ẋ = −λ x + N(t, x), N = f + λ x, with λ frozen over the step; the variation of
/// constants, x(tₙ + h) = e^{−λh} xₙ + ∫₀ʰ e^{−λ(h−τ)} N dτ, is taken with N at classic
/// RK4's four stages (Cox & Matthews 2002, "Exponential time differencing for stiff
/// systems", J. Comput. Phys. 176, 430–455, eq. 26–29: their ETD4RK's stages a, b and
/// weights; its third stage replaced by classic RK4's, from xₙ along the second midpoint's N,
/// so that every stage follows from xₙ and the previous stage alone, as the GPU's stage
/// machine keeps them). With z = λ dt and φ₁, φ₂, φ₃ of [`phi`]:
///
/// ```text
/// a = e^{−z/2} xₙ + dt/2 φ₁(−z/2) Nₙ      b = e^{−z/2} xₙ + dt/2 φ₁(−z/2) N_a
/// c = e^{−z} xₙ + dt φ₁(−z) N_b
/// xₙ₊₁ = e^{−z} xₙ + dt [w₁ Nₙ + w₂ (N_a + N_b) + w₄ N_c]
/// w₁ = φ₁ − 3φ₂ + 4φ₃,  w₂ = 2 (φ₂ − 2φ₃),  w₄ = 4φ₃ − φ₂   (at −z)
/// ```
///
/// The weights integrate e^{−λ(h−τ)} times the quadratic through N at 0, h/2, h exactly,
/// and w₁ + 2w₂ + w₄ = φ₁: the linear part is integrated exactly (factor e^{−z} for any
/// z ≥ 0) and a constant N gives the exact lag, so a fast linear lag sets no step limit and
/// its forcing's variation is integrated with the exponential's own weight; what remains
/// explicit is the rest of f (for the HGM states of src/model/unsteady_airfoil.rs: the
/// change of λ within the step and the states' coupling through their targets). As z → 0
/// the scheme is classic RK4 (φ₁, φ₂, φ₃ → 1, 1/2, 1/6: weights 1/6, 1/3, 1/6). Components
/// with `rates[i] == 0` take classic RK4 to the bit.
pub fn step_from_exponential<const N: usize, E>(
    x: &[f64; N],
    k1: &[f64; N],
    t: f64,
    dt: f64,
    rates: &[f64; N],
    mut f: impl FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
) -> Result<[f64; N], E> {
    let exponential = |i: usize| rates[i] != 0.0;
    // φ only where needed: the classic components (most of the coupled state) skip it.
    let phis = |c: f64| -> [[f64; 3]; N] {
        std::array::from_fn(|i| {
            if exponential(i) {
                phi(-c * rates[i] * dt)
            } else {
                [0.0; 3]
            }
        })
    };
    let (half, full) = (phis(0.5), phis(1.0));
    // The stage's effective slope from xₙ: x_s = xₙ + c_s dt s_s, with N − λ xₙ = k + λ (x − xₙ)
    // (the exponential's e^{−λ c dt} xₙ − xₙ = −λ c dt φ₁ xₙ folded in).
    let slope = |k: &[f64; N], xs: &[f64; N], i: usize, p: f64| {
        if exponential(i) {
            p * (k[i] + rates[i] * (xs[i] - x[i]))
        } else {
            k[i]
        }
    };
    let along = |k: &[f64; N], xs: &[f64; N], c: f64, phis: &[[f64; 3]; N]| {
        std::array::from_fn(|i| x[i] + c * dt * slope(k, xs, i, phis[i][0]))
    };
    let x2 = along(k1, x, 0.5, &half);
    let k2 = f(t + 0.5 * dt, &x2)?;
    let x3 = along(&k2, &x2, 0.5, &half);
    let k3 = f(t + 0.5 * dt, &x3)?;
    let x4 = along(&k3, &x3, 1.0, &full);
    let k4 = f(t + dt, &x4)?;
    Ok(std::array::from_fn(|i| {
        if exponential(i) {
            let [w1, w2, w4] = exponential_weights(full[i]);
            let m = |k: &[f64; N], xs: &[f64; N]| k[i] + rates[i] * (xs[i] - x[i]);
            x[i] + dt * (w1 * m(k1, x) + w2 * (m(&k2, &x2) + m(&k3, &x3)) + w4 * m(&k4, &x4))
        } else {
            x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        }
    }))
}

/// The weights w₁, w₂, w₄ of [`step_from_exponential`]'s last combination from
/// [φ₁, φ₂, φ₃] at −z.
pub fn exponential_weights([p1, p2, p3]: [f64; 3]) -> [f64; 3] {
    [
        p1 - 3.0 * p2 + 4.0 * p3,
        2.0 * (p2 - 2.0 * p3),
        4.0 * p3 - p2,
    ]
}

/// |z| below which [`phi`] sums its series: there the closed forms lose to cancellation
/// up to ~ε/|z|³ (φ₃; the GPU's f32 port shares it).
pub const PHI_SERIES: f64 = 1.0;
/// Terms of [`phi`]'s series: the remainder below 1/21! ≈ 2e-20 for |z| < 1.
pub const PHI_TERMS: u32 = 20;

/// [φ₁(z), φ₂(z), φ₃(z)], φ_k(z) = Σ_j z^j / (j + k)! (φ₁ = (e^z − 1)/z,
/// φ₂ = (e^z − 1 − z)/z², φ₃ = (e^z − 1 − z − z²/2)/z³; Hochbruck & Ostermann 2010, Acta
/// Numerica 19, eq. 2.10): the series of [`PHI_TERMS`] terms for |z| < [`PHI_SERIES`], the
/// closed forms beyond. [1, 1/2, 1/6] at z = 0.
pub fn phi(z: f64) -> [f64; 3] {
    if z.abs() < PHI_SERIES {
        let mut out = [0.0; 3];
        for (k, o) in out.iter_mut().enumerate() {
            // z^j / (j + k + 1)!, from j = 0.
            let mut term = 1.0 / (1..=k + 1).map(|n| n as f64).product::<f64>();
            for j in 0..PHI_TERMS as usize {
                *o += term;
                term *= z / (j + k + 2) as f64;
            }
        }
        out
    } else {
        let e = z.exp_m1();
        [
            e / z,
            (e - z) / (z * z),
            (e - z - 0.5 * z * z) / (z * z * z),
        ]
    }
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

    #[test]
    fn exponential_step_is_exact_on_a_lag_and_stable_at_any_step() {
        // ẋ = −λ (x − u) with constant u: xₙ₊₁ − u = e^{−λ dt} (xₙ − u) exactly (N = λ u is
        // constant, which the weights integrate without error), at λ dt = 50 where classic
        // RK4 grows by ≈ 2.4e5 a step; and a stiff lag in a component beside an oscillator
        // leaves the oscillator's step bit-identical to classic RK4.
        let (lambda, u, dt) = (1000.0, 0.3, 0.05);
        let f = |_: f64, x: &[f64; 3]| Ok::<_, ()>([x[1], -x[0], -lambda * (x[2] - u)]);
        let rates = [0.0, 0.0, lambda];
        let mut x = [1.0, 0.0, 1.0];
        let mut exact = 1.0 - u;
        for i in 0..20 {
            let t = f64::from(i) * dt;
            let k1 = f(t, &x).unwrap();
            let classic = step(&x, t, dt, f).unwrap();
            x = step_from_exponential(&x, &k1, t, dt, &rates, f).unwrap();
            exact *= (-lambda * dt).exp();
            assert_eq!((x[0], x[1]), (classic[0], classic[1]));
            // Rounding of the O(1) terms: a few 1e-16.
            assert!(
                (x[2] - u - exact).abs() < 1e-14,
                "{} vs {}",
                x[2] - u,
                exact
            );
        }
    }

    #[test]
    fn phi_functions_join_their_closed_forms() {
        // Series and closed forms agree at the switch (|z| = 1, where the closed forms'
        // cancellation costs ~1e-15), and the weights sum to φ₁.
        for z in [-1.0, 1.0] {
            let series = phi(z - z * 1e-12);
            let closed = phi(z);
            for (s, c) in series.iter().zip(&closed) {
                assert!((s - c).abs() < 1e-11, "{z}: {s} vs {c}");
            }
        }
        assert_eq!(phi(0.0), [1.0, 0.5, 1.0 / 6.0]);
        for z in [-0.01, -0.7, -3.3, -40.0] {
            let p = phi(z);
            let [w1, w2, w4] = exponential_weights(p);
            assert!((w1 + 2.0 * w2 + w4 - p[0]).abs() < 1e-15, "{z}");
        }
    }
}
