// The flexible blades of the coupled model, f32: a function-by-function port of
// src/model/structure/blade.rs (its module docs have the kinematics and the equations: ElastoDyn's
// flap 1, flap 2 and edge 1 assumed modes of each blade, Jonkman 2007, NREL/TP-500-41958, by
// Kane's method with the partial velocities of the undeflected geometry). The host's data are
// a `BladesGpu` (src/gpu/layout.rs; `sim.blades` in the simulation kernel, passed in as `b`)
// and each element's twisted shapes (`BladeElementGpu::shapes`). Nothing here reads `sim`, so
// the standalone BEM kernel, which has no `sim`, takes this file too (bem.wgsl's `rotor_sum`
// uses the element functions). common.wgsl and bem.wgsl (`bem`, `BladeAxes`) are prepended by
// src/gpu/mod.rs.

// The blade's body-frame axes (`BladeFrame`): x_b out of the chord plane and y_b toward the
// trailing edge, turned with the collective pitch θ, z_b the span.
struct BladeFrame {
    x: vec3<f32>,
    y: vec3<f32>,
    z: vec3<f32>,
}

// The frame of the blade with `axes` (bem.wgsl `blade_axes_of`) at pitch `pitch` (`BladeFrame::new`).
fn blade_frame(axes: BladeAxes, pitch: f32) -> BladeFrame {
    let s = sin(pitch);
    let c = cos(pitch);
    return BladeFrame(axes.normal * c + axes.tangential * s, axes.normal * s - axes.tangential * c, axes.span);
}

// Φ x_b + Ψ y_b of a (Φ, Ψ) pair (`BladeFrame::vector`).
fn frame_vector(f: BladeFrame, p: vec2<f32>) -> vec3<f32> {
    return f.x * p.x + f.y * p.y;
}

// The element's mode shapes s_m = Φ_m x_b + Ψ_m y_b in body axes, column m: its deflection
// is `s q` for modal values q (`element_deflections`), its share of the modal forces
// `sᵀ f dr` (`generalised_forces`' aerodynamic sum).
fn element_shapes(f: BladeFrame, e: BladeElementGpu) -> mat3x3<f32> {
    let a = e.shapes[0];
    let b = e.shapes[1];
    return mat3x3<f32>(frame_vector(f, a.xy), frame_vector(f, a.zw), frame_vector(f, b.xy));
}

// A 3 x 3 matrix of its columns.
fn columns3(c: array<vec4<f32>, 3>) -> mat3x3<f32> {
    return mat3x3<f32>(c[0].xyz, c[1].xyz, c[2].xyz);
}

// Σ_m p_m x_m of per-mode pairs `p` (`pair_sum`).
fn pair_sum(p: array<vec4<f32>, 3>, x: vec3<f32>) -> vec2<f32> {
    return p[0].xy * x.x + p[1].xy * x.y + p[2].xy * x.z;
}

// S_m of a blade in frame `f`, column m (`first_moments`).
fn blade_first_moments(b: BladesGpu, f: BladeFrame) -> mat3x3<f32> {
    return mat3x3<f32>(frame_vector(f, b.first[0].xy), frame_vector(f, b.first[1].xy), frame_vector(f, b.first[2].xy));
}

// H_m about the PRP of a blade in frame `f`, the apex at `apex`, column m (`angular_moments`).
fn blade_angular_moments(b: BladesGpu, f: BladeFrame, apex: vec3<f32>) -> mat3x3<f32> {
    var h: mat3x3<f32>;
    for (var m = 0u; m < BLADE_MODES; m++) {
        let r = b.moment[m].xy;
        h[m] = cross(apex, frame_vector(f, b.first[m].xy)) + cross(f.z, f.x) * r.x + cross(f.z, f.y) * r.y;
    }
    return h;
}

// G_m = Σ m s_m·(x_s × ρ), the coupling to the rotor's spin (`spin_coupling`).
fn blade_spin_coupling(b: BladesGpu, f: BladeFrame) -> vec3<f32> {
    let arm = cross(b.shaft.xyz, f.z);
    return vec3<f32>(
        dot(frame_vector(f, b.moment[0].xy), arm),
        dot(frame_vector(f, b.moment[1].xy), arm),
        dot(frame_vector(f, b.moment[2].xy), arm),
    );
}

// K* = K + Ω² (K_c − M_⊥) + (g_b·z_b) K_g at rotor speed `speed`, specific gravity `gravity`
// (body axes; `effective_stiffness`).
fn blade_effective_stiffness(b: BladesGpu, f: BladeFrame, speed: f32, gravity: vec3<f32>) -> mat3x3<f32> {
    let shaft = b.shaft.xyz;
    let a = dot(f.x, shaft);
    let c = dot(f.y, shaft);
    let pp = mat3x3<f32>(b.products[0].xyz, b.products[1].xyz, b.products[2].xyz);
    let ps = mat3x3<f32>(b.products[3].xyz, b.products[4].xyz, b.products[5].xyz);
    let ss = mat3x3<f32>(b.products[6].xyz, b.products[7].xyz, b.products[8].xyz);
    let along = pp * (a * a) + (ps + transpose(ps)) * (a * c) + ss * (c * c);
    let perpendicular = pp + ss - along;
    return columns3(b.stiffness) + (columns3(b.centrifugal) - perpendicular) * (speed * speed)
        + columns3(b.gravity_axial) * dot(gravity, f.z);
}

// Q_m − C q̇ − K* q of one blade (`generalised_forces`): `aero` its modal aerodynamic forces
// Σ_e dr s_m(e)·f_e (bem.wgsl `rotor_sum`'s `modal`), q and q̇ its coordinates and rates.
fn blade_generalised_forces(b: BladesGpu, f: BladeFrame, gravity: vec3<f32>, speed: f32, aero: vec3<f32>, q: vec3<f32>, rate: vec3<f32>) -> vec3<f32> {
    let shaft = b.shaft.xyz;
    let restoring = -(blade_effective_stiffness(b, f, speed, gravity) * q + columns3(b.damping) * rate);
    var out: vec3<f32>;
    for (var m = 0u; m < BLADE_MODES; m++) {
        let first = frame_vector(f, b.first[m].xy);
        let radial = frame_vector(f, b.moment[m].xy);
        let centripetal = -dot(f.z, shaft) * dot(radial, shaft);
        out[m] = aero[m] + dot(first, gravity) + speed * speed * centripetal + restoring[m];
    }
    return out;
}

// The tip deflection (out of plane, in plane) in the coned frame at pitch `pitch`
// (`tip_deflection`: ElastoDyn's OoPDefl, IPDefl).
fn blade_tip_deflection(b: BladesGpu, q: vec3<f32>, pitch: f32) -> vec2<f32> {
    let p = pair_sum(b.tip, q);
    let s = sin(pitch);
    let c = cos(pitch);
    return vec2<f32>(p.x * c + p.y * s, -p.x * s + p.y * c);
}

// The modal terms of a blade's root moment about the root, body axes (`root_moment`): the
// modal inertia, the deflected masses under the specific force `specific` and their
// centrifugal load at rotor speed `speed`.
fn blade_root_moment(b: BladesGpu, f: BladeFrame, speed: f32, specific: vec3<f32>, q: vec3<f32>, accel: vec3<f32>) -> vec3<f32> {
    let h = bem.hub_radius;
    let shaft = b.shaft.xyz;
    let sa = frame_vector(f, pair_sum(b.first, accel));
    let ra = frame_vector(f, pair_sum(b.moment, accel));
    let su = frame_vector(f, pair_sum(b.first, q));
    let ru = frame_vector(f, pair_sum(b.moment, q));
    let z = f.z;
    let arm = ru - su * h;
    let centrifugal = cross(ru, z) - cross(ru, shaft) * dot(z, shaft) + cross(z, arm)
        - cross(z, shaft) * dot(arm, shaft);
    return -cross(z, ra - sa * h) + cross(su, specific) + centrifugal * (speed * speed);
}

// The blades' modal coordinates and rates of an evaluated state, column k blade k's (flap 1,
// flap 2, edge 1): what the rotor's loads need of them (bem.wgsl `rotor_sum`).
struct BladeStates {
    q: mat3x3<f32>,
    rate: mat3x3<f32>,
}

fn blade_states(x: StateGpu) -> BladeStates {
    return BladeStates(
        mat3x3<f32>(x.blade[0].xyz, x.blade[1].xyz, x.blade[2].xyz),
        mat3x3<f32>(x.blade_rate[0].xyz, x.blade_rate[1].xyz, x.blade_rate[2].xyz),
    );
}

// A blade element's elastic displacement from its undeflected position and its velocity
// relative to the rotor's frame, body axes (src/model/bem.rs `ElementDeflection`; zero for
// rigid blades).
struct ElementDeflection {
    offset: vec3<f32>,
    velocity: vec3<f32>,
}
