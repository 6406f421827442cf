// The ensemble simulation's I/O and stage machine, shared by its two entry points
// (kernels/simulate_thread.wgsl: one invocation per realisation; kernels/simulate_workgroup.wgsl:
// one workgroup per realisation). A realisation advances its coupled state (coupled.wgsl's
// `partial_loads` and `derivative`, rk4.wgsl's stages, controller.wgsl once per step) and
// reduces its outputs on the device, as src/cpu/mod.rs `run` and src/ensemble/mod.rs reduce
// them on the CPU: every `output_every` steps the channels of `fowt run` (src/channels.rs, the
// values of src/cpu/mod.rs `push_outputs`) update their running statistics (Welford), the
// fatigue channels their bounded turning-point buffers (src/stats/rainflow.rs
// `TurningPoints`: the same steps, overflow flagged), and kept realisations write the sample
// to `series`.
//
// Each loop iteration of an entry point runs one evaluation (`next_request`, the loads,
// `complete_request`): an RK4 stage, whose first at (t, x) under the command at t (the
// controller is called before it) is the step's output sample too, as in src/cpu/mod.rs,
// or after the last step the last sample, so `sim.evaluations` bounds a
// dispatch's work and its loop trips (lavapipe stops a shader's loops after 65 535 iterations
// without a word: the host sizes the budget and checks every realisation's step count at the
// end). Realisations stay in lockstep: all of them are at the same step and stage; a
// realisation that diverges stops where it is, with its cause, and the others go on.
// Everything else is prepended by src/gpu/mod.rs, the shared constants first: the column
// `CH_<name>` of every fixed channel, FIXED_CHANNELS and MAX_CHANNELS come from src/channels.rs
// and src/gpu/constants.rs, as the host's.

@group(MODEL_GROUP) @binding(FATIGUE_CHANNELS_BINDING) var<storage, read> fatigue_channels: array<u32>;

@group(IO_GROUP) @binding(STATES_BINDING) var<storage, read_write> states: array<SimState>;
@group(IO_GROUP) @binding(STATS_BINDING) var<storage, read_write> stats: array<ChannelStats>;
@group(IO_GROUP) @binding(TURNING_BINDING) var<storage, read_write> turning: array<f32>;
@group(IO_GROUP) @binding(TURNING_META_BINDING) var<storage, read_write> turning_meta: array<TurningMeta>;
@group(IO_GROUP) @binding(SERIES_BINDING) var<storage, read_write> series: array<f32>;

fn commands(s: SimState) -> Commands {
    return Commands(s.controller.w, s.controller.z);
}

// Time of a point of step `step` that lies `half_steps` half steps from t = 0.
fn time_at(half_steps: u32) -> Time {
    return Time(half_steps, 0.0);
}

fn seconds(half_steps: u32) -> f32 {
    return f32(half_steps) * 0.5 * sim.dt;
}

// The free stream at the inertial point p (src/model/wind.rs `RotorInflow::velocity_at`): the
// realisation's field at the inflow's time, or the sheared profile of the hub-point series.
fn free_stream(inflow: InflowGpu, p: vec3<f32>) -> vec3<f32> {
    if inflow.field != NO_FIELD {
        return field_velocity(inflow.field, p, inflow.time);
    }
    return vec3<f32>(speed_at(inflow, p.z), 0.0, 0.0);
}

// Whether the loaded chunks of the field the rotor of `input` samples hold every point it
// samples: the elements and the apex lie within the tip radius of the apex.
fn rotor_in_field_window(input: BemInput) -> bool {
    if input.inflow.field == NO_FIELD {
        return true;
    }
    let apex = input.pose.translation.x + (rotation_matrix(input.pose.rotation.xyz) * bem.apex.xyz).x;
    return field_window_holds(input.inflow.field, input.inflow.time, apex - bem.tip_radius, apex + bem.tip_radius);
}

// The free stream averaged over every blade element's inertial position (src/cpu/mod.rs
// `disc_average_wind`, behind RtVAvgxh).
fn disc_average_wind(input: BemInput) -> vec3<f32> {
    let rot = rotation_matrix(input.pose.rotation.xyz);
    var sum = vec3<f32>(0.0);
    for (var blade = 0u; blade < bem.blades; blade++) {
        let span = blade_axes_of(input, blade).span;
        for (var i = 0u; i < bem.elements; i++) {
            let p = bem.apex.xyz + span * elements[i].r;
            sum += free_stream(input.inflow, input.pose.translation.xyz + rot * p);
        }
    }
    return sum / f32(bem.blades * bem.elements);
}

// The channel values of src/cpu/mod.rs `push_outputs` from the evaluation `ev` at (t, x).
fn channel_values(r: u32, t: u32, x: StateGpu, cmd: Commands, ev: Derivative) -> array<f32, MAX_CHANNELS> {
    var v: array<f32, MAX_CHANNELS>;
    let rot = rotation_matrix(x.angles.xyz);
    let to_body = transpose(rot);
    let input = bem_input(r, seconds(t), x, cmd);
    let nacelle_rot = nacelle_rotation(input, rot);
    let shaft = nacelle_rot * shaft_axis();
    let apex = rot * bem.apex.xyz;
    let omega = x.omega.xyz;
    var apex_acceleration = ev.acceleration + cross(ev.angular_acceleration, apex)
        + cross(omega, cross(omega, apex));
    if sim.tower.enabled != 0u {
        apex_acceleration += rot * tower_apex_shape(ev.tower_acceleration);
    }
    let specific = vec3<f32>(0.0, 0.0, -sim.gravity) - apex_acceleration;
    // ElastoDyn's LSShftFxa: aerodynamic force plus the rotor's weight less its inertial force.
    let shaft_thrust = dot(shaft, ev.rotor.out.force.xyz + sim.rotor_mass * specific);
    let apex_velocity = input.velocity.xyz + cross(input.angular_velocity.xyz, nacelle_rot * bem.apex.xyz);
    var wind = vec3<f32>(ev.hub_speed, 0.0, 0.0);
    if input.inflow.field != NO_FIELD {
        wind = disc_average_wind(input);
    }
    let relative_wind = wind - apex_velocity;
    let generator_speed = sim.gearbox_ratio * (x.speed - x.twist_rate);
    var lss_torque = ev.rotor.out.torque - sim.rotor_inertia * ev.rotor_acceleration;
    if sim.torsion != 0u {
        lss_torque = shaft_torque(x);
    }
    v[CH_Time] = seconds(t);
    v[CH_Wave1Elev] = kinematics(r, vec3<f32>(0.0), time_at(t)).pressure / sim.gravity;
    for (var i = 0u; i < 3u; i++) {
        v[CH_PtfmSurge + i] = x.position[i];
        v[CH_PtfmRoll + i] = x.angles[i] * RAD_TO_DEG;
    }
    v[CH_RotSpeed] = x.speed * RAD_S_TO_RPM;
    v[CH_GenSpeed] = generator_speed * RAD_S_TO_RPM;
    v[CH_BldPitch1] = cmd.pitch * RAD_TO_DEG;
    v[CH_GenTq] = cmd.torque / 1e3;
    v[CH_GenPwr] = sim.generator_efficiency * cmd.torque * generator_speed / 1e3;
    v[CH_RotThrust] = shaft_thrust / 1e3;
    v[CH_RtAeroFxh] = ev.rotor.out.thrust / 1e3;
    v[CH_RotTorq] = lss_torque / 1e3;
    v[CH_RtVAvgxh] = dot(relative_wind, shaft);
    // The wind at the undisplaced hub (`Wind::hub_velocity`).
    let hub = hub_wind(r, seconds(t));
    v[CH_Wind1VelX] = hub.x;
    v[CH_Wind1VelY] = hub.y;
    v[CH_Wind1VelZ] = hub.z;
    v[CH_LSShftTq] = lss_torque / 1e3;
    var root = blade_root_moments(input, ev.rotor, transpose(nacelle_rot) * specific);
    if FLEXIBLE_BLADES {
        root += flexible_root_moments(input, ev, transpose(nacelle_rot) * specific, x);
    }
    v[CH_RootMxb1] = root.x / 1e3;
    v[CH_RootMyb1] = root.y / 1e3;
    let spin = spin_about_shaft(x, ShaftAccelerations(ev.rotor_acceleration, ev.generator_acceleration));
    var momentum = vec3<f32>(0.0);
    if sim.gyroscopic != 0u {
        momentum = shaft * spin.x;
    }
    let part = PartMotion(
        Wrench(ev.rotor.out.force.xyz, ev.rotor.out.moment.xyz),
        rot,
        omega,
        ev.acceleration,
        ev.angular_acceleration,
        momentum,
        shaft * spin.y,
    );
    let rigid = tower_loads(part);
    var base = rigid.base;
    var yaw_bearing = rigid.yaw_bearing;
    if sim.tower.enabled != 0u {
        base = wrench_add(base, tower_base_correction(rot, x.tower, ev.tower_acceleration));
        yaw_bearing = yaw_bearing_load(yaw_bearing, rot, x.tower, ev.tower_acceleration);
    }
    v[CH_TwrBsFxt] = base.force.x / 1e3;
    v[CH_TwrBsFyt] = base.force.y / 1e3;
    v[CH_TwrBsMxt] = base.moment.x / 1e3;
    v[CH_TwrBsMyt] = base.moment.y / 1e3;
    for (var i = 0u; i < 3u; i++) {
        v[CH_YawBrFxp + i] = yaw_bearing.force[i] / 1e3;
        v[CH_YawBrMxp + i] = yaw_bearing.moment[i] / 1e3;
    }
    let body_velocity = to_body * x.velocity.xyz;
    let body_acceleration = to_body * ev.acceleration;
    for (var i = 0u; i < 3u; i++) {
        v[CH_PtfmTVxt + i] = body_velocity[i];
        v[CH_PtfmTAxt + i] = body_acceleration[i];
    }
    for (var i = 0u; i < sim.lines; i++) {
        let line = line_out[scratch_slot(r, i, sim.lines)];
        v[FIXED_CHANNELS + i] = length(vec2<f32>(line.hf, line.vf)) / 1e3;
        v[FIXED_CHANNELS + sim.lines + i] = length(vec2<f32>(line.ha, line.va)) / 1e3;
    }
    if sim.tower.enabled != 0u {
        // src/channels.rs TOWER_CHANNELS: TTDspFA, TTDspSS, Q_TFA1 .. Q_TSS2.
        let at = FIXED_CHANNELS + 2u * sim.lines;
        let top = modes_sum(sim.tower.top_translation, x.tower);
        v[at] = top.x;
        v[at + 1u] = top.y;
        for (var a = 0u; a < 4u; a++) {
            v[at + 2u + a] = x.tower[a];
        }
    }
    if FLEXIBLE_BLADES {
        // src/channels.rs BLADE_CHANNELS: OoPDefl1, IPDefl1, TipDxc1, TipDyc1, Q_BF1 .. Q_BE1.
        let at = FIXED_CHANNELS + 2u * sim.lines + select(0u, TOWER_CHANNEL_COUNT, sim.tower.enabled != 0u);
        let q = x.blade[0].xyz;
        let tip = blade_tip_deflection(sim.blades, q, cmd.pitch);
        v[at] = tip.x;
        v[at + 1u] = tip.y;
        v[at + 2u] = tip.x;
        v[at + 3u] = tip.y;
        for (var m = 0u; m < BLADE_MODES; m++) {
            v[at + 4u + m] = q[m];
        }
    }
    return v;
}

// The flexible blade's terms of blade 1's root moments (src/cpu/mod.rs
// `flexible_root_moments`): the aerodynamic forces at the deflected elements (the rotor sums'
// `root_deflection`) and the modal terms (blade.wgsl `blade_root_moment`) under the specific
// force `specific` (nacelle axes), as (edgewise, flapwise) in the pitched blade frame.
fn flexible_root_moments(input: BemInput, ev: Derivative, specific: vec3<f32>, x: StateGpu) -> vec2<f32> {
    let f = blade_frame(blade_axes_of(input, 0u), input.rotor.pitch);
    let modal = blade_root_moment(sim.blades, f, x.speed, specific, x.blade[0].xyz, ev.blade_acceleration[0]);
    let moment = ev.rotor.root_deflection + modal;
    return vec2<f32>(dot(moment, f.x), dot(moment, f.y));
}

// The index in the CPU's state vector (src/model/coupled.rs `BLADE`, `BLADE_RATE`) of the
// first blade state of `x` that is not finite, or -1.
fn blade_not_finite(x: StateGpu) -> i32 {
    for (var i = 0u; i < BLADE_COORDINATES; i++) {
        let k = i / BLADE_MODES;
        let m = i % BLADE_MODES;
        if !(abs(x.blade[k][m]) <= 3.4e38) {
            return i32(BLADE + i);
        }
    }
    for (var i = 0u; i < BLADE_COORDINATES; i++) {
        if !(abs(x.blade_rate[i / BLADE_MODES][i % BLADE_MODES]) <= 3.4e38) {
            return i32(BLADE_RATE + i);
        }
    }
    return -1;
}

// The outputs are field-major, as the design card asks (DESIGN.md §12): item k of every
// realisation side by side, `stats[c * n + r]`, `turning_meta[f * n + r]`, turning point j of
// fatigue channel f at `turning[(f * capacity + j) * n + r]`. Neighbouring invocations of the
// thread kernel (neighbouring realisations) update the same channel in the same instruction,
// so their loads and stores fall into one contiguous run; the workgroup kernel's lane 0 writes
// them alone, where the layout costs nothing. src/gpu/simulation/readback.rs reads them so.
fn field_major(r: u32, k: u32) -> u32 {
    return k * sim.realisations + r;
}

// Turning point j of fatigue channel f of realisation r.
fn turning_slot(r: u32, f: u32, j: u32) -> u32 {
    return field_major(r, f * sim.turning_capacity + j);
}

// One sample into a turning-point buffer, the steps of `TurningPoints::push`: a plateau is
// skipped, a sample going on in the last point's direction moves the last point, a reversal
// appends (or, with the buffer full, sets the overflow flag and stops the buffer).
fn push_turning(r: u32, f: u32, x: f32) {
    let slot = field_major(r, f);
    var m = turning_meta[slot];
    if m.overflowed != 0u {
        return;
    }
    var append = m.count < 2u;
    if m.count > 0u {
        let last = turning[turning_slot(r, f, m.count - 1u)];
        if x == last {
            turning_meta[slot].samples = m.samples + 1u;
            return;
        }
        if m.count >= 2u {
            let before = turning[turning_slot(r, f, m.count - 2u)];
            append = sign(x - last) != sign(last - before);
        }
    }
    if !append {
        turning[turning_slot(r, f, m.count - 1u)] = x;
    } else if m.count == sim.turning_capacity {
        m.overflowed = 1u;
        turning_meta[slot] = m;
        return;
    } else {
        turning[turning_slot(r, f, m.count)] = x;
        m.count += 1u;
    }
    m.samples += 1u;
    turning_meta[slot] = m;
}

// One output sample: the kept series takes every sample; the running statistics (Welford's
// update, `Running::push`) and turning points only those of the analysis window
// (`Record::statistics`, `Raw::from_record`).
fn record_sample(r: u32, s: ptr<function, SimState>, v: array<f32, MAX_CHANNELS>) {
    let k = (*s).samples;
    if (*s).keep_slot != SIM_NOT_KEPT {
        for (var c = 0u; c < sim.channels; c++) {
            series[((*s).keep_slot * sim.samples + k) * sim.channels + c] = v[c];
        }
    }
    (*s).samples = k + 1u;
    if k < sim.window_start {
        return;
    }
    let n = k - sim.window_start + 1u;
    for (var c = 0u; c < sim.channels; c++) {
        let i = field_major(r, c);
        var st = stats[i];
        if n == 1u {
            st = ChannelStats(v[c], v[c], v[c], 0.0);
        } else {
            st.min = min(st.min, v[c]);
            st.max = max(st.max, v[c]);
            let delta = v[c] - st.mean;
            st.mean += delta / f32(n);
            st.m2 += delta * (v[c] - st.mean);
        }
        stats[i] = st;
    }
    for (var f = 0u; f < sim.fatigue; f++) {
        push_turning(r, f, v[fatigue_channels[f]]);
    }
}

fn fail(s: ptr<function, SimState>, cause: u32, value: f32, step: u32) {
    (*s).status = SIM_DIVERGED;
    (*s).cause = cause;
    (*s).cause_value = value;
    (*s).fail_step = step;
}

// Why a new state is not physical any more (src/cpu/mod.rs `absurd`), SIM_CAUSE_NONE if it is.
fn check_state(s: ptr<function, SimState>, x: StateGpu) {
    let step = (*s).step + 1u;
    let values = array<f32, MECHANICAL_LEN>(
        x.position.x, x.position.y, x.position.z, x.angles.x, x.angles.y, x.angles.z,
        x.velocity.x, x.velocity.y, x.velocity.z, x.omega.x, x.omega.y, x.omega.z,
        x.azimuth, x.speed,
        x.tower.x, x.tower.y, x.tower.z, x.tower.w,
        x.tower_rate.x, x.tower_rate.y, x.tower_rate.z, x.tower_rate.w,
        x.twist, x.twist_rate,
    );
    for (var i = 0u; i < MECHANICAL_LEN; i++) {
        // No isinf/isnan in WGSL, and implementations may fold them away: a finite f32 is
        // at most 3.4e38, and a NaN fails every comparison.
        if !(abs(values[i]) <= 3.4e38) {
            fail(s, SIM_CAUSE_NOT_FINITE, f32(i), step);
            return;
        }
    }
    if abs(x.angles.x) > sim.max_tilt {
        fail(s, SIM_CAUSE_ROLL, x.angles.x * RAD_TO_DEG, step);
    } else if abs(x.angles.y) > sim.max_tilt {
        fail(s, SIM_CAUSE_PITCH, x.angles.y * RAD_TO_DEG, step);
    } else if abs(x.position.z) > sim.max_heave {
        fail(s, SIM_CAUSE_HEAVE, x.position.z, step);
    } else if abs(x.speed) > sim.max_rotor_speed {
        fail(s, SIM_CAUSE_ROTOR_SPEED, x.speed * RAD_S_TO_RPM, step);
    }
}

// What a realisation evaluates next: nothing (it is done, or diverged), an RK4 stage (the
// first also the step's output sample when one is due), or the last output sample after the
// last step; at `half_steps` half steps, at state `x`, under `cmd`, with the aerodynamic
// states at x + h k_prev (dynamic_inflow.wgsl; h = c_s dt, 0 for the first stage and the last
// sample).
struct Request {
    kind: u32,
    half_steps: u32,
    x: StateGpu,
    cmd: Commands,
    h: f32,
}

const REQUEST_NONE: u32 = 0u;
const REQUEST_SAMPLE: u32 = 1u;
const REQUEST_STAGE: u32 = 2u;

// The start of step `step`: the controller call (from the state at the step's start), then
// the first stage; after the last step, the last output sample if one is due, else the end.
fn start_step(s: ptr<function, SimState>) {
    let step = (*s).step;
    if step == sim.total_steps && step % sim.output_every != 0u {
        (*s).status = SIM_DONE;
        return;
    }
    if step > 0u {
        let c = (*s).controller;
        let next = controller_step(
            ControllerStateGpu(c.x, c.y, c.z, c.w),
            sim.gearbox_ratio * ((*s).x.speed - (*s).x.twist_rate),
            sim.dt,
        );
        (*s).controller = vec4<f32>(next.filtered_speed, next.speed_error_integral, next.pitch, next.torque);
    }
    (*s).phase = SIM_PHASE_K1;
    (*s).k_sum = StateGpu();
}

// The next evaluation of realisation `s` (after `start_step` at a step's start): the RK4
// stage it is at, or after the last step the last output sample.
fn next_request(s: ptr<function, SimState>) -> Request {
    var req: Request;
    req.kind = REQUEST_NONE;
    if (*s).status != SIM_RUNNING {
        return req;
    }
    if (*s).phase == SIM_PHASE_SAMPLE {
        start_step(s);
        if (*s).status != SIM_RUNNING {
            return req;
        }
    }
    let step = (*s).step;
    if step == sim.total_steps {
        return Request(REQUEST_SAMPLE, 2u * step, (*s).x, commands(*s), 0.0);
    }
    let stage = (*s).phase;
    let x = stage_state((*s).x, (*s).k_prev, stage, sim.dt);
    let h = select(stage_offset(stage, sim.dt), 0.0, stage == 1u);
    return Request(REQUEST_STAGE, stage_half_steps(step, stage), x, commands(*s), h);
}

// The loads of request `req` of realisation r that fall to lane `first` of `stride`.
fn request_loads(r: u32, req: Request, first: u32, stride: u32) -> Loads {
    return partial_loads(
        r, time_at(req.half_steps), seconds(req.half_steps), req.x, req.cmd, first, stride, req.h,
    );
}

// The end of a step for realisation r's aerodynamic states (bem.wgsl `aero`: the
// dynamic-inflow filter's, the HGM states, those of the options on), written when every new
// state is finite; else the index of the first one that is not in the CPU's state vector
// (src/model/coupled.rs `INFLOW`, `AIRFOIL`, as src/model/divergence.rs `absurd` reports
// it), and nothing written.
fn aero_finish(r: u32, dt: f32) -> i32 {
    let n = bem.blades * bem.elements;
    // The filter's elements (i < n), then the airfoil's: the state vector's order.
    for (var i = 0u; i < 2u * n; i++) {
        let flag = select(BEM_DYNAMIC_INFLOW, BEM_UNSTEADY_AIRFOIL, i >= n);
        if !aero_on(flag) {
            continue;
        }
        let bad = first_not_finite(aero_end(r, i % n, flag, dt, n));
        if bad >= 0 {
            let first = select(MECHANICAL_LEN, AIRFOIL, i >= n);
            return i32(first + ELEMENT_STATES * (i % n)) + bad;
        }
    }
    for (var i = 0u; i < 2u * n; i++) {
        let flag = select(BEM_DYNAMIC_INFLOW, BEM_UNSTEADY_AIRFOIL, i >= n);
        if aero_on(flag) {
            aero[aero_slot(r, i % n, flag, AERO_STATE, n)] = aero_end(r, i % n, flag, dt, n);
        }
    }
    return -1;
}

// Realisation r's request `req` completed with the total of its `loads`: the RK4 stage taken
// (the fourth ends the step), the dynamic-inflow filter's and the HGM states' in the same
// stage (dynamic_inflow.wgsl, unsteady_airfoil.wgsl), and the sample recorded if it is one's
// evaluation too.
fn complete_request(r: u32, s: ptr<function, SimState>, req: Request, loads: Loads) {
    let time = time_at(req.half_steps);
    let ev = derivative(r, time, seconds(req.half_steps), req.x, req.cmd, loads);
    if ev.cause != SIM_CAUSE_NONE {
        fail(s, ev.cause, ev.cause_value, (*s).step);
        return;
    }
    let stage = (*s).phase;
    // Stage 1 is at (t, x) under the command at t: the output sample's evaluation too, as
    // on the CPU (src/cpu/mod.rs `simulate`).
    if req.kind == REQUEST_SAMPLE || (stage == SIM_PHASE_K1 && (*s).step % sim.output_every == 0u) {
        record_sample(r, s, channel_values(r, req.half_steps, req.x, req.cmd, ev));
    }
    if req.kind == REQUEST_SAMPLE {
        (*s).status = SIM_DONE;
        return;
    }
    (*s).k_prev = ev.dx;
    (*s).k_sum = state_axpy((*s).k_sum, stage_weight(stage), ev.dx);
    let dynamic = aero_on(BEM_DYNAMIC_INFLOW);
    let unsteady = aero_on(BEM_UNSTEADY_AIRFOIL);
    if dynamic {
        inflow_take_stage(r, stage, req.h, stage_weight(stage), loads.rotor);
    }
    if unsteady {
        airfoil_take_stage(r, stage, req.h, sim.dt);
    }
    if stage < 4u {
        (*s).phase = stage + 1u;
        return;
    }
    var next = rk4_finish((*s).x, (*s).k_sum, sim.dt);
    // The azimuth only enters through sin and cos: wrapped, it keeps its f32 digits.
    next.azimuth -= TWO_PI * floor(next.azimuth / TWO_PI);
    check_state(s, next);
    if (*s).status == SIM_RUNNING && (dynamic || unsteady) {
        let bad = aero_finish(r, sim.dt);
        if bad >= 0 {
            fail(s, SIM_CAUSE_NOT_FINITE, f32(bad), (*s).step + 1u);
        }
    }
    // After the aerodynamic states: the CPU's state order (the blades' last).
    if (*s).status == SIM_RUNNING && FLEXIBLE_BLADES {
        let bad = blade_not_finite(next);
        if bad >= 0 {
            fail(s, SIM_CAUSE_NOT_FINITE, f32(bad), (*s).step + 1u);
        }
    }
    if (*s).status == SIM_RUNNING {
        (*s).x = next;
        (*s).step += 1u;
        (*s).phase = SIM_PHASE_SAMPLE;
    }
}
