//! Parity of the GPU ensemble simulation (shaders/kernels/simulate.wgsl, f32, in both
//! decompositions: a thread and a workgroup per realisation) with the CPU reference
//! (`fowt::cpu::run`, f64), issue 4's items 2: one RK4 step, and 60 s trajectories of 64
//! realisations of the OC3 load case in turbulent wind and an irregular sea, each with
//! its own random streams (the scenario seed is drawn afresh each run and printed).
//!
//! Fails under `CI=true` without an adapter (tests/common); `FOWT_PARITY_SEED` repeats a run.

mod common;

use common::check::{Worst, largest, zip};
use common::{
    DECOMPOSITIONS, RuntimeDir, context, controller_events, del_parity, dof_trajectory_errors,
    kept_series, seed,
};
use fowt::channels::PLATFORM_DOFS;
use fowt::cpu::CpuRunner;
use fowt::ensemble::{self, Realisation};
use fowt::gpu::simulation::{GpuSettings, Simulator};
use fowt::output::Status;
use fowt::scenario::{self, Scenario};
use std::path::Path;

/// Realisations per run.
const REALISATIONS: u64 = 64;

/// The OC3 turbine at rated wind with IEC class B turbulence in a JONSWAP sea (Hs 4 m,
/// Tp 10 s, 50 components), with `duration` and the scenario seed `seed`, started at rest
/// (`initial.mode = "given"`): the start-up's large motion is what these bounds are scaled by.
fn load_case(duration: f64, output_dt: f64, seed: u64) -> Scenario {
    let sets = [
        "initial.mode=given".to_string(),
        format!("simulation.duration={duration}"),
        format!("simulation.output_dt={output_dt}"),
        format!("seed={seed}"),
        "wind.ti=0.14".into(),
        "waves.hs=4".into(),
        "waves.tp=10".into(),
        "waves.components=50".into(),
    ];
    scenario::load(Path::new("scenarios/oc3_hywind.toml"), &sets).expect("load case")
}

/// Both runners on realisations 0..REALISATIONS, every series kept.
fn both(sim: &Simulator, s: &Scenario) -> (Vec<Realisation>, Vec<Realisation>) {
    let indices: Vec<u64> = (0..REALISATIONS).collect();
    let started = std::time::Instant::now();
    let gpu = ensemble::run(sim, s, &indices, &indices).expect("GPU run");
    let gpu_wall = started.elapsed().as_secs_f64();
    let started = std::time::Instant::now();
    let cpu = ensemble::run(&CpuRunner, s, &indices, &indices).expect("CPU run");
    println!(
        "{} s × {REALISATIONS}: GPU {gpu_wall:.1} s, CPU {:.1} s wall",
        s.simulation.duration,
        started.elapsed().as_secs_f64()
    );
    for (g, c) in zip("GPU vs CPU realisations", &gpu, &cpu) {
        assert_eq!(g.index, c.index, "realisation order");
        assert_eq!(c.status, Status::Ok, "CPU realisation {}", c.index);
        assert_eq!(g.status, Status::Ok, "GPU realisation {}", g.index);
    }
    (gpu, cpu)
}

/// One step of dt = 0.05 s from the scenario's initial state (at rest, rotor at its initial
/// speed): the change of each platform DOF and velocity and of the rotor speed over the step.
///
/// Bound: 1e-3 of the largest CPU change of that channel over the realisations, plus the
/// f32 rounding of the value itself (4 ulp of the largest |value|): the step's change is
/// the RK4 combination of four derivative evaluations whose load models agree with the CPU
/// to ≤ 3e-5 (tests/gpu_parity_*.rs), so 1e-3 leaves a factor of 30 for the coupling.
fn one_step(sim: &Simulator, seed: u64) {
    let s = load_case(0.05, 0.05, seed);
    let (gpu, cpu) = both(sim, &s);
    let channels = PLATFORM_DOFS
        .iter()
        .chain(&["PtfmTVxt", "PtfmTVyt", "PtfmTVzt", "RotSpeed"]);
    for channel in channels {
        let change = |r: &Realisation| {
            let x = kept_series(r, channel);
            assert_eq!(x.len(), 2, "{channel}: two samples, t = 0 and dt");
            x[1] - x[0]
        };
        let largest_change = largest(
            &format!("{channel}: CPU change"),
            cpu.iter().map(|r| change(r).abs()),
        );
        let largest_value = largest(
            &format!("{channel}: CPU value"),
            cpu.iter().map(|r| kept_series(r, channel)[1].abs()),
        );
        let bound = 1e-3 * largest_change + 4.0 * f32::EPSILON as f64 * largest_value;
        let mut error = Worst::new(format!("one step {channel} (realisation)"));
        for (g, c) in zip("realisations", &gpu, &cpu) {
            let (xg, xc) = (kept_series(g, channel), kept_series(c, channel));
            assert_eq!(
                xg.len(),
                2,
                "{channel}: GPU samples of realisation {}",
                g.index
            );
            error.compare(xg[1], xc[1], 1.0, g.index);
        }
        println!("{error}, bound {bound:.3e}");
        error.assert_within(bound);
    }
}

/// 60 s trajectories sampled every 0.1 s: each platform DOF of each realisation within 1e-3
/// of the motion's scale over the realisation (issue 4's item 2): the largest range of the
/// DOFs of its kind (translations: surge, sway, heave; rotations: roll, pitch, yaw). From rest
/// the platform surges ~10 m and pitches ~5° in the first minute. The f32 rounding enters
/// the coupled state through those large motions, so a weakly excited DOF (roll, driven by
/// the rotor torque alone, a tenth of pitch) carries an error of the large DOF's size: scaled
/// by its own small range, seed 20261218 put roll at 1.7e-3.
///
/// Controller events: at rated wind the controller's switch to region 3 at 1° of pitch is
/// discontinuous in the state, so a realisation whose pitch reaches it within rounding takes
/// it a step apart on the two sides, and the runners then integrate different torques. Seed
/// 1797877442190926301 (the same before and after the field's streaming, bit for bit):
/// realisation 3's generator torque, ramping at its 15 kN·m/s rate limit at t ≈ 35 s, leads by
/// one step (0.75 kN·m) on the GPU; the pitch then differs by 0.03°, and PtfmPitch's error
/// grows from 1e-5 at 37 s to 1.12e-3 at 49.5 s (`fowt ensemble` of the case on both
/// backends, realisation 3 kept). Such a realisation is compared up to the sample before its
/// torques part (`common::controller_events`), and its DELs are left out; at most
/// [`MAX_CONTROLLER_EVENTS`] of the 64 may have one, so that a runner whose torque differs
/// everywhere still fails. Measured on lavapipe with that seed on today's model (whose OC3
/// aerodynamic defaults moved the trajectories: the event is gone): no event in either
/// decomposition, every sample compared, PtfmPitch ≤ 3.1e-5, the others ≤ 1.1e-5, DELs
/// ≤ 6.3e-5 — the 1e-3 criterion with a factor 30 to spare. The smooth 8 m/s case of
/// tests/gpu_parity_structure.rs stays ≤ 4.5e-5.
fn trajectories(sim: &Simulator, seed: u64) {
    let s = load_case(60.0, 0.1, seed);
    let (gpu, cpu) = both(sim, &s);
    let events = controller_events(&s, &gpu, &cpu);
    for (c, event) in zip("realisations", &cpu, &events) {
        if let Some(k) = event {
            let t = kept_series(c, "Time")[*k];
            println!(
                "realisation {}: the runners' torques part at {t:.1} s: compared before it",
                c.index
            );
        }
    }
    let count = events.iter().flatten().count();
    assert!(
        count <= MAX_CONTROLLER_EVENTS,
        "{count} realisations with a controller event (at most {MAX_CONTROLLER_EVENTS})"
    );
    for worst in dof_trajectory_errors(&gpu, &cpu, &events) {
        println!("{worst}");
        worst.assert_within(1e-3);
    }
    // Damage-equivalent loads from the device's turning points against rainflow on the CPU's
    // f64 series: the histories lie within 1e-3 of their range of each other, so each cycle's
    // range moves by at most 2e-3 of the largest; 1e-2 leaves a margin for a cycle that the
    // two sides pair differently at a near-tie.
    let smooth = |r: &[Realisation]| -> Vec<Realisation> {
        zip("realisations", r, &events)
            .filter(|(_, e)| e.is_none())
            .map(|(x, _)| x.clone())
            .collect()
    };
    let worst = del_parity("60 s", &smooth(&gpu), &smooth(&cpu));
    println!("{worst}");
    worst.assert_within(1e-2);
}

/// Realisations of [`trajectories`] that may part at a controller event (its doc).
const MAX_CONTROLLER_EVENTS: usize = 8;

/// A turning-point buffer too small for its history is flagged: the channel's DELs are NaN,
/// never those of a truncated history; a buffer that held its history gives the same DELs as
/// a roomy one, and the statistics are untouched. Eight points cannot hold ten seconds of the
/// blade-root and tower-base moments (once-per-revolution gravity and 3P: ≥ 4 reversals a
/// second), the first two fatigue channels.
fn turning_overflow(sim: &Simulator, seed: u64) {
    let s = load_case(10.0, 0.1, seed);
    let small = GpuSettings {
        turning_capacity: 8,
        ..GpuSettings::default()
    };
    let indices = [0, 1];
    let cramped = ensemble::run(&sim.with_settings(small), &s, &indices, &[]).expect("GPU run");
    let roomy = ensemble::run(sim, &s, &indices, &[]).expect("GPU run");
    assert_eq!(cramped.len(), indices.len(), "realisations");
    for (a, b) in zip("cramped vs roomy realisations", &cramped, &roomy) {
        assert_eq!(a.stats, b.stats);
        assert!(
            a.dels[..2].iter().flatten().all(|d| d.is_nan()),
            "{:?}",
            a.dels
        );
        assert_eq!(a.dels.len(), b.dels.len(), "fatigue channels");
        for (da, db) in a.dels.iter().flatten().zip(b.dels.iter().flatten()) {
            assert!(db.is_finite() && (da.is_nan() || da == db), "{da} vs {db}");
        }
    }
}

#[test]
fn one_step_sixty_second_trajectories_and_dels_match_the_cpu() {
    let _runtime = RuntimeDir::set("gpu_parity_step");
    let Some(ctx) = context() else { return };
    let seed = seed();
    println!("seed {seed} (FOWT_PARITY_SEED={seed} repeats this run)");
    // Both decompositions of the kernel (src/gpu/simulation.rs), whichever the adapter's default.
    for d in DECOMPOSITIONS {
        println!("{d}");
        let sim = Simulator::with_decomposition(&ctx, d);
        one_step(&sim, seed);
        trajectories(&sim, seed);
        turning_overflow(&sim, seed);
    }
}
