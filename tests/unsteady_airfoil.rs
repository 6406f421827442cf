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
use fowt::model::unsteady_airfoil::{HgmAirfoil, HgmState, SectionInputs, UnsteadyCoefficients};
use fowt::model::wind::Inflow;
use fowt::output::Status;
use fowt::scenario::Scenario;
use fowt::scenario::tables::read_polar;
use std::collections::BTreeMap;

/// The OC3 r-test time step (`DT = 0.0125` s in 5MW_OC3Spar_DLL_WTurb_WavesIrr.fst), where
/// classic RK4 (the checks below that step the model and the standalone HGM with it) is
/// accurate on HGM's fastest time constant at the tip, T_p T_u ≈ 1.7 · 1.4 m / (2 · 80 m/s)
/// ≈ 0.015 s; the runners' exponential step (src/model/rk4.rs `step_from_exponential`) is
/// checked at the default 0.05 s below.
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
    let quasi = scenario(&[&base[..], &["model.aero.unsteady_airfoil=false"]].concat());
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

/// A section pitching through α(t) = mean + amplitude sin 2π f t (rad) at relative speed
/// `speed` (m/s), chord `chord` (m), with its pitch rate: α at the aerodynamic centre, α₃₄ =
/// α + ω (c/2)/W (the r-test driver's inputs, tests/unsteady_reference.rs).
fn pitching(
    mean_deg: f64,
    amplitude_deg: f64,
    frequency: f64,
    speed: f64,
    chord: f64,
) -> impl Fn(f64) -> SectionInputs {
    move |t| {
        let w = 2.0 * PI * frequency;
        let alpha = (mean_deg + amplitude_deg * (w * t).sin()).to_radians();
        let rate = amplitude_deg.to_radians() * w * (w * t).cos();
        SectionInputs {
            alpha_34: alpha + rate * chord / 2.0 / speed,
            alpha_ac: alpha,
            speed,
            pitch_rate: rate,
            chord,
        }
    }
}

/// The HGM states and (C_l, C_d) at one instant.
type Sample = ([f64; 4], (f64, f64));

/// A section's inputs over time.
type Drive = Box<dyn Fn(f64) -> SectionInputs>;

/// HGM under `inputs(t)` from its steady state at t = 0 over `steps` steps of dt, by the
/// coupled model's scheme (`exponential`: rk4::step_from_exponential with the rates at the
/// step's start, as src/model/coupled.rs `step_from`) or by classic RK4; the states and
/// (C_l, C_d) at every step's end, `None` from the first state that is not finite.
fn hgm_history(
    foil: &HgmAirfoil,
    inputs: &dyn Fn(f64) -> SectionInputs,
    dt: f64,
    steps: usize,
    exponential: bool,
) -> Option<Vec<Sample>> {
    let f = |t: f64, x: &[f64; 4]| {
        Ok::<_, ()>(
            foil.derivative(&HgmState::from_array(x), &inputs(t))
                .to_array(),
        )
    };
    let mut x = foil.steady_state(&inputs(0.0)).to_array();
    let mut out = Vec::with_capacity(steps);
    for i in 0..steps {
        let t = i as f64 * dt;
        let rates = if exponential {
            foil.rates(&inputs(t))
        } else {
            [0.0; 4]
        };
        x = rk4::step_from_exponential(&x, &f(t, &x).unwrap(), t, dt, &rates, f).unwrap();
        if !x.iter().all(|v| v.is_finite() && v.abs() < 1e6) {
            return None;
        }
        let c = foil.coefficients(&HgmState::from_array(&x), &inputs(t + dt));
        out.push((x, (c.cl, c.cd)));
    }
    Some(out)
}

/// The NREL 5 MW airfoil `name` with its HGM data (scenarios/data/nrel5mw).
fn nrel_foil(name: &str) -> HgmAirfoil {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/data/nrel5mw");
    let polar = read_polar(&root.join(format!("airfoils/{name}.csv"))).expect("polar");
    let text = std::fs::read_to_string(root.join("airfoils_unsteady.toml")).expect("toml");
    let table: BTreeMap<String, UnsteadyCoefficients> = toml::from_str(&text).expect("parses");
    HgmAirfoil::new(&polar, table[name]).expect("HGM data")
}

/// The largest difference over the last of `cycles` cycles of each state x₁..x₄, C_l and
/// C_d between HGM at dt (exponential step) and the classic RK4 reference at dt/8.
fn errors_at(
    foil: &HgmAirfoil,
    inputs: &dyn Fn(f64) -> SectionInputs,
    dt: f64,
    steps_per_cycle: usize,
    cycles: usize,
) -> Vec<Worst<usize>> {
    let n = steps_per_cycle * cycles;
    let coarse = hgm_history(foil, inputs, dt, n, true).expect("finite at dt");
    let fine = hgm_history(foil, inputs, dt / 8.0, 8 * n, false).expect("finite at dt/8");
    let names = ["x1", "x2", "x3", "x4", "C_l", "C_d"];
    let mut worst: Vec<Worst<usize>> = names.iter().map(|n| Worst::new(*n)).collect();
    let fine_at_coarse: Vec<_> = fine.iter().skip(7).step_by(8).collect();
    for (i, (c, f)) in zip("steps", &coarse, &fine_at_coarse)
        .enumerate()
        .skip(n - steps_per_cycle)
    {
        let got = [c.0[0], c.0[1], c.0[2], c.0[3], c.1.0, c.1.1];
        let want = [f.0[0], f.0[1], f.0[2], f.0[3], f.1.0, f.1.1];
        for (w, (g, r)) in worst.iter_mut().zip(got.iter().zip(&want)) {
            w.compare(*g, *r, 1.0, i);
        }
    }
    worst
}

#[test]
fn the_exponential_step_is_accurate_at_the_default_step() {
    // The default dt = 0.05 s against classic RK4 at dt/8 = 0.00625 s (|λ dt| ≤ 0.42 there:
    // RK4's error ~ (λ dt)⁵/120 of a step's change, < 1e-4 of it), over the third of three
    // 1 Hz pitching cycles, 20 steps a cycle:
    // - the r-test case (tests/unsteady_reference.rs: DU21_A17, 7.5° ± 2°, 40 m/s, chord
    //   3.5 m, λ dt ≤ 0.67);
    // - the NREL 5 MW tip (NACA64_A17, chord 1.419 m, W = 80 m/s: 1/(T_p T_u) = 66 1/s,
    //   λ dt = 3.3) pitching 12° ± 8° through the polar's stall, where classic RK4 at 0.05 s
    //   diverges (its factor 1 − z + z²/2 − z³/6 + z⁴/24 at z = 3.3 is 2.1 a step).
    let tip = nrel_foil("NACA64_A17");
    let tip_inputs = pitching(12.0, 8.0, 1.0, 80.0, 1.419);
    assert!(tip.rates(&tip_inputs(0.0))[2] * 0.05 > 3.0);
    assert!(
        hgm_history(&tip, &tip_inputs, 0.05, 60, false).is_none(),
        "classic RK4 at 0.05 s diverges on the tip's states"
    );
    let cases: [(&str, HgmAirfoil, Drive); 2] = [
        (
            "r-test DU21",
            nrel_foil("DU21_A17"),
            Box::new(pitching(7.5, 2.0, 1.0, 40.0, 3.5)),
        ),
        ("NREL 5 MW tip", tip, Box::new(tip_inputs)),
    ];
    // Bounds at 0.05 s, 2× the measured (DU21: C_l 2.3e-4, C_d 4.2e-6, x₃ 4.4e-4, x₄ 2.8e-4;
    // tip: C_l 2.5e-2, C_d 6.4e-4, x₃ 2.9e-2, x₄ 1.8e-2; x₁, x₂ ≤ 1.1e-5 in both). The tip's
    // 0.025 in C_l is 1.7 % of the static maximum 1.453, at 20 steps through a cycle of stall;
    // the r-test case's 2.3e-4 is 1/4 of tests/unsteady_reference.rs's integration bound on
    // the driver's 1/60 s step (1e-4 at 1/240 s). And the order: halving dt cuts the C_l error
    // by 7.9 (DU21) and 4.9 (tip) — third order in the coupled states (the replaced third
    // stage; x₁, x₂, lags of the inputs alone, by 16: fourth) — so more than 4 is asked,
    // which a first-order scheme (2) or a lag integrated wrongly (no convergence) fails.
    let bounds = [
        [2e-5, 2e-5, 1e-3, 6e-4, 5e-4, 1e-5],
        [2e-5, 2e-5, 6e-2, 4e-2, 5e-2, 1.3e-3],
    ];
    for ((name, foil, inputs), bound) in cases.iter().zip(bounds) {
        let at = |dt: f64| errors_at(foil, inputs.as_ref(), dt, (1.0 / dt).round() as usize, 3);
        let (coarse, half) = (at(0.05), at(0.025));
        for ((c, h), b) in coarse.iter().zip(&half).zip(bound) {
            println!(
                "{name}: {c} (0.05 s); {h} (0.025 s); ratio {:.1}",
                c.error() / h.error()
            );
            c.assert_within(b);
        }
        let ratio = coarse[4].error() / half[4].error();
        assert!(ratio > 4.0, "{name}: C_l error ratio {ratio}");
    }
}

#[test]
fn the_coupled_model_runs_the_default_step_with_the_unsteady_airfoil() {
    // The OC3 deck's turbine at 16 m/s in class B turbulence, 60 s, at the default dt = 0.05 s
    // (refused before: classic RK4 on the tip's states diverged within 20 s) against the same
    // at 0.0125 s (the OC3 deck's DT), next to the same two steps without the option: the
    // HGM states' integration adds to the step's difference no more than the mechanics' own.
    let case = |dt: &str, unsteady: &str| {
        let s = common::region_3_turbulence(7, &["simulation.duration=60", dt, unsteady]);
        let out = run(&s, &RunOptions::default());
        assert!(matches!(out.status, Status::Ok), "{}", out.status);
        out.record
    };
    let on = "model.aero.unsteady_airfoil=true";
    let off = "model.aero.unsteady_airfoil=false";
    let fine = "simulation.dt=0.0125";
    let default = "simulation.dt=0.05";
    let (a, b) = (case(default, on), case(fine, on));
    let (c, d) = (case(default, off), case(fine, off));
    for name in ["RotThrust", "RotTorq", "GenPwr", "BldPitch1", "PtfmPitch"] {
        let diff = |x: &fowt::output::Record, y: &fowt::output::Record| {
            let (x, y) = (
                x.column(name).expect("channel"),
                y.column(name).expect("channel"),
            );
            let scale = largest(
                "range",
                [y.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                    - y.iter().copied().fold(f64::INFINITY, f64::min)],
            );
            let mut w = Worst::new(format!("{name}: dt 0.05 vs 0.0125 s, of the range"));
            for (k, (p, q)) in zip(name, x, y).enumerate() {
                w.compare(*p, *q, scale, k);
            }
            w
        };
        let (with, without) = (diff(&a, &b), diff(&c, &d));
        println!("unsteady airfoil on: {with}\n                 off: {without}");
        // Measured with/without 0.53–1.06 (RotThrust 1.30e-3 vs 2.35e-3 of the range, the
        // rest ≤ 4.6e-3 either way): 1.5× leaves the margin; a lag integrated off by per
        // cents of C_l at the tip (classic RK4 diverges) moves these by far more.
        assert!(
            with.error() <= 1.5 * without.error(),
            "{name}: {} vs {}",
            with.error(),
            without.error()
        );
    }
}
