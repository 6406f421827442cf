//! `fowt ensemble`: N realisations of one load case; one row of statistics per realisation.

use super::ScenarioArgs;
use crate::ensemble::Backend as Runner;
use crate::ensemble::runner::{self, Plan, Progress, Shard};
use crate::gpu::context::{AdapterChoice, GpuContext};
use crate::gpu::simulation::{Decomposition, GpuSettings, Simulator};
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;

/// Realisations of a scenario without an `[ensemble]` study.
const DEFAULT_REALISATIONS: u64 = 8;
/// Realisations per batch on the GPU: one dispatch of 1024 invocations, written as one part.
const GPU_BATCH: usize = 1024;

/// Which runner simulates the ensemble.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Backend {
    /// The GPU when a hardware adapter is found, else the multi-threaded CPU.
    #[default]
    Auto,
    /// The GPU runner.
    Gpu,
    /// The multi-threaded f64 CPU reference.
    Cpu,
}

/// How the GPU kernel maps realisations onto the device (`gpu::simulation::Decomposition`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum GpuKernel {
    /// The adapter's default: a workgroup per realisation on a hardware GPU, a thread on the
    /// software adapter.
    #[default]
    Auto,
    /// One invocation per realisation.
    Thread,
    /// One workgroup per realisation, its lanes sharing blade elements, strips and lines.
    Workgroup,
}

/// Arguments of `fowt ensemble`.
#[derive(Debug, Args)]
pub struct EnsembleArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Output folder: realisations.parquet, timeseries_<index>.parquet.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Runner.
    #[arg(long, value_enum, default_value_t)]
    backend: Backend,
    /// Adapter of `--backend gpu`: auto (hardware preferred), hardware or software
    /// (lavapipe); default: the FOWT_ADAPTER environment variable, else auto.
    #[arg(long)]
    adapter: Option<String>,
    /// GPU kernel decomposition (benches/ensemble.rs compares them on a device).
    #[arg(long, value_enum, default_value_t)]
    gpu_kernel: GpuKernel,
    /// Number of realisations (indices 0..N, each with its own random streams); default: the
    /// scenario's `[ensemble]` study, or 8 seeds of its load case.
    #[arg(long)]
    realisations: Option<u64>,
    /// Scenario seed (overrides `seed` of the file).
    #[arg(long)]
    seed: Option<u64>,
    /// Realisations whose full time series are written, e.g. 0,5,17.
    #[arg(long, value_delimiter = ',')]
    keep_series: Vec<u64>,
    /// Run shard K of N (1-based); default: SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT when
    /// set, else everything.
    #[arg(long)]
    shard: Option<String>,
    /// Continue the results already in --out, running only the missing realisations.
    #[arg(long)]
    resume: bool,
    /// Realisations per batch (each batch is written as soon as it finishes); default: 4 per
    /// thread on the CPU, 1024 on the GPU.
    #[arg(long)]
    batch_size: Option<usize>,
}

/// Runs `fowt ensemble`.
pub fn run(a: &EnsembleArgs) -> Result<(), Box<dyn std::error::Error>> {
    let mut s = a.scenario.load()?;
    if let Some(seed) = a.seed {
        s.seed = seed;
    }
    let count = a
        .realisations
        .or(s.study.as_ref().map(|st| st.realisations()))
        .unwrap_or(DEFAULT_REALISATIONS);
    if count == 0 {
        return Err("--realisations: must be at least 1".into());
    }
    if let Some(i) = a.keep_series.iter().find(|&&i| i >= count) {
        return Err(format!("--keep-series {i}: only realisations 0..{count} run").into());
    }
    let threads = rayon::current_num_threads();
    let gpu = match a.backend {
        Backend::Cpu => {
            eprintln!("backend cpu: {threads} threads");
            None
        }
        Backend::Gpu => {
            let choice = match &a.adapter {
                Some(choice) => choice.parse()?,
                None => AdapterChoice::from_env()?,
            };
            let ctx = GpuContext::new(choice)?;
            eprintln!("backend gpu: {}", ctx.adapter);
            Some(ctx)
        }
        Backend::Auto => match GpuContext::new(AdapterChoice::Hardware) {
            Ok(ctx) => {
                eprintln!(
                    "backend auto: hardware adapter {}; running on the GPU",
                    ctx.adapter
                );
                Some(ctx)
            }
            Err(e) => {
                eprintln!(
                    "backend auto: no hardware GPU ({e}); running on the CPU with {threads} threads"
                );
                None
            }
        },
    };
    let simulator = gpu.as_ref().map(|ctx| {
        Simulator::with_decomposition(
            ctx,
            match a.gpu_kernel {
                GpuKernel::Auto => Decomposition::for_adapter(ctx),
                GpuKernel::Thread => Decomposition::thread(ctx),
                GpuKernel::Workgroup => Decomposition::workgroup(),
            },
        )
    });
    if let Some(simulator) = &simulator {
        eprintln!("GPU kernel: {}", simulator.decomposition());
    }
    let runner = match &simulator {
        Some(simulator) => Runner::Gpu(simulator, GpuSettings::default()),
        None => Runner::Cpu,
    };
    let shard = match &a.shard {
        Some(spec) => Shard::parse(spec)?,
        None => Shard::from_slurm().transpose()?.unwrap_or_else(Shard::all),
    };
    let plan = Plan {
        out: a.out.clone(),
        realisations: count,
        shard,
        batch_size: a.batch_size.unwrap_or(match runner {
            Runner::Cpu => 4 * threads,
            Runner::Gpu(..) => GPU_BATCH,
        }),
        resume: a.resume,
        keep_series: a.keep_series.clone(),
    };
    let started = std::time::Instant::now();
    let bar = std::io::stderr().is_terminal().then(ProgressBar::no_length);
    if let Some(bar) = &bar {
        bar.set_style(
            ProgressStyle::with_template(
                "{bar:40} {pos}/{len} realisations, {per_sec}, ETA {eta} {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
    }
    let duration = s.simulation.duration;
    let mut report = |p: Progress| {
        let wall = started.elapsed().as_secs_f64();
        let rate = p.done as f64 * duration / wall.max(1e-9);
        match &bar {
            Some(bar) => {
                bar.set_length(p.total);
                bar.set_position(p.done);
                bar.set_message(format!(
                    "{rate:.0} simulated s per wall s, {} diverged",
                    p.diverged
                ));
            }
            None => eprintln!(
                "{}/{} realisations, {rate:.0} simulated s per wall s, {} diverged",
                p.done, p.total, p.diverged
            ),
        }
    };
    let file = runner::run(&s, &plan, &runner, &mut report)?;
    if let Some(bar) = &bar {
        bar.finish();
    }
    eprintln!(
        "shard {}/{}: {:.1} s wall; wrote {}",
        shard.index + 1,
        shard.count,
        started.elapsed().as_secs_f64(),
        file.display()
    );
    Ok(())
}
