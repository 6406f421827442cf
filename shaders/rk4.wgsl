// The classic fourth-order Runge-Kutta step with a fixed step size, f32: src/model/rk4.rs
// `step` cut into its four stages so that a dispatch may stop between any two of them (the
// loop budget of src/gpu/simulation.rs). Stage s (1..4) evaluates the derivative at
// x + c_s dt k_(s-1), t + c_s dt with c = (0, 1/2, 1/2, 1) and adds w_s k_s to the running sum,
// w = (1, 2, 2, 1); the step ends with x + dt/6 (k1 + 2 k2 + 2 k3 + k4), as on the CPU.
// common.wgsl is prepended by src/gpu/mod.rs.

fn state_axpy(x: StateGpu, h: f32, k: StateGpu) -> StateGpu {
    var out = x;
    out.position += h * k.position;
    out.angles += h * k.angles;
    out.velocity += h * k.velocity;
    out.omega += h * k.omega;
    out.azimuth += h * k.azimuth;
    out.speed += h * k.speed;
    out.twist += h * k.twist;
    out.twist_rate += h * k.twist_rate;
    out.tower += h * k.tower;
    out.tower_rate += h * k.tower_rate;
    for (var b = 0u; b < MAX_BLADES; b++) {
        out.blade[b] += h * k.blade[b];
        out.blade_rate[b] += h * k.blade_rate[b];
    }
    return out;
}

// Time of stage `stage` (1..4) of step `step` in half steps τ = dt/2: 2 step + (0, 1, 1, 2).
fn stage_half_steps(step: u32, stage: u32) -> u32 {
    return 2u * step + select(select(1u, 2u, stage == 4u), 0u, stage == 1u);
}

// c_s dt of stage `stage`: (0, 1/2, 1/2, 1) dt.
fn stage_offset(stage: u32, dt: f32) -> f32 {
    return f32(stage_half_steps(0u, stage)) * 0.5 * dt;
}

// The state stage `stage` evaluates at: x, then x + c_s dt k_(s-1).
fn stage_state(x: StateGpu, k_prev: StateGpu, stage: u32, dt: f32) -> StateGpu {
    if stage == 1u {
        return x;
    }
    return state_axpy(x, stage_offset(stage, dt), k_prev);
}

// The stage's weight w_s in the final sum.
fn stage_weight(stage: u32) -> f32 {
    return select(2.0, 1.0, stage == 1u || stage == 4u);
}

// x + dt/6 Σ w_s k_s.
fn rk4_finish(x: StateGpu, k_sum: StateGpu, dt: f32) -> StateGpu {
    return state_axpy(x, dt / 6.0, k_sum);
}
