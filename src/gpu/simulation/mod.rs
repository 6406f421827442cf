//! The ensemble simulation on the GPU: `shaders/kernels/simulate.wgsl` with a thread or a
//! workgroup per realisation ([`Decomposition`]), the f32 port of [`crate::cpu::simulate`]
//! behind [`crate::ensemble::Runner`]. The outputs are reduced on the device (running
//! statistics per channel, turning points of the fatigue channels, the full series only for
//! kept realisations) and handed back as the pipeline's [`crate::ensemble::Raw`].
//!
//! Files, one job each: this one compiles the kernel and runs batches; [`budget`] sizes a
//! dispatch's loop budget, [`decomposition`] the mapping onto the device, [`memory`] the
//! device bytes per realisation, `upload` the model, environment and state buffers,
//! `readback` what comes back (statistics, turning points, series, divergence causes).
//!
//! A batch shares the model of its scenario (rotor, spar, Morison strips, mooring, mass
//! properties, controller): those go to the model group once. What differs between
//! realisations — the sea, the wind record, the initial state — is the environment group and
//! the state buffer. The realisations arrive prepared ([`crate::ensemble::prepare`]): the GPU
//! uploads the same inputs, sea, wind and initial state as the CPU integrates.
//!
//! # Dispatches and the loop budget
//! Every loop iteration of the kernel runs at most one derivative evaluation; a dispatch runs
//! [`crate::gpu::layout::SimParams::evaluations`] of them and the host dispatches until every realisation is done.
//! lavapipe stops a shader's loops after 65 535 iterations in all (nested loops share the
//! count) without an error, so on a software adapter the budget is sized from the loop trips
//! of one evaluation ([`trips_per_evaluation`]); a hardware GPU takes
//! [`HARDWARE_STEPS_PER_DISPATCH`] steps per dispatch. Either way the device's own step
//! counter must reach the end: a realisation still running after the last dispatch is an
//! error ([`GpuError::Truncated`]), never a short result.
//!
//! # Decomposition
//! [`Decomposition`] (DESIGN.md §2) picks the kernel's entry point; both run the same stage
//! machine and models (`shaders/kernels/simulate.wgsl`, `shaders/coupled.wgsl`):
//! - [`Decomposition::Thread`]: one invocation per realisation takes every blade element,
//!   line and strip itself; branches are uniform across a workgroup because all realisations
//!   are at the same step and stage, only the iteration counts of Brent and Newton differ.
//! - [`Decomposition::Workgroup`]: a workgroup per realisation whose lanes share the blade
//!   elements, lines and strips of each evaluation and add their loads in workgroup memory;
//!   lane 0 integrates. On a hardware GPU this keeps 64× the threads resident for the same
//!   ensemble (10 000 realisations are 10 000 threads, about 4 % of an H100's, the other way).
//!
//! [`Simulator::new`] takes the thread decomposition on a software adapter, where it is the
//! faster (BENCHMARKS.md: a lavapipe workgroup runs on one CPU thread, its lanes in 8-wide
//! SIMD, so lanes left idle by the 51 elements and 31 strips and lane 0's serial part cost
//! CPU time), and the workgroup decomposition on a hardware GPU, where it is expected to be
//! (not measured yet: no hardware GPU was at hand).
//!
//! # Memory per realisation
//! [`memory_per_realisation`] counts the device bytes a realisation needs: state, statistics,
//! turning points, mooring scratch, its sea's components and wind record (its series too when
//! kept).

pub mod budget;
pub mod decomposition;
pub mod memory;
mod readback;
mod upload;

pub use budget::{HARDWARE_STEPS_PER_DISPATCH, trips_per_evaluation};
pub use decomposition::{Decomposition, LOADS_BYTES, REQUEST_BYTES};
pub use memory::memory_per_realisation;

use crate::ensemble::{Prepared, Raw, Runner, RunnerError};
use crate::gpu::buffers::{
    bind_group, compute_pipeline_with, encode_dispatches, entry, workgroups,
};
use crate::gpu::constants::{
    BEM_PHI_BINDING, ENVIRONMENT_GROUP, IO_GROUP, LINE_OUT_BINDING, MAX_CHANNELS, MAX_LINES,
    MODEL_GROUP, SERIES_BINDING, STATES_BINDING, STATS_BINDING, TURNING_BINDING,
    TURNING_META_BINDING,
};
use crate::gpu::context::{GpuContext, GpuError};
use crate::gpu::layout::{SIM_DIVERGED, SIM_DONE, SimState};
use crate::gpu::morison::SeaData;
use crate::gpu::{kernels, simulation_source};
use crate::model::coupled::System;
use crate::scenario::Scenario;
use crate::scenario::wind::gpu_refusal;
use readback::Readback;
use upload::{Batch, initial_state, sim_params};

/// Dispatches per queue submission.
const DISPATCHES_PER_SUBMIT: u64 = 64;
/// Default bound on the turning points kept per fatigue channel and realisation.
pub const TURNING_CAPACITY: usize = 4096;
/// Realisations per batch when the user names none: one part file per 1024, enough to fill a
/// hardware GPU's dispatch.
const DEFAULT_BATCH: usize = 1024;

/// How to run a batch on the GPU.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpuSettings {
    /// Turning points kept per fatigue channel (a realisation that needs more has its DELs
    /// of that channel reported as NaN).
    pub turning_capacity: usize,
    /// Derivative evaluations per dispatch; `None` sizes it for the adapter.
    pub evaluations_per_dispatch: Option<u32>,
}

impl Default for GpuSettings {
    fn default() -> Self {
        Self {
            turning_capacity: TURNING_CAPACITY,
            evaluations_per_dispatch: None,
        }
    }
}

/// The compiled simulation kernel on one device.
#[derive(Debug, Clone)]
pub struct Simulator {
    ctx: GpuContext,
    pipeline: wgpu::ComputePipeline,
    decomposition: Decomposition,
    settings: GpuSettings,
}

impl Simulator {
    /// Compiles the kernel for `ctx`'s adapter with its default decomposition (once:
    /// lavapipe takes seconds).
    pub fn new(ctx: &GpuContext) -> Self {
        Self::with_decomposition(ctx, Decomposition::for_adapter(ctx))
    }

    /// [`Simulator::new`] with `decomposition` (benches/ensemble.rs and the parity tests
    /// run both). Panics on a lane count that is not a power of two or exceeds the device's
    /// workgroup size or workgroup memory.
    pub fn with_decomposition(ctx: &GpuContext, decomposition: Decomposition) -> Self {
        let (entry, constant) = match decomposition {
            Decomposition::Thread { workgroup_size } => {
                (kernels::SIMULATE_THREAD, ("WORKGROUP_SIZE", workgroup_size))
            }
            Decomposition::Workgroup { lanes } => {
                let limits = ctx.limits();
                let by_memory =
                    (limits.max_compute_workgroup_storage_size - REQUEST_BYTES) / LOADS_BYTES;
                let limit = limits.max_compute_invocations_per_workgroup.min(by_memory);
                assert!(
                    lanes.is_power_of_two() && lanes <= limit,
                    "lanes per realisation must be a power of two of at most {limit} (this \
                     device's workgroup size and memory), not {lanes}"
                );
                (kernels::SIMULATE_WORKGROUP, ("LANES", lanes))
            }
        };
        let pipeline = compute_pipeline_with(
            ctx,
            "simulate",
            &simulation_source(entry),
            &[(constant.0, constant.1 as f64)],
        );
        Self {
            ctx: ctx.clone(),
            pipeline,
            decomposition,
            settings: GpuSettings::default(),
        }
    }

    /// The same compiled kernel, run with `settings`.
    pub fn with_settings(&self, settings: GpuSettings) -> Self {
        Self {
            settings,
            ..self.clone()
        }
    }

    /// The decomposition the kernel was compiled for.
    pub fn decomposition(&self) -> Decomposition {
        self.decomposition
    }

    /// The adapter it runs on.
    pub fn context(&self) -> &GpuContext {
        &self.ctx
    }

    /// The most realisations whose turning points fit one storage binding (the largest
    /// per-realisation buffer), and at most 65 535 workgroups.
    fn realisations_per_batch(&self, scenario: &Scenario) -> usize {
        let limits = self.ctx.limits();
        let binding = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size) as usize;
        let chans = scenario.channels();
        let fatigue = chans.iter().filter(|c| c.fatigue).count().max(1);
        let capacity = self.settings.turning_capacity.max(2);
        let by_binding = binding / (fatigue * capacity * size_of::<f32>());
        let by_groups = limits.max_compute_workgroups_per_dimension as usize
            * self.decomposition.realisations_per_workgroup() as usize;
        by_binding.min(by_groups).max(1)
    }

    /// One batch that fits the device: the model of its first realisation (a study varies only
    /// the environment, so every realisation of a scenario shares it), each realisation's
    /// state, sea and wind.
    fn run_batch(&self, batch: &[Prepared], keep: &[bool]) -> Result<Vec<Raw>, GpuError> {
        let Some(first) = batch.first() else {
            return Ok(Vec::new());
        };
        let scenario = &first.scenario;
        let sys = System::new(scenario);
        let lines = sys.mooring.lines.len();
        if lines > MAX_LINES {
            return Err(GpuError::BatchTooLarge {
                what: "mooring lines",
                value: lines as u64,
                limit: MAX_LINES as u64,
            });
        }
        let mut kept = 0;
        let states: Vec<SimState> = batch
            .iter()
            .zip(keep)
            .map(|(p, &k)| {
                let slot = k.then(|| {
                    kept += 1;
                    kept - 1
                });
                initial_state(p, slot)
            })
            .collect();
        let mut params = sim_params(scenario, &sys, batch.len());
        params.turning_capacity = self.settings.turning_capacity.max(2) as u32;
        // The device tables take owned records; a copy per batch is small next to its run.
        let seas: Vec<_> = batch.iter().map(|p| p.sea.clone()).collect();
        let winds = batch
            .iter()
            .map(|p| {
                let refused = || GpuError::Model(gpu_refusal(&p.scenario).unwrap_or_default());
                p.wind.hub_series().cloned().ok_or_else(refused)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let sea_data = SeaData::new(&self.ctx, &seas, 0.5 * scenario.simulation.dt)?;
        let trips = trips_per_evaluation(scenario, sea_data.most_components);
        params.evaluations = budget::evaluations_per_dispatch(&self.ctx, &self.settings, trips)?;
        let upload = Batch {
            scenario,
            sys: &sys,
            params: &params,
            states: &states,
            seas: &sea_data,
            winds: &winds,
            kept,
        };
        let readback = self.dispatch(&upload, batch)?;
        Ok(readback::collect(scenario, &params, &readback))
    }
}

impl Runner for Simulator {
    /// Runs `batch` in as many device batches as the storage bindings require.
    fn simulate(&self, batch: &[Prepared], keep: &[bool]) -> Result<Vec<Raw>, RunnerError> {
        if keep.len() != batch.len() {
            return Err(
                format!("{} keep flags for {} realisations", keep.len(), batch.len()).into(),
            );
        }
        let Some(first) = batch.first() else {
            return Ok(Vec::new());
        };
        let per_batch = self.realisations_per_batch(&first.scenario);
        let mut out = Vec::with_capacity(batch.len());
        for (part, keep) in batch.chunks(per_batch).zip(keep.chunks(per_batch)) {
            out.extend(self.run_batch(part, keep)?);
        }
        Ok(out)
    }

    fn default_batch(&self) -> usize {
        DEFAULT_BATCH
    }
}

impl Simulator {
    /// Uploads, dispatches until the end and reads back.
    fn dispatch(&self, b: &Batch, batch: &[Prepared]) -> Result<Readback, GpuError> {
        let model = self.model_group(b)?;
        let environment = self.environment_group(b)?;
        let out = self.outputs(b)?;
        let io = self.bind_group(
            IO_GROUP,
            "simulate io",
            &[
                entry(STATES_BINDING, &out.states),
                entry(STATS_BINDING, &out.stats),
                entry(TURNING_BINDING, &out.turning),
                entry(TURNING_META_BINDING, &out.meta),
                entry(SERIES_BINDING, &out.series),
                entry(LINE_OUT_BINDING, &out.line_out),
                entry(BEM_PHI_BINDING, &out.bem_phi),
            ],
        );
        self.advance(
            b,
            [
                (MODEL_GROUP, &model),
                (IO_GROUP, &io),
                (ENVIRONMENT_GROUP, &environment),
            ],
        )?;
        let readback = self.read(&out)?;
        if let Some((i, s)) = readback
            .states
            .iter()
            .enumerate()
            .find(|(_, s)| s.status != SIM_DONE && s.status != SIM_DIVERGED)
        {
            return Err(GpuError::Truncated {
                realisation: batch[i].index,
                step: s.step as u64,
                steps: b.params.total_steps as u64,
            });
        }
        Ok(readback)
    }

    fn bind_group(
        &self,
        group: u32,
        label: &str,
        entries: &[wgpu::BindGroupEntry],
    ) -> wgpu::BindGroup {
        bind_group(&self.ctx, &self.pipeline, group, label, entries)
    }

    /// Dispatches until every realisation has had the loop iterations of the whole run:
    /// four stages a step, one per output sample and one to finish.
    fn advance(&self, b: &Batch, groups: [(u32, &wgpu::BindGroup); 3]) -> Result<(), GpuError> {
        let ctx = &self.ctx;
        let per_group = self.decomposition.realisations_per_workgroup();
        let workgroups = workgroups(ctx, b.states.len(), per_group)?;
        let total = b.params.total_steps as u64;
        let iterations = 4 * total + total / b.params.output_every as u64 + 2;
        let dispatches = iterations.div_ceil(b.params.evaluations as u64);
        let mut done = 0;
        while done < dispatches {
            let chunk = DISPATCHES_PER_SUBMIT.min(dispatches - done);
            let encoder = encode_dispatches(ctx, &self.pipeline, &groups, workgroups, chunk);
            ctx.queue.submit([encoder.finish()]);
            done += chunk;
        }
        Ok(())
    }
}
