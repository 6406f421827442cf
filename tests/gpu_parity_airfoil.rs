//! Parity of the GPU ensemble simulation with the HGM unsteady airfoil (`[model.aero]
//! unsteady_airfoil`: shaders/unsteady_airfoil.wgsl, its states in the kernel's RK4 stages)
//! with the CPU reference (src/model/unsteady_airfoil.rs, f64), in both decompositions: the
//! HGM states themselves after one step (alone and with dynamic inflow on, whose filter's
//! states precede them on the device), then 20 s of two realisations of the OC3 turbine
//! trimmed at 16 m/s (the states start settled, uploaded from the trim) in IEC class B
//! turbulence, whose gusts move each element's α faster than the states follow (issue 16,
//! "CPU–GPU parity on lavapipe for every new state and option").
//!
//! Fails under `CI=true` without an adapter (tests/common); `FOWT_PARITY_SEED` repeats a run.

mod common;

use common::check::{Worst, largest, zip};
use common::{RuntimeDir, context, cpu_first_step, option_trajectories, region_3_turbulence, seed};
use fowt::ensemble::{Prepared, prepare_batch};
use fowt::gpu::simulation::Simulator;
use fowt::model::coupled;
use fowt::scenario::Scenario;

/// Realisations per run.
const REALISATIONS: u64 = 2;

/// [`region_3_turbulence`] for 20 s at the default dt = 0.05 s (the HGM states' exponential
/// step, src/model/rk4.rs `step_from_exponential`: the tip's λ dt ≈ 3.3, where classic RK4
/// diverged), with `extra` overrides; turbulence swings each element's α by degrees.
fn load_case(seed: u64, extra: &[&str]) -> Scenario {
    region_3_turbulence(seed, &[&["simulation.duration=20"], extra].concat())
}

/// The option under test.
const UNSTEADY: &str = "model.aero.unsteady_airfoil=true";

/// Bound on the GPU's difference from the CPU, of the channel's range over the realisation:
/// the bound of tests/gpu_parity_step.rs's trajectories (f32 rounding carried through the
/// coupled state), as tests/gpu_parity_inflow.rs. Measured at 16 m/s, dt 0.025 s before the
/// exponential step (seeds 7, 12345, 1797891933904608158): ≤ 2.3e-5 (RtAeroFxh), ≤ 1.6e-5
/// (BldPitch1), ≤ 1.8e-5 (RotTorq), the same in both decompositions (at rated wind, before
/// the switch to 16 m/s: ≤ 2.2e-4); at dt 0.05 s with it (one clock seed): ≤ 1.5e-5
/// (BldPitch1), ≤ 9.4e-6 (RootMyb1), ≤ 4.6e-6 (RtAeroFxh), both decompositions.
const PARITY: f64 = 1e-3;
/// How far above the parity bound the unsteady airfoil's own effect must lie on at least
/// one channel: a GPU that ignored the HGM states (static polars) would sit at the effect's
/// distance from the CPU. Measured at 16 m/s: 0.21 to 0.55 of the range on the largest
/// channel, RotTorq (from
/// the first sample on: the states start settled at the trim's mean wind and lag the
/// turbulent wind's α at t = 0).
const EFFECT_MARGIN: f64 = 10.0;

/// The f32 BEM's error on an element's α, rad: φ's f32 solve to ~1e-5 rad
/// (tests/gpu_parity_bem.rs), with a factor of 3.
const ALPHA_ERROR: f64 = 3e-5;

/// The HGM states themselves after one step from the trimmed start (settled at the trim's
/// mean wind, so the step's change is the states' answer to the turbulence at t = 0): each
/// element's four states on the GPU against the CPU's step, state by state. Bound for state
/// j: 4 ulp (f32) of its largest |value| (the uploaded start's rounding) plus its target's
/// sensitivity to α times ALPHA_ERROR (over one step a state moves at most the whole way to
/// its target: the exponential step's factor 1 − e^{−λ dt} < 1): A₂ ≤ 1 for x₁, x₂ (targets
/// A_i α₃₄), the largest C_lα for x₃ (target C_lα (α_E − α₀)) and 1 for x₄ (f_st ∈ [0, 1]
/// follows x₃ only, second order within a step: a loose bound). Measured at dt 0.025 s with
/// classic RK4 (seeds 7, 11, 12345): x₁ ≤ 6.6e-7, x₂ ≤ 4.3e-6, x₃ ≤ 2.6e-5, x₄ ≤ 1.3e-6 (an
/// element next to the tip); at dt 0.05 s with the exponential step (one clock seed, alone
/// and with dynamic inflow): x₁ ≤ 1.9e-7, x₂ ≤ 8.3e-7, x₃ ≤ 5.9e-6, x₄ ≤ 2.2e-6, both
/// decompositions; each state's change over the step 50× its bound or more (5× asserted).
/// With `also` (dynamic inflow) on too, the HGM states' blocks follow the filter's on the
/// device (src/gpu/simulation/upload.rs `aero_options`).
fn one_step_states(sim: &Simulator, seed: u64, also: &[&str]) {
    let s = load_case(
        seed,
        &[&[UNSTEADY, "simulation.duration=0.05"], also].concat(),
    );
    let indices: Vec<u64> = (0..REALISATIONS).collect();
    let batch: Vec<Prepared> = prepare_batch(&s, &indices)
        .into_iter()
        .map(|p| p.expect("prepares"))
        .collect();
    let gpu = sim.final_airfoil_states(&batch).expect("GPU run");
    let cpu: Vec<(coupled::State, coupled::State)> = batch
        .iter()
        .map(|p| (p.state, cpu_first_step(p).0))
        .collect();
    let lift_slope = largest(
        "C_lα of the HGM airfoils",
        s.rotor
            .unsteady_airfoils
            .iter()
            .flatten()
            .map(|f| f.lift_slope),
    );
    let sensitivity = [1.0, 1.0, lift_slope, 1.0];
    let elements = 3 * 17;
    let states = |x: &coupled::State, k: usize| coupled::airfoil_state(x, k).to_array();
    for j in 0..4 {
        let per = |x: &coupled::State, k: usize| states(x, k)[j];
        let largest_change = largest(
            "CPU HGM-state change over the step",
            cpu.iter()
                .flat_map(|(x0, x1)| (0..elements).map(move |k| (per(x1, k) - per(x0, k)).abs())),
        );
        let largest_value = largest(
            "CPU |HGM state|",
            cpu.iter()
                .flat_map(|(_, x1)| (0..elements).map(move |k| per(x1, k).abs())),
        );
        let bound = sensitivity[j] * ALPHA_ERROR + 4.0 * f32::EPSILON as f64 * largest_value;
        let mut worst = Worst::new(format!(
            "one step HGM state x{} (realisation, element)",
            j + 1
        ));
        for (r, (g, (_, x1))) in zip("realisations", &gpu, &cpu).enumerate() {
            assert_eq!(g.len(), elements, "GPU HGM states of realisation {r}");
            for (k, gk) in g.iter().enumerate() {
                worst.compare(gk[j], per(x1, k), 1.0, (r, k));
            }
        }
        println!("{worst}, bound {bound:.3e} (largest change {largest_change:.3e})");
        worst.assert_within(bound);
        assert!(
            largest_change > 5.0 * bound,
            "x{}: the step's change {largest_change:.3e} is not above the bound {bound:.3e}",
            j + 1
        );
    }
}

#[test]
fn unsteady_airfoil_trajectories_match_the_cpu() {
    let _runtime = RuntimeDir::set("gpu_parity_airfoil");
    let Some(ctx) = context() else { return };
    let seed = seed();
    println!("seed {seed} (FOWT_PARITY_SEED={seed} repeats this run)");
    let (on, off) = (
        load_case(seed, &[UNSTEADY]),
        load_case(seed, &["model.aero.unsteady_airfoil=false"]),
    );
    let runs = option_trajectories(&ctx, &on, &off, REALISATIONS, |sim| {
        one_step_states(sim, seed, &[]);
        one_step_states(sim, seed, &["model.aero.dynamic_inflow=true"]);
    });
    for run in runs {
        let mut effect = Worst::new(format!(
            "{}: the unsteady airfoil's largest effect (channel)",
            run.decomposition
        ));
        for (c, (parity, own)) in run.channels.iter().enumerate() {
            parity.assert_within(PARITY);
            effect.add(own.error(), c);
        }
        println!("{effect}");
        assert!(
            effect.error() > EFFECT_MARGIN * PARITY,
            "the unsteady airfoil's effect {} is not above the parity bound",
            effect.error()
        );
    }
}
