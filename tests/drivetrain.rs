//! The drivetrain's torsion DOF in the coupled model (src/model/structure/drivetrain.rs):
//! its free torsional oscillation against the two-inertia analytic solution, the steady
//! operating point it leaves unchanged, and the shaft torque it carries.

mod common;

use common::check;
use fowt::cpu::{RunOptions, run};
use fowt::model::coupled::{self, Inputs, STATE_LEN, System, TWIST, Workspace};
use fowt::model::rk4;
use fowt::model::waves::Sea;
use fowt::model::wind::{Wind, WindSeries};
use fowt::scenario::{self, Scenario};
use fowt::stats::decay;
use std::path::Path;

fn load(sets: &[&str]) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/oc3_hywind.toml");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    scenario::load(&path, &sets).expect("scenario loads")
}

#[test]
fn free_torsion_oscillates_at_the_two_inertia_frequency() {
    // Rotor and generator at rest, no wind, still water, no generator torque, the shaft
    // twisted by 1 mrad and released. Two inertias on a spring-damper: ω² = K (1/J_r +
    // 1/(N² J_g)) and ζ = C / (2 √(K J_eq)), J_eq = J_r N² J_g / (J_r + N² J_g) (any text on
    // torsional vibration, e.g. Rao, "Mechanical Vibrations", §6.2 for the undamped pair).
    let s = load(&[
        "model.dofs.drivetrain=true",
        "initial.mode=given",
        "initial.rotor_speed=0",
    ]);
    let sys = System::new(&s);
    let k = sys.torsion.expect("torsion on");
    let d = sys.drivetrain;
    let generator = d.gearbox_ratio.powi(2) * d.generator_inertia;
    let omega = (k.spring * (1.0 / d.rotor_inertia + 1.0 / generator)).sqrt();
    let j_eq = d.rotor_inertia * generator / (d.rotor_inertia + generator);
    let zeta = k.damping / (2.0 * (k.spring * j_eq).sqrt());
    let sea = Sea::still(s.environment.water_depth, s.environment.gravity);
    let wind = Wind::Hub(WindSeries::steady(0.0));
    let inputs = Inputs {
        sea: &sea,
        wind: &wind,
        generator_torque: 0.0,
        pitch: 0.0,
        rotor_locked: false,
    };
    let mut ws = Workspace::new(&sys);
    let mut x = [0.0; STATE_LEN];
    x[TWIST] = 1e-3;
    // dt = 2 ms: 230 steps a period, so RK4's own error (∝ (ω dt)⁴) is far below the bounds.
    let dt = 2e-3;
    let (mut t, mut twist) = (Vec::new(), Vec::new());
    for i in 0..2000 {
        t.push(i as f64 * dt);
        twist.push(x[TWIST]);
        x = rk4::step(&x, i as f64 * dt, dt, |t, x| {
            coupled::derivative(&sys, &inputs, t, x, &mut ws)
        })
        .expect("evaluates");
    }
    check::all_finite("twist", "decay", &twist);
    let got = decay::analyse(&t, &twist, 0.02).expect("it oscillates");
    let damped = omega * (1.0 - zeta * zeta).sqrt();
    // 1e-4 on the period (2.2199 Hz) and 1e-3 on ζ (5.0 %): the decay's extremes are
    // interpolated between samples 2 ms apart, and the still rotor's aerodynamic drag adds
    // a damping far below the damper's. Measured: 7e-8 and 9e-7.
    let period = std::f64::consts::TAU / damped;
    assert!(
        (got.period_s / period - 1.0).abs() < 1e-4,
        "{got:?} vs {period} s"
    );
    assert!(
        (got.damping_ratio / zeta - 1.0).abs() < 1e-3,
        "{got:?} vs ζ {zeta}"
    );
}

#[test]
fn the_start_is_twisted_under_the_flexible_tower_too() {
    // The tower's static settling zeroes the tower's modal rates only: the shaft's twist at
    // rest, K δ = N T_gen (ElastoDyn DrTr), must survive it (it was once wiped with them).
    let s = load(&[
        "initial.mode=trim",
        "model.dofs.drivetrain=true",
        "model.dofs.tower_fa1=true",
    ]);
    let (x, c) = fowt::model::trim::initial_conditions(&s).expect("trim");
    let k = s.torsion.as_ref().expect("torsion on").spring;
    let expected = s.drivetrain.gearbox_ratio * c.torque / k;
    assert!(
        expected > 1e-4,
        "the trim has the generator loaded: {expected}"
    );
    // 1e-12: the same product, assigned once and left alone by the settling.
    assert!(
        (x[TWIST] - expected).abs() <= 1e-12 * expected,
        "twist {} against N T/K {expected}",
        x[TWIST]
    );
}

#[test]
fn the_torsion_keeps_the_steady_operating_point() {
    // Steady rated wind: the shaft carries the generator's torque (K δ = N T_gen, the start
    // the trim gives it), so the rotor and generator speeds, the power and the shaft torque
    // are the rigid shaft's, and LSShftTq (now K δ + C δ̇) equals the rigid model's
    // aerodynamic torque less the rotor's spin-up.
    let mean = |sets: &[&str], name: &str| {
        let out = run(&load(sets), &RunOptions::default());
        let c = out.record.column(name).expect(name).to_vec();
        let tail = &c[c.len() / 2..];
        check::all_finite(name, "tail", tail);
        tail.iter().sum::<f64>() / tail.len() as f64
    };
    let rigid = ["simulation.duration=60"];
    let torsion = ["simulation.duration=60", "model.dofs.drivetrain=true"];
    for name in ["RotSpeed", "GenSpeed", "GenPwr", "LSShftTq"] {
        let (a, b) = (mean(&torsion, name), mean(&rigid, name));
        // 1e-4: in steady wind both settle on the same balance of torques; the twist's
        // oscillation (2.2 Hz, 5 % damped) has died out within the first seconds.
        assert!((a / b - 1.0).abs() < 1e-4, "{name}: torsion {a}, rigid {b}");
    }
}
