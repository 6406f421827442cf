// The coupled floating wind turbine, f32: the port of src/model/coupled.rs `derivative` (the
// model paper §2.7, eq. 29-37; the module docs there have the state, the loads and the
// rotor-speed DOF). Every load model is called as on the CPU and in the same order: rotor
// (bem.wgsl), mooring (catenary.wgsl), Morison with waves (morison.wgsl, waves.wgsl),
// hydrostatics (hydrostatics.wgsl), OC3's additional loads, gravity and the rigid-body terms
// (rigid_body.wgsl), the flexible tower's (tower.wgsl), the flexible blades' (blade.wgsl: with
// them on, one 20 x 20 solve over the platform, the tower, the blades and the rotor's spin,
// `spin_system`, as the CPU's `blade_accelerations`; with them off the 10 x 10 Cholesky
// solve, unchanged). Differences from the CPU:
// - the rotor is never locked (the GPU runs ensembles; free decays run on the CPU), so the
//   blades' solve always has the spin's row, and it is Gaussian elimination with partial
//   pivoting whether the tower is flexible (the CPU's LU) or not (the CPU's Cholesky);
// - time comes twice: `time` (step · τ + remainder, τ = dt/2) for the wave phases, `t` in f32
//   seconds for the wind record (its error, ulp(t) times the wind's slope, is below 1e-4 m/s).
// The simulation parameters are in the model group.

@group(MODEL_GROUP) @binding(SIM_BINDING) var<uniform> sim: SimParams;

// What the controller holds over a step: generator torque (N m) and collective pitch (rad).
struct Commands {
    torque: f32,
    pitch: f32,
}

// One evaluation: the state derivative and what the output channels need of it.
struct Derivative {
    dx: StateGpu,
    rotor: RotorLoads,
    acceleration: vec3<f32>,
    angular_acceleration: vec3<f32>,
    tower_acceleration: vec4<f32>,
    // Column k blade k's modal accelerations (zero for rigid blades).
    blade_acceleration: mat3x3<f32>,
    rotor_acceleration: f32,
    generator_acceleration: f32,
    hub_speed: f32,
    // SIM_CAUSE_NONE, SIM_CAUSE_MOORING (value: line) or SIM_CAUSE_SINGULAR.
    cause: u32,
    cause_value: f32,
}

fn pose_of(x: StateGpu) -> PoseInput {
    return PoseInput(vec4<f32>(x.position.xyz, 0.0), vec4<f32>(x.angles.xyz, 0.0));
}

// The nacelle frame's rotation of `input` (bem_input's), given the platform's `rot`: the
// platform's own for a rigid tower, without recomputing it from the angles.
fn nacelle_rotation(input: BemInput, rot: mat3x3<f32>) -> mat3x3<f32> {
    if sim.tower.enabled == 0u {
        return rot;
    }
    return rotation_matrix(input.pose.rotation.xyz);
}

// The rotor's input: it moves with the nacelle frame (the platform's, for a rigid tower).
// It samples realisation r's wind at t (s): its field, or the profile of its hub speed.
fn bem_input(r: u32, t: f32, x: StateGpu, cmd: Commands) -> BemInput {
    let rotor = RotorStateGpu(x.azimuth, x.speed, cmd.pitch, 0u);
    let inflow = InflowGpu(hub_wind(r, t).x, sim.shear_exponent, bem.apex.z, field_of(r), t, 0u, 0u, 0u);
    if sim.tower.enabled == 0u {
        return BemInput(pose_of(x), x.velocity, x.omega, rotor, inflow);
    }
    let n = nacelle_of(x);
    return BemInput(n.pose, vec4<f32>(n.velocity, 0.0), vec4<f32>(n.omega, 0.0), rotor, inflow);
}

// OC3's F_i = -B_i q'_i - C_i q_i (`additional_loads`).
fn additional_loads(q: array<f32, 6>, qdot: array<f32, 6>) -> Wrench {
    var f: array<f32, 6>;
    for (var i = 0u; i < 6u; i++) {
        f[i] = -sim.damping[i / 4u][i % 4u] * qdot[i] - sim.stiffness[i / 4u][i % 4u] * q[i];
    }
    return Wrench(vec3<f32>(f[0], f[1], f[2]), vec3<f32>(f[3], f[4], f[5]));
}

// The loads whose models loop over parts of the turbine — blade elements, mooring lines,
// Morison strips — as sums over the share of one lane (`partial_loads`); shares add
// (`loads_add`), and `derivative` takes the total. One invocation per realisation takes
// every part itself (first 0, stride 1); a workgroup per realisation spreads them over its
// lanes and adds the shares in workgroup memory (kernels/simulate_workgroup.wgsl).
struct Loads {
    rotor: RotorSum,
    mooring: MooringSum,
    morison: MorisonSum,
}

fn loads_add(a: Loads, b: Loads) -> Loads {
    return Loads(
        rotor_sum_add(a.rotor, b.rotor),
        mooring_sum_add(a.mooring, b.mooring),
        morison_sum_add(a.morison, b.morison),
    );
}

fn morison_input(x: StateGpu, time: Time) -> MorisonInput {
    return MorisonInput(pose_of(x), x.velocity, x.omega, time.step, time.remainder, 0u, 0u);
}

// Lane `first` of `stride`'s share of the rotor, mooring and Morison loads of realisation r
// at state x, time (time, t), under `cmd`, in the CPU's order; the aerodynamic states at
// x + h k_prev (`rotor_sum`).
fn partial_loads(r: u32, time: Time, t: f32, x: StateGpu, cmd: Commands, first: u32, stride: u32, h: f32) -> Loads {
    let input = bem_input(r, t, x, cmd);
    return Loads(
        rotor_sum(input, r, true, first, stride, h, blade_states(x)),
        mooring_sum(r, pose_of(x), true, first, stride),
        morison_sum(morison_frame(morison_input(x, time), r), first, stride),
    );
}

// The time derivative of realisation r's state x at time (time, t) under `cmd`, given the
// total of its `partial_loads`.
fn derivative(r: u32, time: Time, t: f32, x: StateGpu, cmd: Commands, parts: Loads) -> Derivative {
    var ev: Derivative;
    let rot = rotation_matrix(x.angles.xyz);
    let omega = x.omega.xyz;
    let input = bem_input(r, t, x, cmd);
    ev.hub_speed = input.inflow.hub_speed;
    if !rotor_in_field_window(input) {
        ev.cause = SIM_CAUSE_FIELD_WINDOW;
        ev.cause_value = t;
        return ev;
    }
    ev.rotor = rotor_total(input, parts.rotor);
    // rotor_total gives the moment about the nacelle frame's origin: move it to the PRP.
    let arm = input.pose.translation.xyz - x.position.xyz;
    ev.rotor.out.moment += vec4<f32>(cross(arm, ev.rotor.out.force.xyz), 0.0);
    let moored = parts.mooring;
    if moored.failed < mooring.lines {
        ev.cause = SIM_CAUSE_MOORING;
        ev.cause_value = f32(moored.failed);
        return ev;
    }
    let hydro = morison_output(parts.morison, morison_frame(morison_input(x, time), r));
    let euler = euler_rates(x.angles.xyz, omega);
    if !euler.ok {
        ev.cause = SIM_CAUSE_SINGULAR;
        return ev;
    }
    let q = array<f32, 6>(
        x.position.x, x.position.y, x.position.z, x.angles.x, x.angles.y, x.angles.z,
    );
    let qdot = array<f32, 6>(
        x.velocity.x, x.velocity.y, x.velocity.z, euler.rates.x, euler.rates.y, euler.rates.z,
    );

    let shaft_acc = shaft_accelerations(x, ev.rotor.out.torque, cmd.torque);
    ev.rotor_acceleration = shaft_acc.rotor;
    ev.generator_acceleration = shaft_acc.generator;
    let nacelle_rot = nacelle_rotation(input, rot);
    let shaft = nacelle_rot * shaft_axis();
    let spin = spin_about_shaft(x, shaft_acc);
    var gyroscopic = vec3<f32>(0.0);
    if sim.gyroscopic != 0u {
        gyroscopic = cross(input.angular_velocity.xyz, shaft * spin.x);
    }
    let buoyant = buoyancy(x.position.xyz, x.angles.xyz);
    var loads = Wrench(ev.rotor.out.force.xyz, ev.rotor.out.moment.xyz);
    loads = wrench_add(loads, Wrench(moored.force, moored.moment));
    loads = wrench_add(loads, Wrench(hydro.force.xyz, hydro.moment.xyz));
    loads = wrench_add(loads, Wrench(buoyant.force, buoyant.moment));
    loads = wrench_add(loads, additional_loads(q, qdot));
    loads = wrench_add(loads, weight(sim.structure, rot, sim.gravity));
    let inertial = velocity_terms(sim.structure, rot, omega);
    loads.force -= inertial.force;
    loads.moment -= inertial.moment + gyroscopic + shaft * spin.y;
    var mass = mass_matrix(sim.structure, rot);
    var k = 0u;
    for (var i = 0u; i < 6u; i++) {
        for (var j = i; j < 6u; j++) {
            mass[i][j] += hydro.added_mass[k];
            if j != i {
                mass[j][i] += hydro.added_mass[k];
            }
            k += 1u;
        }
    }
    var modal = vec4<f32>(0.0);
    if sim.tower.enabled != 0u {
        let shift = rot * modes_sum(sim.tower.first_moment, x.tower);
        loads.moment += cross(shift, vec3<f32>(0.0, 0.0, -sim.gravity));
        let rotor = Wrench(ev.rotor.out.force.xyz, ev.rotor.out.moment.xyz);
        let shaft_moment = gyroscopic + shaft * spin.y;
        modal = tower_forces(rotor, shaft_moment, rot, omega, x.tower) + tower_restoring(x);
    }
    if sim.blades.enabled != 0u {
        let terms = blade_terms(input, rot, x, ev.rotor.modal);
        loads.moment += cross(rot * terms.shift, vec3<f32>(0.0, 0.0, -sim.gravity));
        // The spin equation `J Ω̇ = torque` of `shaft_accelerations`, now with the edges'
        // inertia on it; the platform keeps that solve's spin-up moment (as the CPU).
        let inertia = select(sim.shaft_inertia, sim.rotor_inertia, sim.torsion != 0u);
        var b: array<f32, SPIN_DOFS>;
        let f = array<f32, SYSTEM_DOFS>(
            loads.force.x, loads.force.y, loads.force.z,
            loads.moment.x, loads.moment.y, loads.moment.z,
            modal.x, modal.y, modal.z, modal.w,
        );
        for (var i = 0u; i < SYSTEM_DOFS; i++) {
            b[i] = f[i];
        }
        for (var i = 0u; i < BLADE_COORDINATES; i++) {
            b[SYSTEM_DOFS + i] = terms.forces[i / BLADE_MODES][i % BLADE_MODES];
        }
        b[FLEXIBLE_DOFS] = inertia * ev.rotor_acceleration;
        let solved = lu_solve(spin_system(system_matrix(mass, rot), rot, terms, inertia), b);
        if !solved.ok {
            ev.cause = SIM_CAUSE_SINGULAR;
            return ev;
        }
        let a = solved.x;
        ev.acceleration = vec3<f32>(a[0], a[1], a[2]);
        ev.angular_acceleration = vec3<f32>(a[3], a[4], a[5]);
        ev.tower_acceleration = vec4<f32>(a[6], a[7], a[8], a[9]);
        for (var i = 0u; i < BLADE_COORDINATES; i++) {
            ev.blade_acceleration[i / BLADE_MODES][i % BLADE_MODES] = a[SYSTEM_DOFS + i];
        }
        ev.rotor_acceleration = a[FLEXIBLE_DOFS];
    } else {
        let b = array<f32, SYSTEM_DOFS>(
            loads.force.x, loads.force.y, loads.force.z,
            loads.moment.x, loads.moment.y, loads.moment.z,
            modal.x, modal.y, modal.z, modal.w,
        );
        let solved = cholesky_solve(system_matrix(mass, rot), b);
        if !solved.ok {
            ev.cause = SIM_CAUSE_SINGULAR;
            return ev;
        }
        let a = solved.x;
        ev.acceleration = vec3<f32>(a[0], a[1], a[2]);
        ev.angular_acceleration = vec3<f32>(a[3], a[4], a[5]);
        ev.tower_acceleration = vec4<f32>(a[6], a[7], a[8], a[9]);
    }
    let q_dot = blade_states(x).rate;
    let q_ddot = ev.blade_acceleration;
    ev.dx = StateGpu(
        x.velocity,
        vec4<f32>(euler.rates, 0.0),
        vec4<f32>(ev.acceleration, 0.0),
        vec4<f32>(ev.angular_acceleration, 0.0),
        x.speed,
        ev.rotor_acceleration,
        x.twist_rate,
        ev.rotor_acceleration - ev.generator_acceleration,
        x.tower_rate,
        ev.tower_acceleration,
        array<vec4<f32>, 3>(vec4<f32>(q_dot[0], 0.0), vec4<f32>(q_dot[1], 0.0), vec4<f32>(q_dot[2], 0.0)),
        array<vec4<f32>, 3>(vec4<f32>(q_ddot[0], 0.0), vec4<f32>(q_ddot[1], 0.0), vec4<f32>(q_ddot[2], 0.0)),
    );
    return ev;
}

// The blades' terms of one evaluation (src/model/coupled.rs `BladeTerms`), body axes: per
// blade k the columns S_m, H_m (about the PRP), G_m and Q_m − C q̇ − K* q, and Σ S_m q_m.
struct BladeTerms {
    first: array<mat3x3<f32>, 3>,
    angular: array<mat3x3<f32>, 3>,
    spin: mat3x3<f32>,
    forces: mat3x3<f32>,
    shift: vec3<f32>,
}

// `BladeTerms::new` at state x with the rotor of `input` (its azimuth, speed and pitch), the
// platform's rotation `rot` and the rotor sums' modal aerodynamic forces `aero`.
fn blade_terms(input: BemInput, rot: mat3x3<f32>, x: StateGpu, aero: mat3x3<f32>) -> BladeTerms {
    let b = sim.blades;
    let gravity = transpose(rot) * vec3<f32>(0.0, 0.0, -sim.gravity);
    let states = blade_states(x);
    var t: BladeTerms;
    for (var k = 0u; k < b.num_blades; k++) {
        let f = blade_frame(blade_axes_of(input, k), input.rotor.pitch);
        t.first[k] = blade_first_moments(b, f);
        t.angular[k] = blade_angular_moments(b, f, bem.apex.xyz);
        t.spin[k] = blade_spin_coupling(b, f);
        t.forces[k] = blade_generalised_forces(b, f, gravity, x.speed, aero[k], states.q[k], states.rate[k]);
        t.shift += t.first[k] * states.q[k];
    }
    return t;
}

alias MatSpin = array<array<f32, SPIN_DOFS>, SPIN_DOFS>;

// The mass matrix over the platform, the tower, the blades and the rotor's spin
// (src/model/coupled.rs `flexible_mass` bordered as `blade_accelerations`): `inner` the
// 10 x 10 `system_matrix`, the blades' block M, their coupling [R S; R H] to the platform and
// t_a·S + ω_a·(H − top × S) to the tower (ω_a without its part about the shaft), the spin row
// [0 … G … J] with the tower top's turn about the shaft w_a = x_s·ω_a in the spin's and the
// blades' rows (not symmetric: solved by `lu_solve`); the slots beyond the rotor's blades
// are the identity's.
fn spin_system(inner: MatSys, rot: mat3x3<f32>, t: BladeTerms, inertia: f32) -> MatSpin {
    let b = sim.blades;
    let tw = sim.tower;
    let shaft = b.shaft.xyz;
    var m: MatSpin;
    for (var i = 0u; i < SPIN_DOFS; i++) {
        m[i][i] = 1.0;
    }
    for (var i = 0u; i < SYSTEM_DOFS; i++) {
        for (var j = 0u; j < SYSTEM_DOFS; j++) {
            m[i][j] = inner[i][j];
        }
    }
    m[FLEXIBLE_DOFS][FLEXIBLE_DOFS] = inertia;
    for (var k = 0u; k < b.num_blades; k++) {
        let at = SYSTEM_DOFS + BLADE_MODES * k;
        for (var i = 0u; i < BLADE_MODES; i++) {
            for (var j = 0u; j < BLADE_MODES; j++) {
                m[at + i][at + j] = b.mass[j][i];
            }
        }
        for (var n = 0u; n < BLADE_MODES; n++) {
            let s = t.first[k][n];
            let h = t.angular[k][n];
            let rs = rot * s;
            let rh = rot * h;
            let c = at + n;
            for (var i = 0u; i < 3u; i++) {
                m[i][c] = rs[i];
                m[c][i] = rs[i];
                m[3u + i][c] = rh[i];
                m[c][3u + i] = rh[i];
            }
            if tw.enabled != 0u {
                for (var a = 0u; a < 4u; a++) {
                    let w = tw.top_rotation[a].xyz - shaft * dot(shaft, tw.top_rotation[a].xyz);
                    let v = dot(tw.top_translation[a].xyz, s) + dot(w, h - cross(tw.top.xyz, s));
                    m[6u + a][c] = v;
                    m[c][6u + a] = v;
                }
            }
            m[c][FLEXIBLE_DOFS] = t.spin[k][n];
            m[FLEXIBLE_DOFS][c] = t.spin[k][n];
        }
    }
    if tw.enabled != 0u {
        for (var a = 0u; a < 4u; a++) {
            let w = dot(shaft, tw.top_rotation[a].xyz);
            m[FLEXIBLE_DOFS][6u + a] = inertia * w;
            for (var k = 0u; k < b.num_blades; k++) {
                for (var n = 0u; n < BLADE_MODES; n++) {
                    m[SYSTEM_DOFS + BLADE_MODES * k + n][6u + a] += t.spin[k][n] * w;
                }
            }
        }
    }
    return m;
}

struct SpinSolution {
    x: array<f32, SPIN_DOFS>,
    ok: bool,
}

// m x = b by Gaussian elimination with partial pivoting (the CPU's LU, nalgebra `lu`); not
// ok when a pivot is zero.
fn lu_solve(m_in: MatSpin, b_in: array<f32, SPIN_DOFS>) -> SpinSolution {
    var m = m_in;
    var b = b_in;
    var ok = true;
    for (var k = 0u; k < SPIN_DOFS; k++) {
        var p = k;
        for (var i = k + 1u; i < SPIN_DOFS; i++) {
            if abs(m[i][k]) > abs(m[p][k]) {
                p = i;
            }
        }
        let row = m[k];
        m[k] = m[p];
        m[p] = row;
        let v = b[k];
        b[k] = b[p];
        b[p] = v;
        let pivot = m[k][k];
        ok = ok && abs(pivot) > 0.0;
        let inverse = 1.0 / select(1.0, pivot, pivot != 0.0);
        for (var i = k + 1u; i < SPIN_DOFS; i++) {
            let factor = m[i][k] * inverse;
            for (var j = k; j < SPIN_DOFS; j++) {
                m[i][j] -= factor * m[k][j];
            }
            b[i] -= factor * b[k];
        }
    }
    var x: array<f32, SPIN_DOFS>;
    for (var n = 0u; n < SPIN_DOFS; n++) {
        let i = SPIN_DOFS - 1u - n;
        var s = b[i];
        for (var j = i + 1u; j < SPIN_DOFS; j++) {
            s -= m[i][j] * x[j];
        }
        x[i] = s / select(1.0, m[i][i], m[i][i] != 0.0);
    }
    return SpinSolution(x, ok);
}
