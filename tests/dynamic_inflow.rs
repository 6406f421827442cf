//! Verification of Øye's dynamic inflow in the coupled model (`[model.aero] dynamic_inflow`,
//! src/model/dynamic_inflow.rs, src/model/bem.rs "Dynamic inflow", the filter's states in
//! src/model/coupled.rs): a steady run gives the quasi-steady run's loads, and after a step
//! in blade pitch each element's induced velocity follows the analytic response of Øye's two
//! filters with the run's τ₁, τ₂ while the thrust's overshoot decays with τ₁ and settles on
//! the steady BEM value (issue 16, "Checks: dynamic inflow").

mod common;

use common::aero::{Trimmed, aero_only, scenario};
use common::check::{Worst, largest, zip};

use fowt::cpu::{RunOptions, run};
use fowt::model::bem::{RotorLoads, RotorState, rotor_loads};
use fowt::model::coupled::{self, INFLOW, Workspace};
use fowt::model::dynamic_inflow::{OYE_COUPLING, TimeConstants, tau1};
use fowt::model::rk4;
use fowt::model::wind::Inflow;
use fowt::output::Status;
use fowt::scenario::Scenario;

/// A channel of a CPU run of `s`.
fn channel(s: &Scenario, name: &str) -> Vec<f64> {
    let out = run(s, &RunOptions::default());
    assert!(matches!(out.status, Status::Ok), "{}", out.status);
    out.record.column(name).expect("channel").to_vec()
}

#[test]
fn a_steady_run_keeps_the_quasi_steady_loads() {
    // Rated steady wind with shear, still water, the controller on, 60 s: the filter's
    // states start at the quasi-steady solution of the trim and only lag the 1P variation
    // the shear and the tilt give each element's W_qs, so the rotor totals (whose 1P terms
    // cancel over three blades) stay within a fraction of a per cent of the quasi-steady run:
    // measured 6.4e-4 (thrust), 6.3e-4 (power), 1.5e-4 (surge) of the largest value; the
    // bounds are about 3× that, and a filter that started unsettled (W = 0) or lagged the
    // mean would move the thrust by tens of per cent.
    // The unsteady airfoil (on by default) off: the filter alone.
    let base = [
        "simulation.duration=60",
        "waves.kind=still",
        "model.aero.unsteady_airfoil=false",
    ];
    let quasi = scenario(&base);
    let dynamic = scenario(&[&base[..], &["model.aero.dynamic_inflow=true"]].concat());
    for (name, bound) in [("RotThrust", 2e-3), ("GenPwr", 2e-3), ("PtfmSurge", 5e-4)] {
        let (a, b) = (channel(&quasi, name), channel(&dynamic, name));
        let scale = largest("quasi-steady |value|", a.iter().map(|v| v.abs()));
        let mut worst = Worst::new(format!("{name}: dynamic vs quasi-steady, of the largest"));
        for (k, (x, y)) in zip(name, &a, &b).enumerate() {
            worst.compare(*y, *x, scale, k);
        }
        println!("{worst}");
        worst.assert_within(bound);
    }
}

/// The response of Øye's filters to a step of W_qs from `w0` to `w1` at t = 0 from the
/// equilibrium at `w0` (module docs of src/model/dynamic_inflow.rs):
/// W_red = (1 − k) (w1 + Δ e^{−t/τ₁}), τ₂ Ẇ = W_red + k w1 − W, W(0) = w0, Δ = w0 − w1:
/// W(t) = w1 + Δ (A e^{−t/τ₁} + (1 − A) e^{−t/τ₂}), A = (1 − k) τ₁ / (τ₁ − τ₂).
fn step_response(w0: f64, w1: f64, tau: TimeConstants, t: f64) -> f64 {
    let a = (1.0 - OYE_COUPLING) * tau.tau1 / (tau.tau1 - tau.tau2);
    w1 + (w0 - w1) * (a * (-t / tau.tau1).exp() + (1.0 - a) * (-t / tau.tau2).exp())
}

#[test]
fn a_pitch_step_decays_with_oyes_time_constants() {
    // Øye's pitch-step experiment (the Tjæreborg rotor's, Øye 1990; Hansen, "Aerodynamics of
    // Wind Turbines", §10): the trimmed rotor at 11.4 m/s in uniform wind with the platform,
    // azimuth and rotor speed held (only the filter's states integrated, so each element's
    // W_qs and τ₁ are constant after the step), the pitch raised by 2° at t = 0.
    let trimmed = Trimmed::new(&[
        "model.aero.dynamic_inflow=true",
        "wind.shear_exponent=0",
        "model.aero.unsteady_airfoil=false",
    ]);
    let (s, sys) = (&trimmed.scenario, &trimmed.system);
    let (x0, c) = (trimmed.start, trimmed.controller);
    let env = s.environment;
    let inputs = |pitch: f64| trimmed.inputs(pitch);
    let mut ws = Workspace::new(sys);
    // The start is the filter's equilibrium: its derivative vanishes but for rounding.
    let d0 = coupled::derivative(sys, &inputs(c.pitch), 0.0, &x0, &mut ws).expect("evaluates");
    let w_scale = largest(
        "|W_qs| before the step",
        ws.rotor
            .elements
            .iter()
            .map(|e| e.quasi_steady_induced[0].abs()),
    );
    let start = largest("|dW/dt| at the start", d0[INFLOW..].iter().map(|v| v.abs()));
    println!("start: largest |dW/dt| {start:.3e} m/s², W_qs up to {w_scale:.3} m/s");
    assert!(start < 1e-9 * w_scale, "{start}");
    let thrust0 = ws.rotor.thrust;
    let before: Vec<[f64; 2]> = ws
        .rotor
        .elements
        .iter()
        .map(|e| e.quasi_steady_induced)
        .collect();

    let pitch = c.pitch + 2f64.to_radians();
    let stepped = inputs(pitch);
    coupled::derivative(sys, &stepped, 0.0, &x0, &mut ws).expect("evaluates");
    let after: Vec<[f64; 2]> = ws
        .rotor
        .elements
        .iter()
        .map(|e| e.quasi_steady_induced)
        .collect();
    let t1 = tau1(
        s.rotor.tip_radius,
        ws.rotor.disc_axial_induction,
        ws.rotor.disc_normal_speed,
    );
    // τ₁ = 1.1 R / ((1 − 1.3 ā) Ū₀) with ā ≈ 0.2 of the pitched rotor and Ū₀ ≈ 11.4 m/s
    // (the 2.5° precone and 5° tilt take < 0.5 % off): 7–11 s.
    println!(
        "tau1 {t1:.3} s (ā {:.4}, Ū₀ {:.3} m/s)",
        ws.rotor.disc_axial_induction, ws.rotor.disc_normal_speed
    );
    assert!((7.0..11.0).contains(&t1), "{t1}");
    // The frozen-wake thrust just after the step, and the quasi-steady one it settles on.
    let jump = ws.rotor.thrust;
    let mut settled = RotorLoads::new(&s.rotor);
    let state = RotorState {
        azimuth: x0[coupled::AZIMUTH],
        speed: x0[coupled::ROTOR_SPEED],
        pitch,
    };
    let inflow = Inflow::uniform(s.wind.speed, s.rotor.apex.z);
    let motion = coupled::motion(&x0);
    rotor_loads(
        &s.rotor,
        env.air_density,
        &inflow,
        &motion,
        &state,
        &mut settled,
    );
    let target = settled.thrust;
    println!("thrust: {thrust0:.1} N before, {jump:.1} N at 0+, {target:.1} N quasi-steady after");
    // The step lowers the thrust by ≈ 13 % (measured), the frozen wake's at 0+ by more
    // (≈ 21 %): the undershoot that the filter lets decay.
    assert!(target < 0.95 * thrust0 && (jump - target).abs() > 0.1 * (thrust0 - target));

    let dt = s.simulation.dt;
    let steps = (6.0 * t1 / dt).ceil() as usize;
    let n = s.rotor.elements.len();
    let mut x = x0;
    let mut filter = Worst::new("W vs the analytic step response, of the largest |ΔW_qs|");
    let delta = largest(
        "|ΔW_qs|",
        zip("elements", &before, &after).map(|(b, a)| (b[0] - a[0]).abs()),
    );
    let mut thrust = Vec::with_capacity(steps);
    for i in 1..=steps {
        let t = (i - 1) as f64 * dt;
        x = rk4::step(&x, t, dt, |t, x| {
            coupled::derivative(sys, &stepped, t, x, &mut ws).map(aero_only)
        })
        .expect("steps");
        coupled::derivative(sys, &stepped, t + dt, &x, &mut ws).expect("evaluates");
        thrust.push((t + dt, ws.rotor.thrust));
        for (k, (b, a)) in zip("elements", &before, &after).enumerate() {
            let tau = TimeConstants::new(t1, s.rotor.elements[k % n].r / s.rotor.tip_radius);
            let w = coupled::inflow_state(&x, k).induced;
            for j in 0..2 {
                let want = step_response(b[j], a[j], tau, t + dt);
                filter.compare(w[j], want, delta, (k, j, i));
            }
        }
    }
    println!("{filter}");
    // RK4 at dt = 0.05 s on time constants ≥ τ₂(tip) = 0.13 τ₁ ≈ 1 s: a global error
    // ~ (dt/τ₂)⁴ ≈ 1e-5 of the step; 1e-4 leaves room and fails on any wiring error (a
    // wrong τ, state slot or input moves W by ≥ 1e-2 of the step).
    filter.assert_within(1e-4);

    // The thrust's overshoot (T − T_qs) / (T(0+) − T_qs) after t ≥ 2 τ₁, where the τ₂ terms
    // are below e^{−2/0.39} < 1 % of it, decays as e^{−t/τ₁}: its logarithmic rate between
    // 2 τ₁ and 4 τ₁ against 1/τ₁. The loads are nonlinear in W, but the overshoot there is
    // < 8 % of the first and the rate is 1.005 / τ₁ (measured); the bound 3 %.
    let overshoot = |t: f64| {
        let &(_, v) = thrust
            .iter()
            .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
            .expect("samples");
        (v - target) / (jump - target)
    };
    let (y2, y4) = (overshoot(2.0 * t1), overshoot(4.0 * t1));
    let rate = (y2 / y4).ln() / (2.0 * t1);
    println!(
        "overshoot {y2:.4} at 2τ₁, {y4:.5} at 4τ₁: rate {rate:.5} 1/s vs 1/τ₁ {:.5}",
        1.0 / t1
    );
    assert!(y2 > 0.0 && y4 > 0.0, "{y2} {y4}");
    assert!((rate * t1 - 1.0).abs() < 0.03, "{}", rate * t1);
    // Settled: after 6 τ₁ the overshoot is e^{−6} ≈ 2.5e-3 of the first.
    let last = thrust.last().expect("samples").1;
    let left = (last - target).abs() / (jump - target).abs();
    println!("after 6 τ₁: thrust {last:.1} N, {left:.2e} of the first overshoot left");
    assert!(left < 5e-3, "{left}");
}
