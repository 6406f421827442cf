//! Ensemble throughput: realisation-seconds simulated per CPU second and per wall-clock second
//! for N realisations of the OC3 turbulent/irregular load case (11.4 m/s, TI 0.14, Kaimal;
//! JONSWAP Hs 6 m, Tp 10 s, 200 components; dt 0.05 s; the case is printed as the scenario
//! built it) on the CPU with one thread, the CPU with every thread, and the GPU
//! (`FOWT_ADAPTER` picks it), in one run so that the ratios hold; and the device memory per
//! realisation (goal ≤ 256 KiB, issue 4). CPU time is the whole process's, every thread: on
//! lavapipe it includes the software rasteriser's threads, on a hardware GPU only the host's
//! share, so there the wall figure is the one to read.
//!
//! `cargo bench --bench ensemble`; `FOWT_BENCH_N=64,256,1024` (default 64,256) sets the
//! ensemble sizes, `FOWT_BENCH_SECONDS` (default 20) the simulated time of each realisation,
//! `FOWT_BENCH_BACKENDS=cpu1,cpu,gpu` (default all three) what runs: `gpu` is the adapter's
//! default decomposition (`Decomposition::for_adapter`), `gpu-thread:8` one invocation per
//! realisation, 8 per workgroup, `gpu-workgroup:64` a workgroup of 64 lanes per realisation.
//! `FOWT_BENCH_MODELS=rigid,tower,field,dynamic_inflow` (default `rigid`) runs each case on the rigid
//! structure in the hub-point wind, with the flexible tower (`[model.dofs]` tower modes 1 and
//! 2 fore-aft and side-to-side on), and in the full-field wind (`wind.kind = "field"`, the
//! default grid, generated per realisation; on the GPU streamed in chunks of the default
//! `GpuSettings`), and with Øye's dynamic inflow (`model.aero.dynamic_inflow`), in one run.
//! Each case runs once: an ensemble is long enough to average out the machine's noise.

mod common;

use common::{Timing, describe, timed};
use fowt::cpu::CpuRunner;
use fowt::ensemble;
use fowt::gpu::GpuContext;
use fowt::gpu::simulation::{
    Decomposition, FIELD_CHUNK, FIELD_MARGIN, Simulator, TURNING_CAPACITY, memory_per_realisation,
};
use fowt::gpu::wind::FieldStream;
use fowt::model::wind::Wind;
use fowt::scenario::{self, Scenario};
use std::path::Path;
use std::time::Instant;

fn env_list(name: &str, default: &str) -> Vec<String> {
    std::env::var(name)
        .unwrap_or_else(|_| default.into())
        .split(',')
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

/// The load case on `model`: `rigid`, `tower` (every tower mode a DOF) or `field` (the
/// rigid structure in the full-field wind).
fn load_case(seconds: f64, model: &str) -> Scenario {
    let mut sets = vec![
        format!("simulation.duration={seconds}"),
        "wind.ti=0.14".into(),
        "wind.spectrum=kaimal".into(),
        "waves.kind=jonswap".into(),
        "waves.hs=6".into(),
        "waves.tp=10".into(),
        "simulation.dt=0.05".into(),
    ];
    match model {
        "rigid" => {}
        "tower" => sets.extend(
            ["tower_fa1", "tower_fa2", "tower_ss1", "tower_ss2"]
                .map(|d| format!("model.dofs.{d}=true")),
        ),
        "field" => sets.push("wind.kind=field".into()),
        "dynamic_inflow" => sets.push("model.aero.dynamic_inflow=true".into()),
        other => panic!("FOWT_BENCH_MODELS: unknown model {other}"),
    }
    scenario::load(Path::new("scenarios/oc3_hywind.toml"), &sets).expect("load case")
}

fn main() {
    // SAFETY: first in `main`, before any other thread exists.
    unsafe { fowt::gpu::context::private_runtime_dir() };
    let seconds: f64 = std::env::var("FOWT_BENCH_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20.0);
    let sizes: Vec<u64> = env_list("FOWT_BENCH_N", "64,256")
        .iter()
        .map(|s| s.parse().expect("FOWT_BENCH_N: integers"))
        .collect();
    let backends = env_list("FOWT_BENCH_BACKENDS", "cpu1,cpu,gpu");
    let models = env_list("FOWT_BENCH_MODELS", "rigid");
    let ctx = backends
        .iter()
        .any(|b| b.starts_with("gpu"))
        .then(|| GpuContext::from_env().expect("GPU adapter"));
    if let Some(ctx) = &ctx {
        println!("adapter: {}", ctx.adapter);
    }
    let simulators: Vec<(&str, Simulator)> = backends
        .iter()
        .filter_map(|b| Some((b.as_str(), decomposition(b, ctx.as_ref()?)?)))
        .map(|(b, d)| (b, warmed_up(ctx.as_ref().expect("adapter"), d)))
        .collect();
    for model in &models {
        let s = load_case(seconds, model);
        if model == "field" {
            println!(
                "the field: wind.kind = \"field\", its default grid, generated per realisation"
            );
        }
        print_memory(&load_case(600.0, model), model);
        println!("case: ({model}) {}", describe(&s));
        for &n in &sizes {
            for backend in &backends {
                run_case(&s, n, backend, &simulators, model);
            }
        }
    }
}

/// Device memory per realisation of a ten-minute case (the wind record grows with the
/// duration; a full field's chunk slots do not).
fn print_memory(ten_minutes: &Scenario, model: &str) {
    let p = ensemble::prepare(ten_minutes, 0).expect("realisation 0 prepares");
    let chans = ten_minutes.channels();
    let (wind_samples, field_samples) = match &p.wind {
        Wind::Hub(series) => (series.speeds.len(), 0),
        // A realisation with a field carries a one-sample stand-in record.
        Wind::Field(field) => {
            let tip = ten_minutes.rotor.tip_radius;
            let dt = ten_minutes.simulation.dt;
            let stream = FieldStream::new(
                vec![Some(field.as_ref())],
                FIELD_CHUNK,
                FIELD_MARGIN + tip,
                dt,
            );
            (1, stream.samples())
        }
    };
    let bytes = memory_per_realisation(
        chans.len(),
        chans.iter().filter(|c| c.fatigue).count(),
        ten_minutes.mooring.lines.len(),
        ten_minutes.rotor.num_blades * ten_minutes.rotor.elements.len(),
        p.sea.components.len(),
        wind_samples + field_samples,
        TURNING_CAPACITY,
    );
    println!(
        "device memory per realisation ({model}, 600 s): {bytes} bytes ({:.1} KiB) with {} \
         wave components, a {wind_samples}-sample wind record, {field_samples} field-chunk \
         samples and {TURNING_CAPACITY} turning points per fatigue channel",
        bytes as f64 / 1024.0,
        p.sea.components.len(),
    );
}

/// One ensemble of `n` realisations of `s` on `backend`, timed and printed.
fn run_case(s: &Scenario, n: u64, backend: &str, simulators: &[(&str, Simulator)], model: &str) {
    let indices: Vec<u64> = (0..n).collect();
    // The rayon pool that ran a CPU backend, as it reports itself.
    let mut threads = String::new();
    let mut pool_size = || threads = format!(" ({} threads)", rayon::current_num_threads());
    let t = timed(|| match backend {
        "cpu1" => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .build()
                .expect("pool");
            pool.install(|| {
                pool_size();
                cpu_run(s, &indices)
            })
        }
        "cpu" => {
            pool_size();
            cpu_run(s, &indices)
        }
        gpu if gpu.starts_with("gpu") => {
            let (_, simulator) = simulators
                .iter()
                .find(|(b, _)| *b == gpu)
                .expect("simulator");
            ensemble::run(simulator, s, &indices, &[]).expect("GPU run")
        }
        other => panic!("FOWT_BENCH_BACKENDS: unknown backend {other}"),
    });
    println!(
        "N = {n:6} {backend:>16} {model}{threads}: {}",
        rates(&t, n as f64 * s.simulation.total_duration())
    );
}

/// Realisation-seconds per CPU second and per wall second.
fn rates(t: &Timing, realisation_seconds: f64) -> String {
    format!(
        "{:.1} realisation-s per CPU s ({:.2} s CPU), {:.1} per wall s ({:.2} s wall)",
        realisation_seconds / t.cpu,
        t.cpu,
        realisation_seconds / t.wall,
        t.wall
    )
}

/// The CPU pipeline on `indices` (the current rayon pool's threads).
fn cpu_run(s: &Scenario, indices: &[u64]) -> Vec<ensemble::Realisation> {
    ensemble::run(&CpuRunner, s, indices, &[]).expect("CPU run")
}

/// The GPU decomposition a backend name asks for (`None` for a CPU backend).
fn decomposition(backend: &str, ctx: &GpuContext) -> Option<Decomposition> {
    let size = |spec: &str| spec.parse().expect("FOWT_BENCH_BACKENDS: gpu-…:<integer>");
    match backend.split_once(':') {
        _ if backend == "gpu" => Some(Decomposition::for_adapter(ctx)),
        Some(("gpu-thread", n)) => Some(Decomposition::Thread {
            workgroup_size: size(n),
        }),
        Some(("gpu-workgroup", n)) => Some(Decomposition::Workgroup { lanes: size(n) }),
        _ => None,
    }
}

/// A simulator for `d`, its kernel compiled and dispatched once: the driver compiles at the
/// first dispatch, which is not part of the throughput.
fn warmed_up(ctx: &GpuContext, d: Decomposition) -> Simulator {
    let simulator = Simulator::with_decomposition(ctx, d);
    let step = load_case(0.05, "rigid");
    let started = Instant::now();
    ensemble::run(&simulator, &step, &[0], &[]).expect("GPU warm-up");
    println!(
        "{d}: kernel compiled and first dispatch {:.1} s",
        started.elapsed().as_secs_f64()
    );
    simulator
}
