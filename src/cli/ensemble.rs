//! `fowt ensemble`: N realisations of one load case; one row of statistics per realisation.

use super::ScenarioArgs;
use crate::backend::{self, Backend, Choice, GpuKernel};
use crate::ensemble::runner::{self, Plan, Progress, Shard};
use crate::gpu::context::AdapterChoice;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;

/// Realisations of a scenario without an `[ensemble]` study.
const DEFAULT_REALISATIONS: u64 = 8;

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
    for w in crate::scenario::study::ensemble_warnings(&s, count) {
        eprintln!("warning: {w}");
    }
    if let Some(i) = a.keep_series.iter().find(|&&i| i >= count) {
        return Err(format!("--keep-series {i}: only realisations 0..{count} run").into());
    }
    let choice = Choice {
        backend: a.backend,
        adapter: match &a.adapter {
            Some(choice) => choice.parse()?,
            None => AdapterChoice::from_env()?,
        },
        kernel: a.gpu_kernel,
    };
    let opened = backend::open(&choice, &s)?;
    eprintln!("{}", opened.description);
    let shard = match &a.shard {
        Some(spec) => Shard::parse(spec)?,
        None => Shard::from_slurm().transpose()?.unwrap_or_else(Shard::all),
    };
    let plan = Plan {
        out: a.out.clone(),
        realisations: count,
        shard,
        batch_size: a.batch_size,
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
    let duration = s.simulation.total_duration();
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
    let file = runner::run(&s, &plan, opened.runner.as_ref(), &mut report)?;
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
