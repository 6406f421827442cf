// Structural load channels of the rigid structure, f32: a port of src/model/structural.rs
// (its module docs have the frames and equations: ElastoDyn's blade frame, the rigid blade's
// gravity/inertial and centrifugal terms, Newton-Euler for the topside on the tower base and
// for the nacelle and rotor on the yaw bearing).
// Differences from the CPU: blade 1's aerodynamic sums Σ (r - h) dr F_n and Σ (r - h) dr F_t
// come from `rotor_loads` (shaders/bem.wgsl) instead of the stored element solutions.
// common.wgsl, bem.wgsl (blade axes, `bem`) and rigid_body.wgsl are prepended by
// src/gpu/mod.rs.

// Edgewise (x) and flapwise (y) root moments of blade 1 (`blade_root_moments`), N m;
// `specific_force` is gravity minus the apex acceleration in body axes.
fn blade_root_moments(input: BemInput, loads: RotorLoads, specific_force: vec3<f32>) -> vec2<f32> {
    let axes = blade_axes_of(input, 0u);
    let sb = sin(bem.precone);
    let cb = cos(bem.precone);
    let speed = input.rotor.speed;
    let inertial = sim.blade_first_moment * cross(axes.span, specific_force)
        - speed * speed * cb * sb
            * (bem.hub_radius * sim.blade_first_moment + sim.blade_second_moment) * axes.tangential;
    let st = sin(input.rotor.pitch);
    let ct = cos(input.rotor.pitch);
    let x_b = axes.normal * ct + axes.tangential * st;
    let y_b = axes.normal * st - axes.tangential * ct;
    let flap_n = loads.root_normal;
    let edge_t = loads.root_tangential;
    return vec2<f32>(
        edge_t * ct - flap_n * st + dot(inertial, x_b),
        flap_n * ct + edge_t * st + dot(inertial, y_b),
    );
}

// The rigid structure's loads on the tower (`tower_loads`), body axes: the topside's on the
// tower base (F = F_aero + m (g - a_cg), M = M_aero,b + (r_cg - r_b) x m (g - a_cg) - I alpha
// - w x I w - w x h - J Omega' x_s) and the nacelle and rotor's on the yaw bearing.
struct TowerLoads {
    base: Wrench,
    yaw_bearing: Wrench,
}

fn tower_loads(motion: PartMotion) -> TowerLoads {
    return TowerLoads(
        load_below(sim.topside, vec3<f32>(0.0, 0.0, sim.tower_base_z), motion),
        load_below(sim.rna, vec3<f32>(0.0, 0.0, sim.tower_top_z), motion),
    );
}

// What `load_below` needs of the evaluation: the rotor's wrench about the PRP, the platform's
// rotation, angular velocity and accelerations, the spin's momentum and spin-up.
struct PartMotion {
    aero: Wrench,
    rot: mat3x3<f32>,
    omega: vec3<f32>,
    acceleration: vec3<f32>,
    angular_acceleration: vec3<f32>,
    spin_momentum: vec3<f32>,
    spin_up: vec3<f32>,
}

// Newton-Euler for the rigid part `m` carrying the rotor: its load on the body point `point`
// below it (`load_below`), body axes.
fn load_below(m: MassGpu, point: vec3<f32>, p: PartMotion) -> Wrench {
    let rc = p.rot * m.cg.xyz;
    let rb = p.rot * point;
    let a_cg = p.acceleration + cross(p.angular_acceleration, rc) + cross(p.omega, cross(p.omega, rc));
    let specific = m.mass * (vec3<f32>(0.0, 0.0, -sim.gravity) - a_cg);
    let inertia = p.rot * mat3_of(m.inertia) * transpose(p.rot);
    let force = p.aero.force + specific;
    let moment = p.aero.moment - cross(rb, p.aero.force) + cross(rc - rb, specific)
        - inertia * p.angular_acceleration
        - cross(p.omega, inertia * p.omega)
        - cross(p.omega, p.spin_momentum)
        - p.spin_up;
    let to_body = transpose(p.rot);
    return Wrench(to_body * force, to_body * moment);
}
