//! Blade-element momentum (BEM) rotor aerodynamics.
//!
//! # Inflow angle
//! Each element's inflow angle φ is the root of Ning's one-dimensional residual (Ning 2014,
//! "A simple solution method for the blade element momentum equations with guaranteed
//! convergence", Wind Energy 17, doi:10.1002/we.1636, §3; as coded in CCBlade and AeroDyn 15's
//! `inductionFactors0`). With σ′ = B c / (2π r), F the Prandtl loss factor and the induction
//! force coefficients
//!
//! ```text
//! cₙ = c_l cos φ + c_d sin φ        cₜ = c_l sin φ − c_d cos φ
//! ```
//!
//! where each drag term is switchable ([`Rotor::drag_in_axial_induction`],
//! [`Rotor::drag_in_tangential_induction`]: AeroDyn 15 `AIDrag`, `TIDrag`, both `False` in its
//! OC3 input, so left out by default; CCBlade's `usecd` sets both):
//!
//! ```text
//! k  = σ′ cₙ / (4 F sin²φ)          k′ = σ′ cₜ / (4 F sin φ cos φ)
//! momentum/empirical region (φ > 0):
//!     a = k / (1 + k)                                   k ≤ 2/3 (momentum)
//!     a = (g₁ − √g₂) / g₃                                k > 2/3 (Buhl 2005, NREL/TP-500-36834)
//!       g₁ = 2Fk − (10/9 − F),  g₂ = 2Fk − F(4/3 − F),  g₃ = 2Fk − (25/9 − 2F)
//!     R(φ) = sin φ / (1 − a) − cos φ (1 − k′) / λᵣ
//! propeller-brake region (φ < 0):
//!     a = k / (k − 1),   R(φ) = sin φ (1 − k) − cos φ (1 − k′) / λᵣ
//! a′ = k′ / (1 − k′),   λᵣ = V_y / V_x
//! ```
//! where V_x is the relative wind normal to the coned rotor plane and V_y the in-plane
//! tangential relative wind (positive for a blade moving into still air). Without tangential
//! induction k′ = a′ = 0. Prandtl's factors are F_tip = (2/π) acos exp(−B (R_tip − r)/(2 r |sin φ|))
//! and F_hub = (2/π) acos exp(−B (r − R_hub)/(2 R_hub |sin φ|)) (Ning 2014 §2, CCBlade).
//!
//! Ning shows a root always lies in (0, π/2] (the usual windmill state), else in [−π/4, 0)
//! (propeller brake, a > 1), else in (π/2, π) (a′ < −1). The equations are written for
//! V_x, V_y > 0; other sign combinations are mapped onto that case by reflecting the
//! velocity triangle (φ → −φ for V_x < 0, φ → π − φ for V_y < 0, which flips the sign of the
//! lift seen by the momentum balance), the same quadrant bookkeeping as CCBlade.jl's `solve`.
//! The bracket is then refined by Brent's method (Brent 1973, ch. 4) on a FIXED budget of
//! [`BRENT_ITERATIONS`] iterations: a lane that has converged keeps its answer, so on a GPU
//! every element runs the same loop (uniform control flow); the CPU leaves the loop once
//! converged, which gives the same bits (the converged state is a fixed point of the
//! iteration). The residual R(φ*) is reported per element.
//!
//! When |V_x| or |V_y| is below [`MIN_VELOCITY`] (parked blade, flow in the rotor plane) the
//! momentum balance degenerates; as AeroDyn 15 (`VelocityIsZero`, `BEMT_UnCoupledSolve`) we
//! then take φ = atan2(V_x, V_y) with no induction and report a zero residual.
//!
//! # Loads
//! With the converged inductions (limited to AeroDyn 15's range a ∈ [−1, 1.5], a′ ∈ [−1, 1])
//! the relative speed is W² = (V_x (1 − a))² + (V_y (1 + a′))² and the element loads per unit
//! length, now with drag (the model paper eq. 1–2 per blade; CCBlade `distributedAeroLoads`),
//! are N′ = ½ρW²c (c_l cos φ + c_d sin φ) along the coned-plane normal and
//! T′ = ½ρW²c (c_l sin φ − c_d cos φ) in the direction of rotation. The spanwise component
//! and the airfoil pitching moment are neglected. Loads are summed element by element
//! (AeroDyn v14 nodes: force per length × element length).
//!
//! # Skewed wake
//! With [`Rotor::skewed_wake`] the converged, limited axial induction is redistributed over
//! the disc by the Pitt–Peters correction of [`crate::model::skew`] (AeroDyn 15
//! `ApplySkewedWakeCorrection`, `SkewMod = 2`), with F the element's loss factor at the solved
//! φ, r/R = r / [`Rotor::tip_radius`] and the skew angle χ₀ and downwind azimuth ψ_dw of the
//! relative wind at the rotor apex (wind at the apex's inertial height minus the apex's
//! velocity from platform motion, in body axes). As AeroDyn 15's `BEMT_CalcOutput`, the
//! corrected a then sets φ = atan2(V_x (1 − a), V_y (1 + a′)), α and c_l, c_d, and the loads
//! follow as below (φ as the solved root shifted by the triangle's change, the same at
//! convergence; `solve_element_from` says why); the residual reported is the solve's. Where the correction leaves a
//! unchanged (χ₀ = 0, a = 0) the element's solution is bit-identical to the uncorrected one.
//!
//! # Dynamic inflow
//! With [`Rotor::dynamic_inflow`] the solve above gives the quasi-steady induced velocities
//! W_qs = (−a V_x, a′ V_y) of the limited inductions (before the skewed-wake correction, as
//! AeroDyn 15's `SetInputs_For_DBEMT`), reported per element with the disc averages τ₁
//! needs ([`RotorLoads::disc_axial_induction`], [`RotorLoads::disc_normal_speed`]), and the
//! loads use the filtered W of [`crate::model::dynamic_inflow`] instead: a = −W_x / V_x,
//! a′ = W_y / V_y (none where |V| < [`MIN_VELOCITY`]; AeroDyn 15
//! `calculate_Inductions_from_DBEMT`), then the skewed-wake correction of that a, and φ, α,
//! c_l, c_d and the loads from the inductions as for the skewed wake below. The filter's
//! states are the caller's (the coupled model's state vector, [`crate::model::coupled`]).
//!
//! # Unsteady airfoil
//! With [`Rotor::unsteady_airfoils`] the element's c_l, c_d after the steps above come from
//! the HGM dynamic-stall model ([`crate::model::unsteady_airfoil`], AeroDyn 15 `UAMod = 4`)
//! at the element's four states, with α at the 3/4-chord point and at the aerodynamic centre
//! both the element's α and U its relative speed W ([`SectionInputs::rigid`]); the induction
//! solve keeps the static polar, as AeroDyn 15's BEMT (UA enters its outputs only). The
//! states are the caller's, as the dynamic inflow's.
//!
//! # Tower influence
//! With [`Rotor::tower`]'s models on, each element's undisturbed wind is disturbed by the
//! tower at the element's position before the element's velocity is subtracted: potential
//! flow around the tower (AeroDyn 15 `TwrPotent = 1`) and Powles' downwind shadow
//! (`TwrShadow = 1`), with the tower's diameter and drag coefficient at the element's height
//! and the relative wind at the tower including the platform's motion
//! ([`Tower::disturbed_wind`], equations and sources in [`crate::model::tower_influence`]).
//! Elements off the tower's height range (the upper half of the rotor) or beyond its reach
//! keep their wind bit for bit.
//!
//! # Geometry (platform body frame)
//! Rotor axis x_s = (cos τ, 0, −sin τ) for shaft tilt τ (upwind end raised), in-plane "up"
//! z_s = (sin τ, 0, cos τ); the rotor turns about +x_s (clockwise seen from upwind). Blade
//! k at azimuth ψ_k = ψ + 2πk/B (ψ = 0 up) has the radial direction
//! e_r = R_{x_s}(ψ_k) z_s = cos ψ_k z_s + sin ψ_k (x_s × z_s), the blade axis
//! e_b = cos β e_r − sin β x_s for precone β (coned upwind), the coned-plane normal
//! n = cos β x_s + sin β e_r and the direction of rotation t = x_s × e_r. An element at
//! distance r from the apex sits at p = apex + r e_b. Its relative velocity is the wind at its
//! inertial height, U(z) along +x, minus the platform point velocity (the model paper eq. 6–7:
//! the loads use the wind relative to the moving element) minus Ω x_s × r e_b;
//! V_x = v_rel · n and V_y = −v_rel · t (CCBlade's `windturbine_op` projections).
//!
//! Cp and Ct use the tip radius R = [`Rotor::tip_radius`] for the swept area, the convention
//! of Jonkman et al. 2009 (NREL/TP-500-38060: tip-speed ratio Ω R / V with R = 63 m, 80 m/s
//! rated tip speed); the projected radius R cos β would raise them by 1/cos²β = 0.19 % for
//! the NREL 5 MW.
//!
//! # Speed
//! One RK4 stage of the coupled model has ≈ 12.5 µs for its whole right-hand side
//! (DESIGN.md §7); the cold solve above costs ≈ 13 residual evaluations per element
//! (5 region ends + ≈ 8 Brent steps) and the loads one more. Measured changes that won
//! (BENCHMARKS.md has the figures), none of which moves a result beyond round-off:
//! - **Warm start.** [`rotor_loads`] reads each element's previous φ from the
//!   [`RotorLoads`] it writes into (the coupled model keeps one per realisation, so it is part
//!   of the realisation's state and the answer may depend on it only through which root is
//!   found), moved to the current V_x, V_y through the velocity triangle with its inductions.
//!   Where that φ, reflected for the current velocity signs, lies in the windmill
//!   region (0, π/2], R is evaluated there, then a Newton step past the root with the
//!   previous solve's slope dR/dφ (and once more with the secant slope if that fell short),
//!   then at φ ± 0.01, 0.05, 0.25 rad (clamped to the region, on the side the sign of R points
//!   to first) until a sign change brackets a root; Brent then starts from a bracket with both
//!   ends next to the root: ≈ 3.8 evaluations per element in the design case (5.4 with the
//!   previous φ and the fixed half-widths alone) instead of ≈ 13.6 cold. With no sign change, or a previous φ in
//!   the propeller-brake or reversed regions, Ning's bracketing runs as before. Both find a root pinned to [`PHI_TOLERANCE`]; where the
//!   windmill region holds a single root (every state of the `tests/bem.rs` sweeps) it is the
//!   cold start's root; where it holds several, the warm start follows the one continuous
//!   with the previous step. A fresh [`RotorLoads::new`], or
//!   [`RotorLoads::forget_warm_start`], gives the cold start.
//! - **Polar segment index.** A binary search over up to ~140 rows per evaluation is replaced
//!   by a uniform-bin [`PolarIndex`] built once per polar in [`RotorLoads::new`]; it finds the
//!   same segment, so c_l, c_d are bit-identical (nothing is resampled).
//! - **No `atan2` in the residual.** The reflection is linear in φ (see `Section::sign`).
//! - **No repeated evaluation.** Brent carries the inductions and polar coefficients of its
//!   best point, so the loads reuse them instead of evaluating R once more.
//!
//! - **Saturated loss factors.** Where Prandtl's exponent is ≥ 40 (the hub loss of all but
//!   the innermost elements) `acos(e⁻ˣ)` is `π/2` to the last bit, so its `exp` and `acos`
//!   are skipped (`SATURATED_LOSS_EXPONENT` has the proof); the polar look-up's angle wrap
//!   skips its `fmod` when the angle is already in range. Both bit-identical.
//! - **No transcendental twice.** The skewed-wake correction takes F from the root's
//!   evaluation ([`Induction`] carries it) and cos(ψ − ψ_dw) once per blade (bit-identical);
//!   the triangle's change and the warm start's centre are small turns of a known angle,
//!   taken by atan's series ([`small_angle`], round-off) where they are ≤ 0.01 rad: the
//!   three `atan2` per element of the two (one for the centre, two for the correction) go.
//!
//! Prandtl's `exp`/`acos` are otherwise kept exact. The floor that remains is ≈ 4
//! evaluations per element, each with one `sin_cos`, one `exp` and one `acos`
//! (BENCHMARKS.md: ≈ 3.8 per element in the design case, "The design case, fourth step").

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use crate::model::airfoil::{Coefficients, Polar, PolarIndex};
use crate::model::dynamic_inflow::{self, InflowState};
use crate::model::frame::{Motion, Pose, Vec3, Wrench};
use crate::model::skew;
use crate::model::tower_influence::Tower;
use crate::model::unsteady_airfoil::{HgmAirfoil, HgmState, SectionInputs};
use crate::model::wind::{FreeStream, Inflow};

/// One blade element (AeroDyn v14 node: the element's centre).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BladeElement {
    /// Distance from the rotor apex to the element centre along the (coned) blade axis, m.
    pub r: f64,
    /// Element length along the blade axis, m.
    pub dr: f64,
    /// Chord, m.
    pub chord: f64,
    /// Aerodynamic twist, rad (positive toward feather).
    pub twist: f64,
    /// Index into [`Rotor::polars`].
    pub polar: usize,
}

/// Rotor geometry and aerodynamic data.
#[derive(Debug, Clone, PartialEq)]
pub struct Rotor {
    /// Number of blades, equally spaced in azimuth.
    pub num_blades: usize,
    /// Rotor apex to blade root along the blade axis, m.
    pub hub_radius: f64,
    /// Rotor apex to blade tip along the blade axis, m.
    pub tip_radius: f64,
    /// Precone, rad; positive cones the blades upwind (away from the tower).
    pub precone: f64,
    /// Shaft tilt, rad; positive tilts the rotor axis nose-up (upwind end raised).
    pub shaft_tilt: f64,
    /// Rotor apex in the platform body frame (relative to the PRP), m; x < 0 upwind.
    pub apex: Vec3,
    /// Blade elements, root to tip.
    pub elements: Vec<BladeElement>,
    /// Airfoil polars referenced by the elements.
    pub polars: Vec<Polar>,
    /// Prandtl tip loss on.
    pub tip_loss: bool,
    /// Prandtl hub loss on.
    pub hub_loss: bool,
    /// Tangential induction (swirl) on.
    pub tangential_induction: bool,
    /// Drag term c_d sin φ in the axial induction's cₙ (AeroDyn 15 `AIDrag`).
    pub drag_in_axial_induction: bool,
    /// Drag term −c_d cos φ in the tangential induction's cₜ (AeroDyn 15 `TIDrag`).
    pub drag_in_tangential_induction: bool,
    /// Pitt–Peters skewed-wake correction of the axial induction (AeroDyn 15 `SkewMod = 2`;
    /// [`crate::model::skew`], module docs "Skewed wake").
    pub skewed_wake: bool,
    /// Øye's dynamic inflow (AeroDyn 15 `WakeMod = 2`, `DBEMT_Mod = 2`; module docs "Dynamic
    /// inflow"): the loads use the filtered induced velocities the caller passes to
    /// [`rotor_loads_with_states`].
    pub dynamic_inflow: bool,
    /// The HGM unsteady airfoil of each polar ([`Rotor::polars`]' order; `None` for a polar
    /// without unsteady data, which keeps its static coefficients), empty with the model off
    /// (AeroDyn 15 `AFAeroMod = 2`; module docs "Unsteady airfoil").
    pub unsteady_airfoils: Vec<Option<HgmAirfoil>>,
    /// The tower and its influence on the elements' inflow (module docs, "Tower influence").
    pub tower: Tower,
}

/// Brent iterations per element at most (a converged element idles). Bisection alone
/// needs 34 to shrink the widest bracket (π/2) below [`PHI_TOLERANCE`]; over the operating
/// sweep of `tests/bem.rs` Brent never needs more than 24 (16 is not enough), the rest is
/// margin.
pub const BRENT_ITERATIONS: usize = 40;

/// Bracket width at which Brent's method stops refining φ, rad.
pub const PHI_TOLERANCE: f64 = 1e-10;

/// Below this relative-velocity component (m/s) an element gets no induction, as AeroDyn 15's
/// `VelocityIsZero`.
pub const MIN_VELOCITY: f64 = 1e-3;

/// Distance of the bracket ends from the singular angles 0 and π (Ning 2014 §3, CCBlade: 1e-6).
pub const PHI_EPSILON: f64 = 1e-6;

/// AeroDyn 15 `BEMT_MinInduction` / `BEMT_MaxInduction`: limits applied to the axial
/// induction before the loads are computed.
pub const AXIAL_INDUCTION_RANGE: (f64, f64) = (-1.0, 1.5);
/// The same limits of the tangential induction.
pub const TANGENTIAL_INDUCTION_RANGE: (f64, f64) = (-1.0, 1.0);

/// Instantaneous rotor state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RotorState {
    /// Azimuth of blade 1, rad; 0 points up (along z_s), increasing in the direction of rotation.
    pub azimuth: f64,
    /// Rotor speed about +x_s, rad/s.
    pub speed: f64,
    /// Collective blade pitch, rad (positive toward feather).
    pub pitch: f64,
}

/// The BEM solution at one element.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElementSolution {
    /// Inflow angle between the rotor plane and the relative wind, rad, in (−π, π].
    pub phi: f64,
    /// Angle of attack φ − (twist + pitch), rad.
    pub alpha: f64,
    /// Axial induction factor.
    pub a: f64,
    /// Tangential induction factor.
    pub a_prime: f64,
    /// Force per unit length along the coned-plane normal n (downwind), N/m.
    pub normal_force: f64,
    /// Force per unit length in the direction of rotation t, N/m.
    pub tangential_force: f64,
    /// Relative speed W including induction, m/s.
    pub relative_speed: f64,
    /// Ning's residual R(φ) at the returned φ (dimensionless; 0 when converged).
    pub residual: f64,
    /// Width of the final bracket on φ, rad: at most [`PHI_TOLERANCE`] once Brent has
    /// converged. Where R is steep (φ → 0 with a → 1, a blade in nearly reversed flow) a
    /// converged φ can leave |R| ~ 1e-4; the bracket then shows the convergence.
    pub phi_bracket: f64,
    /// The solve's limited axial induction, before the skewed-wake correction and the
    /// dynamic-inflow filter (the one averaged into τ₁).
    pub quasi_steady_a: f64,
    /// The quasi-steady induced velocities W_qs = (−a V_x, a′ V_y) of the solve, m/s: the
    /// dynamic-inflow filter's input.
    pub quasi_steady_induced: [f64; 2],
    /// dR/dφ of the solve's reflected residual at its root (0 where unknown), from which the
    /// next warm start takes its first bracket ([`warm_inflow_angle`]).
    slope: f64,
    /// The solve's physical root φ (before the skewed-wake and dynamic-inflow changes) and
    /// (cos φ, sin φ) there ((0, 0) where not at hand): the next warm start's centre
    /// ([`predicted_root`]).
    root_phi: f64,
    root_direction: (f64, f64),
}

/// Aerodynamic loads of the whole rotor.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorLoads {
    /// Element solutions, blade-major: `elements[blade * n + i]` for element i of `blade`.
    pub elements: Vec<ElementSolution>,
    /// Rotor thrust along x_s, N.
    pub thrust: f64,
    /// Aerodynamic torque about x_s (positive drives the rotor), N·m.
    pub torque: f64,
    /// Aerodynamic power torque × Ω, W.
    pub power: f64,
    /// Power coefficient P / (½ρπR²V³), V the hub-height free-stream speed (0 when V = 0).
    pub cp: f64,
    /// Thrust coefficient T / (½ρπR²V²) (0 when V = 0).
    pub ct: f64,
    /// Aerodynamic force and moment on the rotor about the displaced PRP, inertial axes.
    pub wrench: Wrench,
    /// Mean over the elements of [`ElementSolution::quasi_steady_a`] (AeroDyn 15
    /// `AxInd_disk`).
    pub disc_axial_induction: f64,
    /// Mean over the elements of the uninduced relative wind along the shaft axis x_s, m/s
    /// (AeroDyn 15 `Un_disk`).
    pub disc_normal_speed: f64,
    /// Segment index of each of the rotor's polars, built once (module docs, "Speed").
    polar_indices: Vec<PolarIndex>,
    /// Whether `elements` holds a previous solution to warm-start from.
    warm: bool,
}

impl RotorLoads {
    /// Zeroed loads with room for every element of `rotor`; the first [`rotor_loads`] into
    /// them is a cold start.
    pub fn new(rotor: &Rotor) -> Self {
        Self {
            elements: vec![ElementSolution::default(); rotor.num_blades * rotor.elements.len()],
            thrust: 0.0,
            torque: 0.0,
            power: 0.0,
            cp: 0.0,
            ct: 0.0,
            wrench: Wrench::zero(),
            disc_axial_induction: 0.0,
            disc_normal_speed: 0.0,
            polar_indices: rotor.polars.iter().map(PolarIndex::new).collect(),
            warm: false,
        }
    }

    /// Makes the next [`rotor_loads`] a cold start (Ning's bracketing for every element), as
    /// after a discontinuous jump of the state.
    pub fn forget_warm_start(&mut self) {
        self.warm = false;
    }
}

/// Unit vectors of one blade in the platform body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BladeAxes {
    /// Blade axis e_b (apex to tip, coned).
    pub span: Vec3,
    /// Normal n to the coned rotor plane (downwind).
    pub normal: Vec3,
    /// Direction of rotation t.
    pub tangential: Vec3,
}

impl Rotor {
    /// Rotor axis x_s in the body frame: `(cos τ, 0, −sin τ)`.
    pub fn shaft_axis(&self) -> Vec3 {
        let (s, c) = self.shaft_tilt.sin_cos();
        Vec3::new(c, 0.0, -s)
    }

    /// In-plane "up" z_s in the body frame: `(sin τ, 0, cos τ)`.
    pub fn shaft_up(&self) -> Vec3 {
        let (s, c) = self.shaft_tilt.sin_cos();
        Vec3::new(s, 0.0, c)
    }

    /// Axes of a blade at azimuth `psi` (0 up), body frame (see the module docs).
    pub fn blade_axes(&self, psi: f64) -> BladeAxes {
        let (xs, zs) = (self.shaft_axis(), self.shaft_up());
        let (sp, cp) = psi.sin_cos();
        let radial = zs * cp + xs.cross(&zs) * sp;
        let (sb, cb) = self.precone.sin_cos();
        BladeAxes {
            span: radial * cb - xs * sb,
            normal: xs * cb + radial * sb,
            tangential: xs.cross(&radial),
        }
    }
}

/// Inputs of one element's BEM solve, reflected so that V_x, V_y > 0 (see the module docs).
struct Section<'a> {
    lookup: Lookup<'a>,
    /// Local solidity σ′ = B c / (2π r).
    solidity: f64,
    /// The reflection (module docs) as φ ≡ `sign` φ_c + `phase` (mod 2π); as φ → −φ and
    /// φ → π − φ are linear, it needs no `atan2`, and it is its own inverse.
    sign: f64,
    phase: f64,
    /// Twist + pitch, rad.
    theta: f64,
    /// B (R_tip − r) / (2 r), or `None` without tip loss.
    tip_loss: Option<f64>,
    /// B (r − R_hub) / (2 R_hub), or `None` without hub loss.
    hub_loss: Option<f64>,
    swirl: bool,
    axial_drag: bool,
    tangential_drag: bool,
    /// Local speed ratio |V_y| / |V_x|.
    lambda_r: f64,
}

/// A polar and, where the caller holds one, its segment index (else a binary search).
#[derive(Clone, Copy)]
struct Lookup<'a> {
    polar: &'a Polar,
    index: Option<&'a PolarIndex>,
}

impl Lookup<'_> {
    fn coefficients(&self, alpha: f64) -> Coefficients {
        match self.index {
            Some(index) => index.coefficients(self.polar, alpha),
            None => self.polar.coefficients(alpha),
        }
    }
}

/// What the residual evaluation at one (reflected) inflow angle produces beyond the residual:
/// the inductions, the polar's c_l and c_d (as looked up, before the reflection), the
/// angle's sine and cosine, which the loads reuse where their φ is that angle, and the loss
/// factor F there, which the skewed-wake correction reuses at the root. Only what the loads
/// need: [`brent`] copies it at each iterate.
#[derive(Debug, Clone, Copy)]
struct Induction {
    a: f64,
    a_prime: f64,
    lift_drag: (f64, f64),
    sin_cos: (f64, f64),
    loss: f64,
}

/// The solved (reflected) inflow angle, the width of its final bracket, the residual there
/// and what the residual evaluation there produced (kept so that the loads need no further
/// evaluation).
#[derive(Debug, Clone, Copy)]
struct Root<T> {
    phi: f64,
    bracket: f64,
    residual: f64,
    /// dR/dφ there, from the last two distinct iterates (0 where there are none).
    slope: f64,
    at: T,
}

/// One evaluation of a residual function: (x, f(x), what else the evaluation produced).
type Sample<T> = (f64, f64, T);

impl<'a> Section<'a> {
    /// The reflected section for relative wind (`vx`, `vy`), both nonzero.
    fn new(
        rotor: &Rotor,
        element: &BladeElement,
        lookup: Lookup<'a>,
        theta: f64,
        vx: f64,
        vy: f64,
    ) -> Self {
        let b = rotor.num_blades as f64;
        let r = element.r;
        let (sx, sy) = (vx.signum(), vy.signum());
        Section {
            lookup,
            solidity: b * element.chord / (2.0 * PI * r),
            sign: sx * sy,
            phase: if sy > 0.0 { 0.0 } else { sx * PI },
            theta,
            tip_loss: rotor
                .tip_loss
                .then(|| b * (rotor.tip_radius - r) / (2.0 * r)),
            hub_loss: rotor
                .hub_loss
                .then(|| b * (r - rotor.hub_radius) / (2.0 * rotor.hub_radius)),
            swirl: rotor.tangential_induction,
            axial_drag: rotor.drag_in_axial_induction,
            tangential_drag: rotor.drag_in_tangential_induction,
            lambda_r: vy.abs() / vx.abs(),
        }
    }

    /// The physical inflow angle in (−π, π] for the reflected angle `phi_c` in (−π, π],
    /// and back.
    fn physical_phi(&self, phi_c: f64) -> f64 {
        let phi = self.sign * phi_c + self.phase;
        if phi > PI {
            phi - 2.0 * PI
        } else if phi <= -PI {
            phi + 2.0 * PI
        } else {
            phi
        }
    }

    /// Prandtl tip × hub loss factor (module docs), floored as AeroDyn 15 does so that
    /// k stays finite at the tip.
    fn loss_factor(&self, abs_sin_phi: f64) -> f64 {
        let prandtl = |f: f64| {
            let x = f / abs_sin_phi;
            let angle = if x >= SATURATED_LOSS_EXPONENT {
                FRAC_PI_2
            } else {
                (-x).exp().min(1.0).acos()
            };
            2.0 / PI * angle
        };
        let tip = self.tip_loss.map_or(1.0, prandtl);
        let hub = self.hub_loss.map_or(1.0, prandtl);
        (tip * hub).max(1e-4)
    }

    /// Ning's residual and the inductions at reflected angle `phi_c` (module docs).
    fn induction(&self, phi_c: f64) -> (f64, Induction) {
        let (s, c) = phi_c.sin_cos();
        // One reflection of the velocity triangle reverses the lift the momentum balance sees.
        // The polar wraps α, so the unwrapped reflection serves.
        let alpha = self.sign * phi_c + self.phase - self.theta;
        let coefficients = self.lookup.coefficients(alpha);
        // Drag opposes the relative wind in every quadrant, so the reflection leaves c_d alone
        // (reflecting N′ and T′ of the module docs gives the same cₙ, cₜ with c_l → ±c_l).
        let (cl, cd) = (self.sign * coefficients.cl, coefficients.cd);
        let f = self.loss_factor(s.abs());
        // σ′ cₙ, without drag in the order that keeps the bits of the drag-free model.
        let solidity_cn = if self.axial_drag {
            self.solidity * (cl * c + cd * s)
        } else {
            self.solidity * cl * c
        };
        let k = solidity_cn / (4.0 * f * s * s);
        // k′ cos φ = σ′ (cₜ / sin φ) / (4F): kept as a product so that φ = π/2 stays finite.
        // Without drag cₜ / sin φ is c_l, written so to keep its bits.
        let ct_over_sin = if self.tangential_drag {
            cl - cd * c / s
        } else {
            cl
        };
        let kp_cos = if self.swirl {
            self.solidity * ct_over_sin / (4.0 * f)
        } else {
            0.0
        };
        let swirl_term = (c - kp_cos) / self.lambda_r;
        let (a, residual) = if phi_c > 0.0 {
            // sin φ / (1 − a) is written as sin φ (1 + k) in the momentum state so that k → −1
            // (a → ∞) stays finite.
            if k <= 2.0 / 3.0 {
                (k / (1.0 + k), s * (1.0 + k) - swirl_term)
            } else {
                let a = buhl_induction(k, f);
                (a, s / (1.0 - a) - swirl_term)
            }
        } else {
            (k / (k - 1.0), s * (1.0 - k) - swirl_term)
        };
        // a′ = k′ / (1 − k′) = k′cos φ / (cos φ − k′cos φ).
        let a_prime = if self.swirl {
            kp_cos / (c - kp_cos)
        } else {
            0.0
        };
        let induction = Induction {
            a,
            a_prime,
            lift_drag: (coefficients.cl, coefficients.cd),
            sin_cos: (s, c),
            loss: f,
        };
        (residual, induction)
    }

    /// [`Self::induction`] as a [`Sample`] for [`brent`].
    fn sample(&self, phi_c: f64) -> Sample<Induction> {
        let (residual, induction) = self.induction(phi_c);
        (phi_c, residual, induction)
    }
}

/// Where Prandtl's exponent `x = f / |sin φ|` is at least this, `acos(e⁻ˣ)` is `FRAC_PI_2` to
/// the last bit, so [`Section::loss_factor`] skips its `exp` and `acos` (the hub loss of
/// every element but the innermost, whose `f = B (r − R_hub)/(2 R_hub)` is tens). Proof:
/// `e⁻⁴⁰ < 4.3e-18` and `acos y = π/2 − y − O(y³)`, while `π/2` lies 6.1e-17 above its double
/// `FRAC_PI_2` and half an ulp there is 1.1e-16, so `π/2 − y` rounds to `FRAC_PI_2` (glibc's
/// `acos` is correctly rounded; `prandtl_saturation_is_bit_exact` checks the host's libm).
const SATURATED_LOSS_EXPONENT: f64 = 40.0;

/// Buhl's (2005, NREL/TP-500-36834) empirical high-induction relation solved for a, in
/// Ning's (2014) form with the loss factor F: a = (g₁ − √g₂)/g₃, the root of
/// g₃a² − 2g₁a + C = 0 with C = 2Fk − 4/9 (g₂ = g₁² − g₃C).
///
/// Where g₁ ≥ 0 the root is taken as C/(g₁ + √g₂), its rationalised form: along g₃ = 0
/// (F < 5/6, k = 25/(18F) − 1) Ning's numerator and denominator vanish together, and their
/// quotient keeps no digits in f32 (the GPU's port, shaders/bem.wgsl `buhl_one_minus_a`;
/// tests/gpu_parity_bem.rs has the case). Where g₁ < 0, g₃ < g₁ < 0 (g₃ − g₁ = F − 5/3), so
/// Ning's form has no cancellation there, while the rationalised one would (g₁ + √g₂ → 0).
fn buhl_induction(k: f64, f: f64) -> f64 {
    let g1 = 2.0 * f * k - (10.0 / 9.0 - f);
    let root = (2.0 * f * k - f * (4.0 / 3.0 - f)).max(0.0).sqrt();
    if g1 >= 0.0 {
        (2.0 * f * k - 4.0 / 9.0) / (g1 + root)
    } else {
        (g1 - root) / (2.0 * f * k - (25.0 / 9.0 - 2.0 * f))
    }
}

/// Brent's root finder on a bracket `[a, b]` with `f(a)·f(b) ≤ 0`, run for a fixed
/// [`BRENT_ITERATIONS`] iterations (left early once converged: same result) (Brent 1973, ch. 4; the `zbrent` form of Press et al.,
/// Numerical Recipes §9.3). `f` returns a [`Sample`] at x; the result carries the
/// best root estimate, the bracket width and the sample there.
fn brent<T: Copy>(f: impl Fn(f64) -> Sample<T>, start_a: Sample<T>, start_b: Sample<T>) -> Root<T> {
    let ((mut a, mut fa, mut ta), (mut b, mut fb, mut tb)) = (start_a, start_b);
    let (mut c, mut fc, mut tc) = (b, fb, tb);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..BRENT_ITERATIONS {
        if fb * fc > 0.0 {
            (c, fc, tc) = (a, fa, ta);
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            (a, fa, ta) = (b, fb, tb);
            (b, fb, tb) = (c, fc, tc);
            (c, fc, tc) = (a, fa, ta);
        }
        // Numerical Recipes' tol is 2ε|b| + PHI_TOLERANCE/2, whose converged bracket may be
        // up to 4ε|b| wider than PHI_TOLERANCE; without the ε term it is at most that, as
        // `ElementSolution::phi_bracket` promises, and a step of tol ≫ ulp(b) (|b| ≤ π) still
        // moves b.
        let tol = 0.5 * PHI_TOLERANCE;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol || fb == 0.0 {
            // Converged: (a, b, c) is now a fixed point of the iteration, so leaving the loop
            // gives bit for bit what idling through the rest of the budget (a GPU lane) gives.
            break;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            // Inverse quadratic interpolation, or the secant step when only two points differ.
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * xm * s, 1.0 - s)
            } else {
                let (q, r) = (fa / fc, fb / fc);
                (
                    s * (2.0 * xm * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            if 2.0 * p < (3.0 * xm * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        (a, fa, ta) = (b, fb, tb);
        (b, fb, tb) = f(b + if d.abs() > tol { d } else { tol.copysign(xm) });
    }
    // The loop refreshes the bracket partner c only at the top; do it once more for the
    // final b (a holds the previous iterate).
    if fb * fc > 0.0 {
        c = a;
    }
    let bracket = if fb == 0.0 { 0.0 } else { (c - b).abs() };
    // The partner nearest b: c once the bracket has closed, else the previous iterate.
    let (x, fx) = if c != b { (c, fc) } else { (a, fa) };
    let slope = (fx - fb) / (x - b);
    Root {
        phi: b,
        bracket,
        residual: fb,
        slope: if slope.is_finite() { slope } else { 0.0 },
        at: tb,
    }
}

/// Solves one element for its inflow angle and loads (a cold start).
///
/// `vx`, `vy`: relative wind normal to the coned plane and tangential (positive for a blade
/// moving into still air), m/s; `pitch`: collective pitch, rad.
pub fn solve_element(
    rotor: &Rotor,
    element: &BladeElement,
    pitch: f64,
    vx: f64,
    vy: f64,
    air_density: f64,
) -> ElementSolution {
    let polar = &rotor.polars[element.polar];
    let inputs = ElementInputs {
        pitch,
        vx,
        vy,
        air_density,
        filtered: None,
        airfoil: None,
    };
    let lookup = Lookup { polar, index: None };
    solve_element_from(rotor, element, lookup, &inputs, None, None)
}

/// What the skewed-wake correction needs of one element beyond its solve.
#[derive(Debug, Clone, Copy)]
struct ElementSkew {
    /// The rotor's skew angle χ₀, rad.
    angle: f64,
    /// The cosine of the element's azimuth from the most downwind blade position,
    /// cos(ψ − ψ_dw): its blade's, taken once per blade.
    cos_azimuth_from_downwind: f64,
}

/// The rotor's skew angle χ₀ and downwind azimuth ψ_dw (body frame, [`crate::model::skew`])
/// from the relative wind at the rotor apex: the wind at the apex's inertial height minus the
/// apex's velocity from platform motion. AeroDyn 15 averages that relative wind over the
/// blade nodes; at the apex it is the same for uniform wind and differs by the shear's
/// curvature over the disc otherwise.
fn rotor_skew(rotor: &Rotor, inflow: &impl FreeStream, motion: &Motion) -> (f64, f64) {
    let wind = inflow.velocity_at(&motion.pose.point(&rotor.apex));
    let v = motion.pose.rotation.transpose() * (wind - motion.point_velocity(&rotor.apex));
    let xs = rotor.shaft_axis();
    (
        skew::skew_angle(xs, v),
        skew::downwind_azimuth(xs, rotor.shaft_up(), v),
    )
}

/// The arguments of [`solve_element`], and the element's dynamic-inflow filter states and
/// unsteady airfoil with its states when the loads use them (module docs, "Dynamic inflow",
/// "Unsteady airfoil").
struct ElementInputs<'a> {
    pitch: f64,
    vx: f64,
    vy: f64,
    air_density: f64,
    filtered: Option<InflowState>,
    airfoil: Option<(&'a HgmAirfoil, HgmState)>,
}

/// [`solve_element`] with an optional polar index and an optional previous solution (its
/// physical inflow angle, rad, and its residual's slope) to warm-start from.
fn solve_element_from(
    rotor: &Rotor,
    element: &BladeElement,
    lookup: Lookup,
    inputs: &ElementInputs,
    previous: Option<&ElementSolution>,
    skew: Option<ElementSkew>,
) -> ElementSolution {
    let &ElementInputs {
        pitch,
        vx,
        vy,
        air_density,
        filtered,
        airfoil,
    } = inputs;
    let theta = element.twist + pitch;
    // `root.phi` is the reflected angle.
    let (phi, root) = if vx.abs() < MIN_VELOCITY || vy.abs() < MIN_VELOCITY {
        let phi = vx.atan2(vy);
        let c = lookup.coefficients(phi - theta);
        let none = Induction {
            a: 0.0,
            a_prime: 0.0,
            lift_drag: (c.cl, c.cd),
            sin_cos: phi.sin_cos(),
            loss: 1.0,
        };
        let root = Root {
            phi,
            bracket: 0.0,
            residual: 0.0,
            slope: 0.0,
            at: none,
        };
        (phi, root)
    } else {
        let section = Section::new(rotor, element, lookup, theta, vx, vy);
        let root = previous
            .and_then(|p| {
                let predicted = predicted_root(p, vx, vy);
                warm_inflow_angle(&section, section.physical_phi(predicted), p.slope)
            })
            .unwrap_or_else(|| solve_inflow_angle(&section));
        (section.physical_phi(root.phi), root)
    };
    // The root's direction (cos φ, sin φ) for the next warm start, where the root's
    // evaluation has its sine and cosine (φ is the reflected root: V_x, V_y > 0).
    let (root_phi, root_direction) = if phi.to_bits() == root.phi.to_bits() {
        (phi, (root.at.sin_cos.1, root.at.sin_cos.0))
    } else {
        (phi, (0.0, 0.0))
    };
    let induction = root.at;
    let a = induction
        .a
        .clamp(AXIAL_INDUCTION_RANGE.0, AXIAL_INDUCTION_RANGE.1);
    let a_prime = induction
        .a_prime
        .clamp(TANGENTIAL_INDUCTION_RANGE.0, TANGENTIAL_INDUCTION_RANGE.1);
    let quasi_steady = (a, a_prime);
    let (a, a_prime) = filtered.map_or(quasi_steady, |w| w.inductions(vx, vy, MIN_VELOCITY));
    // The loss factor F at the solved φ is the root's evaluation's (the reflections keep
    // |sin φ|, so it is the physical angle's too): the same bits as evaluating it afresh,
    // without the exp and acos pair; 1 without induction (a = 0 there, which the correction
    // leaves at 0).
    let skewed = skew.map_or(a, |skew| {
        skew::skewed_induction(
            a,
            skew.angle,
            element.r / rotor.tip_radius,
            induction.loss,
            skew.cos_azimuth_from_downwind,
        )
    });
    // As AeroDyn 15 (`BEMT_CalcOutput`: `ComputePhiFromInductions` after
    // `calculate_Inductions_from_DBEMT` and `ApplySkewedWakeCorrection_AllNodes`), inductions
    // other than the solve's set φ, α and the polar coefficients anew; unchanged ones keep the
    // solve's (and its bits). The new φ is the root shifted by the change of the velocity
    // triangle's angle, which at the converged root equals atan2(V_x (1 − a), V_y (1 + a′))
    // but keeps the root's precision: the triangle's angle as a function of the root's φ
    // (through a) is steep where a fixed-point BEM iteration diverges, and would magnify the
    // root's rounding (f32 on the GPU: rotor totals 10× further from the CPU's).
    let (a, phi, (cl, cd)) = if (skewed, a_prime) == quasi_steady {
        (skewed, phi, induction.lift_drag)
    } else {
        let phi = phi + triangle_change(vx, vy, quasi_steady, (skewed, a_prime));
        let c = lookup.coefficients(phi - theta);
        (skewed, phi, (c.cl, c.cd))
    };
    // √(x² + y²) directly, not `hypot`: the speeds are far from overflow and underflow, and
    // its error (≤ 1.5 ulp against hypot's 1) is far below the root's tolerance, for a fifth
    // of hypot's instructions.
    let (wx, wy) = (vx * (1.0 - a), vy * (1.0 + a_prime));
    let w = (wx * wx + wy * wy).sqrt();
    let alpha = phi - theta;
    let (cl, cd) = airfoil.map_or((cl, cd), |(foil, state)| {
        let c = foil.coefficients(&state, &SectionInputs::rigid(alpha, w, element.chord));
        (c.cl, c.cd)
    });
    // The root's sine and cosine where φ is the root (the usual reflection, V_x, V_y > 0,
    // is the identity): the same bits as a fresh `sin_cos`.
    let (s, c) = if phi.to_bits() == root.phi.to_bits() {
        induction.sin_cos
    } else {
        phi.sin_cos()
    };
    let q = 0.5 * air_density * w * w * element.chord;
    ElementSolution {
        phi,
        root_phi,
        root_direction,
        alpha,
        a,
        a_prime,
        normal_force: q * (cl * c + cd * s),
        tangential_force: q * (cl * s - cd * c),
        relative_speed: w,
        residual: root.residual,
        phi_bracket: root.bracket,
        slope: root.slope,
        quasi_steady_a: quasi_steady.0,
        quasi_steady_induced: dynamic_inflow::quasi_steady_induced(
            quasi_steady.0,
            quasi_steady.1,
            vx,
            vy,
        ),
    }
}

/// The change of the velocity triangle's angle atan2(V_x (1 − a), V_y (1 + a′)) from the
/// inductions (a, a′) = `from` to `to`. Where both sides V_y (1 + a′) are positive both
/// angles lie in (−π/2, π/2), so their difference lies in (−π, π) and is the angle of
/// z_to · conj(z_from), z = V_y (1 + a′) + i V_x (1 − a): one `atan2` instead of two, which
/// differs from the two angles' difference by rounding only (the cross product's error,
/// ≲ 2ε |z_to| |z_from|, is ≲ 2ε rad of the angle, as each `atan2`'s half-ulp of an angle
/// ≲ π/2), and that angle is [`small_angle`]'s. Elsewhere (V_y < 0: the angles straddle
/// ±π) the two angles' difference.
fn triangle_change(vx: f64, vy: f64, from: (f64, f64), to: (f64, f64)) -> f64 {
    let (from, to) = (triangle(vx, vy, from), triangle(vx, vy, to));
    angle_between(from, to).unwrap_or_else(|| to.1.atan2(to.0) - from.1.atan2(from.0))
}

/// The velocity triangle's sides z = (V_y (1 + a′), V_x (1 − a)) at the inductions (a, a′).
fn triangle(vx: f64, vy: f64, (a, a_prime): (f64, f64)) -> (f64, f64) {
    (vy * (1.0 + a_prime), vx * (1.0 - a))
}

/// The angle from `from` to `to` (x, y), i.e. of z_to · conj(z_from) by [`small_angle`],
/// where both x are positive ([`triangle_change`] says why that is their angles' difference);
/// `None` elsewhere.
fn angle_between(from: (f64, f64), to: (f64, f64)) -> Option<f64> {
    (from.0 > 0.0 && to.0 > 0.0)
        .then(|| small_angle(to.1 * from.0 - to.0 * from.1, to.0 * from.0 + to.1 * from.1))
}

/// The warm start's centre for this call's V_x, V_y from the previous solution `p`: at a
/// converged root φ = atan2(V_x (1 − a), V_y (1 + a′)), so the triangle's angle with the
/// previous solve's inductions moves the previous root with this call's V_x, V_y and leaves
/// the solve only the inductions' change (the angle is one step of the fixed-point iteration
/// from the previous root, closer to the new root than that root). It is taken as the
/// previous root turned by the small angle from its direction to the triangle
/// ([`angle_between`]: no `atan2` where that is ≤ 0.01 rad, the usual step), else as the
/// triangle's `atan2`.
fn predicted_root(p: &ElementSolution, vx: f64, vy: f64) -> f64 {
    let now = triangle(vx, vy, (p.quasi_steady_a, p.a_prime));
    angle_between(p.root_direction, now)
        .map_or_else(|| now.1.atan2(now.0), |turn| p.root_phi + turn)
}

/// The largest |y|/x at which [`small_angle`] takes the series.
const SMALL_ANGLE_RATIO: f64 = 0.01;

/// `atan2(y, x)`, by the series t − t³/3 + t⁵/5 − t⁷/7 of atan t, t = y/x, where x > 0 and
/// |t| ≤ [`SMALL_ANGLE_RATIO`]: the first term left out, t⁹/9, is below 0.07 ulp of t
/// there (1.1e-19 against ulp(0.01) = 1.7e-18, and it falls as t⁸ relative to t), so the
/// series is within the roundings of its few operations (≲ 1 ulp, as `atan2`'s own) for a
/// fraction of `atan2`'s instructions (the skewed wake's change of the velocity triangle,
/// ≲ 0.01 rad, is one per element). Else `atan2` itself.
fn small_angle(y: f64, x: f64) -> f64 {
    if x > 0.0 && y.abs() <= SMALL_ANGLE_RATIO * x {
        let t = y / x;
        let t2 = t * t;
        t * (1.0 - t2 * (1.0 / 3.0 - t2 * (1.0 / 5.0 - t2 * (1.0 / 7.0))))
    } else {
        y.atan2(x)
    }
}

/// How far past the root [`warm_inflow_angle`]'s Newton ends lie, in units of the predicted
/// step: 0.3 % beyond, so that a slope off by less than that still brackets. Tuned on the
/// design case's instruction count (BENCHMARKS.md, "The design case, fourth step": closer
/// ends make Brent's first step better, until too many fall short).
const NEWTON_OVERSHOOT: f64 = 1.003;

/// Half-widths of the brackets tried around the previous inflow angle, rad: the first holds
/// one RK4 step's change (≲ 1e-3 rad at dt = 0.05 s) with a wide margin; each next one is 5×
/// wider, and then Ning's bracketing takes over.
pub const WARM_HALF_WIDTHS: [f64; 3] = [0.01, 0.05, 0.25];

/// The root in the windmill region (0, π/2] next to the previous reflected angle `phi0`
/// (module docs, "Speed"), or `None` when `phi0` is outside that region or no bracket of
/// [`WARM_HALF_WIDTHS`] around it shows a sign change.
///
/// The first brackets tried end a Newton step past the root: from φ₀ with the previous
/// solve's `slope` (dR/dφ), `φ₁ = φ₀ − NEWTON_OVERSHOOT R(φ₀)/slope`; where R(φ₁) has R(φ₀)'s
/// sign (φ₁ fell short), once more from φ₁ with the secant slope through both. Both stay
/// within the first warm half-width of φ₀. Brent's first step from such a bracket lands far
/// closer to the root than from a fixed half-width, so it needs fewer steps (BENCHMARKS.md,
/// "The design case, fourth step"). A slope of 0 (unknown) makes the first try the first fixed
/// half-width; with no sign change after both tries the fixed half-widths follow. Whichever
/// bracket is found, Brent pins the root to [`PHI_TOLERANCE`].
fn warm_inflow_angle(section: &Section, phi0: f64, slope: f64) -> Option<Root<Induction>> {
    if !(PHI_EPSILON..=FRAC_PI_2).contains(&phi0) {
        return None;
    }
    let r = |phi: f64| section.sample(phi);
    let centre = r(phi0);
    let h = WARM_HALF_WIDTHS[0];
    let (lowest, highest) = ((phi0 - h).max(PHI_EPSILON), (phi0 + h).min(FRAC_PI_2));
    let (mut near, mut slope) = (centre, slope);
    for _ in 0..2 {
        let step = (-NEWTON_OVERSHOOT * near.1 / slope).clamp(-h, h);
        // A step too small to move φ (R(φ) ≈ 0) still leaves it, by Brent's tolerance.
        let step = if step.abs() < PHI_TOLERANCE {
            PHI_TOLERANCE.copysign(step)
        } else {
            step
        };
        let end = r((near.0 + step).clamp(lowest, highest));
        if near.1 * end.1 <= 0.0 {
            return Some(brent(r, end, near));
        }
        slope = (end.1 - near.1) / (end.0 - near.0);
        near = end;
    }
    // R(π/2) = 1 + k′cos φ / λᵣ is positive unless the lift is strongly negative, so R
    // typically rises through the root: search first on the side the sign of R(φ₀) points
    // to (a heuristic for speed only; either side's sign change brackets a root).
    let first = if centre.1 > 0.0 { -1.0 } else { 1.0 };
    for h in WARM_HALF_WIDTHS {
        for side in [first, -first] {
            let end = (phi0 + side * h).clamp(PHI_EPSILON, FRAC_PI_2);
            let end = r(end);
            if centre.1 * end.1 <= 0.0 {
                return Some(brent(r, end, centre));
            }
        }
    }
    None
}

/// Ning's bracketing (module docs): the residual at the five region ends, the first region
/// with a sign change, then Brent. With no sign change anywhere (not seen for physical
/// inputs) the end with the smallest |R| is returned with the whole region as its bracket.
fn solve_inflow_angle(section: &Section) -> Root<Induction> {
    let r = |phi: f64| section.sample(phi);
    let ends = [
        PHI_EPSILON,
        FRAC_PI_2,
        -FRAC_PI_4,
        -PHI_EPSILON,
        PI - PHI_EPSILON,
    ];
    let values = ends.map(r);
    let regions = [(0, 1), (2, 3), (1, 4)];
    match regions
        .iter()
        .find(|&&(i, j)| values[i].1 * values[j].1 <= 0.0)
    {
        Some(&(i, j)) => brent(r, values[i], values[j]),
        None => {
            let best = (0..ends.len())
                .min_by(|&i, &j| values[i].1.abs().total_cmp(&values[j].1.abs()))
                .unwrap_or(0);
            Root {
                phi: ends[best],
                bracket: FRAC_PI_2,
                residual: values[best].1,
                slope: 0.0,
                at: values[best].2,
            }
        }
    }
}

/// Aerodynamic loads of the rotor at one instant, written into `out` (no allocation).
///
/// `out` must come from [`RotorLoads::new`] for this rotor. Each element sees the free
/// stream at its own inertial position (the sheared profile at its height, or a full field
/// there: [`FreeStream`]) minus its velocity from platform motion and rotation (module
/// docs); the element forces are summed into thrust and torque about x_s and into the
/// wrench about the displaced PRP in inertial axes.
pub fn rotor_loads(
    rotor: &Rotor,
    air_density: f64,
    inflow: &impl FreeStream,
    motion: &Motion,
    state: &RotorState,
    out: &mut RotorLoads,
) {
    let none = AeroStates::default();
    rotor_loads_with_states(rotor, air_density, inflow, motion, state, &none, out);
}

/// The aerodynamic states of every element, blade-major as [`RotorLoads::elements`], where
/// the loads use them.
#[derive(Debug, Clone, Copy, Default)]
pub struct AeroStates<'a> {
    /// The dynamic-inflow filter's (module docs, "Dynamic inflow").
    pub inflow: Option<&'a [InflowState]>,
    /// The unsteady airfoil's, for the elements whose polar has an [`HgmAirfoil`] (module
    /// docs, "Unsteady airfoil").
    pub airfoil: Option<&'a [HgmState]>,
    /// The flexible blades' deflection at each element (body axes of the rotor's frame):
    /// each element sits at its deflected position and its deflection velocity enters the
    /// relative wind (the aeroelastic damping of [`crate::model::structure::blade`]).
    pub deflection: Option<&'a [ElementDeflection]>,
}

/// A blade element's elastic displacement and its velocity relative to the rotor's frame,
/// body axes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ElementDeflection {
    /// Displacement from the undeflected position, m.
    pub offset: Vec3,
    /// Its rate, m/s.
    pub velocity: Vec3,
}

/// [`rotor_loads`] with each element's loads from its aerodynamic states where `states`
/// holds them; [`AeroStates::default`] gives the quasi-steady loads of [`rotor_loads`].
pub fn rotor_loads_with_states(
    rotor: &Rotor,
    air_density: f64,
    inflow: &impl FreeStream,
    motion: &Motion,
    state: &RotorState,
    states: &AeroStates,
    out: &mut RotorLoads,
) {
    let xs = rotor.shaft_axis();
    let rot = &motion.pose.rotation;
    let to_body = rot.transpose();
    let n = rotor.elements.len();
    let warm = out.warm;
    let skew = rotor.skewed_wake.then(|| rotor_skew(rotor, inflow, motion));
    let (mut force, mut moment) = (Vec3::zeros(), Vec3::zeros());
    let (mut thrust, mut torque) = (0.0, 0.0);
    let (mut disc_a, mut disc_speed) = (0.0, 0.0);
    for blade in 0..rotor.num_blades {
        let psi = state.azimuth + 2.0 * PI * blade as f64 / rotor.num_blades as f64;
        let axes = rotor.blade_axes(psi);
        let spin = xs.cross(&axes.span) * state.speed;
        let element_skew = skew.map(|(angle, downwind)| ElementSkew {
            angle,
            cos_azimuth_from_downwind: (psi - downwind).cos(),
        });
        for (i, element) in rotor.elements.iter().enumerate() {
            let deflection = states.deflection.map(|d| d[blade * n + i]);
            let arm = match deflection {
                Some(d) => axes.span * element.r + d.offset,
                None => axes.span * element.r,
            };
            let p = rotor.apex + arm;
            let wind = inflow.velocity_at(&motion.pose.point(&p));
            let wind = rotor.tower.disturbed_wind(p, wind, motion);
            let mut v_rel = to_body * (wind - motion.point_velocity(&p)) - spin * element.r;
            if let Some(d) = deflection {
                v_rel -= d.velocity;
            }
            let vx = v_rel.dot(&axes.normal);
            let vy = -v_rel.dot(&axes.tangential);
            let inputs = ElementInputs {
                pitch: state.pitch,
                vx,
                vy,
                air_density,
                filtered: states.inflow.map(|f| f[blade * n + i]),
                airfoil: states.airfoil.and_then(|x| {
                    let foil = rotor.unsteady_airfoils[element.polar].as_ref()?;
                    Some((foil, x[blade * n + i]))
                }),
            };
            let lookup = Lookup {
                polar: &rotor.polars[element.polar],
                index: Some(&out.polar_indices[element.polar]),
            };
            let previous = warm.then_some(&out.elements[blade * n + i]);
            let sol = solve_element_from(rotor, element, lookup, &inputs, previous, element_skew);
            let f = (axes.normal * sol.normal_force + axes.tangential * sol.tangential_force)
                * element.dr;
            force += f;
            moment += p.cross(&f);
            thrust += f.dot(&xs);
            torque += arm.cross(&f).dot(&xs);
            disc_a += sol.quasi_steady_a;
            disc_speed += v_rel.dot(&xs);
            out.elements[blade * n + i] = sol;
        }
    }
    let v = inflow.hub_speed();
    let dynamic = 0.5 * air_density * PI * rotor.tip_radius.powi(2) * v * v;
    let power = torque * state.speed;
    out.warm = true;
    let count = out.elements.len().max(1) as f64;
    out.disc_axial_induction = disc_a / count;
    out.disc_normal_speed = disc_speed / count;
    out.thrust = thrust;
    out.torque = torque;
    out.power = power;
    out.ct = if dynamic > 0.0 { thrust / dynamic } else { 0.0 };
    out.cp = if dynamic > 0.0 {
        power / (dynamic * v)
    } else {
        0.0
    };
    out.wrench = Wrench {
        force: rot * force,
        moment: rot * moment,
    };
}

/// Steady loads of the isolated rotor (the tower's influence left out, as WT_Perf and
/// CCBlade compute the published Cp and Ct) in uniform wind `wind_speed` (m/s) on the
/// undisplaced platform at rotor speed `rpm` and collective pitch `pitch_deg` (degrees),
/// evaluated at azimuth 0.
///
/// Shaft tilt makes each blade's loads vary once per revolution, but for three (or more)
/// equally spaced blades the once-per-revolution terms cancel in the rotor totals, leaving a
/// B-per-revolution ripple of second order in the tilt; one azimuth therefore stands for the
/// average (the integration tests bound the ripple). The tower's potential flow is no such
/// ripple: it speeds the blades beside it up and slows the one passing it (−0.24 % torque over
/// a revolution, +0.75 % at azimuth 0), which the trim averages over the passage.
pub fn steady(
    rotor: &Rotor,
    air_density: f64,
    wind_speed: f64,
    rpm: f64,
    pitch_deg: f64,
) -> RotorLoads {
    let rotor = &Rotor {
        tower: Tower::default(),
        ..rotor.clone()
    };
    let mut out = RotorLoads::new(rotor);
    let state = RotorState {
        azimuth: 0.0,
        speed: rpm * PI / 30.0,
        pitch: pitch_deg.to_radians(),
    };
    let inflow = Inflow::uniform(wind_speed, rotor.apex.z);
    let motion = Motion::at_rest(Pose::identity());
    rotor_loads(rotor, air_density, &inflow, &motion, &state, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_the_dottie_number() {
        // cos x = x has the single root 0.739085133215161 (Dottie number) in [0, 1].
        let f = |x: f64| (x, x.cos() - x, ());
        let root = brent(f, f(0.0), f(1.0));
        assert!((root.phi - 0.739_085_133_215_160_6).abs() < 1e-10);
        assert!(root.bracket <= PHI_TOLERANCE);
    }

    #[test]
    fn small_angle_is_atan2_to_round_off() {
        // Over the series' range and past it (where atan2 itself is taken), both signs,
        // against libm's atan2: within 2 ulp of the angle.
        for k in -2000..=2000 {
            let t = f64::from(k) * 1e-5 * (1.0 + 1e-3 * f64::from(k % 7));
            for x in [1e-3, 0.7, 9.0] {
                let (y, exact) = (t * x, (t * x).atan2(x));
                let error = (small_angle(y, x) - exact).abs();
                assert!(
                    error <= 2.0 * f64::EPSILON * exact.abs(),
                    "t {t}, x {x}: {error:e}"
                );
            }
        }
        // Not x > 0: atan2's quadrants.
        assert_eq!(small_angle(1e-4, -1.0), 1e-4f64.atan2(-1.0));
        assert_eq!(small_angle(0.0, 0.0), 0.0);
    }

    #[test]
    fn prandtl_saturation_is_bit_exact() {
        // The shortcut of `SATURATED_LOSS_EXPONENT` must give the bits of the full formula
        // from the threshold to past exp's underflow (745) and at infinity (|sin φ| = 0).
        let full = |x: f64| (-x).exp().min(1.0).acos();
        let mut x = SATURATED_LOSS_EXPONENT;
        while x < 800.0 {
            assert_eq!(full(x), FRAC_PI_2, "x = {x}");
            x += 0.0137;
        }
        assert_eq!(full(f64::INFINITY), FRAC_PI_2);
        // Below the threshold the shortcut would be wrong somewhere: the bound is not loose
        // by orders of magnitude.
        assert_ne!(full(36.0), FRAC_PI_2);
    }

    #[test]
    fn buhl_joins_momentum_theory_at_a_0_4() {
        // Buhl 2005: with F = 1 the empirical curve meets CT = 4a(1 − a) at a = 0.4, where the
        // momentum relation a = k/(1 + k) gives k = 2/3.
        let k = 2.0 / 3.0;
        assert!((buhl_induction(k, 1.0) - 0.4).abs() < 1e-12);
        assert!((buhl_induction(k + 1e-6, 1.0) - 0.4).abs() < 1e-5);
    }

    #[test]
    fn buhl_is_the_quadratics_root_where_it_degenerates() {
        // Along g₃ = 0 the relation g₃a² − 2g₁a + C = 0 is linear: a = C/(2g₁) =
        // (21 − 18F)/(30 − 18F) at k = 25/(18F) − 1 (Ning 2014's form with g₃ = 0), which
        // Ning's (g₁ − √g₂)/g₃ gives only as 0/0. F = 5/6 puts it at k = 2/3, a = 0.4.
        for f in [0.5, 0.7, 0.8, 5.0 / 6.0] {
            let k = 25.0 / (18.0 * f) - 1.0;
            let linear = (21.0 - 18.0 * f) / (30.0 - 18.0 * f);
            assert!((buhl_induction(k, f) - linear).abs() < 1e-14, "F = {f}");
            // Continuous across the line: a step of 1e-9 in k moves a by O(1e-9).
            assert!(
                (buhl_induction(k + 1e-9, f) - linear).abs() < 1e-8,
                "F = {f}"
            );
        }
        // At F = 1/3, k = 2/3 the rationalised form is 0/0 and Ning's is taken: a = 0.4.
        assert!((buhl_induction(2.0 / 3.0, 1.0 / 3.0) - 0.4).abs() < 1e-14);
    }
}
