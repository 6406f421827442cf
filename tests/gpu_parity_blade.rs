//! Parity of the GPU ensemble simulation with the flexible blades (shaders/blade.wgsl, the
//! 20 × 20 solve of shaders/coupled.wgsl, the deflected elements of shaders/bem.wgsl; f32,
//! both decompositions) with the CPU reference (src/model/structure/blade.rs,
//! src/model/coupled.rs, f64): the OC3 turbine trimmed at 8 m/s (below rated, where the
//! controller's torque law is continuous: tests/gpu_parity_structure.rs has why) with every
//! blade mode and every tower mode on, in turbulent wind and an irregular sea. First the
//! eighteen blade states after one step from the trimmed start (settled on the host,
//! `coupled::settle_structure`, and uploaded), then trajectories of the blade channels, the
//! blade-root moments from the flexible model, the platform, the tower and the rotor speed,
//! and the DELs; the blades' own effect (CPU, blades on against off) on the root moments is
//! checked to lie well above the parity bound, so a GPU that left the blades rigid would fail.
//!
//! Fails under `CI=true` without an adapter (tests/common); `FOWT_PARITY_SEED` repeats a run.

mod common;

use common::check::{Worst, largest, zip};
use common::{
    DECOMPOSITIONS, RuntimeDir, compare_group, context, cpu_first_step, del_parity, flexible_case,
    range_difference, run_kept, seed,
};
use fowt::backend::{self, Backend, Choice};
use fowt::channels::{BLADE_CHANNELS, PLATFORM_DOFS, TOWER_CHANNELS};
use fowt::cpu::CpuRunner;
use fowt::ensemble::{Prepared, prepare_batch};
use fowt::gpu::simulation::Simulator;
use fowt::model::coupled::{self, BLADE, BLADE_RATE};
use fowt::model::structure::blade::BLADE_COORDINATES;
use fowt::scenario::Scenario;

/// Realisations per run: lavapipe's time (two decompositions and the one-step runs) stays
/// under a minute.
const REALISATIONS: u64 = 2;

/// The trajectories' bound, of the largest range of the channel's group over the
/// realisation: tests/gpu_parity_step.rs `trajectories`' and tests/gpu_parity_structure.rs'
/// 1e-3 (f32 rounding carried through the coupled state; the blades' loads are the element
/// forces the BEM parity bounds and gravity's, from the same f32 inputs). Measured (seeds 7,
/// 11 and one clock seed, both decompositions): ≤ 4.0e-5 (PtfmPitch), the blade channels ≤ 3.2e-5
/// (OoPDefl1), RootMxb1/RootMyb1 ≤ 2.4e-5; the DELs ≤ 6.1e-4 relative (bound 1e-2).
const PARITY: f64 = 1e-3;

/// How far above [`PARITY`] the blades' own effect on the root moments must lie: measured
/// 0.078 of the range (RootMxb1) and 0.28 (RootMyb1), 78 and 280 × the bound.
const EFFECT_MARGIN: f64 = 10.0;

/// [`common::flexible_case`] with the blades' DOFs on or off.
fn load_case(seed: u64, duration: f64, blades: bool) -> Scenario {
    let dofs = ["flap1", "flap2", "edge1"].map(|d| format!("model.dofs.{d}={blades}"));
    flexible_case(seed, duration, &dofs)
}

/// Every blade state after one step of dt from the trimmed, settled start, GPU against the
/// CPU's step ([`cpu_first_step`]). Bound (tests/gpu_parity_step.rs `one_step`'s): 1e-3 of
/// the largest CPU change of a blade coordinate or rate over the step plus 4 ulp (f32) of
/// the largest |state| (the uploaded start's rounding). The start is settled, so the step's
/// change is the blades' answer to the turbulence, the waves and the azimuth's turn; a GPU
/// whose modal forces, couplings or solve were off by the order of that change fails.
/// Measured: coordinates ≤ 7.7e-7 m (bound 1.1–1.4e-5 m), rates ≤ 3.4e-5 m/s (bound
/// 1.8–4.4e-4 m/s), both decompositions.
///
/// The binary's time on lavapipe: 14–34 s with Mesa's shader cache warm, 82–197 s cold (load
/// 4–6: the blades' kernels' compile, ≈ 45–115 s for the thread kernel; BENCHMARKS.md).
fn one_step(sim: &Simulator, seed: u64) {
    let mut s = load_case(seed, 1.0, true);
    // One step, sampled at its ends (the final states are the step's end either way).
    s.simulation.duration = s.simulation.dt;
    s.simulation.output_dt = s.simulation.dt;
    let indices: Vec<u64> = (0..REALISATIONS).collect();
    let batch: Vec<Prepared> = prepare_batch(&s, &indices)
        .into_iter()
        .map(|p| p.expect("prepares"))
        .collect();
    let gpu = sim.final_states(&batch).expect("GPU run");
    let cpu: Vec<(coupled::State, coupled::State)> = batch
        .iter()
        .map(|p| (p.state, cpu_first_step(p).0))
        .collect();
    // Coordinates and rates have their own scales: each set its own bound.
    for (what, first) in [("coordinates, m", BLADE), ("rates, m/s", BLADE_RATE)] {
        let set = first..first + BLADE_COORDINATES;
        let change = largest(
            "CPU blade-state change over the step",
            cpu.iter()
                .flat_map(|(x0, x1)| set.clone().map(move |i| (x1[i] - x0[i]).abs())),
        );
        let value = largest(
            "CPU |blade state|",
            cpu.iter()
                .flat_map(|(_, x1)| set.clone().map(move |i| x1[i].abs())),
        );
        let bound = 1e-3 * change + 4.0 * f32::EPSILON as f64 * value;
        let mut worst = Worst::new(format!("one step blade {what} (realisation, state index)"));
        for (r, (g, (_, x1))) in zip("realisations", &gpu, &cpu).enumerate() {
            // Both are whole states (`coupled::State`, one length).
            for i in set.clone() {
                worst.compare(g[i], x1[i], 1.0, (r, i));
            }
        }
        println!("{worst}, bound {bound:.3e} (largest change {change:.3e})");
        assert!(
            change > 0.0,
            "the blades' {what} did not move over the step"
        );
        worst.assert_within(bound);
    }
}

#[test]
fn flexible_blade_states_trajectories_and_dels_match_the_cpu() {
    let _runtime = RuntimeDir::set("gpu_parity_blade");
    let Some(ctx) = context() else { return };
    let seed = seed();
    println!("seed {seed} (FOWT_PARITY_SEED={seed} repeats this run)");
    let on = load_case(seed, 20.0, true);
    let choice = Choice {
        backend: Backend::Gpu,
        ..Choice::default()
    };
    backend::open(&choice, &on).expect("the GPU runs the blade DOFs");
    let started = std::time::Instant::now();
    let cpu = run_kept(&CpuRunner, &on, REALISATIONS);
    let rigid = run_kept(&CpuRunner, &load_case(seed, 20.0, false), REALISATIONS);
    println!("CPU {:.1} s wall", started.elapsed().as_secs_f64());
    // The blades' own effect on the blade-root moments (the aerodynamic forces at the
    // deflected elements, the modal inertia, the deflected masses' weight): the parity
    // check below would not see a GPU that left them rigid unless it is well above the bound.
    for channel in ["RootMxb1", "RootMyb1"] {
        let effect = range_difference("CPU blades on vs off", channel, &cpu, &rigid);
        println!("{effect}");
        assert!(
            effect.error() > EFFECT_MARGIN * PARITY,
            "{channel}: the blades' effect {} is not above {EFFECT_MARGIN} × the bound",
            effect.error()
        );
    }
    for d in DECOMPOSITIONS {
        println!("{d}");
        let sim = Simulator::with_decomposition(&ctx, d);
        one_step(&sim, seed);
        let started = std::time::Instant::now();
        let gpu = run_kept(&sim, &on, REALISATIONS);
        println!("GPU {:.1} s wall", started.elapsed().as_secs_f64());
        // The tip deflections of blade 1 (out of and in plane, the same pair twice) and its
        // modal coordinates, each group of its kind's largest range.
        compare_group(&gpu, &cpu, &BLADE_CHANNELS[..4], PARITY);
        compare_group(&gpu, &cpu, &BLADE_CHANNELS[4..], PARITY);
        compare_group(&gpu, &cpu, &["RootMxb1", "RootMyb1"], PARITY);
        compare_group(&gpu, &cpu, &PLATFORM_DOFS[..3], PARITY);
        compare_group(&gpu, &cpu, &PLATFORM_DOFS[3..], PARITY);
        compare_group(&gpu, &cpu, &TOWER_CHANNELS, PARITY);
        compare_group(&gpu, &cpu, &["RotSpeed"], PARITY);
        // DELs as tests/gpu_parity_step.rs: 1e-2 relative (RootMyb1 now from the flexible
        // blade).
        let worst = del_parity("20 s", &gpu, &cpu);
        println!("{worst}");
        worst.assert_within(1e-2);
    }
}
