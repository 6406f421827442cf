//! Ensembles: N realisations of one load case, each with its own random streams derived from
//! (scenario seed, realisation index) alone ([`crate::seeds`]), so any thread count, batch,
//! shard or backend gives the same numbers.
//!
//! # The realisation pipeline
//! Every realisation goes through the same three stages, whichever runner simulates it:
//! 1. **prepare** ([`prepare`]): its inputs, scenario, sea, wind and initial state, on the host;
//! 2. **simulate** ([`Runner::simulate`]): the CPU reference (`crate::cpu::CpuRunner`, f64)
//!    or the GPU kernel (`crate::gpu::simulation::Simulator`, f32), chosen by
//!    [`crate::backend`]; a runner returns per-channel statistics, turning points, status and
//!    the kept series ([`Raw`]);
//! 3. **reduce** ([`reduce`]): DELs from the turning points, one [`Realisation`] row.
//!
//! [`run`] drives the three; [`runner`] batches, shards and resumes them. This module imports
//! neither runner: the runners implement [`Runner`] and stand side by side.
//!
//! Statistics are taken over the output samples (every `simulation.output_dt`) of the
//! analysis window: the `simulation.duration` after `simulation.transient`.

pub mod prepare;
pub mod reduce;
pub mod runner;

pub use prepare::{Prepared, Unprepared, prepare, prepare_batch};
pub use reduce::{Raw, Realisation, del_reference_cycles, reduce, unprepared};

use crate::channels::Channel;
use crate::output::{Column, ColumnData, Table};
use crate::scenario::Scenario;
use crate::scenario::study::Sampled;
use crate::stats::fatigue::WOHLER_EXPONENTS;
use crate::stats::running::Running;
use rayon::prelude::*;

/// A runner's failure to simulate a batch (the GPU's device errors, say), boxed so this
/// module needs no runner's types.
pub type RunnerError = Box<dyn std::error::Error + Send + Sync>;

/// What simulates prepared realisations: the CPU reference or the GPU kernel.
pub trait Runner: Sync {
    /// Simulates `batch`; keeps the full series of the realisations whose `keep` is set.
    /// One [`Raw`] per realisation, in the order of `batch`.
    fn simulate(&self, batch: &[Prepared], keep: &[bool]) -> Result<Vec<Raw>, RunnerError>;

    /// Realisations per batch of `scenario` when the user names none: enough to keep the
    /// runner busy, few enough that an interrupted run loses little (and that a batch's
    /// prepared inputs, full wind fields included, fit the host).
    fn default_batch(&self, scenario: &Scenario) -> usize;
}

/// Runs realisations `indices` of `scenario` through the pipeline on `runner`; keeps the full
/// series of those in `keep`. Results come back in the order of `indices`; a realisation that
/// could not be prepared ([`Unprepared`]) is not simulated and comes back diverged at t = 0.
pub fn run(
    runner: &dyn Runner,
    scenario: &Scenario,
    indices: &[u64],
    keep: &[u64],
) -> Result<Vec<Realisation>, RunnerError> {
    let prepared = prepare_batch(scenario, indices);
    let batch: Vec<Prepared> = prepared
        .iter()
        .filter_map(|p| p.as_ref().ok())
        .cloned()
        .collect();
    let kept: Vec<bool> = batch.iter().map(|p| keep.contains(&p.index)).collect();
    let raw = runner.simulate(&batch, &kept)?;
    if raw.len() != batch.len() {
        return Err(format!(
            "the runner returned {} results for {} realisations",
            raw.len(),
            batch.len()
        )
        .into());
    }
    let simulated: Vec<Realisation> = batch
        .par_iter()
        .zip(raw.into_par_iter())
        .map(|(p, raw)| reduce(p, raw))
        .collect();
    let mut simulated = simulated.into_iter();
    let channels = scenario.channels();
    Ok(prepared
        .into_iter()
        .map(|p| match p {
            Ok(_) => simulated
                .next()
                .expect("one result per prepared realisation"),
            Err(u) => unprepared(&u, &channels),
        })
        .collect())
}

/// The per-realisation table: `index`, `seed`, `bin` and `seed_index` (the seed number within
/// its bin; both −1 outside a scatter diagram), `probability`, the sampled inputs, `status`,
/// and `<Channel>_min`, `_max`, `_mean`, `_std` for every channel but Time, and
/// `<Channel>_DEL_m<m>` for the fatigue channels and each Wöhler exponent.
pub fn realisations_table(
    scenario: &Scenario,
    channels: &[Channel],
    rows: &[Realisation],
) -> Table {
    let f64_column = |name: &str, unit: &str, data: Vec<f64>| Column {
        name: name.into(),
        unit: unit.into(),
        data: ColumnData::F64(data),
    };
    let i64_column = |name: &str, f: &dyn Fn(&Realisation) -> i64| Column {
        name: name.into(),
        unit: String::new(),
        data: ColumnData::I64(rows.iter().map(f).collect()),
    };
    let input = |f: fn(&Sampled) -> f64| rows.iter().map(|r| f(&r.inputs)).collect::<Vec<f64>>();
    let mut columns = vec![
        i64_column("index", &|r| r.index as i64),
        i64_column("seed", &|_| scenario.seed as i64),
        i64_column("bin", &|r| r.inputs.bin.map_or(-1, |b| b as i64)),
        i64_column("seed_index", &|r| {
            r.inputs.seed_index.map_or(-1, |k| k as i64)
        }),
        f64_column("probability", "", input(|s| s.probability)),
        f64_column("wind_speed", "m/s", input(|s| s.wind_speed)),
        f64_column("wind_ti", "", input(|s| s.ti)),
        f64_column("waves_hs", "m", input(|s| s.hs)),
        f64_column("waves_tp", "s", input(|s| s.tp)),
        f64_column(
            "wave_direction",
            "deg",
            input(|s| s.wave_direction.to_degrees()),
        ),
        f64_column("current_speed", "m/s", input(|s| s.current_speed)),
        Column {
            name: "status".into(),
            unit: String::new(),
            data: ColumnData::Str(rows.iter().map(|r| r.status.to_string()).collect()),
        },
    ];
    for (c, channel) in channels
        .iter()
        .enumerate()
        .filter(|(_, ch)| ch.name != "Time")
    {
        let stat = |name: &str, f: fn(&Running) -> f64| {
            f64_column(
                &format!("{}_{name}", channel.name),
                channel.unit,
                rows.iter().map(|r| f(&r.stats[c])).collect(),
            )
        };
        columns.push(stat("min", |r| r.min));
        columns.push(stat("max", |r| r.max));
        columns.push(stat("mean", |r| r.mean));
        columns.push(stat("std", Running::std));
    }
    for (f, channel) in channels.iter().filter(|c| c.fatigue).enumerate() {
        for (k, m) in WOHLER_EXPONENTS.iter().enumerate() {
            columns.push(f64_column(
                &format!("{}_DEL_m{m}", channel.name),
                channel.unit,
                rows.iter().map(|r| r.dels[f][k]).collect(),
            ));
        }
    }
    Table { columns }
}
