// Dynamic inflow, f32: the port of src/model/dynamic_inflow.rs (Øye's filter of the
// quasi-steady induced velocities, AeroDyn `DBEMT_Mod = 2` in the continuous form of
// `DBEMT_Mod = 3`; the equations and sources are in its module docs), with the same names,
// and the filter's states on the device in bem.wgsl's `aero` (the state W_red.xy, W.xy, as
// `InflowState::to_array`; the input W_qs.xy), under BEM_DYNAMIC_INFLOW. The constants
// (OYE_COUPLING, MAX_DISC_INDUCTION, MIN_DISC_SPEED, MAX_TAU1) come from src/gpu/constants.rs;
// common.wgsl is prepended by src/gpu/mod.rs.

// τ₁ = 1.1 R / ((1 − 1.3 ā) Ū₀), s, with ā ≤ 0.5, Ū₀ ≥ 0.1 m/s and τ₁ ≤ 100 s.
fn tau1(tip_radius: f32, disc_axial_induction: f32, disc_normal_speed: f32) -> f32 {
    let a = min(disc_axial_induction, MAX_DISC_INDUCTION);
    let u = max(disc_normal_speed, MIN_DISC_SPEED);
    return min(1.1 * tip_radius / ((1.0 - 1.3 * a) * u), MAX_TAU1);
}

// W_qs = (−a V_x, a′ V_y), m/s.
fn quasi_steady_induced(a: f32, a_prime: f32, vx: f32, vy: f32) -> vec2<f32> {
    return vec2<f32>(-a * vx, a_prime * vy);
}

// τ₁ and τ₂ = (0.39 − 0.26 (r/R)²) τ₁ at the span ratio r/R.
struct TimeConstants {
    tau1: f32,
    tau2: f32,
}

fn time_constants(tau1: f32, span_ratio: f32) -> TimeConstants {
    return TimeConstants(tau1, (0.39 - 0.26 * span_ratio * span_ratio) * tau1);
}

// One element's states: W_red in xy, W in zw (`InflowState::to_array`'s order).
struct InflowState {
    reduced: vec2<f32>,
    induced: vec2<f32>,
}

fn inflow_state(x: vec4<f32>) -> InflowState {
    return InflowState(x.xy, x.zw);
}

fn inflow_array(s: InflowState) -> vec4<f32> {
    return vec4<f32>(s.reduced, s.induced);
}

// d/dt of the states for the quasi-steady induction `quasi_steady` (`InflowState::derivative`).
fn inflow_derivative(s: InflowState, quasi_steady: vec2<f32>, tau: TimeConstants) -> InflowState {
    let k = OYE_COUPLING;
    return InflowState(
        ((1.0 - k) * quasi_steady - s.reduced) / tau.tau1,
        (s.reduced + k * quasi_steady - s.induced) / tau.tau2,
    );
}

// The inductions (a, a′) = (−W_x / V_x, W_y / V_y) of the filtered W, none along a component
// below `min_velocity` (`InflowState::inductions`).
fn inflow_inductions(s: InflowState, vx: f32, vy: f32, min_velocity: f32) -> vec2<f32> {
    var out = vec2<f32>(0.0);
    if abs(vx) >= min_velocity {
        out.x = -s.induced.x / vx;
    }
    if abs(vy) >= min_velocity {
        out.y = s.induced.y / vy;
    }
    return out;
}

// Element k's states at the RK4 stage that evaluates at x + h k_prev (`aero_stage_state`).
fn inflow_stage_state(r: u32, k: u32, h: f32, elements: u32) -> InflowState {
    return inflow_state(aero_stage_state(r, k, BEM_DYNAMIC_INFLOW, h, elements));
}

// RK4 stage `stage` (1..4, weight `weight`, evaluated at x + h k_prev) of realisation r's
// filter states, after the rotor reduction: each element's derivative under the W_qs its
// lane wrote, with τ₁ of the disc averages of `sum` and τ₂ at its r / R
// (src/model/coupled.rs `inflow_derivative`), kept as k_prev and added to the stages' sum.
fn inflow_take_stage(r: u32, stage: u32, h: f32, weight: f32, sum: RotorSum) {
    let n = bem.blades * bem.elements;
    let count = f32(n);
    let t1 = tau1(bem.tip_radius, sum.disc_axial_induction / count, sum.disc_normal_speed / count);
    for (var k = 0u; k < n; k++) {
        let tau = time_constants(t1, elements[k % bem.elements].r / bem.tip_radius);
        let x = inflow_stage_state(r, k, h, n);
        let qs = aero[aero_slot(r, k, BEM_DYNAMIC_INFLOW, AERO_INPUT, n)].xy;
        let d = inflow_array(inflow_derivative(x, qs, tau));
        aero_take_stage(r, k, BEM_DYNAMIC_INFLOW, stage, weight, d, n);
    }
}
