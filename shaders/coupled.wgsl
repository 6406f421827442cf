// The coupled floating wind turbine, f32: the port of src/model/coupled.rs `derivative` (the
// model paper §2.7, eq. 29-37; the module docs there have the state, the loads and the
// rotor-speed DOF). Every load model is called as on the CPU and in the same order: rotor
// (bem.wgsl), mooring (catenary.wgsl), Morison with waves (morison.wgsl, waves.wgsl),
// hydrostatics (hydrostatics.wgsl), OC3's additional loads, gravity and the rigid-body terms
// (rigid_body.wgsl), the flexible tower's (tower.wgsl), the flexible blades' (blade.wgsl: with
// them on, the platform, the tower, the blades and the rotor's spin solved together,
// `blade_solve`, as the CPU's `blade_accelerations`; with them off the 10 x 10 Cholesky
// solve, unchanged). Differences from the CPU:
// - the rotor is never locked (the GPU runs ensembles; free decays run on the CPU), so the
//   blades' solve always has the spin's row; it eliminates the blades and the spin before a
//   10 x 10 Cholesky solve (`blade_solve`) where the CPU solves the 20 x 20 system whole;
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
    var terms: BladeTerms;
    if FLEXIBLE_BLADES {
        terms = blade_terms(input, rot, x, ev.rotor.modal);
        loads.moment += cross(rot * terms.shift, vec3<f32>(0.0, 0.0, -sim.gravity));
    }
    let b = array<f32, SYSTEM_DOFS>(
        loads.force.x, loads.force.y, loads.force.z,
        loads.moment.x, loads.moment.y, loads.moment.z,
        modal.x, modal.y, modal.z, modal.w,
    );
    var solved: Solution;
    if FLEXIBLE_BLADES {
        // The spin equation `J Ω̇ = torque` of `shaft_accelerations`, now with the edges'
        // inertia on it; the platform keeps that solve's spin-up moment (as the CPU).
        let inertia = select(sim.shaft_inertia, sim.rotor_inertia, sim.torsion != 0u);
        let flexible = blade_solve(system_matrix(mass, rot), b, rot, terms, inertia, inertia * ev.rotor_acceleration);
        solved = flexible.solution;
        ev.blade_acceleration = flexible.blades;
        ev.rotor_acceleration = flexible.spin;
    } else {
        solved = cholesky_solve(system_matrix(mass, rot), b);
    }
    if !solved.ok {
        ev.cause = SIM_CAUSE_SINGULAR;
        return ev;
    }
    let a = solved.x;
    ev.acceleration = vec3<f32>(a[0], a[1], a[2]);
    ev.angular_acceleration = vec3<f32>(a[3], a[4], a[5]);
    ev.tower_acceleration = vec4<f32>(a[6], a[7], a[8], a[9]);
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

// What `blade_solve` gives: the platform's and the tower's accelerations (as
// `cholesky_solve`'s), the blades' (column k blade k's) and the rotor's spin acceleration.
struct BladeSolution {
    solution: Solution,
    blades: mat3x3<f32>,
    spin: f32,
}

// Blade k's coupling to the platform and the tower, column n mode n's (rows 0..10 of the CPU's
// `flexible_mass` in the blade's column): [R S_n; R H_n; t_a·S_n + ω_a·(H_n − top × S_n)], ω_a
// without its part about the shaft (zero rows for a rigid tower).
fn blade_coupling(rot: mat3x3<f32>, t: BladeTerms, k: u32) -> array<array<f32, SYSTEM_DOFS>, 3> {
    let tw = sim.tower;
    let shaft = sim.blades.shaft.xyz;
    var c: array<array<f32, SYSTEM_DOFS>, 3>;
    for (var n = 0u; n < BLADE_MODES; n++) {
        let s = t.first[k][n];
        let h = t.angular[k][n];
        let rs = rot * s;
        let rh = rot * h;
        for (var i = 0u; i < 3u; i++) {
            c[n][i] = rs[i];
            c[n][3u + i] = rh[i];
        }
        if tw.enabled != 0u {
            for (var a = 0u; a < 4u; a++) {
                let w = tw.top_rotation[a].xyz - shaft * dot(shaft, tw.top_rotation[a].xyz);
                c[n][6u + a] = dot(tw.top_translation[a].xyz, s) + dot(w, h - cross(tw.top.xyz, s));
            }
        }
    }
    return c;
}

// The inverse of a 3 x 3 matrix by its columns' cross products (the blades' modal mass M,
// positive definite; the identity's row for a mode off).
fn inverse3(m: mat3x3<f32>) -> mat3x3<f32> {
    let r = mat3x3<f32>(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
    return transpose(r) * (1.0 / dot(m[0], r[0]));
}

// The CPU's `blade_accelerations` solve (platform 6, tower 4, blades 9, spin 1; src/model/
// coupled.rs has the matrix and why the tower top's turn about the shaft makes it
// non-symmetric), here by eliminating the blades and the spin first: with u = (a, α, q̈_t),
// blade k's rows `C_k u + M q̈_k + G_k Ω̇ = Q_k` (C_k = B_kᵀ + G_k ŵᵀ, B_k its
// `blade_coupling`, ŵ = (0, x_s·ω_a) the tower top's turn about the shaft) and the spin's
// `J ŵ·u + Σ G_k·q̈_k + J Ω̇ = τ`, the platform's and the tower's rows `A u + Σ B_k q̈_k = f`
// reduce to the symmetric positive-definite
//   (A − Σ_k B_k M⁻¹ B_kᵀ − b bᵀ / j) u = f − Σ_k B_k M⁻¹ Q_k + b z₀,
//   b = Σ_k B_k M⁻¹ G_k,   j = J − Σ_k G_k·M⁻¹ G_k,   z₀ = (τ − Σ_k G_k·M⁻¹ Q_k) / j,
// (the ŵ terms cancel: they only move the spin to the nacelle's frame), solved by
// `cholesky_solve`; then Ω̇ = z₀ + b·u / j − ŵ·u and q̈_k = M⁻¹ (Q_k − B_kᵀ u − G_k (ŵ·u + Ω̇)).
// The same solution as the CPU's 20 x 20 LU to rounding, with 10 x 10 and 3 x 3 matrices only
// (a 20 x 20 array in the kernel took lavapipe minutes to compile). `inner` is the 10 x 10
// `system_matrix`, `f` its right-hand side, `torque` τ = J Ω̇ of the shaft's own equation.
fn blade_solve(inner: MatSys, f: array<f32, SYSTEM_DOFS>, rot: mat3x3<f32>, t: BladeTerms, inertia: f32, torque: f32) -> BladeSolution {
    let minv = inverse3(columns3(sim.blades.mass));
    var reduced = inner;
    var rhs = f;
    var b: array<f32, SYSTEM_DOFS>;
    var gg = 0.0;
    var gq = 0.0;
    for (var k = 0u; k < sim.blades.num_blades; k++) {
        let c = blade_coupling(rot, t, k);
        let h = minv * t.spin[k];
        let mq = minv * t.forces[k];
        gg += dot(t.spin[k], h);
        gq += dot(t.spin[k], mq);
        for (var i = 0u; i < SYSTEM_DOFS; i++) {
            let ci = vec3<f32>(c[0][i], c[1][i], c[2][i]);
            let wi = minv * ci;
            for (var j = 0u; j < SYSTEM_DOFS; j++) {
                reduced[i][j] -= dot(wi, vec3<f32>(c[0][j], c[1][j], c[2][j]));
            }
            b[i] += dot(ci, h);
            rhs[i] -= dot(ci, mq);
        }
    }
    let j_spin = inertia - gg;
    let z0 = (torque - gq) / j_spin;
    for (var i = 0u; i < SYSTEM_DOFS; i++) {
        for (var j = 0u; j < SYSTEM_DOFS; j++) {
            reduced[i][j] -= b[i] * b[j] / j_spin;
        }
        rhs[i] += b[i] * z0;
    }
    let solved = cholesky_solve(reduced, rhs);
    var out: BladeSolution;
    out.solution = Solution(solved.x, solved.ok && j_spin > 0.0);
    let u = solved.x;
    var bu = 0.0;
    for (var i = 0u; i < SYSTEM_DOFS; i++) {
        bu += b[i] * u[i];
    }
    var turn = 0.0;
    if sim.tower.enabled != 0u {
        let shaft = sim.blades.shaft.xyz;
        for (var a = 0u; a < 4u; a++) {
            turn += dot(shaft, sim.tower.top_rotation[a].xyz) * u[6u + a];
        }
    }
    let absolute = z0 + bu / j_spin;
    out.spin = absolute - turn;
    for (var k = 0u; k < sim.blades.num_blades; k++) {
        let c = blade_coupling(rot, t, k);
        var cu = vec3<f32>(0.0);
        for (var i = 0u; i < SYSTEM_DOFS; i++) {
            cu += vec3<f32>(c[0][i], c[1][i], c[2][i]) * u[i];
        }
        out.blades[k] = minv * (t.forces[k] - cu - t.spin[k] * absolute);
    }
    return out;
}
