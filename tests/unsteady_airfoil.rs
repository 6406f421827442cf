//! Verification of the HGM unsteady airfoil in the coupled model (`[model.aero]
//! unsteady_airfoil`, src/model/unsteady_airfoil.rs, src/model/bem.rs "Unsteady airfoil", the
//! states in src/model/coupled.rs): in attached steady flow the elements keep the static
//! polar's loads, and a blade pitching through stall gives each element the dynamic-stall
//! loop of the standalone model driven by the element's own α and W (issue 16, "Checks:
//! dynamic stall").

mod common;

use common::aero::{Trimmed, aero_only, assert_dynamic_stall_loop, scenario};
use common::check::{Worst, largest, zip};
use std::f64::consts::PI;
use std::path::Path;

use fowt::cpu::{RunOptions, run};
use fowt::model::bem::{ElementSolution, RotorLoads, RotorState, rotor_loads};
use fowt::model::coupled::{self, AIRFOIL, Workspace};
use fowt::model::rk4;
use fowt::model::unsteady_airfoil::{HgmState, SectionInputs};
use fowt::model::wind::Inflow;
use fowt::output::Status;
use fowt::scenario::Scenario;

/// The OC3 r-test time step (`DT = 0.0125` s in 5MW_OC3Spar_DLL_WTurb_WavesIrr.fst): HGM's
/// fastest time constant at the tip, T_p T_u ≈ 1.7 · 1.4 m / (2 · 80 m/s) ≈ 0.015 s, needs
/// dt ≲ 0.04 s for RK4's stability (|λ dt| < 2.8); the default 0.05 s is beyond it.
const DT: &str = "simulation.dt=0.0125";

/// The element's lift coefficient from its loads: N′ = q (c_l cos φ + c_d sin φ),
/// T′ = q (c_l sin φ − c_d cos φ), q = ½ ρ W² c, so c_l = (N′ cos φ + T′ sin φ) / q.
fn lift(e: &ElementSolution, chord: f64, air_density: f64) -> f64 {
    let q = 0.5 * air_density * e.relative_speed.powi(2) * chord;
    let (s, c) = e.phi.sin_cos();
    (e.normal_force * c + e.tangential_force * s) / q
}

#[test]
fn attached_flow_keeps_the_static_polar() {
    // Region 2 (8 m/s, fine pitch): no element stalls. At the trimmed start each element's
    // HGM states are its steady state, whose C_l, C_d are the static polar's wherever
    // f_st ∈ [0, 1] (module docs of src/model/unsteady_airfoil.rs): the element loads equal the
    // static-polar BEM's but for rounding, and the states' derivative vanishes. Without the
    // tower's potential flow (on by default): its dip as a blade passes the tower lasts
    // ≈ 0.1 s at the tip, which HGM lags by design (7.7e-3 of the largest thrust over the
    // run below), so it is no slowly varying α.
    let base = [
        DT,
        "wind.speed=8",
        "simulation.duration=30",
        "model.aero.tower_potential=false",
    ];
    let trimmed = Trimmed::new(&[&base[..], &["model.aero.unsteady_airfoil=true"]].concat());
    let (s, sys) = (&trimmed.scenario, &trimmed.system);
    let (x0, c) = (trimmed.start, trimmed.controller);
    assert!(s.rotor.unsteady_airfoils.iter().flatten().count() == 6);
    let env = s.environment;
    let inputs = trimmed.inputs(c.pitch);
    let mut ws = Workspace::new(sys);
    let dx = coupled::derivative(sys, &inputs, 0.0, &x0, &mut ws).expect("evaluates");
    let mut static_loads = RotorLoads::new(&s.rotor);
    let state = RotorState {
        azimuth: x0[coupled::AZIMUTH],
        speed: x0[coupled::ROTOR_SPEED],
        pitch: c.pitch,
    };
    let inflow = Inflow {
        hub_speed: s.wind.speed,
        shear_exponent: s.wind.shear_exponent,
        hub_height: s.rotor.apex.z,
    };
    rotor_loads(
        &s.rotor,
        env.air_density,
        &inflow,
        &coupled::motion(&x0),
        &state,
        &mut static_loads,
    );
    let scale = largest(
        "|N′| of the static polar",
        static_loads.elements.iter().map(|e| e.normal_force.abs()),
    );
    let mut loads = Worst::new("HGM vs static element loads, of the largest |N′|");
    for (k, (u, q)) in zip("elements", &ws.rotor.elements, &static_loads.elements).enumerate() {
        loads.compare(u.normal_force, q.normal_force, scale, (k, "N'"));
        loads.compare(u.tangential_force, q.tangential_force, scale, (k, "T'"));
    }
    println!("{loads}");
    // Rounding only: C_l = f C_l,inv + (1 − f) C_l,fs with f from the same interpolated
    // values, ~1e-15 relative; 1e-10 leaves the f64 margin and fails on any lag of α.
    loads.assert_within(1e-10);
    let rate = largest(
        "|ẋ| of the HGM states at the start",
        dx[AIRFOIL..].iter().map(|v| v.abs()),
    );
    println!("HGM states' largest |ẋ| at the start: {rate:.2e}");
    assert!(rate < 1e-8, "{rate}");

    // And a 30 s steady run keeps the static-polar run's rotor loads: the elements' α vary
    // 1P with shear and tilt, slowly against T_u ≈ 0.02–0.2 s, so HGM's lag moves the loads
    // by little (measured 7.6e-4 of the largest thrust, 5.3e-4 of the largest power, with
    // the controller and platform answering); bound 2e-3, where the static polar not
    // returned or a lag of the mean would move them by per cents.
    let quasi = scenario(&base);
    for name in ["RotThrust", "GenPwr"] {
        let column = |s: &Scenario| {
            let out = run(s, &RunOptions::default());
            assert!(matches!(out.status, Status::Ok), "{}", out.status);
            out.record.column(name).expect("channel").to_vec()
        };
        let (a, b) = (column(&quasi), column(s));
        let scale = largest("|static-polar value|", a.iter().map(|v| v.abs()));
        let mut worst = Worst::new(format!("{name}: HGM vs static polar, of the largest"));
        for (k, (x, y)) in zip(name, &a, &b).enumerate() {
            worst.compare(*y, *x, scale, k);
        }
        println!("{worst}");
        worst.assert_within(2e-3);
    }
}

#[test]
fn a_pitching_blade_traces_the_dynamic_stall_loop() {
    // The trimmed rotor at 11.4 m/s with the platform, azimuth and speed held, its pitch
    // oscillating so that an outboard NACA64_A17 element's α swings 12° ± 8° through the
    // polar's stall (static C_l max 1.453 at 13.5°) at reduced frequency k = ω T_u ≈ 0.1,
    // the standalone check's (tests/unsteady_aero.rs) wired through the element. The pitch
    // is the controller's, held over each step, so each step's α and W are constant and
    // the standalone HGM under the same held inputs is the same RK4: the element must match
    // it to rounding. The loop then shows the dynamic stall.
    let trimmed = Trimmed::new(&[
        DT,
        "model.aero.unsteady_airfoil=true",
        "wind.shear_exponent=0",
    ]);
    let (s, sys) = (&trimmed.scenario, &trimmed.system);
    let (x0, c) = (trimmed.start, trimmed.controller);
    let env = s.environment;
    let inputs = |pitch: f64| trimmed.inputs(pitch);
    let k = s
        .rotor
        .elements
        .iter()
        .position(|e| s.rotor.polars[e.polar].name == "NACA64_A17" && e.r > 50.0)
        .expect("an outboard NACA64_A17 element");
    let element = s.rotor.elements[k];
    let foil = s.rotor.unsteady_airfoils[element.polar]
        .clone()
        .expect("HGM data");
    let mut ws = Workspace::new(sys);
    coupled::derivative(sys, &inputs(c.pitch), 0.0, &x0, &mut ws).expect("evaluates");
    let start = ws.rotor.elements[k];
    let tu = element.chord / (2.0 * start.relative_speed);
    let omega = 0.1 / tu;
    let offset = 12f64.to_radians() - start.alpha;
    let amplitude = 8f64.to_radians();
    println!(
        "element {k} (r {:.2} m, chord {:.3} m): α {:.2}° at the trim, W {:.1} m/s, T_u {tu:.4} s, ω {omega:.2} rad/s",
        element.r,
        element.chord,
        start.alpha.to_degrees(),
        start.relative_speed
    );
    let dt = s.simulation.dt;
    let period = 2.0 * PI / omega;
    let steps = (4.0 * period / dt).ceil() as usize;
    let mut x = x0;
    // The standalone model under the element's held inputs, from the same start.
    let mut reference = coupled::airfoil_state(&x0, k).to_array();
    let mut parity = Worst::new("element C_l vs standalone HGM under its inputs");
    let mut cycle = Vec::new();
    for i in 0..steps {
        let t = i as f64 * dt;
        let pitch = c.pitch - offset - amplitude * (omega * t).sin();
        let held = inputs(pitch);
        coupled::derivative(sys, &held, t, &x, &mut ws).expect("evaluates");
        let e = ws.rotor.elements[k];
        let section = SectionInputs::rigid(e.alpha, e.relative_speed, element.chord);
        let want = foil
            .coefficients(&HgmState::from_array(&reference), &section)
            .cl;
        let got = lift(&e, element.chord, env.air_density);
        parity.compare(got, want, 1.0, i);
        if t >= 3.0 * period {
            cycle.push((e.alpha, got));
        }
        x = rk4::step(&x, t, dt, |t, x| {
            coupled::derivative(sys, &held, t, x, &mut ws).map(aero_only)
        })
        .expect("steps");
        reference = rk4::step(&reference, t, dt, |_, r| {
            Ok::<_, ()>(
                foil.derivative(&HgmState::from_array(r), &section)
                    .to_array(),
            )
        })
        .expect("steps");
    }
    println!("{parity}");
    // The same RK4 on the same held inputs; the element's C_l recovered from its forces
    // through φ: rounding of a few 1e-16 relative, so 1e-10.
    parity.assert_within(1e-10);

    // As the standalone loop (measured there 1.692 up, 1.358 down, ×1.17; here 1.651 up,
    // 1.467 down, ×1.136: no pitch rate in the element's inputs, and α a staircase).
    assert_dynamic_stall_loop(&cycle, |a| foil.polar().coefficients(a).cl);
}

#[test]
fn a_step_too_long_for_the_hgm_states_is_refused() {
    // The default dt = 0.05 s: the tip's HGM states (T_p T_u ≈ 0.015 s) make RK4 diverge
    // within 20 s (measured: the platform rolls past 60° at 18.3 s); the build refuses it by
    // name with the largest stable step, and the OC3 deck's 0.0125 s passes.
    let overrides = ["model.aero.unsteady_airfoil=true".to_string()];
    let refused = fowt::scenario::load(Path::new("scenarios/oc3_hywind.toml"), &overrides)
        .expect_err("dt = 0.05 s refused")
        .to_string();
    println!("{refused}");
    assert!(
        refused.contains("simulation.dt") && refused.contains("unsteady_airfoil"),
        "{refused}"
    );
    scenario(&[DT, "model.aero.unsteady_airfoil=true"]);
}
