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

// The states' decay rates at the inputs (`HgmAirfoil::rates`).
fn hgm_rates(p: u32, s: SectionInputs) -> vec4<f32> {
    let foil = polars[p];
    let tu = section_tu(s);
    return vec4<f32>(foil.b1 / tu, foil.b2 / tu, 1.0 / (foil.t_p * tu), 1.0 / (foil.t_f0 * tu));
}

// [φ₁(z), φ₂(z), φ₃(z)] (src/model/rk4.rs `phi`): the series below PHI_SERIES, the closed
// forms beyond (no expm1 in WGSL: beyond |z| = 1 exp(z) − 1 loses little).
fn phi(z: f32) -> vec3<f32> {
    if abs(z) < PHI_SERIES {
        var out = vec3<f32>(0.0);
        var first = 1.0;
        for (var k = 0u; k < 3u; k++) {
            // z^j / (j + k + 1)!, from j = 0.
            first /= f32(k + 1u);
            var term = first;
            for (var j = 0u; j < PHI_TERMS; j++) {
                out[k] += term;
                term *= z / f32(j + k + 2u);
            }
        }
        return out;
    }
    let e = exp(z) - 1.0;
    return vec3<f32>(e / z, (e - z) / (z * z), (e - z - 0.5 * z * z) / (z * z * z));
}

// The last combination's weights w₁, w₂, w₄ from φ at −z (`exponential_weights`).
fn exponential_weights(p: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(p.x - 3.0 * p.y + 4.0 * p.z, 2.0 * (p.y - 2.0 * p.z), 4.0 * p.z - p.y);
}

// Stage `stage` (1..4, at x + h k_prev) of realisation r's HGM states after the rotor's
// evaluation, in the exponential RK4 of the CPU (src/model/rk4.rs `step_from_exponential`,
// through src/model/coupled.rs `step_from`): each element's derivative k at the α and W its
// lane wrote, m = k + λ (x_s − xₙ) with λ the rates at the step's first W (kept in the input's
// .z at stage 1), k_prev = φ₁(−c λ dt) m for the next stage at offset c dt (that stage's
// state xₙ + c dt k_prev), and 6 w_s m added to the stages' sum (xₙ + dt/6 Σ the step's
// end: 1, 2, 2, 1 as λ dt → 0); elements without unsteady data keep zero derivatives.
fn airfoil_take_stage(r: u32, stage: u32, h: f32, dt: f32) {
    let n = bem.blades * bem.elements;
    for (var k = 0u; k < n; k++) {
        let element = elements[k % bem.elements];
        if !has_unsteady_data(element.polar) {
            continue;
        }
        let input = aero_slot(r, k, BEM_UNSTEADY_AIRFOIL, AERO_INPUT, n);
        if stage == 1u {
            aero[input].z = aero[input].y;
        }
        let section = aero[input];
        let inputs = rigid_section(section.x, section.y, element.chord);
        let rates = hgm_rates(element.polar, rigid_section(section.x, section.z, element.chord));
        let x = aero_stage_state(r, k, BEM_UNSTEADY_AIRFOIL, h, n);
        let start = aero[aero_slot(r, k, BEM_UNSTEADY_AIRFOIL, AERO_STATE, n)];
        let d = hgm_array(hgm_derivative(element.polar, hgm_state(x), inputs));
        let m = d + rates * (x - start);
        let next = select(0.5, 1.0, stage == 3u);
        var slope: vec4<f32>;
        var sum: vec4<f32>;
        for (var j = 0u; j < 4u; j++) {
            slope[j] = phi(-next * rates[j] * dt).x;
            let w = exponential_weights(phi(-rates[j] * dt));
            sum[j] = 6.0 * select(select(w.y, w.x, stage == 1u), w.z, stage == 4u) * m[j];
        }
        aero[aero_slot(r, k, BEM_UNSTEADY_AIRFOIL, AERO_K_PREV, n)] = slope * m;
        let at = aero_slot(r, k, BEM_UNSTEADY_AIRFOIL, AERO_K_SUM, n);
        aero[at] = select(aero[at], vec4<f32>(0.0), stage == 1u) + sum;
    }
}
