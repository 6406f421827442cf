//! Parity of the GPU ensemble simulation with the flexible structure (shaders/tower.wgsl,
//! shaders/drivetrain.wgsl, f32, both decompositions) with the CPU reference
//! (src/model/structure/tower.rs, drivetrain.rs, f64): 30 s trajectories of the OC3 turbine in
//! turbulent wind and an irregular sea with every tower mode and the drivetrain's torsion on,
//! the bounds of tests/gpu_parity_step.rs `trajectories` for the platform DOFs, the tower's
//! and the drivetrain's channels and the tower-top loads, and its DEL bound for the fatigue
//! channels (the tower-base moment now from the flexible model).
//!
//! The wind is 8 m/s, below rated, from its trimmed operating point: there the controller's torque law is continuous in the
//! generator speed and the blades stay at fine pitch. Near rated the law switches to region 3
//! when the pitch passes 1°, and the torque then ramps at its rate limit: a switch one step
//! apart on the two sides (f32 against f64) shifts the ramp by a step (750 N·m on the
//! high-speed shaft), which the shaft torque and the nacelle's roll moment carry as ≈ 7 % of
//! their range — a difference of the controller's timing, not of the structure's model.
//!
//! Fails under `CI=true` without an adapter (tests/common); `FOWT_PARITY_SEED` repeats a run.

mod common;

use common::check::{Worst, largest, smallest, zip};
use common::{DECOMPOSITIONS, RuntimeDir, context, del_parity, flexible_case, seed};
use fowt::channels::{PLATFORM_DOFS, TOWER_CHANNELS};
use fowt::cpu::CpuRunner;
use fowt::ensemble::{self, Realisation};
use fowt::gpu::simulation::Simulator;
use fowt::output::{Record, Status};
use fowt::scenario::Scenario;

/// Realisations per run: each has its own wind and sea, 16 spread the f32 error over enough
/// histories while keeping lavapipe's share of CI under a minute.
const REALISATIONS: u64 = 16;

/// [`common::flexible_case`] over 30 s with the drivetrain's torsion on too.
fn load_case(seed: u64) -> Scenario {
    flexible_case(seed, 30.0, &["model.dofs.drivetrain=true".to_string()])
}

fn series<'a>(r: &'a Realisation, channel: &str) -> &'a [f64] {
    let record: &Record = r.series.as_ref().expect("kept");
    record.column(channel).expect("channel")
}

/// Each channel of `group` within `bound` of the largest range of the group's channels over
/// the realisation (the scale of tests/gpu_parity_step.rs `trajectories`).
fn compare_group(gpu: &[Realisation], cpu: &[Realisation], group: &[&str], bound: f64) {
    let range = |r: &Realisation, channel: &str| {
        let what = format!("{channel} CPU samples of realisation {}", r.index);
        let x = series(r, channel);
        largest(&what, x.iter().copied()) - smallest(&what, x.iter().copied())
    };
    for channel in group {
        let mut worst = Worst::new(format!(
            "30 s {channel}, of its group's largest range (realisation, sample)"
        ));
        for (g, c) in zip("realisations", gpu, cpu) {
            let scale = largest("ranges", group.iter().map(|k| range(c, k)));
            let scale = scale.max(f64::MIN_POSITIVE);
            for (k, (a, b)) in zip(channel, series(g, channel), series(c, channel)).enumerate() {
                worst.compare(*a, *b, scale, (g.index, k));
            }
        }
        println!("{worst}");
        worst.assert_within(bound);
    }
}

fn trajectories(sim: &Simulator, seed: u64) {
    let s = load_case(seed);
    let indices: Vec<u64> = (0..REALISATIONS).collect();
    let gpu = ensemble::run(sim, &s, &indices, &indices).expect("GPU run");
    let cpu = ensemble::run(&CpuRunner, &s, &indices, &indices).expect("CPU run");
    for (g, c) in zip("GPU vs CPU realisations", &gpu, &cpu) {
        assert_eq!(g.index, c.index, "realisation order");
        assert_eq!(c.status, Status::Ok, "CPU realisation {}", c.index);
        assert_eq!(g.status, Status::Ok, "GPU realisation {}", g.index);
    }
    // 1e-3, tests/gpu_parity_step.rs `trajectories`' bound: the tower adds four modes whose
    // loads are the rotor's and gravity's, computed from the same f32 inputs.
    compare_group(&gpu, &cpu, &PLATFORM_DOFS[..3], 1e-3);
    compare_group(&gpu, &cpu, &PLATFORM_DOFS[3..], 1e-3);
    compare_group(&gpu, &cpu, &TOWER_CHANNELS, 1e-3);
    // The loads on the deflected tower top, of their kind's largest range: 1e-3 as well.
    compare_group(&gpu, &cpu, &["YawBrFxp", "YawBrFyp", "YawBrFzp"], 1e-3);
    compare_group(&gpu, &cpu, &["YawBrMxp", "YawBrMyp", "YawBrMzp"], 1e-3);
    compare_group(&gpu, &cpu, &["TwrBsMxt", "TwrBsMyt"], 1e-3);
    // The drivetrain: rotor and generator speeds, and the shaft torque through the spring.
    compare_group(&gpu, &cpu, &["RotSpeed"], 1e-3);
    compare_group(&gpu, &cpu, &["GenSpeed"], 1e-3);
    compare_group(&gpu, &cpu, &["LSShftTq"], 1e-3);
    // DELs as tests/gpu_parity_step.rs: 1e-2 relative.
    let worst = del_parity("30 s", &gpu, &cpu);
    println!("{worst}");
    worst.assert_within(1e-2);
}

#[test]
fn flexible_structure_trajectories_and_dels_match_the_cpu() {
    let _runtime = RuntimeDir::set("gpu_parity_structure");
    let Some(ctx) = context() else { return };
    let seed = seed();
    println!("seed {seed} (FOWT_PARITY_SEED={seed} repeats this run)");
    for d in DECOMPOSITIONS {
        println!("{d}");
        trajectories(&Simulator::with_decomposition(&ctx, d), seed);
    }
}
