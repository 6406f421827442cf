//! Parity of the GPU ensemble simulation with Øye's dynamic inflow (`[model.aero]
//! dynamic_inflow`: shaders/dynamic_inflow.wgsl, its states in the kernel's RK4 stages) with
//! the CPU reference (src/model/dynamic_inflow.rs, f64), in both decompositions: 30 s of two
//! realisations of the OC3 turbine trimmed at rated wind (the filter's states start settled,
//! uploaded from the trim) in IEC class B turbulence, whose gusts move the blade pitch and
//! the induction the filter lags (issue 16, "CPU–GPU parity on lavapipe for every new state
//! and option").
//!
//! Fails under `CI=true` without an adapter (tests/common); `FOWT_PARITY_SEED` repeats a run.

mod common;

use common::check::{Worst, largest, smallest, zip};
use common::{DECOMPOSITIONS, RuntimeDir, context, seed};
use fowt::backend::{self, Backend, Choice};
use fowt::cpu::CpuRunner;
use fowt::ensemble::{self, Realisation};
use fowt::gpu::simulation::Simulator;
use fowt::output::{Record, Status};
use fowt::scenario::{self, Scenario};
use std::path::Path;

/// Realisations per run.
const REALISATIONS: u64 = 2;

/// Channels compared: the rotor's loads the filter changes, the blade pitch they drive, the
/// platform's response.
const CHANNELS: [&str; 6] = [
    "RtAeroFxh",
    "RotTorq",
    "RootMyb1",
    "BldPitch1",
    "RotSpeed",
    "PtfmPitch",
];

/// The OC3 turbine trimmed at rated wind in turbulence (TI 0.14), still water, 30 s sampled
/// every 0.1 s, with the scenario seed `seed` and `extra` overrides.
fn load_case(seed: u64, extra: &[&str]) -> Scenario {
    let mut sets = vec![
        "simulation.duration=30".to_string(),
        "simulation.output_dt=0.1".into(),
        format!("seed={seed}"),
        "wind.ti=0.14".into(),
        "waves.kind=still".into(),
    ];
    sets.extend(extra.iter().map(|s| s.to_string()));
    scenario::load(Path::new("scenarios/oc3_hywind.toml"), &sets).expect("load case")
}

fn run(runner: &impl ensemble::Runner, s: &Scenario) -> Vec<Realisation> {
    let indices: Vec<u64> = (0..REALISATIONS).collect();
    let out = ensemble::run(runner, s, &indices, &indices).expect("run");
    assert_eq!(out.len(), indices.len(), "realisations");
    for r in &out {
        assert_eq!(r.status, Status::Ok, "realisation {}", r.index);
    }
    out
}

fn series<'a>(r: &'a Realisation, channel: &str) -> &'a [f64] {
    let record: &Record = r.series.as_ref().expect("kept");
    record.column(channel).expect("channel")
}

/// The largest difference of `channel` between the runs `a` and `b`, sample by sample, of
/// the channel's range in `b` over each realisation.
fn difference(
    what: &str,
    channel: &str,
    a: &[Realisation],
    b: &[Realisation],
) -> Worst<(u64, usize)> {
    let mut worst = Worst::new(format!(
        "{what} {channel}, of its range (realisation, sample)"
    ));
    for (x, y) in zip("realisations", a, b) {
        assert_eq!(x.index, y.index, "realisation order");
        let (sx, sy) = (series(x, channel), series(y, channel));
        let samples = format!("{channel} samples of realisation {}", y.index);
        let range = largest(&samples, sy.iter().copied()) - smallest(&samples, sy.iter().copied());
        for (k, (u, v)) in zip(&samples, sx, sy).enumerate() {
            worst.compare(*u, *v, range.max(f64::MIN_POSITIVE), (y.index, k));
        }
    }
    worst
}

/// Bound on the GPU's difference from the CPU, of the channel's range over the realisation:
/// the bound of tests/gpu_parity_step.rs's trajectories (f32 rounding carried through the
/// coupled state). Measured (seed 7): 1.3e-4 (BldPitch1, the controller's gain on the speed
/// error), 6.1e-5 (RotTorq), ≤ 4.2e-5 for the others, the same in both decompositions.
const PARITY: f64 = 1e-3;
/// How far above the parity bound the filter's own effect must lie: measured 0.16 to 0.71
/// of the range (the dynamic run's loads leave the quasi-steady run's within seconds).
const EFFECT_MARGIN: f64 = 10.0;

#[test]
fn dynamic_inflow_trajectories_match_the_cpu() {
    let _runtime = RuntimeDir::set("gpu_parity_inflow");
    let Some(ctx) = context() else { return };
    let seed = seed();
    println!("seed {seed} (FOWT_PARITY_SEED={seed} repeats this run)");
    let dynamic = load_case(seed, &["model.aero.dynamic_inflow=true"]);
    // The GPU runs the option: the backend opens it.
    let choice = Choice {
        backend: Backend::Gpu,
        ..Choice::default()
    };
    backend::open(&choice, &dynamic).expect("the GPU runs dynamic inflow");
    let cpu = run(&CpuRunner, &dynamic);
    let quasi = run(&CpuRunner, &load_case(seed, &[]));
    for d in DECOMPOSITIONS {
        println!("{d}");
        let started = std::time::Instant::now();
        let gpu = run(&Simulator::with_decomposition(&ctx, d), &dynamic);
        println!("GPU {:.1} s wall", started.elapsed().as_secs_f64());
        for channel in CHANNELS {
            let parity = difference("GPU vs CPU", channel, &gpu, &cpu);
            let effect = difference("CPU dynamic vs quasi-steady", channel, &cpu, &quasi);
            println!("{parity}\n{effect}");
            parity.assert_within(PARITY);
            // The filter's effect is well above the parity error: a GPU that ignored the
            // filter states (or lost them) would sit at the effect's distance.
            assert!(
                effect.error() > EFFECT_MARGIN * PARITY,
                "{channel}: the filter's effect {} is not above the parity bound",
                effect.error()
            );
        }
    }
}
