//! Dynamic inflow: Øye's dynamic BEM filter of the induced velocities (AeroDyn `DBEMT_Mod`).
//!
//! # Model
//! Øye's model (Øye 1990; Branlard 2017, "Wind Turbine Aerodynamics and Vorticity-Based
//! Methods", Springer, §10; AeroDyn theory manual "Dynamic BEM Theory") lags each element's
//! quasi-steady induced velocity W_qs (the BEM solution's −a V_x axially, a′ V_y tangentially)
//! through two first-order filters:
//!
//! ```text
//! W_int + τ₁ Ẇ_int = W_qs + k τ₁ Ẇ_qs          k = 0.6
//! W     + τ₂ Ẇ     = W_int
//! τ₁ = 1.1 / (1 − 1.3 min(ā, 0.5)) · R / Ū₀      τ₂ = (0.39 − 0.26 (r/R)²) τ₁
//! ```
//! with ā the disc-averaged axial induction, Ū₀ the disc-averaged uninduced normal speed and
//! R the tip radius. Written with the reduced induction W_red = W_int − k W_qs, the derivative
//! of W_qs (discontinuous at a step in pitch or wind) drops out and the model is a linear ODE
//! in continuous states (Branlard, Jonkman et al. 2022, "A multipurpose lifting-line flow
//! solver for arbitrary wind energy concepts", Wind Energ. Sci. 7, doi:10.5194/wes-7-455-2022;
//! AeroDyn `DBEMT_Mod = 3`, `DBEMT_CalcContStateDeriv`):
//!
//! ```text
//! Ẇ_red = (−W_red + (1 − k) W_qs) / τ₁
//! Ẇ     = ( W_red + k W_qs − W) / τ₂
//! ```
//! which is what [`InflowState::derivative`] returns, so the two 2-vectors per element join
//! the RK4 state vector. The discrete form of `DBEMT_Mod = 1/2` gives the same W for the same
//! τ₁ (AeroDyn theory manual).
//!
//! τ₁ follows `DBEMT_Mod = 2` ("varying τ₁", [`tau1`]): ā is limited to 0.5, Ū₀ to ≥ 0.1 m/s
//! and τ₁ to ≤ 100 s (AeroDyn `ComputeTau1`). `DBEMT_Mod = 1` is the same filter with a
//! user-given constant τ₁.

/// Øye's coupling constant k (AeroDyn `k_0ye`).
pub const OYE_COUPLING: f64 = 0.6;
/// Upper limit on the disc-averaged axial induction in τ₁ (AeroDyn `max_AxInd`).
pub const MAX_DISC_INDUCTION: f64 = 0.5;
/// Lower limit on the disc-averaged normal speed in τ₁, m/s (AeroDyn `min_Un`).
pub const MIN_DISC_SPEED: f64 = 0.1;
/// Upper limit on τ₁, s (AeroDyn `ComputeTau1`).
pub const MAX_TAU1: f64 = 100.0;

/// τ₁ = 1.1 R / ((1 − 1.3 ā) Ū₀), s, with ā ≤ 0.5, Ū₀ ≥ 0.1 m/s and τ₁ ≤ 100 s.
pub fn tau1(tip_radius: f64, disc_axial_induction: f64, disc_normal_speed: f64) -> f64 {
    let a = disc_axial_induction.min(MAX_DISC_INDUCTION);
    let u = disc_normal_speed.max(MIN_DISC_SPEED);
    (1.1 * tip_radius / ((1.0 - 1.3 * a) * u)).min(MAX_TAU1)
}

/// The quasi-steady induced velocities W_qs = (−a V_x, a′ V_y) of the inductions `a`,
/// `a_prime` in the relative wind (`vx`, `vy`), m/s (AeroDyn 15 `SetInputs_For_DBEMT`,
/// eq. 38 of its DBEMT notes).
pub fn quasi_steady_induced(a: f64, a_prime: f64, vx: f64, vy: f64) -> [f64; 2] {
    [-a * vx, a_prime * vy]
}

/// The two time constants of one element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeConstants {
    /// τ₁, s.
    pub tau1: f64,
    /// τ₂ = (0.39 − 0.26 (r/R)²) τ₁, s.
    pub tau2: f64,
}

impl TimeConstants {
    /// τ₁ and τ₂ at the span ratio r/R (r from the rotor centre, R the tip radius).
    pub fn new(tau1: f64, span_ratio: f64) -> Self {
        Self {
            tau1,
            tau2: (0.39 - 0.26 * span_ratio * span_ratio) * tau1,
        }
    }
}

/// The filter states of one element: axial and tangential components, m/s.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InflowState {
    /// Reduced induced velocity W_red = W_int − k W_qs.
    pub reduced: [f64; 2],
    /// Dynamic induced velocity W, the one the element's loads use.
    pub induced: [f64; 2],
}

impl InflowState {
    /// The equilibrium for a constant quasi-steady induction (AeroDyn `DBEMT_InitStates`):
    /// W = W_qs, W_red = (1 − k) W_qs.
    pub fn steady(quasi_steady: [f64; 2]) -> Self {
        Self {
            reduced: quasi_steady.map(|w| (1.0 - OYE_COUPLING) * w),
            induced: quasi_steady,
        }
    }

    /// d/dt of the states for the quasi-steady induction `quasi_steady` (see the module doc).
    pub fn derivative(&self, quasi_steady: [f64; 2], tau: TimeConstants) -> Self {
        let k = OYE_COUPLING;
        Self {
            reduced: std::array::from_fn(|i| {
                ((1.0 - k) * quasi_steady[i] - self.reduced[i]) / tau.tau1
            }),
            induced: std::array::from_fn(|i| {
                (self.reduced[i] + k * quasi_steady[i] - self.induced[i]) / tau.tau2
            }),
        }
    }

    /// The inductions (a, a′) = (−W_x / V_x, W_y / V_y) of the filtered W in the relative wind
    /// (`vx`, `vy`); none along a component below `min_velocity` (AeroDyn 15
    /// `calculate_Inductions_from_DBEMT`, whose `VelocityIsZero` is the BEM's).
    pub fn inductions(&self, vx: f64, vy: f64, min_velocity: f64) -> (f64, f64) {
        let ratio = |w: f64, v: f64| if v.abs() < min_velocity { 0.0 } else { w / v };
        (-ratio(self.induced[0], vx), ratio(self.induced[1], vy))
    }

    /// The states as a flat array (reduced, then induced) for an RK4 state vector.
    pub fn to_array(&self) -> [f64; 4] {
        [
            self.reduced[0],
            self.reduced[1],
            self.induced[0],
            self.induced[1],
        ]
    }

    /// The inverse of [`InflowState::to_array`].
    pub fn from_array(x: &[f64; 4]) -> Self {
        Self {
            reduced: [x[0], x[1]],
            induced: [x[2], x[3]],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tau1_formula_and_limits() {
        // R 63 m, ā 0.3, Ū 11.4 m/s: 1.1 · 63 / (0.61 · 11.4) = 9.9655 s.
        assert!((tau1(63.0, 0.3, 11.4) - 69.3 / (0.61 * 11.4)).abs() < 1e-12);
        // ā above 0.5 is limited to 0.5; Ū below 0.1 m/s to 0.1; τ₁ to 100 s.
        assert_eq!(tau1(63.0, 0.8, 11.4), tau1(63.0, 0.5, 11.4));
        assert_eq!(tau1(63.0, 0.0, 0.0), MAX_TAU1);
        let t = TimeConstants::new(10.0, 1.0);
        assert!((t.tau2 - 1.3).abs() < 1e-12);
    }

    #[test]
    fn steady_state_is_an_equilibrium() {
        let w = [-3.2, 0.4];
        let d = InflowState::steady(w).derivative(w, TimeConstants::new(8.0, 0.7));
        // Zero up to the rounding of (1 − k) w + k w − w.
        assert!(d.to_array().iter().all(|v| v.abs() < 1e-15), "{d:?}");
        let s = InflowState::steady(w);
        assert_eq!(InflowState::from_array(&s.to_array()), s);
    }
}
