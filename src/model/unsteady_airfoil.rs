//! Unsteady airfoil aerodynamics: the Beddoes–Leishman-type dynamic-stall model of Hansen,
//! Gaunaa & Madsen (HGM), as AeroDyn's `UAMod = 4`.
//!
//! # Why this variant
//! HGM has four continuous states per blade element and a right-hand side without branches
//! on the flow history, so it joins the coupled model's RK4 state vector as it is (on the CPU
//! and, with uniform control flow, on the GPU). The discrete-time Beddoes–Leishman variants
//! (`UAMod = 2/3`) update their states once per time step with flags for leading-edge
//! separation and vortex shedding, which fits neither an RK4 right-hand side nor a GPU lane.
//! HGM models trailing-edge separation (the stall of thick wind-turbine airfoils) and the
//! attached-flow lag of the wake vorticity; it leaves out leading-edge vortex lift.
//!
//! # Model (Hansen, Gaunaa & Madsen 2004, "A Beddoes–Leishman type dynamic stall model in
//! state-space and indicial formulations", Risø-R-1354(EN); as AeroDyn implements it, Branlard
//! et al. 2022, doi:10.5194/wes-7-455-2022, and the AeroDyn theory manual "Beddoes-Leishman
//! 4-states model (UAMod=4)")
//! With T_u = c / (2U) (limited to [0.001, 50] s), ω the section's pitch rate, α₃₄ the angle
//! of attack at the 3/4-chord point, α_ac at the aerodynamic centre:
//!
//! ```text
//! ẋ₁ = b₁/T_u (A₁ α₃₄ − x₁)            ẋ₂ = b₂/T_u (A₂ α₃₄ − x₂)
//! ẋ₃ = (C_l^p − x₃) / (T_p T_u)        ẋ₄ = (f_st(α_F) − x₄) / (T_f T_u),  x₄ ∈ [0, 1]
//! α_E = α₃₄ (1 − A₁ − A₂) + x₁ + x₂    C_l^p = C_lα (α_E − α₀) + π T_u ω    α_F = x₃/C_lα + α₀
//! C_l = x₄ C_lα (α_E − α₀) + (1 − x₄) C_l,fs(α_E) + π T_u ω
//! C_d = C_d(α_E) + [(α_ac − α_E) + T_u ω] C_l,circ + [C_d(α_E) − C_d(α₀)] ΔC_d″
//! C_m = C_m(α_E) − π/2 T_u ω
//! ΔC_d″ = (√f_st(α_E) − √x₄)/2 − (f_st(α_E) − x₄)/4,   C_l,circ = C_l − π T_u ω
//! ```
//! T_u ω is limited to ±1.5 (AeroDyn `MaxTuOmega`). x₁, x₂ are Wagner's indicial lag of the
//! circulatory angle, x₃ the lag of the leading-edge pressure, x₄ the lag of the separation
//! point.
//!
//! # Separation function (AeroDyn `ComputeUASeparationFunction_onCl`)
//! From the static polar, per table row, with C_l,inv = C_lα (α − α₀):
//! f = (2 √(C_l / C_l,inv) − 1)² (Kirchhoff flow, HGM eq. 59), 1 where that exceeds 1, and
//! C_l,fs = (C_l − C_l,inv f) / (1 − f) (HGM eq. 61), C_l/2 where f = 1 (C_l/C_l,inv < 0 counts
//! as 0). Above α₁, from the first row where f takes its smallest value there, and below α₂,
//! up to the last such row, f = 0 and C_l,fs = C_l: deep stall is fully separated (AeroDyn
//! `ComputeUASeparationFunction_zero`, with the file's α₁, α₂ for AeroDyn's computed
//! `alphaUpper`, `alphaLower`). At an angle the model needs, f_st = (C_l − C_l,fs)/(C_l,inv − C_l,fs) (HGM
//! eq. 60) from the linearly interpolated C_l and C_l,fs, limited to [0, 1], so that in steady
//! flow C_l returns the static polar wherever f_st is inside [0, 1].
//!
//! # α₀ and C_lα
//! The NREL 5 MW airfoil files (AirfoilInfo v1.01) give α₀ and C_nα but no C_lα; AeroDyn
//! then fits C_lα to the table and clips f to 1 where the static lift exceeds C_lα (α − α₀),
//! which loses the static polar there. Here α₀ is the table's zero-lift angle nearest the
//! file's α₀ (the files' α₀ are not always the tables' zero: NACA64_A17 gives −4.432°, its
//! table crosses zero at −3.84°), and C_lα is the largest C_l/(α − α₀) over the rows between
//! the negative and positive stall angles (the smallest C_l in [−30°, α₀] and the largest in
//! [α₀, 30°]): the slope of the tangent to the lift curve through α₀. The inviscid lift is
//! then nowhere below the static lift between the stall angles, f ≤ 1 without clipping, and
//! steady flow returns the static polar. The price: where the table's lift curve is steeper
//! away from α₀ than at α₀ (DU21_A17 between −8° and −10°) C_lα exceeds the lift slope at α₀.
//! The file's C_nα (e.g. 6.20/rad for DU21) lies well below the table's lift slope near α₀
//! (≈ 7.3/rad) and is not used.

use std::f64::consts::PI;

use serde::Deserialize;

use crate::model::airfoil::{Coefficients, Polar, wrap_angle};

/// Half-width of the window searched for the stall angles of the lift slope, deg.
pub const STALL_SEARCH_DEG: f64 = 30.0;
/// Limits on T_u = c/(2U), s (AeroDyn `Get_Tu`).
pub const TU_RANGE: (f64, f64) = (0.001, 50.0);
/// Lower limit on U in T_u, m/s (AeroDyn `UA_u_min`).
pub const MIN_SPEED: f64 = 0.01;
/// Limit on |T_u ω| (AeroDyn `MaxTuOmega`).
pub const MAX_TU_OMEGA: f64 = 1.5;

/// One airfoil's unsteady coefficients, as in `scenarios/data/nrel5mw/airfoils_unsteady.toml`
/// (angles in degrees as in the AeroDyn files).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnsteadyCoefficients {
    /// Zero-lift angle of the file, deg (the table's zero crossing nearest it is used).
    pub alpha0_deg: f64,
    /// Angle near positive stall, deg (upper end of the attached range for C_lα).
    pub alpha1_deg: f64,
    /// Angle near negative stall, deg (lower end of the attached range).
    pub alpha2_deg: f64,
    /// Dimensionless separation-point time constant T_f (AeroDyn `T_f0`).
    pub t_f0: f64,
    /// Dimensionless leading-edge pressure time constant T_p (AeroDyn `T_p`).
    pub t_p: f64,
    /// Wagner constant A₁.
    pub a1: f64,
    /// Wagner constant A₂.
    pub a2: f64,
    /// Wagner constant b₁.
    pub b1: f64,
    /// Wagner constant b₂.
    pub b2: f64,
}

impl UnsteadyCoefficients {
    /// Checks the ranges the model needs; the error names the field.
    pub fn validate(&self) -> Result<(), String> {
        let positive = [
            ("t_f0", self.t_f0),
            ("t_p", self.t_p),
            ("b1", self.b1),
            ("b2", self.b2),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name} = {v}: must be a finite number > 0"));
            }
        }
        for (name, v) in [("a1", self.a1), ("a2", self.a2)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{name} = {v}: must be a finite number >= 0"));
            }
        }
        if self.a1 + self.a2 > 1.0 {
            return Err(format!("a1 + a2 = {}: must be <= 1", self.a1 + self.a2));
        }
        if !(self.alpha2_deg < self.alpha0_deg && self.alpha0_deg < self.alpha1_deg) {
            return Err(format!(
                "alpha2_deg < alpha0_deg < alpha1_deg needed, got {} {} {}",
                self.alpha2_deg, self.alpha0_deg, self.alpha1_deg
            ));
        }
        Ok(())
    }
}

/// An airfoil prepared for the HGM model: its static polar, the polar with C_l replaced by
/// the fully separated C_l,fs (C_d, C_m are the static ones), α₀ and C_lα.
#[derive(Debug, Clone, PartialEq)]
pub struct HgmAirfoil {
    coefficients: UnsteadyCoefficients,
    steady: Polar,
    separated: Polar,
    /// Zero-lift angle of the table, rad.
    pub alpha0: f64,
    /// Lift slope of the attached flow, 1/rad.
    pub lift_slope: f64,
}

/// Inputs of one blade section at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionInputs {
    /// Angle of attack at the 3/4-chord point, rad.
    pub alpha_34: f64,
    /// Angle of attack at the aerodynamic centre, rad.
    pub alpha_ac: f64,
    /// Relative speed at the aerodynamic centre, m/s.
    pub speed: f64,
    /// Pitch (torsion) rate of the section, rad/s, positive nose up.
    pub pitch_rate: f64,
    /// Chord, m.
    pub chord: f64,
}

impl SectionInputs {
    /// A rigid blade's section at angle of attack `alpha` (rad) in relative speed `speed`
    /// (m/s): α at the 3/4-chord point and at the aerodynamic centre are the element's, with
    /// no pitch rate (the blades do not twist, and the collective pitch is held over each
    /// step as the controller's command).
    pub fn rigid(alpha: f64, speed: f64, chord: f64) -> Self {
        Self {
            alpha_34: alpha,
            alpha_ac: alpha,
            speed,
            pitch_rate: 0.0,
            chord,
        }
    }

    /// T_u = c / (2U), limited as AeroDyn.
    fn tu(&self) -> f64 {
        (self.chord / (2.0 * self.speed.max(MIN_SPEED))).clamp(TU_RANGE.0, TU_RANGE.1)
    }

    /// T_u ω, limited as AeroDyn.
    fn tu_omega(&self) -> f64 {
        (self.tu() * self.pitch_rate).clamp(-MAX_TU_OMEGA, MAX_TU_OMEGA)
    }
}

/// The four HGM states of one blade element.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HgmState {
    /// x₁: first Wagner lag of the circulatory angle, rad.
    pub lag1: f64,
    /// x₂: second Wagner lag, rad.
    pub lag2: f64,
    /// x₃: lagged potential lift coefficient C_l^p′.
    pub lift: f64,
    /// x₄: lagged separation point f″.
    pub separation: f64,
}

impl HgmAirfoil {
    /// Prepares `polar` with `coefficients`; the error says why the data do not fit.
    pub fn new(polar: &Polar, coefficients: UnsteadyCoefficients) -> Result<Self, String> {
        coefficients.validate()?;
        let alpha0 = zero_lift_angle(polar, coefficients.alpha0_deg.to_radians())?;
        let (lo, hi) = (
            coefficients.alpha2_deg.to_radians(),
            coefficients.alpha1_deg.to_radians(),
        );
        let (stall_lo, stall_hi) = stall_angles(polar, alpha0);
        let lift_slope = polar
            .alpha
            .iter()
            .zip(&polar.cl)
            .filter(|&(&a, _)| a >= stall_lo && a <= stall_hi && a != alpha0)
            .map(|(&a, &cl)| cl / (a - alpha0))
            .fold(f64::NEG_INFINITY, f64::max);
        if !(lift_slope.is_finite() && lift_slope > 0.0) {
            return Err(format!(
                "{}: no positive lift slope between the stall angles",
                polar.name
            ));
        }
        let separated = Polar {
            name: format!("{} fully separated", polar.name),
            cl: fully_separated_lift(polar, alpha0, lift_slope, (lo, hi)),
            ..polar.clone()
        };
        Ok(Self {
            coefficients,
            steady: polar.clone(),
            separated,
            alpha0,
            lift_slope,
        })
    }

    /// The static polar.
    pub fn polar(&self) -> &Polar {
        &self.steady
    }

    /// The fully separated polar: C_l,fs per row, the static C_d and C_m.
    pub fn separated_polar(&self) -> &Polar {
        &self.separated
    }

    /// The unsteady coefficients the airfoil was prepared with.
    pub fn unsteady_coefficients(&self) -> &UnsteadyCoefficients {
        &self.coefficients
    }

    /// The static C_d at α₀ (the drag of attached flow, in the unsteady C_d's separation term).
    pub fn attached_drag(&self) -> f64 {
        self.steady.coefficients(self.alpha0).cd
    }

    /// C_l,inv = C_lα (α − α₀), with α − α₀ wrapped into [−π, π).
    fn inviscid(&self, alpha: f64) -> f64 {
        self.lift_slope * wrap_angle(alpha - self.alpha0)
    }

    /// f_st(α) = (C_l − C_l,fs) / (C_l,inv − C_l,fs) in [0, 1] (HGM eq. 60), and the
    /// separated polar's coefficients (C_l,fs, C_d, C_m) at α.
    pub fn separation(&self, alpha: f64) -> (f64, Coefficients) {
        let cl = self.steady.coefficients(alpha).cl;
        let sep = self.separated.coefficients(alpha);
        let d = self.inviscid(alpha) - sep.cl;
        let f = if d == 0.0 { 1.0 } else { (cl - sep.cl) / d };
        (f.clamp(0.0, 1.0), sep)
    }

    /// The decay rates of the four states at `inputs`, 1/s: b₁/T_u, b₂/T_u, 1/(T_p T_u),
    /// 1/(T_f T_u) (module doc), each state's ẋ = −λ x + λ u with u its target. The coupled
    /// model integrates the states with these as integrating factors
    /// ([`crate::model::rk4::step_from_exponential`]), so that they impose no step limit
    /// (the tip's 1/(T_p T_u) ≈ 67 1/s on the NREL 5 MW would hold classic RK4 to
    /// dt ≤ 2.785/67 ≈ 0.04 s).
    pub fn rates(&self, inputs: &SectionInputs) -> [f64; 4] {
        let c = &self.coefficients;
        let tu = inputs.tu();
        [
            c.b1 / tu,
            c.b2 / tu,
            1.0 / (c.t_p * tu),
            1.0 / (c.t_f0 * tu),
        ]
    }

    /// The equilibrium for constant inputs (AeroDyn `HGM_Steady`).
    pub fn steady_state(&self, inputs: &SectionInputs) -> HgmState {
        let c = &self.coefficients;
        let lift = self.inviscid(inputs.alpha_34) + PI * inputs.tu_omega();
        HgmState {
            lag1: c.a1 * inputs.alpha_34,
            lag2: c.a2 * inputs.alpha_34,
            lift,
            separation: self.separation(lift / self.lift_slope + self.alpha0).0,
        }
    }

    /// α_E = α₃₄ (1 − A₁ − A₂) + x₁ + x₂.
    fn effective_alpha(&self, state: &HgmState, inputs: &SectionInputs) -> f64 {
        let c = &self.coefficients;
        inputs.alpha_34 * (1.0 - c.a1 - c.a2) + state.lag1 + state.lag2
    }

    /// d/dt of the states (module doc).
    pub fn derivative(&self, state: &HgmState, inputs: &SectionInputs) -> HgmState {
        let c = &self.coefficients;
        let tu = inputs.tu();
        let alpha_e = self.effective_alpha(state, inputs);
        let potential = self.inviscid(alpha_e) + PI * inputs.tu_omega();
        let alpha_f = state.lift / self.lift_slope + self.alpha0;
        let x4 = state.separation.clamp(0.0, 1.0);
        HgmState {
            lag1: c.b1 / tu * (c.a1 * inputs.alpha_34 - state.lag1),
            lag2: c.b2 / tu * (c.a2 * inputs.alpha_34 - state.lag2),
            lift: (potential - state.lift) / (c.t_p * tu),
            separation: (self.separation(alpha_f).0 - x4) / (c.t_f0 * tu),
        }
    }

    /// The unsteady C_l, C_d, C_m (module doc).
    pub fn coefficients(&self, state: &HgmState, inputs: &SectionInputs) -> Coefficients {
        let tu_omega = inputs.tu_omega();
        let alpha_e = self.effective_alpha(state, inputs);
        let x4 = state.separation.clamp(0.0, 1.0);
        let (f_e, sep) = self.separation(alpha_e);
        let circulatory = x4 * self.inviscid(alpha_e) + (1.0 - x4) * sep.cl;
        let cd0 = self.attached_drag();
        let drag_sep = (f_e.sqrt() - x4.sqrt()) / 2.0 - (f_e - x4) / 4.0;
        Coefficients {
            cl: circulatory + PI * tu_omega,
            cd: sep.cd
                + (inputs.alpha_ac - alpha_e + tu_omega) * circulatory
                + (sep.cd - cd0) * drag_sep,
            cm: sep.cm - 0.5 * PI * tu_omega,
        }
    }
}

impl HgmState {
    /// The states as a flat array (x₁..x₄) for an RK4 state vector.
    pub fn to_array(&self) -> [f64; 4] {
        [self.lag1, self.lag2, self.lift, self.separation]
    }

    /// The inverse of [`HgmState::to_array`].
    pub fn from_array(x: &[f64; 4]) -> Self {
        Self {
            lag1: x[0],
            lag2: x[1],
            lift: x[2],
            separation: x[3],
        }
    }
}

/// The angles of the table's smallest C_l in [−30°, α₀] and largest in [α₀, 30°], rad.
fn stall_angles(polar: &Polar, alpha0: f64) -> (f64, f64) {
    let window = STALL_SEARCH_DEG.to_radians();
    let rows = |lo: f64, hi: f64| {
        polar
            .alpha
            .iter()
            .zip(&polar.cl)
            .filter(move |&(&a, _)| a >= lo && a <= hi)
    };
    let pick = |lo: f64, hi: f64, sign: f64| {
        rows(lo, hi)
            .max_by(|x, y| (sign * x.1).total_cmp(&(sign * y.1)))
            .map_or(alpha0, |(&a, _)| a)
    };
    (pick(-window, alpha0, -1.0), pick(alpha0, window, 1.0))
}

/// The zero crossing of the table's linearly interpolated C_l nearest `near` (rad).
fn zero_lift_angle(polar: &Polar, near: f64) -> Result<f64, String> {
    polar
        .alpha
        .windows(2)
        .zip(polar.cl.windows(2))
        .filter(|(_, c)| c[0] <= 0.0 && c[1] > 0.0)
        .map(|(a, c)| a[0] - c[0] * (a[1] - a[0]) / (c[1] - c[0]))
        .min_by(|x, y| (x - near).abs().total_cmp(&(y - near).abs()))
        .ok_or_else(|| format!("{}: the lift never crosses zero upward", polar.name))
}

/// C_l,fs per table row (module doc, "Separation function"); `(lo, hi)` = (α₂, α₁), rad.
fn fully_separated_lift(
    polar: &Polar,
    alpha0: f64,
    lift_slope: f64,
    (lo, hi): (f64, f64),
) -> Vec<f64> {
    let inviscid = |i: usize| lift_slope * wrap_angle(polar.alpha[i] - alpha0);
    let kirchhoff = |i: usize| {
        let ratio = if inviscid(i) == 0.0 {
            1.0
        } else {
            (polar.cl[i] / inviscid(i)).max(0.0)
        };
        (2.0 * ratio.sqrt() - 1.0).powi(2).min(1.0)
    };
    let mut f: Vec<f64> = (0..polar.alpha.len()).map(kirchhoff).collect();
    let smallest = |rows: &mut dyn Iterator<Item = usize>, f: &[f64]| {
        rows.fold(None, |best: Option<usize>, i| match best {
            Some(b) if f[b] <= f[i] => Some(b),
            _ => Some(i),
        })
    };
    let above = polar.alpha.partition_point(|&a| a <= hi);
    let below = polar.alpha.partition_point(|&a| a < lo);
    if let Some(high) = smallest(&mut (above..f.len()), &f) {
        f[high..].fill(0.0);
    }
    if let Some(low) = smallest(&mut (0..below).rev(), &f) {
        f[..=low].fill(0.0);
    }
    f.iter()
        .enumerate()
        .map(|(i, &f)| {
            let cl = polar.cl[i];
            if f >= 1.0 {
                cl / 2.0
            } else {
                (cl - inviscid(i) * f) / (1.0 - f)
            }
        })
        .collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Coefficients of the unit tests' airfoils (the GPU's upload test shares them).
    pub(crate) fn coefficients() -> UnsteadyCoefficients {
        UnsteadyCoefficients {
            alpha0_deg: 0.0,
            alpha1_deg: 10.0,
            alpha2_deg: -10.0,
            t_f0: 3.0,
            t_p: 1.7,
            a1: 0.3,
            a2: 0.7,
            b1: 0.14,
            b2: 0.53,
        }
    }

    #[test]
    fn rejects_bad_coefficients_by_name() {
        let bad = UnsteadyCoefficients {
            t_p: 0.0,
            ..coefficients()
        };
        assert!(bad.validate().unwrap_err().starts_with("t_p"));
        let bad = UnsteadyCoefficients {
            a1: 0.6,
            ..coefficients()
        };
        assert!(bad.validate().unwrap_err().starts_with("a1 + a2"));
    }

    /// C_l = 2π α over ±10°, stalled (C_l = 0.5 sin 2α) outside, every 5°.
    pub(crate) fn flat_plate() -> Polar {
        let alpha: Vec<f64> = (-36..=36)
            .map(|k| f64::from(k) * 5f64.to_radians())
            .collect();
        let cl: Vec<f64> = alpha
            .iter()
            .map(|&a| {
                if a.abs() <= 10f64.to_radians() + 1e-12 {
                    2.0 * PI * a
                } else {
                    0.5 * (2.0 * a).sin()
                }
            })
            .collect();
        let n = alpha.len();
        Polar {
            name: "plate".into(),
            alpha,
            cl,
            cd: vec![0.01; n],
            cm: vec![0.0; n],
        }
    }

    #[test]
    fn flat_plate_is_fully_attached() {
        // f = 1 inside ±10°, and the Kirchhoff f of the stalled rows is below 1.
        let polar = flat_plate();
        let foil = HgmAirfoil::new(&polar, coefficients()).unwrap();
        assert!(foil.alpha0.abs() < 1e-15);
        assert!((foil.lift_slope - 2.0 * PI).abs() < 1e-12);
        assert_eq!(foil.separation(5f64.to_radians()).0, 1.0);
        assert!(foil.separation(20f64.to_radians()).0 < 0.5);
        let s = HgmState::default();
        assert_eq!(HgmState::from_array(&s.to_array()), s);
    }
}
