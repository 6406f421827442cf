//! Parity of the GPU ensemble simulation with Øye's dynamic inflow (`[model.aero]
//! dynamic_inflow`: shaders/dynamic_inflow.wgsl, its states in the kernel's RK4 stages) with
//! the CPU reference (src/model/dynamic_inflow.rs, f64), in both decompositions: 30 s of two
//! realisations of the OC3 turbine trimmed at 16 m/s (the filter's states start settled,
//! uploaded from the trim) in IEC class B turbulence, whose gusts move the blade pitch and
//! the induction the filter lags (issue 16, "CPU–GPU parity on lavapipe for every new state
//! and option"), and before them the filter's states themselves after one step.
//!
//! Fails under `CI=true` without an adapter (tests/common); `FOWT_PARITY_SEED` repeats a run.

mod common;

use common::check::{Worst, largest, zip};
use common::{
    AERO_CHANNELS, RuntimeDir, context, cpu_first_step, option_trajectories, region_3_turbulence,
    seed,
};
use fowt::ensemble::{Prepared, prepare_batch};
use fowt::gpu::simulation::Simulator;
use fowt::model::coupled;
use fowt::model::dynamic_inflow::{TimeConstants, tau1};
use fowt::scenario::Scenario;

/// Realisations per run.
const REALISATIONS: u64 = 2;

/// [`region_3_turbulence`] for 30 s, with `extra` overrides.
fn load_case(seed: u64, extra: &[&str]) -> Scenario {
    // The unsteady airfoil (on by default) off: the filter alone.
    let alone = [
        "simulation.duration=30",
        "model.aero.unsteady_airfoil=false",
    ];
    region_3_turbulence(seed, &[&alone[..], extra].concat())
}

/// Bound on the GPU's difference from the CPU, of the channel's range over the realisation:
/// the bound of tests/gpu_parity_step.rs's trajectories (f32 rounding carried through the
/// coupled state). Measured at 16 m/s (seeds 7, 11, 1797891933904608158): ≤ 1.7e-5
/// (RootMyb1), ≤ 1.1e-5 (BldPitch1), ≤ 7.1e-6 for the others, the same in both
/// decompositions (at rated wind, before the switch: 1.3e-4, BldPitch1).
const PARITY: f64 = 1e-3;
/// How far above the parity bound the filter's own effect must lie: measured at 16 m/s 0.11
/// to 0.16 of the range on the largest channel (the dynamic run's loads leave the
/// quasi-steady run's within seconds).
const EFFECT_MARGIN: f64 = 10.0;

/// The filter states of prepared realisation `p` after one RK4 step on the CPU
/// ([`cpu_first_step`]), and the bound of [`one_step_filter_states`] for it.
fn cpu_step(p: &Prepared) -> (coupled::State, f64) {
    let (x1, loads) = cpu_first_step(p);
    let t1 = tau1(
        p.scenario.rotor.tip_radius,
        loads.disc_axial_induction,
        loads.disc_normal_speed,
    );
    let fastest = TimeConstants::new(t1, 1.0).tau2;
    let w_qs = largest(
        "CPU |W_qs|",
        loads
            .elements
            .iter()
            .flat_map(|e| e.quasi_steady_induced.map(f64::abs)),
    );
    let bound = W_QS_ERROR * w_qs * p.scenario.simulation.dt / fastest;
    (x1, bound)
}

/// The f32 BEM's error on W_qs at the worst element, relative to the largest |W_qs|: the
/// elements next to the tip, where Prandtl's factor makes a steep in φ and φ's f32 solve
/// (to ~1e-5 rad, tests/gpu_parity_bem.rs) moves a by up to ~1e-4 of itself; 3e-4 leaves a
/// factor of 3 on that, 5–7 on the measured error below.
const W_QS_ERROR: f64 = 3e-4;

/// The filter states themselves after one step of dt = 0.05 s from the trimmed start (settled
/// at the trim's mean wind, so the step's change is the filter's answer to the turbulence at
/// t = 0): each element's four states on the GPU against the CPU's step. Bound: 4 ulp (f32)
/// of the largest |state| (the uploaded start's rounding) plus W_QS_ERROR of the largest
/// |W_qs| carried over the step at the filter's fastest rate, dt / τ₂ at the tip
/// (τ₂ = 0.13 τ₁): 5–8e-5 m/s against a largest change of 1.7–2.7e-3 m/s, so a filter
/// integrated wrongly (another τ, a lost stage, W_qs of the wrong stage), off by the order
/// of the change, fails. Measured: 1.2–1.3e-5 m/s (seeds 7, 11, 12345; the axial W of an element next
/// to the tip), both decompositions.
fn one_step_filter_states(sim: &Simulator, seed: u64) {
    let s = load_case(
        seed,
        &["model.aero.dynamic_inflow=true", "simulation.duration=0.05"],
    );
    let indices: Vec<u64> = (0..REALISATIONS).collect();
    let batch: Vec<Prepared> = prepare_batch(&s, &indices)
        .into_iter()
        .map(|p| p.expect("prepares"))
        .collect();
    let gpu = sim.final_inflow_states(&batch).expect("GPU run");
    let cpu: Vec<(coupled::State, coupled::State, f64)> = batch
        .iter()
        .map(|p| {
            let (x1, bound) = cpu_step(p);
            (p.state, x1, bound)
        })
        .collect();
    let elements = 3 * 17;
    let states = |x: &coupled::State, k: usize| coupled::inflow_state(x, k).to_array();
    let largest_change = largest(
        "CPU filter-state change over the step",
        cpu.iter().flat_map(|(x0, x1, _)| {
            (0..elements).flat_map(move |k| {
                zip("states", states(x1, k), states(x0, k)).map(|(a, b)| (a - b).abs())
            })
        }),
    );
    let largest_value = largest(
        "CPU |filter state|",
        cpu.iter()
            .flat_map(|(_, x1, _)| (0..elements).flat_map(move |k| states(x1, k).map(f64::abs))),
    );
    let carried = largest("bounds", cpu.iter().map(|c| c.2));
    let bound = carried + 4.0 * f32::EPSILON as f64 * largest_value;
    assert!(
        largest_change > 5.0 * bound,
        "the step's change {largest_change:.3e} m/s is not above the bound {bound:.3e}"
    );
    let mut worst = Worst::new("one step filter states, m/s (realisation, element, state)");
    for (r, (g, (_, x1, _))) in zip("realisations", &gpu, &cpu).enumerate() {
        assert_eq!(g.len(), elements, "GPU filter states of realisation {r}");
        for (k, gk) in g.iter().enumerate() {
            for (j, (a, b)) in zip("states", gk, states(x1, k)).enumerate() {
                worst.compare(*a, b, 1.0, (r, k, j));
            }
        }
    }
    println!("{worst}, bound {bound:.3e} (largest change {largest_change:.3e} m/s)");
    worst.assert_within(bound);
}

#[test]
fn dynamic_inflow_trajectories_match_the_cpu() {
    let _runtime = RuntimeDir::set("gpu_parity_inflow");
    let Some(ctx) = context() else { return };
    let seed = seed();
    println!("seed {seed} (FOWT_PARITY_SEED={seed} repeats this run)");
    let on = load_case(seed, &["model.aero.dynamic_inflow=true"]);
    let runs = option_trajectories(&ctx, &on, &load_case(seed, &[]), REALISATIONS, |sim| {
        one_step_filter_states(sim, seed)
    });
    for run in runs {
        for (channel, (parity, effect)) in AERO_CHANNELS.iter().zip(&run.channels) {
            parity.assert_within(PARITY);
            // The filter's effect is well above the parity error: a GPU that ignored the
            // filter states (or lost them) would sit at the effect's distance.
            assert!(
                effect.error() > EFFECT_MARGIN * PARITY,
                "{}, {channel}: the filter's effect {} is not above the parity bound",
                run.decomposition,
                effect.error()
            );
        }
    }
}
