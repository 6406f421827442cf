//! The CPU reference behind [`Runner`]: each prepared realisation simulated in f64 on its own
//! rayon task ([`super::simulate`]), its recorded series reduced to statistics and turning
//! points.

use crate::ensemble::{Prepared, Raw, Runner, RunnerError};
use crate::scenario::Scenario;
use rayon::prelude::*;

/// The multi-threaded f64 CPU runner (rayon's global pool: `RAYON_NUM_THREADS` threads, by
/// default one per core).
#[derive(Debug, Clone, Copy, Default)]
pub struct CpuRunner;

impl Runner for CpuRunner {
    fn simulate(&self, batch: &[Prepared], keep: &[bool]) -> Result<Vec<Raw>, RunnerError> {
        if keep.len() != batch.len() {
            return Err(
                format!("{} keep flags for {} realisations", keep.len(), batch.len()).into(),
            );
        }
        Ok(batch
            .par_iter()
            .zip(keep)
            .map(|(p, &keep)| {
                let out = super::simulate(p, false);
                Raw::from_record(
                    out.record,
                    out.status,
                    keep,
                    p.scenario.simulation.window_start(),
                )
            })
            .collect())
    }

    /// Four realisations per thread: every thread stays busy to the end of a batch.
    fn default_batch(&self, _: &Scenario) -> usize {
        4 * rayon::current_num_threads()
    }
}
