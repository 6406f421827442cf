// Structural load channels of the rigid structure, f32: a port of src/model/structural.rs
// (its module docs have the frames and equations: ElastoDyn's blade frame, the rigid blade's
// gravity/inertial and centrifugal terms, Newton-Euler for the topside on the tower base).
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

// Load of the topside on the tower base (`tower_base_loads`), body axes, about the base
// point: F = F_aero + m (g - a_cg), M = M_aero,b + (r_cg - r_b) x m (g - a_cg) - I alpha
// - w x I w - w x h - J Omega' x_s.
fn tower_base_loads(
    aero: Wrench,
    rot: mat3x3<f32>,
    omega: vec3<f32>,
    acceleration: vec3<f32>,
    angular_acceleration: vec3<f32>,
    spin_momentum: vec3<f32>,
    spin_up: vec3<f32>,
) -> Wrench {
    let m = sim.topside;
    let rc = rot * m.cg.xyz;
    let rb = rot * vec3<f32>(0.0, 0.0, sim.tower_base_z);
    let a_cg = acceleration + cross(angular_acceleration, rc) + cross(omega, cross(omega, rc));
    let specific = m.mass * (vec3<f32>(0.0, 0.0, -sim.gravity) - a_cg);
    let inertia = rot * mat3_of(m.inertia) * transpose(rot);
    let force = aero.force + specific;
    let moment = aero.moment - cross(rb, aero.force) + cross(rc - rb, specific)
        - inertia * angular_acceleration
        - cross(omega, inertia * omega)
        - cross(omega, spin_momentum)
        - spin_up;
    let to_body = transpose(rot);
    return Wrench(to_body * force, to_body * moment);
}
