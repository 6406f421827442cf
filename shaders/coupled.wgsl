// The coupled floating wind turbine, f32: the port of src/model/coupled.rs `derivative` (the
// model paper §2.7, eq. 29-37; the module docs there have the state, the loads and the
// rotor-speed DOF). Every load model is called as on the CPU and in the same order: rotor
// (bem.wgsl), mooring (catenary.wgsl), Morison with waves (morison.wgsl, waves.wgsl),
// hydrostatics (hydrostatics.wgsl), OC3's additional loads, gravity and the rigid-body terms
// (rigid_body.wgsl), the flexible tower's (tower.wgsl). Differences from the CPU:
// - the rotor is never locked (the GPU runs ensembles; free decays run on the CPU);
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
        rotor_sum(input, r, true, first, stride, h),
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
    );
    return ev;
}
