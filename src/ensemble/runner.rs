//! Running an ensemble in batches, sharded and resumable.
//!
//! - **Batches.** Realisations run `batch_size` at a time; each finished batch is written at once
//!   as `realisations<tag>-batch-<first index>.parquet` (temporary file, then rename: an
//!   interrupted run loses at most the batch in flight and never leaves a corrupt file). When the
//!   shard is complete its batches are merged, sorted by index, into `realisations<tag>.parquet`
//!   and the batch files removed.
//! - **Shards.** `--shard K/N` (or Slurm's `SLURM_ARRAY_TASK_ID`, `SLURM_ARRAY_TASK_MIN`,
//!   `SLURM_ARRAY_TASK_COUNT`) runs the realisations whose index i has i mod N = K − 1
//!   (round-robin, so every shard sees every part of a scatter diagram); `<tag>` is
//!   `-shard-K-of-N`. Realisations depend on (seed, index) alone, so the union of the N shards
//!   equals the unsharded run bit for bit.
//! - **Resume.** `--resume` reads every `realisations*.parquet` in the folder, checks that it
//!   belongs to the same scenario, seed and count, and runs only the missing indices of the shard.

use super::{Realisation, Runner, RunnerError, realisations_table};
use crate::output::Status;
use crate::output::run::write_record;
use crate::output::{
    Column, ColumnData, EnsembleMetadata, OutputError, Table, read_parquet, write_parquet,
};
use crate::scenario::Scenario;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// A deterministic slice of the realisations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 0-based shard number.
    pub index: u64,
    /// Number of shards.
    pub count: u64,
}

/// Why an ensemble could not run or write.
#[derive(Debug, thiserror::Error)]
pub enum EnsembleError {
    /// A shard specification is malformed.
    #[error("--shard {0}: expected K/N with 1 ≤ K ≤ N")]
    Shard(String),
    /// Results already in the folder.
    #[error("{0}: already holds results ({1}); use --resume to continue them, or another --out")]
    Exists(PathBuf, String),
    /// Results of another run in the folder.
    #[error("{0}: holds results of another scenario, seed or count ({1}); use another --out")]
    Foreign(PathBuf, String),
    /// Writing or reading a file.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The folder cannot be listed or created.
    #[error("{0}: {1}")]
    Io(PathBuf, std::io::Error),
    /// The runner failed to simulate a batch.
    #[error("{0}")]
    Runner(RunnerError),
    /// The scenario cannot run (a batch that would not fit in memory).
    #[error(transparent)]
    Scenario(#[from] crate::scenario::ScenarioError),
}

impl Shard {
    /// Everything.
    pub fn all() -> Self {
        Self { index: 0, count: 1 }
    }

    /// `K/N`, 1-based K.
    pub fn parse(spec: &str) -> Result<Self, EnsembleError> {
        let bad = || EnsembleError::Shard(spec.into());
        let (k, n) = spec.split_once('/').ok_or_else(bad)?;
        let (k, n): (u64, u64) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Self {
            index: k - 1,
            count: n,
        })
    }

    /// The Slurm job-array task, when the variables are set.
    pub fn from_slurm() -> Option<Result<Self, EnsembleError>> {
        let var = |name: &str| {
            std::env::var(name)
                .ok()
                .and_then(|v| v.trim().parse::<u64>().ok())
        };
        let (id, count) = (var("SLURM_ARRAY_TASK_ID")?, var("SLURM_ARRAY_TASK_COUNT")?);
        let k = id.checked_sub(var("SLURM_ARRAY_TASK_MIN").unwrap_or(0))? + 1;
        Some(Self::parse(&format!("{k}/{count}")))
    }

    /// Whether realisation `i` belongs to this shard.
    pub fn contains(&self, i: u64) -> bool {
        i % self.count == self.index
    }

    /// File-name tag: empty for a single shard.
    pub fn tag(&self) -> String {
        if self.count == 1 {
            String::new()
        } else {
            format!("-shard-{}-of-{}", self.index + 1, self.count)
        }
    }
}

/// How to run an ensemble.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Output folder.
    pub out: PathBuf,
    /// Number of realisations of the whole ensemble.
    pub realisations: u64,
    /// This run's slice.
    pub shard: Shard,
    /// Realisations per batch; `None` takes the runner's default.
    pub batch_size: Option<usize>,
    /// Continue the results in `out`.
    pub resume: bool,
    /// Realisations whose series are written.
    pub keep_series: Vec<u64>,
}

/// Progress after each batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Realisations of this shard finished (including resumed ones).
    pub done: u64,
    /// Realisations of this shard.
    pub total: u64,
    /// Realisations that diverged in this run.
    pub diverged: u64,
}

/// Runs the plan on `runner`; calls `progress` after every batch; returns the final file.
pub fn run(
    s: &Scenario,
    plan: &Plan,
    runner: &dyn Runner,
    progress: &mut dyn FnMut(Progress),
) -> Result<PathBuf, EnsembleError> {
    let batch_size = plan.batch_size.unwrap_or_else(|| runner.default_batch(s));
    s.check_memory(batch_size)?;
    std::fs::create_dir_all(&plan.out).map_err(|e| EnsembleError::Io(plan.out.clone(), e))?;
    let meta = ensemble_metadata(s, plan.realisations);
    let tag = plan.shard.tag();
    let existing = result_files(&plan.out)?;
    let mine: Vec<&PathBuf> = existing.iter().filter(|p| belongs_to(p, &tag)).collect();
    if !plan.resume && !mine.is_empty() {
        let names: Vec<String> = mine.iter().map(|p| file_name(p)).collect();
        return Err(EnsembleError::Exists(plan.out.clone(), names.join(", ")));
    }
    let mut done = BTreeSet::new();
    for file in &existing {
        let (table, file_meta) = read_parquet(file)?;
        if !same_run(&meta, file, &file_meta) {
            return Err(EnsembleError::Foreign(plan.out.clone(), file_name(file)));
        }
        if let Some(Column {
            data: ColumnData::I64(ix),
            ..
        }) = table.column("index")
        {
            done.extend(ix.iter().map(|&i| i as u64));
        }
    }
    let shard: Vec<u64> = (0..plan.realisations)
        .filter(|&i| plan.shard.contains(i))
        .collect();
    let pending: Vec<u64> = shard
        .iter()
        .copied()
        .filter(|i| !done.contains(i))
        .collect();
    let chans = s.channels();
    let mut finished = (shard.len() - pending.len()) as u64;
    let mut diverged = 0;
    for batch in pending.chunks(batch_size.max(1)) {
        let rows: Vec<Realisation> =
            super::run(runner, s, batch, &plan.keep_series).map_err(EnsembleError::Runner)?;
        for r in &rows {
            if let Some(series) = &r.series {
                write_record(
                    &plan.out.join(format!("timeseries_{}.parquet", r.index)),
                    series,
                    s,
                    &r.status,
                )?;
            }
        }
        let name = format!("realisations{tag}-batch-{:08}.parquet", batch[0]);
        write_parquet(
            &plan.out.join(name),
            &realisations_table(s, &chans, &rows),
            &meta,
        )?;
        finished += rows.len() as u64;
        diverged += rows.iter().filter(|r| r.status != Status::Ok).count() as u64;
        progress(Progress {
            done: finished,
            total: shard.len() as u64,
            diverged,
        });
    }
    merge_shard(&plan.out, &tag, &meta)
}

/// Metadata that identifies an ensemble: the scenario, its seed and the realisation count.
fn ensemble_metadata(s: &Scenario, realisations: u64) -> Vec<(String, String)> {
    EnsembleMetadata::new(s, realisations).to_pairs()
}

/// Whether `file`'s metadata `b` is of the run whose metadata is `a` (unreadable: not).
fn same_run(a: &[(String, String)], file: &Path, b: &[(String, String)]) -> bool {
    let read = |m| EnsembleMetadata::from_pairs(file, m).ok();
    matches!((read(a), read(b)), (Some(a), Some(b)) if a.differs_from(&b).is_none())
}

/// Whether a results file is this shard's merged file or one of its batches.
fn belongs_to(p: &Path, tag: &str) -> bool {
    let n = file_name(p);
    n == format!("realisations{tag}.parquet") || n.starts_with(&format!("realisations{tag}-batch-"))
}

fn file_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Every `realisations*.parquet` in a folder, sorted by name.
pub fn result_files(dir: &Path) -> Result<Vec<PathBuf>, EnsembleError> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| EnsembleError::Io(dir.into(), e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let n = file_name(p);
            n.starts_with("realisations") && n.ends_with(".parquet")
        })
        .collect();
    files.sort();
    Ok(files)
}

/// Merges a shard's batch files (and an earlier merged file) into `realisations<tag>.parquet`,
/// rows sorted by index, then removes the batch files.
fn merge_shard(dir: &Path, tag: &str, meta: &[(String, String)]) -> Result<PathBuf, EnsembleError> {
    let merged = dir.join(format!("realisations{tag}.parquet"));
    let mut parts = Vec::new();
    let mut sources = Vec::new();
    for file in result_files(dir)? {
        if belongs_to(&file, tag) {
            parts.push(read_parquet(&file)?.0);
            if file != merged {
                sources.push(file);
            }
        }
    }
    write_parquet(&merged, &concat_sorted(&parts), meta)?;
    for f in sources {
        std::fs::remove_file(&f).map_err(|e| EnsembleError::Io(f.clone(), e))?;
    }
    Ok(merged)
}

/// Concatenates tables with the same columns and sorts the rows by the `index` column.
pub fn concat_sorted(parts: &[Table]) -> Table {
    let Some(first) = parts.first() else {
        return Table {
            columns: Vec::new(),
        };
    };
    let index: Vec<i64> = parts
        .iter()
        .flat_map(|t| match t.column("index").map(|c| &c.data) {
            Some(ColumnData::I64(v)) => v.clone(),
            _ => Vec::new(),
        })
        .collect();
    let mut order: Vec<usize> = (0..index.len()).collect();
    order.sort_by_key(|&i| index[i]);
    let columns = first
        .columns
        .iter()
        .enumerate()
        .map(|(c, col)| {
            let data = match &col.data {
                ColumnData::F64(_) => ColumnData::F64(gather(parts, c, &order, |d| match d {
                    ColumnData::F64(v) => Some(v),
                    _ => None,
                })),
                ColumnData::I64(_) => ColumnData::I64(gather(parts, c, &order, |d| match d {
                    ColumnData::I64(v) => Some(v),
                    _ => None,
                })),
                ColumnData::Str(_) => ColumnData::Str(gather(parts, c, &order, |d| match d {
                    ColumnData::Str(v) => Some(v),
                    _ => None,
                })),
            };
            Column {
                name: col.name.clone(),
                unit: col.unit.clone(),
                data,
            }
        })
        .collect();
    Table { columns }
}

/// Column `c` of every part, concatenated, in the row order `order`.
fn gather<T: Clone>(
    parts: &[Table],
    c: usize,
    order: &[usize],
    values: fn(&ColumnData) -> Option<&Vec<T>>,
) -> Vec<T> {
    let all: Vec<&T> = parts
        .iter()
        .flat_map(|t| values(&t.columns[c].data).into_iter().flatten())
        .collect();
    order.iter().map(|&i| all[i].clone()).collect()
}
