//! One right-hand-side evaluation of each load model, timed with criterion.
//!
//! Every parameter comes from the default scenario (`scenarios/oc3_hywind.toml`): the NREL 5 MW
//! rotor, the OC3-Hywind spar and its three mooring lines. The platform is displaced and moving
//! as it would be mid-simulation, so no model takes a shortcut reserved for the rest pose.
//! DESIGN.md §7 sets the budget these figures are read against: ≥ 1000× real time at
//! dt = 0.05 s with 4 RK4 stages leaves 12.5 µs per right-hand side, all models together.
//! BENCHMARKS.md records the figures and the machine.
//!
//! Run with `cargo bench --bench loads`; the measurement times are kept short so the whole
//! run takes well under a minute on a 2-core machine.

use criterion::{Criterion, criterion_group, criterion_main};
use fowt::model::bem::{RotorLoads, RotorState, rotor_loads};
use fowt::model::catenary::{MooringLoads, mooring_loads};
use fowt::model::frame::{Motion, Pose, Vec3};
use fowt::model::hydrostatics::buoyancy;
use fowt::model::morison::{Morison, morison_loads};
use fowt::model::waves::{Current, FrequencyGrid, Sea, WaveSpectrum};
use fowt::model::wind::Inflow;
use fowt::scenario::{self, Scenario};
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

/// A mid-simulation platform state at rated wind: mean surge offset and pitch under rotor
/// thrust (OC3-Hywind pitches ≈ 3–5° at rated), small roll and yaw so that no axis is exactly
/// aligned, and velocities of the size seen in a 6 m sea.
fn moving_platform() -> Motion {
    Motion {
        pose: Pose::from_dofs(&[
            12.0,
            0.5,
            -0.3,
            0.5_f64.to_radians(),
            4.0_f64.to_radians(),
            1.0_f64.to_radians(),
        ]),
        velocity: Vec3::new(0.8, 0.05, 0.1),
        angular_velocity: Vec3::new(0.002, 0.02, 0.001),
    }
}

/// Benchmarks `<name> warm` and `<name> cold`: `evaluate` on `state` after `warm` restored
/// the previous step's solution (each evaluation starts from it, not from its own, as in a
/// simulation) or after `cold` cleared it.
fn warm_and_cold<S>(
    c: &mut Criterion,
    name: &str,
    state: &mut S,
    warm: impl Fn(&mut S),
    cold: impl Fn(&mut S),
    evaluate: impl Fn(&mut S) -> f64,
) {
    for (start, reset) in [("warm", &warm as &dyn Fn(&mut S)), ("cold", &cold)] {
        c.bench_function(&format!("{name} {start}"), |b| {
            b.iter(|| {
                reset(state);
                evaluate(state)
            })
        });
    }
}

fn oc3() -> Scenario {
    scenario::load(Path::new("scenarios/oc3_hywind.toml"), &[]).expect("default scenario loads")
}

fn rotor(c: &mut Criterion, s: &Scenario) {
    let rotor = &s.rotor;
    let inflow = Inflow {
        hub_speed: 11.4,
        shear_exponent: s.wind.shear_exponent,
        hub_height: rotor.apex.z,
    };
    let state = RotorState {
        azimuth: 0.3,
        speed: 12.1 * std::f64::consts::PI / 30.0,
        pitch: 0.0,
    };
    let motion = moving_platform();
    let rho = s.environment.air_density;
    // The warm start a simulation holds: the solution one step (dt = 0.05 s) earlier, at the
    // platform velocity of `moving_platform` and the rotor speed of `state`.
    let dt = 0.05;
    let mut dofs = motion.pose.dofs();
    dofs[0] -= 0.8 * dt;
    dofs[4] -= 0.02 * dt;
    let earlier_motion = Motion {
        pose: Pose::from_dofs(&dofs),
        ..motion
    };
    let earlier_state = RotorState {
        azimuth: state.azimuth - state.speed * dt,
        ..state
    };
    let mut previous = RotorLoads::new(rotor);
    rotor_loads(
        rotor,
        rho,
        &inflow,
        &earlier_motion,
        &earlier_state,
        &mut previous,
    );
    warm_and_cold(
        c,
        "bem/rotor_loads 11.4 m/s 12.1 rpm shear moving",
        &mut previous.clone(),
        |out| out.elements.copy_from_slice(&previous.elements),
        RotorLoads::forget_warm_start,
        |out| {
            rotor_loads(
                rotor,
                rho,
                black_box(&inflow),
                black_box(&motion),
                black_box(&state),
                out,
            );
            out.thrust
        },
    );
}

fn mooring(c: &mut Criterion, s: &Scenario) {
    let m = &s.mooring;
    let pose = moving_platform().pose;
    // The warm start a simulation would hold: the solution one step (dt = 0.05 s) earlier,
    // at the platform velocity of `moving_platform`.
    let mut previous = pose.dofs();
    previous[0] -= 0.8 * 0.05;
    previous[4] -= 0.02 * 0.05;
    let mut out = MooringLoads::new(m);
    let mut warm0 = vec![(0.0, 0.0); m.lines.len()];
    mooring_loads(m, &Pose::from_dofs(&previous), &mut warm0, &mut out).expect("converges");
    warm_and_cold(
        c,
        "catenary/mooring_loads 3 lines",
        &mut (warm0.clone(), out),
        |(warm, _)| warm.copy_from_slice(&warm0),
        |(warm, _)| warm.fill((0.0, 0.0)),
        |(warm, out)| {
            mooring_loads(m, black_box(&pose), warm, out).expect("converges");
            out.wrench.force.x
        },
    );
}

fn morison(c: &mut Criterion, s: &Scenario) {
    let env = &s.environment;
    let model = Morison::new(&s.spar, s.morison);
    let (hs, tp) = (6.0, 10.0);
    let spectrum = WaveSpectrum::Jonswap {
        hs,
        tp,
        // IEC 61400-3 default γ (≈ 2.9 for Hs 6 m, Tp 10 s).
        gamma: None,
    };
    let grid = FrequencyGrid::around_peak(spectrum.peak_omega(), 200);
    let jonswap = Sea::irregular(
        &spectrum,
        &grid,
        0.0,
        env.water_depth,
        env.gravity,
        Current::none(),
        s.seed,
    );
    let still = Sea::still(env.water_depth, env.gravity);
    let motion = moving_platform();
    for (name, sea) in [
        ("jonswap Hs 6 m Tp 10 s 200 components", &jonswap),
        ("still water", &still),
    ] {
        c.bench_function(&format!("morison/morison_loads {name}"), |b| {
            b.iter(|| {
                morison_loads(
                    &model,
                    env,
                    black_box(sea),
                    black_box(&motion),
                    black_box(123.4),
                )
            })
        });
    }
}

fn hydrostatics(c: &mut Criterion, s: &Scenario) {
    let pose = moving_platform().pose;
    c.bench_function("hydrostatics/buoyancy tilted", |b| {
        b.iter(|| buoyancy(&s.spar, &s.environment, black_box(&pose), black_box(0.0)))
    });
}

fn loads(c: &mut Criterion) {
    let s = oc3();
    rotor(c, &s);
    mooring(c, &s);
    morison(c, &s);
    hydrostatics(c, &s);
}

criterion_group! {
    name = benches;
    // 2-core CI-class machines: 20 samples over 2 s per benchmark keeps a full run near 20 s.
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = loads
}
criterion_main!(benches);
