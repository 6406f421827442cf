// Blade-element momentum rotor loads, f32: one invocation per realisation loops over blades
// and elements (`rotor_loads`), or the lanes of a workgroup share them (`rotor_sum`). A
// function-by-function port of src/model/bem.rs (its module docs have the
// equations and sources: Ning 2014's one-dimensional residual with Prandtl tip/hub loss and
// Buhl's high-induction correction, Ning's bracketing over the three regions, Brent 1973 ch. 4
// in the `zbrent` form of Numerical Recipes §9.3, the model paper's eq. 1–2 and 6–7 for the
// element loads and the relative wind), with these differences:
// - the warm start (`warm_inflow_angle`) reads the previous inflow angles from `bem_phi`,
//   which the simulation kernel keeps per realisation; the standalone kernel starts cold;
// - sign tests f(a)·f(b) ≤ 0 are made on signs, since the f32 product of two small residuals
//   can underflow to 0 and fake a sign change;
// - Brent's tolerance is 2 ε₃₂ |b| + tol/2 with ε₃₂ = 2⁻²³ and the f32 tolerance of
//   src/gpu/bem.rs (the CPU's 1e-10 rad is below f32 resolution);
// - the polar look-up goes through the f32 segment index of airfoil.wgsl;
// - Buhl's relation gives 1 − a without cancellation (`buhl_one_minus_a`).
// Loop trip counts per invocation: blades × elements × (brent_iterations + 45 polar look-ups
// × steps) ≈ 3 × 17 × (40 + 90) ≈ 6600, far below lavapipe's silent 65 535-iteration cut-off.
// The model data are in the model group, the polars too (airfoil.wgsl); the shared constants
// (PHI_EPSILON, WARM_HALF_WIDTHS, the induction ranges of src/model/bem.rs), common.wgsl and
// airfoil.wgsl are prepended to this file by src/gpu/mod.rs.

@group(MODEL_GROUP) @binding(BEM_BINDING) var<uniform> bem: BemParams;
@group(MODEL_GROUP) @binding(ELEMENTS_BINDING) var<storage, read> elements: array<BladeElementGpu>;
// The tower's stations (src/gpu/bem.rs `tower_stations`): (height above the PRP on the body
// z axis, diameter, drag coefficient, unused), rising.
@group(MODEL_GROUP) @binding(TOWER_STATIONS_BINDING) var<storage, read> tower_stations: array<vec4<f32>>;
// Each element's latest inflow angle, blades × elements per realisation: the warm start of
// the next solve (zero, outside the windmill region, starts cold).
@group(IO_GROUP) @binding(BEM_PHI_BINDING) var<storage, read_write> bem_phi: array<f32>;

// The aerodynamic states of every blade element: Øye's dynamic-inflow filter's
// (dynamic_inflow.wgsl) under BEM_DYNAMIC_INFLOW and the HGM unsteady airfoil's
// (unsteady_airfoil.wgsl) under BEM_UNSTEADY_AIRFOIL. Each option on has AERO_BLOCKS vec4
// blocks per element (blade-major k), the filter's first, at `aero_slot`: the state, the RK4
// stages' weighted derivative sum, the last stage's derivative, and the last evaluation's
// input to the derivative (the filter's W_qs, the airfoil's α and W), which `rotor_sum`
// writes. The kernel's stage machine (kernels/simulate.wgsl) integrates the states in the
// mechanics' RK4 stages. Only touched with an option on (uniform flags): the rigid default
// binds one unused value.
@group(IO_GROUP) @binding(AERO_BINDING) var<storage, read_write> aero: array<vec4<f32>>;

// The flexible blades (blade.wgsl), a pipeline-overridable constant that the simulation
// kernel is compiled with for a scenario with blade DOFs (src/gpu/simulation `FLEXIBLE_BLADES`):
// each element at its deflected position with its deflection velocity, and the modal forces
// in the rotor sums (`rotor_sum`). Off, the blades' code is compiled out of every kernel.
override FLEXIBLE_BLADES: bool = false;

const AERO_STATE: u32 = 0u;
const AERO_K_SUM: u32 = 1u;
const AERO_K_PREV: u32 = 2u;
const AERO_INPUT: u32 = 3u;

// Whether the option of flag `flag` (BEM_DYNAMIC_INFLOW, BEM_UNSTEADY_AIRFOIL) is on.
fn aero_on(flag: u32) -> bool {
    return (bem.flags & flag) != 0u;
}

// Block `block` of option `flag`'s states of element k of realisation r among `elements` per
// rotor: realisation-major in both decompositions, so that the host lays out the start
// (src/gpu/simulation/upload.rs `aero_start`) without knowing the entry point.
fn aero_slot(r: u32, k: u32, flag: u32, block: u32, elements: u32) -> u32 {
    let blocks = AERO_BLOCKS * (u32(aero_on(BEM_DYNAMIC_INFLOW)) + u32(aero_on(BEM_UNSTEADY_AIRFOIL)));
    let base = select(0u, AERO_BLOCKS, flag == BEM_UNSTEADY_AIRFOIL && aero_on(BEM_DYNAMIC_INFLOW));
    return (r * blocks + base + block) * elements + k;
}

// x + h k of an element's stored state x: its states at the RK4 stage that evaluates at
// x + h k_prev (h = c_s dt; 0, x itself, for the first stage and a sample), or at the step's
// end, x + dt/6 Σ w_s k_s.
fn advanced(x: vec4<f32>, h: f32, k: vec4<f32>) -> vec4<f32> {
    return select(x + h * k, x, h == 0.0);
}

// Option `flag`'s states of element k at the RK4 stage that evaluates at x + h k_prev.
fn aero_stage_state(r: u32, k: u32, flag: u32, h: f32, elements: u32) -> vec4<f32> {
    let x = aero[aero_slot(r, k, flag, AERO_STATE, elements)];
    return advanced(x, h, aero[aero_slot(r, k, flag, AERO_K_PREV, elements)]);
}

// Option `flag`'s states of element k at the end of the step, x + dt/6 Σ w_s k_s (written by
// kernels/simulate.wgsl `aero_finish` once every new state is finite).
fn aero_end(r: u32, k: u32, flag: u32, dt: f32, elements: u32) -> vec4<f32> {
    let x = aero[aero_slot(r, k, flag, AERO_STATE, elements)];
    return advanced(x, dt / 6.0, aero[aero_slot(r, k, flag, AERO_K_SUM, elements)]);
}

// RK4 stage `stage` (1..4, weight `weight`) of option `flag`'s states of element k: their
// derivative `d` kept as k_prev and added to the stages' sum (the previous step's sum
// dropped at the first stage).
fn aero_take_stage(r: u32, k: u32, flag: u32, stage: u32, weight: f32, d: vec4<f32>, elements: u32) {
    aero[aero_slot(r, k, flag, AERO_K_PREV, elements)] = d;
    let at = aero_slot(r, k, flag, AERO_K_SUM, elements);
    aero[at] = select(aero[at], vec4<f32>(0.0), stage == 1u) + weight * d;
}

// The index of x's first component that is not finite, or −1.
fn first_not_finite(x: vec4<f32>) -> i32 {
    for (var j = 0; j < 4; j++) {
        // No isnan in WGSL (kernels/simulate.wgsl `check_state` says why).
        if !(abs(x[j]) <= 3.4e38) {
            return j;
        }
    }
    return -1;
}

// Unit vectors of one blade in the platform body frame (src/model/bem.rs `BladeAxes`).
struct BladeAxes {
    span: vec3<f32>,
    normal: vec3<f32>,
    tangential: vec3<f32>,
    // The azimuth ψ the axes are of, rad (for the skewed-wake correction).
    azimuth: f32,
}

// Rotor axis x_s = (cos τ, 0, −sin τ).
fn shaft_axis() -> vec3<f32> {
    return vec3<f32>(cos(bem.shaft_tilt), 0.0, -sin(bem.shaft_tilt));
}

// Axes of a blade at azimuth `psi` (0 up): e_r = cos ψ z_s + sin ψ (x_s × z_s),
// e_b = cos β e_r − sin β x_s, n = cos β x_s + sin β e_r, t = x_s × e_r.
fn blade_axes(psi: f32) -> BladeAxes {
    let st = sin(bem.shaft_tilt);
    let ct = cos(bem.shaft_tilt);
    let xs = vec3<f32>(ct, 0.0, -st);
    let zs = vec3<f32>(st, 0.0, ct);
    let radial = zs * cos(psi) + cross(xs, zs) * sin(psi);
    let sb = sin(bem.precone);
    let cb = cos(bem.precone);
    return BladeAxes(radial * cb - xs * sb, xs * cb + radial * sb, cross(xs, radial), psi);
}

// In-plane "up" z_s = (sin τ, 0, cos τ).
fn shaft_up() -> vec3<f32> {
    return vec3<f32>(sin(bem.shaft_tilt), 0.0, cos(bem.shaft_tilt));
}

// ---- Skewed wake: the f32 port of src/model/skew.rs (equations and sources there) ----

// χ₀ = acos(x̂ · V / |V|), 0 for V = 0.
fn skew_angle(axis: vec3<f32>, v: vec3<f32>) -> f32 {
    let speed = length(v);
    if speed == 0.0 {
        return 0.0;
    }
    return acos(clamp(dot(axis, v) / speed, -1.0, 1.0));
}

// ψ_dw: the azimuth at which the blade points along the in-plane part of V (0 without one).
fn downwind_azimuth(axis: vec3<f32>, up: vec3<f32>, v: vec3<f32>) -> f32 {
    let in_plane = v - dot(v, axis) * axis;
    let s = dot(in_plane, cross(axis, up));
    let c = dot(in_plane, up);
    if s == 0.0 && c == 0.0 {
        return 0.0;
    }
    return atan2(s, c);
}

// a (1 + 15π/32 · F · tan(χ/2) · r/R · cos(ψ − ψ_dw)), χ = (1 + 0.6 a) |χ₀|, tan(χ/2) held
// at 1 beyond χ = π/2.
fn skewed_induction(a: f32, skew: f32, span_ratio: f32, loss: f32, azimuth_from_downwind: f32) -> f32 {
    let chi = (1.0 + 0.6 * a) * abs(skew);
    var tan_half = 1.0;
    if chi <= FRAC_PI_2 {
        tan_half = tan(0.5 * chi);
    }
    return a * (1.0 + PITT_PETERS * loss * tan_half * span_ratio * cos(azimuth_from_downwind));
}

// ---- Tower influence: the f32 port of src/model/tower_influence.rs (equations and sources
// there) ----

// (diameter, drag coefficient) at body height z, linear between the stations; a diameter 0
// off the tower (below its first station, above its last, or fewer than two stations).
fn tower_section(z: f32) -> vec2<f32> {
    let n = arrayLength(&tower_stations);
    if n < 2u || z < tower_stations[0].x || z > tower_stations[n - 1u].x {
        return vec2<f32>(0.0);
    }
    // The first station above z, at most the last (`partition_point` on the CPU).
    var i = 1u;
    while i < n - 1u && tower_stations[i].x <= z {
        i += 1u;
    }
    let lo = tower_stations[i - 1u];
    let hi = tower_stations[i];
    let w = (z - lo.x) / (hi.x - lo.x);
    return vec2<f32>(lo.y + w * (hi.y - lo.y), lo.z + w * (hi.z - lo.z));
}

// The disturbance as fractions of W, (u/W − 1, v/W), at the normalised position (x̄, ȳ):
// potential flow under BEM_TOWER_POTENTIAL, Powles' shadow under BEM_TOWER_SHADOW.
fn tower_disturbance(xbar: f32, ybar: f32, drag: f32) -> vec2<f32> {
    let r2 = xbar * xbar + ybar * ybar;
    var d = vec2<f32>(0.0);
    if (bem.flags & BEM_TOWER_POTENTIAL) != 0u {
        let r4 = r2 * r2;
        d.x += (ybar * ybar - xbar * xbar) / r4;
        d.y -= 2.0 * xbar * ybar / r4;
    }
    if (bem.flags & BEM_TOWER_SHADOW) != 0u && xbar > 0.0 {
        let root = sqrt(sqrt(r2));
        if abs(ybar) < root {
            let c = cos(FRAC_PI_2 * ybar / root);
            d.x += max(-drag / root * c * c, MAX_SHADOW_DEFICIT);
        }
    }
    return d;
}

// The undisturbed wind `wind` (inertial) at the element at body position `point`, disturbed
// by the tower on the body z axis, with the relative wind at the tower point (0, 0, point.z)
// including the platform's motion (src/model/tower_influence.rs `Tower::disturbed_wind`).
fn tower_disturbed_wind(input: BemInput, frame: RotorFrame, point: vec3<f32>, wind: vec3<f32>) -> vec3<f32> {
    if (bem.flags & (BEM_TOWER_POTENTIAL | BEM_TOWER_SHADOW)) == 0u {
        return wind;
    }
    let section = tower_section(point.z);
    let diameter = section.x;
    if diameter == 0.0 {
        return wind;
    }
    let offset = vec3<f32>(point.x, point.y, 0.0);
    let clearance = length(offset) - 0.5 * diameter;
    if clearance > FAR_CLEARANCE * diameter || clearance <= NEAR_CLEARANCE * diameter {
        return wind;
    }
    let arm = frame.rot * vec3<f32>(0.0, 0.0, point.z);
    let tower_velocity = input.velocity.xyz + cross(input.angular_velocity.xyz, arm);
    let relative = frame.to_body * (wind - tower_velocity);
    let normal = vec3<f32>(relative.xy, 0.0);
    let w = length(normal);
    if w == 0.0 {
        return wind;
    }
    let x_hat = normal / w;
    let y_hat = vec3<f32>(-x_hat.y, x_hat.x, 0.0);
    let scale = 2.0 / diameter;
    let d = tower_disturbance(scale * dot(offset, x_hat), scale * dot(offset, y_hat), section.y);
    return wind + frame.rot * (w * (d.x * x_hat + d.y * y_hat));
}

// Power-law wind speed at height z (src/model/wind.rs `Inflow::speed_at`).
fn speed_at(inflow: InflowGpu, z: f32) -> f32 {
    if inflow.shear_exponent == 0.0 {
        return inflow.hub_speed;
    }
    if z <= 0.0 {
        return 0.0;
    }
    return inflow.hub_speed * pow(z / inflow.hub_height, inflow.shear_exponent);
}

// Inputs of one element's BEM solve, reflected so that V_x, V_y > 0 (src/model/bem.rs
// `Section`): φ ≡ sign φ_c + phase (mod 2π).
struct Section {
    polar: u32,
    // Local solidity σ′ = B c / (2π r).
    solidity: f32,
    sign: f32,
    phase: f32,
    // Twist + pitch, rad.
    theta: f32,
    // B (R_tip − r) / (2 r) and B (r − R_hub) / (2 R_hub).
    tip_loss: f32,
    hub_loss: f32,
    // Local speed ratio |V_y| / |V_x|.
    lambda_r: f32,
}

// Inductions, residual and polar coefficients at one reflected inflow angle.
struct Induction {
    residual: f32,
    a: f32,
    a_prime: f32,
    coefficients: Coefficients,
}

// One evaluation of the residual: (φ_c, R(φ_c), what else it produced).
struct Sample {
    x: f32,
    f: f32,
    at: Induction,
}

// The solved reflected inflow angle, its final bracket width and the evaluation there;
// `iterations` is Brent's loop count, counted on the device.
struct Root {
    phi: f32,
    bracket: f32,
    at: Induction,
    iterations: u32,
    // Whether the final bracket meets Brent's stopping test.
    converged: bool,
}

// The reflected section for relative wind (vx, vy), both nonzero.
fn section_new(element: BladeElementGpu, theta: f32, vx: f32, vy: f32) -> Section {
    let b = f32(bem.blades);
    let r = element.r;
    let sx = sign(vx);
    let sy = sign(vy);
    var phase = 0.0;
    if sy < 0.0 {
        phase = sx * PI;
    }
    return Section(
        element.polar,
        b * element.chord / (TWO_PI * r),
        sx * sy,
        phase,
        theta,
        b * (bem.tip_radius - r) / (2.0 * r),
        b * (r - bem.hub_radius) / (2.0 * bem.hub_radius),
        abs(vy) / abs(vx),
    );
}

// The physical inflow angle in (−π, π] for the reflected angle `phi_c`.
fn physical_phi(s: Section, phi_c: f32) -> f32 {
    let phi = s.sign * phi_c + s.phase;
    if phi > PI {
        return phi - TWO_PI;
    }
    if phi <= -PI {
        return phi + TWO_PI;
    }
    return phi;
}

// Prandtl's factor (2/π) acos exp(−f / |sin φ|).
fn prandtl(f: f32, abs_sin_phi: f32) -> f32 {
    return 2.0 / PI * acos(min(exp(-f / abs_sin_phi), 1.0));
}

// Prandtl tip × hub loss factor, floored as AeroDyn 15 does so that k stays finite.
fn loss_factor(s: Section, abs_sin_phi: f32) -> f32 {
    var tip = 1.0;
    if (bem.flags & BEM_TIP_LOSS) != 0u {
        tip = prandtl(s.tip_loss, abs_sin_phi);
    }
    var hub = 1.0;
    if (bem.flags & BEM_HUB_LOSS) != 0u {
        hub = prandtl(s.hub_loss, abs_sin_phi);
    }
    return max(tip * hub, 1.0e-4);
}

// Buhl's (2005) high-induction relation solved for a, in Ning's (2014) form, returned as
// 1 − a. The CPU's `buhl_induction` takes the root of g₃a² − 2g₁a + C = 0 (C = 2Fk − 4/9) as
// C/(g₁ + √g₂) where g₁ ≥ 0 and as Ning's (g₁ − √g₂)/g₃ where g₁ < 0 (it says why); here
// 1 − a of each: (F − 2/3 + √g₂)/(g₁ + √g₂) (g₁ − C = F − 2/3) and (F − 5/3 + √g₂)/g₃
// (g₃ − g₁ = F − 5/3). 1 − a, not a: as φ → 0 (k ~ φ⁻²) a → 1 and in f32 1 − a would keep
// no digits (at the bracket end φ = 1e-6 the residual sin φ / (1 − a) came out with a random
// sign and Ning's bracketing chose another region than the CPU). The rationalised form where
// g₁ ≥ 0: Ning's quotient is 0/0 along g₃ = 0, where its f32 residual was noise in which
// Brent closed on a false root (tests/gpu_parity_bem.rs `…_where_buhls_relation_degenerates`).
fn buhl_one_minus_a(k: f32, f: f32) -> f32 {
    let g1 = 2.0 * f * k - (10.0 / 9.0 - f);
    let root = sqrt(max(2.0 * f * k - f * (4.0 / 3.0 - f), 0.0));
    if g1 >= 0.0 {
        return (f - 2.0 / 3.0 + root) / (g1 + root);
    }
    return (f - 5.0 / 3.0 + root) / (2.0 * f * k - (25.0 / 9.0 - 2.0 * f));
}

// Ning's residual and the inductions at the reflected angle `phi_c`.
fn induction(s: Section, phi_c: f32) -> Induction {
    let sn = sin(phi_c);
    let c = cos(phi_c);
    // One reflection of the velocity triangle reverses the lift the momentum balance sees.
    let coefficients = polar_coefficients(s.polar, s.sign * phi_c + s.phase - s.theta);
    // Drag opposes the relative wind in every quadrant: the reflection leaves c_d alone.
    let cl = s.sign * coefficients.cl;
    let cd = coefficients.cd;
    let f = loss_factor(s, abs(sn));
    // σ′ cₙ, without drag in the order that keeps the bits of the drag-free model.
    var solidity_cn = s.solidity * cl * c;
    if (bem.flags & BEM_AXIAL_DRAG) != 0u {
        solidity_cn = s.solidity * (cl * c + cd * sn);
    }
    let k = solidity_cn / (4.0 * f * sn * sn);
    // k′ cos φ = σ′ (cₜ / sin φ) / (4F), kept as a product so that φ = π/2 stays finite.
    var ct_over_sin = cl;
    if (bem.flags & BEM_TANGENTIAL_DRAG) != 0u {
        ct_over_sin = cl - cd * c / sn;
    }
    var kp_cos = 0.0;
    if (bem.flags & BEM_SWIRL) != 0u {
        kp_cos = s.solidity * ct_over_sin / (4.0 * f);
    }
    let swirl_term = (c - kp_cos) / s.lambda_r;
    var out: Induction;
    out.coefficients = coefficients;
    if phi_c > 0.0 {
        if k <= 2.0 / 3.0 {
            // sin φ / (1 − a) written as sin φ (1 + k) so that k → −1 stays finite.
            out.a = k / (1.0 + k);
            out.residual = sn * (1.0 + k) - swirl_term;
        } else {
            let one_minus_a = buhl_one_minus_a(k, f);
            out.a = 1.0 - one_minus_a;
            out.residual = sn / one_minus_a - swirl_term;
        }
    } else {
        out.a = k / (k - 1.0);
        out.residual = sn * (1.0 - k) - swirl_term;
    }
    out.a_prime = 0.0;
    if (bem.flags & BEM_SWIRL) != 0u {
        out.a_prime = kp_cos / (c - kp_cos);
    }
    return out;
}

fn sample(s: Section, phi_c: f32) -> Sample {
    let at = induction(s, phi_c);
    return Sample(phi_c, at.residual, at);
}

// Whether f(x)·f(y) > 0, on signs (no f32 underflow).
fn same_sign(fx: f32, fy: f32) -> bool {
    return sign(fx) * sign(fy) > 0.0;
}

// Brent's root finder on a bracket with f(a)·f(b) ≤ 0, at most the budget of iterations; it
// stops when |c − b|/2 ≤ tol or f(b) = 0, as the CPU's does.
fn brent(s: Section, start_a: Sample, start_b: Sample) -> Root {
    var a = start_a;
    var b = start_b;
    var c = b;
    var d = b.x - a.x;
    var e = d;
    var converged = false;
    // Counted, not copied from the budget, so a loop the driver cut short shows.
    var iterations = 0u;
    for (var it = 0u; it < bem.brent_iterations; it++) {
        if same_sign(b.f, c.f) {
            c = a;
            d = b.x - a.x;
            e = d;
        }
        if abs(c.f) < abs(b.f) {
            a = b;
            b = c;
            c = a;
        }
        let tol = 2.0 * F32_EPSILON * abs(b.x) + 0.5 * bem.phi_tolerance;
        let xm = 0.5 * (c.x - b.x);
        if abs(xm) <= tol || b.f == 0.0 {
            converged = true;
            break;
        }
        iterations += 1u;
        if abs(e) >= tol && abs(a.f) > abs(b.f) {
            // Inverse quadratic interpolation, or the secant step when only two points differ.
            let sr = b.f / a.f;
            var p: f32;
            var q: f32;
            if a.x == c.x {
                p = 2.0 * xm * sr;
                q = 1.0 - sr;
            } else {
                let qq = a.f / c.f;
                let r = b.f / c.f;
                p = sr * (2.0 * xm * qq * (qq - r) - (b.x - a.x) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (sr - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = abs(p);
            if 2.0 * p < min(3.0 * xm * q - abs(tol * q), abs(e * q)) {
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
        a = b;
        var step = d;
        if abs(d) <= tol {
            step = select(-tol, tol, xm >= 0.0);
        }
        b = sample(s, b.x + step);
    }
    // The loop refreshes the bracket partner c only at the top; once more for the final b.
    if same_sign(b.f, c.f) {
        c = a;
    }
    var bracket = abs(c.x - b.x);
    if b.f == 0.0 {
        bracket = 0.0;
    }
    let tol = 2.0 * F32_EPSILON * abs(b.x) + 0.5 * bem.phi_tolerance;
    return Root(b.x, bracket, b.at, iterations, 0.5 * bracket <= tol);
}

// Ning's bracketing: the residual at the five region ends, the first region with a sign
// change, then Brent; with none (not seen for physical inputs) the end with the smallest |R|
// and the whole region as its bracket, reported as not converged.
fn solve_inflow_angle(s: Section) -> Root {
    var ends = array<f32, 5>(PHI_EPSILON, FRAC_PI_2, -FRAC_PI_4, -PHI_EPSILON, PI - PHI_EPSILON);
    var values: array<Sample, 5>;
    for (var i = 0u; i < 5u; i++) {
        values[i] = sample(s, ends[i]);
    }
    if !same_sign(values[0].f, values[1].f) {
        return brent(s, values[0], values[1]);
    }
    if !same_sign(values[2].f, values[3].f) {
        return brent(s, values[2], values[3]);
    }
    if !same_sign(values[1].f, values[4].f) {
        return brent(s, values[1], values[4]);
    }
    var best = 0u;
    for (var i = 1u; i < 5u; i++) {
        if abs(values[i].f) < abs(values[best].f) {
            best = i;
        }
    }
    return Root(ends[best], FRAC_PI_2, values[best].at, 0u, false);
}

struct WarmRoot {
    root: Root,
    found: bool,
}

// The root in the windmill region (0, π/2] next to the previous reflected angle `phi0`
// (`warm_inflow_angle`), not found when `phi0` is outside that region or no bracket around it
// shows a sign change.
fn warm_inflow_angle(s: Section, phi0: f32) -> WarmRoot {
    var out: WarmRoot;
    if !(phi0 >= PHI_EPSILON && phi0 <= FRAC_PI_2) {
        return out;
    }
    let centre = sample(s, phi0);
    // Search first on the side the sign of R(φ₀) points to (speed only, as on the CPU).
    let first = select(1.0, -1.0, centre.f > 0.0);
    for (var k = 0u; k < 3u; k++) {
        for (var j = 0u; j < 2u; j++) {
            let side = select(-first, first, j == 0u);
            let end = sample(s, clamp(phi0 + side * WARM_HALF_WIDTHS[k], PHI_EPSILON, FRAC_PI_2));
            if !same_sign(centre.f, end.f) {
                out.root = brent(s, end, centre);
                out.found = true;
                return out;
            }
        }
    }
    return out;
}

// One element's solution (`out`) and what the dynamic-inflow filter takes of it: the solve's
// limited axial induction (averaged into τ₁), its W_qs, and the element's uninduced normal
// speed V_rel · x_s (averaged into τ₁; `element_load` sets it).
struct ElementSolve {
    out: ElementOutput,
    quasi_steady_a: f32,
    quasi_steady_induced: vec2<f32>,
    normal_speed: f32,
}

// One element's solution for relative wind (vx, vy) at collective pitch `pitch`, warm-started
// from the previous physical inflow angle `previous` when `warm` (Ning's bracketing when that
// finds no root, as on the CPU).
// `skew`: the rotor's skew angle χ₀ and this element's azimuth from the downwind position
// (`RotorFrame`), used under BEM_SKEWED_WAKE. `filtered`: the dynamic-inflow filter's states,
// whose W the loads use under BEM_DYNAMIC_INFLOW (src/model/bem.rs "Dynamic inflow").
// `foil`: the element's HGM states, whose C_l, C_d the loads use under BEM_UNSTEADY_AIRFOIL
// where its polar has unsteady data (src/model/bem.rs "Unsteady airfoil").
fn solve_element(element: BladeElementGpu, pitch: f32, vx: f32, vy: f32, previous: f32, warm: bool, skew: vec2<f32>, filtered: InflowState, foil: HgmState) -> ElementSolve {
    let theta = element.twist + pitch;
    var phi: f32;
    var at: Induction;
    var out: ElementOutput;
    var loss = 1.0;
    if abs(vx) < bem.min_velocity || abs(vy) < bem.min_velocity {
        phi = atan2(vx, vy);
        at.residual = 0.0;
        at.a = 0.0;
        at.a_prime = 0.0;
        at.coefficients = polar_coefficients(element.polar, phi - theta);
        out.phi_bracket = 0.0;
        out.iterations = 0u;
        out.converged = 1u;
    } else {
        let s = section_new(element, theta, vx, vy);
        var start: WarmRoot;
        if warm {
            start = warm_inflow_angle(s, physical_phi(s, previous));
        }
        var root = start.root;
        if !start.found {
            root = solve_inflow_angle(s);
        }
        phi = physical_phi(s, root.phi);
        at = root.at;
        // The reflections keep |sin φ|; only the correction needs F.
        if (bem.flags & BEM_SKEWED_WAKE) != 0u {
            loss = loss_factor(s, abs(sin(root.phi)));
        }
        out.phi_bracket = root.bracket;
        out.iterations = root.iterations;
        out.converged = u32(root.converged);
    }
    // AeroDyn 15's induction limits.
    let qs_a = clamp(at.a, AXIAL_INDUCTION_RANGE[0], AXIAL_INDUCTION_RANGE[1]);
    let qs_a_prime = clamp(at.a_prime, TANGENTIAL_INDUCTION_RANGE[0], TANGENTIAL_INDUCTION_RANGE[1]);
    var a = qs_a;
    var a_prime = qs_a_prime;
    if (bem.flags & BEM_DYNAMIC_INFLOW) != 0u {
        let filtered_inductions = inflow_inductions(filtered, vx, vy, bem.min_velocity);
        a = filtered_inductions.x;
        a_prime = filtered_inductions.y;
    }
    if (bem.flags & BEM_SKEWED_WAKE) != 0u {
        a = skewed_induction(a, skew.x, element.r / bem.tip_radius, loss, skew.y);
    }
    var coef = at.coefficients;
    // As the CPU (src/model/bem.rs "Skewed wake", "Dynamic inflow"): inductions other than
    // the solve's set φ and the polar anew, the root shifted by the triangle's change (the
    // CPU says why).
    if a != qs_a || a_prime != qs_a_prime {
        let before = atan2(vx * (1.0 - qs_a), vy * (1.0 + qs_a_prime));
        phi += atan2(vx * (1.0 - a), vy * (1.0 + a_prime)) - before;
        coef = polar_coefficients(element.polar, phi - theta);
    }
    let ux = vx * (1.0 - a);
    let uy = vy * (1.0 + a_prime);
    let w = sqrt(ux * ux + uy * uy);
    // The induction solve keeps the static polar; the loads take HGM's at the final α and W.
    if (bem.flags & BEM_UNSTEADY_AIRFOIL) != 0u && has_unsteady_data(element.polar) {
        coef = hgm_coefficients(element.polar, foil, rigid_section(phi - theta, w, element.chord));
    }
    let sn = sin(phi);
    let c = cos(phi);
    let q = 0.5 * bem.air_density * w * w * element.chord;
    out.phi = phi;
    out.alpha = phi - theta;
    out.a = a;
    out.a_prime = a_prime;
    out.normal_force = q * (coef.cl * c + coef.cd * sn);
    out.tangential_force = q * (coef.cl * sn - coef.cd * c);
    out.relative_speed = w;
    out.residual = at.residual;
    return ElementSolve(out, qs_a, quasi_steady_induced(qs_a, qs_a_prime, vx, vy), 0.0);
}

// Body → inertial rotation matrix of the pose angles (columns: the rotated unit vectors).
fn rotation_matrix(angles: vec3<f32>) -> mat3x3<f32> {
    return mat3x3<f32>(
        rotate_body_to_inertial(angles, vec3<f32>(1.0, 0.0, 0.0)),
        rotate_body_to_inertial(angles, vec3<f32>(0.0, 1.0, 0.0)),
        rotate_body_to_inertial(angles, vec3<f32>(0.0, 0.0, 1.0)),
    );
}

// What every element of one realisation's rotor shares: body → inertial rotation and back,
// the shaft axis.
// Under BEM_SKEWED_WAKE also the skew angle χ₀ and the downwind azimuth ψ_dw.
struct RotorFrame {
    rot: mat3x3<f32>,
    to_body: mat3x3<f32>,
    xs: vec3<f32>,
    skew: f32,
    downwind: f32,
}

fn rotor_frame(input: BemInput) -> RotorFrame {
    let rot = rotation_matrix(input.pose.rotation.xyz);
    var frame = RotorFrame(rot, transpose(rot), shaft_axis(), 0.0, 0.0);
    if (bem.flags & BEM_SKEWED_WAKE) != 0u {
        // The relative wind at the apex (src/model/bem.rs `rotor_skew`), body axes.
        let arm = rot * bem.apex.xyz;
        let wind = free_stream(input.inflow, input.pose.translation.xyz + arm);
        let v = frame.to_body * (wind - input.velocity.xyz - cross(input.angular_velocity.xyz, arm));
        frame.skew = skew_angle(frame.xs, v);
        frame.downwind = downwind_azimuth(frame.xs, shaft_up(), v);
    }
    return frame;
}

// Axes of blade `blade` (0 = blade 1) of a realisation's rotor.
fn blade_axes_of(input: BemInput, blade: u32) -> BladeAxes {
    return blade_axes(input.rotor.azimuth + TWO_PI * f32(blade) / f32(bem.blades));
}

// Element `i` of the blade with `axes`: it sees the free stream at its own inertial position
// (`free_stream`, which the entry point defines: the sheared profile, or the field where the
// simulation kernel has one, src/model/wind.rs `FreeStream::velocity_at`) minus its
// velocity from platform motion and rotor rotation, at its deflected position with its
// deflection velocity in the relative wind (`deflection`: the flexible blades' aeroelastic
// coupling, src/model/bem.rs `rotor_loads_with_states`; zero for rigid blades). Returns its solution (warm-started from
// `previous` when `warm`, with the filter states `filtered` under BEM_DYNAMIC_INFLOW and the
// HGM states `foil` under BEM_UNSTEADY_AIRFOIL); its force over the element, body axes, is
// `element_force`.
fn element_load(input: BemInput, frame: RotorFrame, axes: BladeAxes, i: u32, previous: f32, warm: bool, filtered: InflowState, foil: HgmState, deflection: ElementDeflection) -> ElementSolve {
    let element = elements[i];
    let p = bem.apex.xyz + axes.span * element.r + deflection.offset;
    let arm = frame.rot * p;
    let wind = free_stream(input.inflow, input.pose.translation.xyz + arm);
    let disturbed = tower_disturbed_wind(input, frame, p, wind);
    let point_velocity = input.velocity.xyz + cross(input.angular_velocity.xyz, arm);
    let spin = cross(frame.xs, axes.span) * input.rotor.speed;
    let v_rel = frame.to_body * (disturbed - point_velocity) - spin * element.r - deflection.velocity;
    let vx = dot(v_rel, axes.normal);
    let vy = -dot(v_rel, axes.tangential);
    let skew = vec2<f32>(frame.skew, axes.azimuth - frame.downwind);
    var sol = solve_element(element, input.rotor.pitch, vx, vy, previous, warm, skew, filtered, foil);
    sol.normal_speed = dot(v_rel, frame.xs);
    return sol;
}

fn element_force(axes: BladeAxes, sol: ElementOutput, dr: f32) -> vec3<f32> {
    return (axes.normal * sol.normal_force + axes.tangential * sol.tangential_force) * dr;
}

// A rotor's loads and blade 1's aerodynamic root sums `Σ (r − h) dr F_n` and
// `Σ (r − h) dr F_t` (src/model/structural.rs `blade_root_moments`).
struct RotorLoads {
    out: BemOutput,
    root_normal: f32,
    root_tangential: f32,
    // `RotorSum`'s with FLEXIBLE_BLADES.
    modal: mat3x3<f32>,
    root_deflection: vec3<f32>,
}

// The sums over a share of a rotor's elements (`rotor_sum`): force and moment about the
// displaced PRP in body axes, thrust and torque about x_s, blade 1's root sums, Brent counts,
// and under BEM_DYNAMIC_INFLOW the sums of the solves' axial induction and of the normal
// speeds (τ₁'s disc averages, src/model/bem.rs `rotor_loads_with_states`).
// Every term is a plain sum, so shares add (`rotor_sum_add`) in any grouping.
struct RotorSum {
    force: vec3<f32>,
    moment: vec3<f32>,
    thrust: f32,
    torque: f32,
    root_normal: f32,
    root_tangential: f32,
    iterations: u32,
    solved: u32,
    not_converged: u32,
    disc_axial_induction: f32,
    disc_normal_speed: f32,
    // With FLEXIBLE_BLADES: column k blade k's modal aerodynamic forces
    // Σ_e dr s_m(e)·f_e (blade.wgsl `blade_generalised_forces`' Q_m), and blade 1's
    // Σ_e u_e × f_e dr of its deflected elements (src/cpu/mod.rs `flexible_root_moments`).
    modal: mat3x3<f32>,
    root_deflection: vec3<f32>,
}

fn rotor_sum_add(a: RotorSum, b: RotorSum) -> RotorSum {
    return RotorSum(
        a.force + b.force,
        a.moment + b.moment,
        a.thrust + b.thrust,
        a.torque + b.torque,
        a.root_normal + b.root_normal,
        a.root_tangential + b.root_tangential,
        a.iterations + b.iterations,
        a.solved + b.solved,
        a.not_converged + b.not_converged,
        a.disc_axial_induction + b.disc_axial_induction,
        a.disc_normal_speed + b.disc_normal_speed,
        a.modal + b.modal,
        a.root_deflection + b.root_deflection,
    );
}

// The share of the element loads of realisation `r`'s rotor that falls to lane `first` of
// `stride` lanes: elements k = first, first + stride, … of the blades × elements (blade
// k / elements, element k % elements; one lane of one takes them all). Each element's
// inflow angle goes to `bem_phi` (at `scratch_slot`, which the entry point lays out); with
// `warm`, the solve starts from the one there (`RotorLoads`' warm start on the CPU). Under
// BEM_DYNAMIC_INFLOW the loads use the filter's states at the RK4 stage that evaluates at
// x + h k_prev (dynamic_inflow.wgsl) and each element's W_qs goes to `aero`; under
// BEM_UNSTEADY_AIRFOIL they use the HGM states at that stage and each element's α and W go
// to `aero` (unsteady_airfoil.wgsl).
fn rotor_sum(input: BemInput, r: u32, warm: bool, first: u32, stride: u32, h: f32, blades: BladeStates) -> RotorSum {
    let frame = rotor_frame(input);
    let n = bem.blades * bem.elements;
    let dynamic = (bem.flags & BEM_DYNAMIC_INFLOW) != 0u;
    let unsteady = (bem.flags & BEM_UNSTEADY_AIRFOIL) != 0u;
    let flexible = FLEXIBLE_BLADES;
    var sum: RotorSum;
    for (var k = first; k < n; k += stride) {
        let blade = k / bem.elements;
        let i = k % bem.elements;
        let axes = blade_axes_of(input, blade);
        let slot = scratch_slot(r, k, n);
        var filtered: InflowState;
        if dynamic {
            filtered = inflow_stage_state(r, k, h, n);
        }
        var foil: HgmState;
        if unsteady {
            foil = hgm_state(aero_stage_state(r, k, BEM_UNSTEADY_AIRFOIL, h, n));
        }
        var shapes: mat3x3<f32>;
        var deflection: ElementDeflection;
        if flexible {
            shapes = element_shapes(blade_frame(axes, input.rotor.pitch), elements[i]);
            deflection = ElementDeflection(shapes * blades.q[blade], shapes * blades.rate[blade]);
        }
        let solve = element_load(input, frame, axes, i, bem_phi[slot], warm, filtered, foil, deflection);
        let sol = solve.out;
        bem_phi[slot] = sol.phi;
        if unsteady {
            // .z: the step's first W, which unsteady_airfoil.wgsl `airfoil_take_stage` keeps.
            let input = aero_slot(r, k, BEM_UNSTEADY_AIRFOIL, AERO_INPUT, n);
            aero[input] = vec4<f32>(sol.alpha, sol.relative_speed, aero[input].z, 0.0);
        }
        if dynamic {
            aero[aero_slot(r, k, BEM_DYNAMIC_INFLOW, AERO_INPUT, n)] = vec4<f32>(solve.quasi_steady_induced, 0.0, 0.0);
            sum.disc_axial_induction += solve.quasi_steady_a;
            sum.disc_normal_speed += solve.normal_speed;
        }
        let element = elements[i];
        let f = element_force(axes, sol, element.dr);
        let from_apex = axes.span * element.r + deflection.offset;
        let p = bem.apex.xyz + from_apex;
        sum.force += f;
        sum.moment += cross(p, f);
        sum.thrust += dot(f, frame.xs);
        sum.torque += dot(cross(from_apex, f), frame.xs);
        if flexible {
            sum.modal[blade] += transpose(shapes) * f;
            if blade == 0u {
                sum.root_deflection += cross(deflection.offset, f);
            }
        }
        if blade == 0u {
            let arm = (element.r - bem.hub_radius) * element.dr;
            sum.root_normal += arm * sol.normal_force;
            sum.root_tangential += arm * sol.tangential_force;
        }
        sum.iterations += sol.iterations;
        if sol.iterations > 0u {
            sum.solved += 1u;
        }
        sum.not_converged += 1u - sol.converged;
    }
    return sum;
}

// The rotor's loads from the sum over all its elements: the wrench turned to inertial axes.
fn rotor_total(input: BemInput, sum: RotorSum) -> RotorLoads {
    let rot = rotation_matrix(input.pose.rotation.xyz);
    var loads: RotorLoads;
    loads.out.force = vec4<f32>(rot * sum.force, 0.0);
    loads.out.moment = vec4<f32>(rot * sum.moment, 0.0);
    loads.out.thrust = sum.thrust;
    loads.out.torque = sum.torque;
    loads.out.power = sum.torque * input.rotor.speed;
    loads.out.iterations = sum.iterations;
    loads.out.solved = sum.solved;
    loads.out.not_converged = sum.not_converged;
    loads.root_normal = sum.root_normal;
    loads.root_tangential = sum.root_tangential;
    loads.modal = sum.modal;
    loads.root_deflection = sum.root_deflection;
    return loads;
}

// Aerodynamic loads of the rotor of realisation `r` in one invocation: the element forces
// summed into thrust and torque about x_s and into the wrench about the displaced PRP in
// inertial axes.
fn rotor_loads(input: BemInput, r: u32, warm: bool) -> RotorLoads {
    return rotor_total(input, rotor_sum(input, r, warm, 0u, 1u, 0.0, BladeStates()));
}
