// The flexible tower of the coupled model, f32: a function-by-function port of
// src/model/structure/tower.rs (its module docs have the kinematics and the equations: the
// assumed modes' generalised forces, the rotor on the deflected tower top, the coupling to the
// platform's six DOFs). `sim.tower` holds the host's matrices (src/gpu/layout.rs `TowerGpu`).
// Differences from the CPU: the nacelle frame's orientation reaches the BEM as Euler angles
// (BemInput's pose), taken back from R R(θ); the tower's rotation R(θ) is Rodrigues' formula.
// common.wgsl, bem.wgsl and rigid_body.wgsl are prepended by src/gpu/mod.rs.

// Σ_a v_a x_a over the four mode slots.
fn modes_sum(v: array<vec4<f32>, 4>, x: vec4<f32>) -> vec3<f32> {
    return v[0].xyz * x.x + v[1].xyz * x.y + v[2].xyz * x.z + v[3].xyz * x.w;
}

// The 4 x 4 matrix of columns `m` times x.
fn modes_mat(m: array<vec4<f32>, 4>, x: vec4<f32>) -> vec4<f32> {
    return m[0] * x.x + m[1] * x.y + m[2] * x.z + m[3] * x.w;
}

// The rotation by the vector θ (angle |θ| about θ/|θ|), Rodrigues' formula.
fn rotation_by(theta: vec3<f32>) -> mat3x3<f32> {
    let angle = length(theta);
    let k = cross_matrix(theta);
    if angle < 1e-12 {
        return mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0)) + k;
    }
    let a = sin(angle) / angle;
    let b = (1.0 - cos(angle)) / (angle * angle);
    return mat3x3<f32>(vec3<f32>(1.0, 0.0, 0.0), vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(0.0, 0.0, 1.0))
        + a * k + b * (k * k);
}

// Roll, pitch, yaw of R = Rz(yaw) Ry(pitch) Rx(roll) ([column][row] indexing).
fn euler_angles(r: mat3x3<f32>) -> vec3<f32> {
    return vec3<f32>(atan2(r[1][2], r[2][2]), asin(clamp(-r[0][2], -1.0, 1.0)), atan2(r[0][1], r[0][0]));
}

// The nacelle frame of state x (`FlexibleTower::nacelle_motion`): pose, velocity and angular
// velocity of the deflected tower top's rigid frame.
struct Nacelle {
    pose: PoseInput,
    rot: mat3x3<f32>,
    velocity: vec3<f32>,
    omega: vec3<f32>,
}

fn nacelle_of(x: StateGpu) -> Nacelle {
    let rot = rotation_matrix(x.angles.xyz);
    let tw = sim.tower;
    let top = tw.top.xyz;
    let t = modes_sum(tw.top_translation, x.tower);
    let theta = modes_sum(tw.top_rotation, x.tower);
    let t_dot = modes_sum(tw.top_translation, x.tower_rate);
    let theta_dot = modes_sum(tw.top_rotation, x.tower_rate);
    let turn = rotation_by(theta);
    let shift = rot * (t + top - turn * top);
    let nacelle_rot = rot * turn;
    return Nacelle(
        PoseInput(vec4<f32>(x.position.xyz + shift, 0.0), vec4<f32>(euler_angles(nacelle_rot), 0.0)),
        nacelle_rot,
        x.velocity.xyz + cross(x.omega.xyz, shift) + rot * (t_dot - cross(theta_dot, top)),
        x.omega.xyz + rot * theta_dot,
    );
}

// The generalised forces Q_a without stiffness and damping (`generalised_forces`): the
// rotor's wrench (about the PRP) at the deflected apex, the spinning parts' moment on the
// nacelle, gravity on S_a and the centripetal term; inertial inputs, platform rotation `rot`.
fn tower_forces(rotor: Wrench, shaft_moment: vec3<f32>, rot: mat3x3<f32>, omega: vec3<f32>, q: vec4<f32>) -> vec4<f32> {
    let tw = sim.tower;
    let to_body = transpose(rot);
    let force = to_body * rotor.force;
    let arm = bem.apex.xyz - tw.top.xyz;
    let apex = bem.apex.xyz + modes_sum(tw.top_translation, q);
    let moment = to_body * rotor.moment - cross(apex, force) - to_body * shaft_moment;
    let gravity = to_body * vec3<f32>(0.0, 0.0, -sim.gravity);
    let w = to_body * omega;
    let j = mat3_of(tw.rotor_inertia);
    var out: vec4<f32>;
    for (var a = 0u; a < 4u; a++) {
        let rotation = tw.top_rotation[a].xyz;
        let apex_shape = tw.top_translation[a].xyz + cross(rotation, arm);
        let p = mat3x3<f32>(tw.centripetal[3u * a].xyz, tw.centripetal[3u * a + 1u].xyz, tw.centripetal[3u * a + 2u].xyz);
        let trace = p[0][0] + p[1][1] + p[2][2];
        let centripetal = dot(w, p * w) - dot(w, w) * trace + dot(rotation, cross(w, j * w));
        out[a] = dot(force, apex_shape) + dot(moment, rotation)
            + dot(tw.first_moment[a].xyz, gravity) - centripetal;
    }
    return out;
}

// −K q − C q̇ (`restoring`).
fn tower_restoring(x: StateGpu) -> vec4<f32> {
    return -(modes_mat(sim.tower.stiffness, x.tower) + modes_mat(sim.tower.damping, x.tower_rate));
}

// The apex's displacement per modal values x, body axes (`apex_shape`).
fn tower_apex_shape(x: vec4<f32>) -> vec3<f32> {
    let tw = sim.tower;
    return modes_sum(tw.top_translation, x)
        + cross(modes_sum(tw.top_rotation, x), bem.apex.xyz - tw.top.xyz);
}

// The modal terms of a part's load on the body point `point` below it (`modal_correction`),
// body axes: -Σ S_a q''_a, -Σ (H_a - r x S_a) q''_a and (Σ S_a q_a) x g_b, the part's
// moments (first, angular).
fn modal_correction(
    first: array<vec4<f32>, 4>,
    angular: array<vec4<f32>, 4>,
    rot: mat3x3<f32>,
    point: vec3<f32>,
    q: vec4<f32>,
    accel: vec4<f32>,
) -> Wrench {
    let s = modes_sum(first, accel);
    let h = modes_sum(angular, accel);
    let gravity = transpose(rot) * vec3<f32>(0.0, 0.0, -sim.gravity);
    return Wrench(-s, -(h - cross(point, s)) + cross(modes_sum(first, q), gravity));
}

// The rigid topside's tower-base load's modal correction (`base_load_correction`).
fn tower_base_correction(rot: mat3x3<f32>, q: vec4<f32>, accel: vec4<f32>) -> Wrench {
    let tw = sim.tower;
    let base = vec3<f32>(0.0, 0.0, sim.tower_base_z);
    return modal_correction(tw.first_moment, tw.angular_moment, rot, base, q, accel);
}

// The rigid yaw-bearing load as YawBr*p (`yaw_bearing_load`): the RNA's modal terms, the
// moment about the deflected top, nacelle-frame axes.
fn yaw_bearing_load(rigid: Wrench, rot: mat3x3<f32>, q: vec4<f32>, accel: vec4<f32>) -> Wrench {
    let tw = sim.tower;
    let c = modal_correction(tw.rna_first_moment, tw.rna_angular_moment, rot, tw.top.xyz, q, accel);
    let t = modes_sum(tw.top_translation, q);
    let to_nacelle = transpose(rotation_by(modes_sum(tw.top_rotation, q)));
    let force = rigid.force + c.force;
    let moment = rigid.moment + c.moment - cross(t, force);
    return Wrench(to_nacelle * force, to_nacelle * moment);
}

// The system matrix [M6 C; C^T M_q] with C = [R S; R H] (`flexible_accelerations`); the
// rigid tower's block is the identity (sim.tower all zero, mass included).
fn system_matrix(platform: Mat6, rot: mat3x3<f32>) -> MatSys {
    let tw = sim.tower;
    var m: MatSys;
    for (var i = 0u; i < 6u; i++) {
        for (var j = 0u; j < 6u; j++) {
            m[i][j] = platform[i][j];
        }
    }
    for (var a = 0u; a < 4u; a++) {
        let s = rot * tw.first_moment[a].xyz;
        let h = rot * tw.angular_moment[a].xyz;
        for (var i = 0u; i < 3u; i++) {
            m[i][6u + a] = s[i];
            m[6u + a][i] = s[i];
            m[3u + i][6u + a] = h[i];
            m[6u + a][3u + i] = h[i];
        }
        for (var b = 0u; b < 4u; b++) {
            m[6u + a][6u + b] = tw.mass[b][a];
        }
        if tw.enabled == 0u {
            m[6u + a][6u + a] = 1.0;
        }
    }
    return m;
}
