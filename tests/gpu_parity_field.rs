//! Parity of the GPU ensemble under a full wind field (`wind.kind = "field"`, issue 14's item
//! 4) with the CPU reference, in both decompositions: the field streamed to the device in
//! time chunks (src/gpu/wind.rs `FieldStream`, 7.5 s chunks, so a 30 s run crosses four chunk
//! boundaries and reuses both slots twice) and sampled by `field_velocity`
//! (shaders/wind.wgsl, the f32 port of `WindField::velocity`) at every blade element. Checks:
//! the platform trajectories and DELs within the bounds of tests/gpu_parity_step.rs, the hub
//! wind (Wind1VelX/Y/Z, the field at a fixed point) within its f32 rounding, the disc-averaged
//! RtVAvgxh; and a chunk margin too small for one realisation's surge stops that realisation
//! with its cause, at or after the time its rotor leaves the margin, while the other finishes.
//!
//! Fails under `CI=true` without an adapter (tests/common); `FOWT_PARITY_SEED` repeats a run.

mod common;

use common::check::{Worst, largest, smallest, zip};
use common::{
    DECOMPOSITIONS, RuntimeDir, context, controller_events, del_parity, dof_trajectory_errors,
    kept_series, seed,
};
use fowt::cpu::CpuRunner;
use fowt::ensemble::{self, Realisation};
use fowt::gpu::simulation::{GpuSettings, Simulator};
use fowt::model::coupled::System;
use fowt::model::wind::Wind;
use fowt::output::Status;
use fowt::scenario::{self, Scenario};
use std::path::Path;

/// Realisations of the parity run.
const REALISATIONS: u64 = 2;

/// Simulated seconds.
const DURATION: f64 = 30.0;

/// Chunk length, s: four boundaries in [`DURATION`].
const CHUNK: f64 = 7.5;

/// f32 machine epsilon.
const EPS: f64 = f32::EPSILON as f64;

/// The OC3 turbine at rated wind in an IEC class B field (default 13 × 13 grid) and a JONSWAP
/// sea, started at rest (`initial.mode = "given"`) as tests/gpu_parity_step.rs does.
fn load_case(seed: u64) -> Scenario {
    let sets = [
        "initial.mode=given".to_string(),
        format!("simulation.duration={DURATION}"),
        "simulation.output_dt=0.1".into(),
        format!("seed={seed}"),
        "wind.kind=\"field\"".into(),
        "wind.ti=0.14".into(),
        "waves.hs=4".into(),
        "waves.tp=10".into(),
        "waves.components=50".into(),
    ];
    scenario::load(Path::new("scenarios/oc3_hywind.toml"), &sets).expect("load case")
}

fn range(x: &[f64], what: &str) -> f64 {
    largest(what, x.iter().copied()) - smallest(what, x.iter().copied())
}

/// The largest change between consecutive steps of realisation `index`'s field, and its
/// largest |component|, m/s.
fn field_scales(s: &Scenario, index: u64) -> (f64, f64) {
    let p = ensemble::prepare(s, index).expect("prepared");
    let Wind::Field(f) = &p.wind else {
        panic!("realisation {index} has no field")
    };
    let step = f.ny * f.nz * 3;
    let v = &f.velocity;
    let change = largest(
        "field step changes",
        (step..v.len()).map(|i| f64::from((v[i] - v[i - step]).abs())),
    );
    (
        change,
        largest("field values", v.iter().map(|x| f64::from(x.abs()))),
    )
}

/// GPU (chunks of [`CHUNK`]) against CPU on the same realisations, every series kept.
fn parity(sim: &Simulator, s: &Scenario) {
    let sim = sim.with_settings(GpuSettings {
        field_chunk: CHUNK,
        ..GpuSettings::default()
    });
    let indices: Vec<u64> = (0..REALISATIONS).collect();
    let started = std::time::Instant::now();
    let gpu = ensemble::run(&sim, s, &indices, &indices).expect("GPU run");
    let gpu_wall = started.elapsed().as_secs_f64();
    let started = std::time::Instant::now();
    let cpu = ensemble::run(&CpuRunner, s, &indices, &indices).expect("CPU run");
    println!(
        "{DURATION} s × {REALISATIONS}: GPU {gpu_wall:.1} s, CPU {:.1} s wall",
        started.elapsed().as_secs_f64()
    );
    for (g, c) in zip("GPU vs CPU realisations", &gpu, &cpu) {
        assert_eq!(g.index, c.index, "realisation order");
        assert_eq!(c.status, Status::Ok, "CPU realisation {}", c.index);
        assert_eq!(g.status, Status::Ok, "GPU realisation {}", g.index);
    }
    // Platform DOFs: within 1e-3 of the largest range of their kind, the bound and reasoning
    // of tests/gpu_parity_step.rs `trajectories` (the field changes the loads, not the f32
    // rounding that the coupled state carries), before a controller event as there; with two
    // realisations none may part.
    let events = controller_events(s, &gpu, &cpu);
    assert!(
        events.iter().all(Option::is_none),
        "controller events: {events:?}"
    );
    for worst in dof_trajectory_errors(&gpu, &cpu, &events) {
        println!("{worst}");
        worst.assert_within(1e-3);
    }
    // The hub wind is the field at the fixed point (0, 0, 90 m): the same f32 samples on both
    // sides, so the difference is the f32 arithmetic. The kernel's time t = f32(half steps) ·
    // dt/2 is within 2 ulp (2 ε₃₂ t ≤ 2 ε₃₂ · 30 s) of the CPU's, which moves the field time by
    // that over the field's 0.05 s step, times the largest change between steps; the
    // interpolation's three products and sums add ≤ 8 ε₃₂ of the largest value.
    for (g, c) in zip("realisations", &gpu, &cpu) {
        let (change, value) = field_scales(s, c.index);
        let bound = 2.0 * EPS * DURATION / 0.05 * change + 8.0 * EPS * value;
        for channel in ["Wind1VelX", "Wind1VelY", "Wind1VelZ"] {
            let mut worst = Worst::new(format!("{channel}, m/s (realisation, sample)"));
            for (k, (a, b)) in
                zip(channel, kept_series(g, channel), kept_series(c, channel)).enumerate()
            {
                worst.compare(*a, *b, 1.0, (g.index, k));
            }
            println!("{worst}, bound {bound:.2e}");
            worst.assert_within(bound);
        }
    }
    // RtVAvgxh averages the field over the elements' positions less the apex velocity: the
    // positions and velocities carry the trajectories' 1e-3 of their scale, and the field's
    // gradients pass that on, so 1e-2 of the channel's range leaves the factor of 10 of the
    // DELs' bound below.
    let mut worst = Worst::new("RtVAvgxh, of its range (realisation, sample)");
    for (g, c) in zip("realisations", &gpu, &cpu) {
        let scale = range(kept_series(c, "RtVAvgxh"), "RtVAvgxh");
        for (k, (a, b)) in zip(
            "RtVAvgxh",
            kept_series(g, "RtVAvgxh"),
            kept_series(c, "RtVAvgxh"),
        )
        .enumerate()
        {
            worst.compare(*a, *b, scale, (g.index, k));
        }
    }
    println!("{worst}");
    worst.assert_within(1e-2);
    // DELs as tests/gpu_parity_step.rs bounds them.
    let worst = del_parity("field", &gpu, &cpu);
    println!("{worst}");
    worst.assert_within(1e-2);
}

/// The largest |x| of the rotor apex over a CPU run: surge plus the apex's body position
/// turned by the pitch (roll and yaw, a tenth of pitch and less, move it by centimetres).
fn apex_reach(r: &Realisation, apex: (f64, f64)) -> f64 {
    let surge = kept_series(r, "PtfmSurge");
    let pitch = kept_series(r, "PtfmPitch");
    largest(
        "apex x",
        zip("surge and pitch", surge, pitch).map(|(x, p)| {
            let p = p.to_radians();
            (x + apex.0 * p.cos() + apex.1 * p.sin()).abs()
        }),
    )
}

/// The fatigue study's 5 m/s and 11.4 m/s bins (realisations 0 and 18, six seeds a bin) from
/// rest: the rated one surges several metres further. A margin halfway between their
/// apexes' largest reach on the CPU covers the calm one's whole run and not the rated one's:
/// the GPU stops the rated realisation with the window cause at a time no earlier than the
/// CPU's apex first passes the margin (the device holds the field for every point within the
/// margin, and more late in a chunk), and runs the calm one to the end.
fn margin_too_small(sim: &Simulator) {
    let path = Path::new("scenarios/fatigue_scatter.toml");
    let sets = [
        "wind.kind=\"field\"",
        "initial.mode=\"given\"",
        "simulation.duration=30",
        "simulation.transient=0",
    ]
    .map(String::from);
    let s = scenario::load(path, &sets).expect("the study loads");
    let indices = [0, 18];
    let cpu = ensemble::run(&CpuRunner, &s, &indices, &indices).expect("CPU run");
    let apex = System::new(&s).rotor.apex;
    let reach: Vec<f64> = cpu
        .iter()
        .map(|r| apex_reach(r, (apex.x, apex.z)))
        .collect();
    println!("apex reach on the CPU: {reach:?} m");
    assert!(
        reach[1] > reach[0] + 2.0,
        "the rated bin reaches further: {reach:?}"
    );
    let margin = 0.5 * (reach[0] + reach[1]);
    let settings = GpuSettings {
        field_chunk: CHUNK,
        field_margin: margin,
        ..GpuSettings::default()
    };
    let gpu = ensemble::run(&sim.with_settings(settings), &s, &indices, &[]).expect("GPU run");
    assert_eq!(gpu.len(), 2, "realisations");
    assert_eq!(gpu[0].status, Status::Ok, "the calm realisation finishes");
    let Status::Diverged { time, cause } = &gpu[1].status else {
        panic!("the rated realisation is stopped: {:?}", gpu[1].status)
    };
    println!("stopped at {time} s: {cause}");
    assert!(cause.contains("wind field"), "{cause}");
    let passes = kept_series(&cpu[1], "Time")
        .iter()
        .zip(
            kept_series(&cpu[1], "PtfmSurge")
                .iter()
                .zip(kept_series(&cpu[1], "PtfmPitch")),
        )
        .find(|(_, (x, p))| {
            let p = p.to_radians();
            (*x + apex.x * p.cos() + apex.z * p.sin()).abs() > margin
        })
        .map(|(t, _)| *t)
        .expect("the rated apex passes the margin");
    assert!(
        *time >= passes - 0.1 && *time < 30.0,
        "stopped at {time} s, the apex passes the margin at {passes} s"
    );
}

#[test]
fn a_streamed_field_matches_the_cpu_and_a_short_margin_stops_one_realisation() {
    let _runtime = RuntimeDir::set("gpu_parity_field");
    let Some(ctx) = context() else { return };
    let seed = seed();
    println!("seed {seed} (FOWT_PARITY_SEED={seed} repeats this run)");
    let s = load_case(seed);
    for d in DECOMPOSITIONS {
        println!("{d}");
        let sim = Simulator::with_decomposition(&ctx, d);
        parity(&sim, &s);
        if d == DECOMPOSITIONS[0] {
            margin_too_small(&sim);
        }
    }
}
