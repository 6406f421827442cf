// Unsteady airfoil aerodynamics, f32: the port of src/model/unsteady_airfoil.rs (the HGM
// dynamic-stall model, AeroDyn `UAMod = 4`; the equations and sources are in its module
// docs), with the same names. A polar's HGM data are in its head (`PolarGpu`: α₀, C_lα,
// C_d(α₀), the Wagner constants and time constants, and `separated`, the entry of `polars`
// that holds its fully separated polar C_l,fs), which src/gpu/bem.rs `polar_tables` prepares
// from the CPU's `HgmAirfoil`. The states on the device are in bem.wgsl's `aero` (the state
// x₁..x₄, `HgmState::to_array`; the input α, W), under BEM_UNSTEADY_AIRFOIL; elements whose
// polar has no unsteady data keep the static polar and their (zero) states, as on the CPU.
// The constants (TU_RANGE, MIN_SPEED, MAX_TU_OMEGA) come from src/gpu/constants.rs;
// common.wgsl and airfoil.wgsl are prepended by src/gpu/mod.rs.

// Inputs of one blade section at one instant (`SectionInputs`).
struct SectionInputs {
    alpha_34: f32,
    alpha_ac: f32,
    speed: f32,
    pitch_rate: f32,
    chord: f32,
}

// A rigid blade's section at angle of attack `alpha` in relative speed `speed`
// (`SectionInputs::rigid`).
fn rigid_section(alpha: f32, speed: f32, chord: f32) -> SectionInputs {
    return SectionInputs(alpha, alpha, speed, 0.0, chord);
}

// T_u = c / (2U), limited as AeroDyn.
fn section_tu(s: SectionInputs) -> f32 {
    return clamp(s.chord / (2.0 * max(s.speed, MIN_SPEED)), TU_RANGE[0], TU_RANGE[1]);
}

// T_u ω, limited as AeroDyn.
fn section_tu_omega(s: SectionInputs) -> f32 {
    return clamp(section_tu(s) * s.pitch_rate, -MAX_TU_OMEGA, MAX_TU_OMEGA);
}

// The four HGM states of one element (`HgmState`, in `to_array`'s order).
struct HgmState {
    lag1: f32,
    lag2: f32,
    lift: f32,
    separation: f32,
}

fn hgm_state(x: vec4<f32>) -> HgmState {
    return HgmState(x.x, x.y, x.z, x.w);
}

fn hgm_array(s: HgmState) -> vec4<f32> {
    return vec4<f32>(s.lag1, s.lag2, s.lift, s.separation);
}

// C_l,inv = C_lα (α − α₀), α − α₀ wrapped.
fn inviscid(foil: PolarGpu, alpha: f32) -> f32 {
    return foil.lift_slope * wrap_angle(alpha - foil.alpha0);
}

// f_st(α) in [0, 1] and the separated polar's coefficients at α (`HgmAirfoil::separation`).
struct Separation {
    f: f32,
    separated: Coefficients,
}

fn separation(p: u32, alpha: f32) -> Separation {
    let foil = polars[p];
    let cl = polar_coefficients(p, alpha).cl;
    let sep = polar_coefficients(foil.separated, alpha);
    let d = inviscid(foil, alpha) - sep.cl;
    let f = select((cl - sep.cl) / d, 1.0, d == 0.0);
    return Separation(clamp(f, 0.0, 1.0), sep);
}

// The equilibrium for constant inputs (`HgmAirfoil::steady_state`).
fn hgm_steady_state(p: u32, s: SectionInputs) -> HgmState {
    let foil = polars[p];
    let lift = inviscid(foil, s.alpha_34) + PI * section_tu_omega(s);
    return HgmState(
        foil.a1 * s.alpha_34,
        foil.a2 * s.alpha_34,
        lift,
        separation(p, lift / foil.lift_slope + foil.alpha0).f,
    );
}

// α_E = α₃₄ (1 − A₁ − A₂) + x₁ + x₂.
fn effective_alpha(foil: PolarGpu, x: HgmState, s: SectionInputs) -> f32 {
    return s.alpha_34 * (1.0 - foil.a1 - foil.a2) + x.lag1 + x.lag2;
}

// d/dt of the states (`HgmAirfoil::derivative`).
fn hgm_derivative(p: u32, x: HgmState, s: SectionInputs) -> HgmState {
    let foil = polars[p];
    let tu = section_tu(s);
    let alpha_e = effective_alpha(foil, x, s);
    let potential = inviscid(foil, alpha_e) + PI * section_tu_omega(s);
    let alpha_f = x.lift / foil.lift_slope + foil.alpha0;
    let x4 = clamp(x.separation, 0.0, 1.0);
    return HgmState(
        foil.b1 / tu * (foil.a1 * s.alpha_34 - x.lag1),
        foil.b2 / tu * (foil.a2 * s.alpha_34 - x.lag2),
        (potential - x.lift) / (foil.t_p * tu),
        (separation(p, alpha_f).f - x4) / (foil.t_f0 * tu),
    );
}

// The unsteady C_l, C_d, C_m (`HgmAirfoil::coefficients`).
fn hgm_coefficients(p: u32, x: HgmState, s: SectionInputs) -> Coefficients {
    let foil = polars[p];
    let tu_omega = section_tu_omega(s);
    let alpha_e = effective_alpha(foil, x, s);
    let x4 = clamp(x.separation, 0.0, 1.0);
    let e = separation(p, alpha_e);
    let circulatory = x4 * inviscid(foil, alpha_e) + (1.0 - x4) * e.separated.cl;
    let drag_sep = (sqrt(e.f) - sqrt(x4)) / 2.0 - (e.f - x4) / 4.0;
    return Coefficients(
        circulatory + PI * tu_omega,
        e.separated.cd + (s.alpha_ac - alpha_e + tu_omega) * circulatory
            + (e.separated.cd - foil.attached_drag) * drag_sep,
        e.separated.cm - 0.5 * PI * tu_omega,
    );
}

// Whether polar p has unsteady data (an HGM airfoil on the CPU).
fn has_unsteady_data(p: u32) -> bool {
    return polars[p].separated != NO_POLAR;
}

// RK4 stage `stage` (1..4, weight `weight`, evaluated at x + h k_prev) of realisation r's
// HGM states, after the rotor's evaluation: each element's derivative at the α and W its
// lane wrote (src/model/coupled.rs `airfoil_derivative`), kept as k_prev and added to the
// stages' sum; elements without unsteady data keep zero derivatives.
fn airfoil_take_stage(r: u32, stage: u32, h: f32, weight: f32) {
    let n = bem.blades * bem.elements;
    for (var k = 0u; k < n; k++) {
        let element = elements[k % bem.elements];
        if !has_unsteady_data(element.polar) {
            continue;
        }
        let section = aero[aero_slot(r, k, BEM_UNSTEADY_AIRFOIL, AERO_INPUT, n)];
        let inputs = rigid_section(section.x, section.y, element.chord);
        let x = hgm_state(aero_stage_state(r, k, BEM_UNSTEADY_AIRFOIL, h, n));
        let d = hgm_array(hgm_derivative(element.polar, x, inputs));
        aero_take_stage(r, k, BEM_UNSTEADY_AIRFOIL, stage, weight, d, n);
    }
}
