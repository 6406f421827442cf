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
//! turning points, mooring scratch, its sea's components and wind record, a full field's two
//! chunk slots (src/gpu/wind.rs `FieldStream`; its series too when kept).
//!
//! # Full fields
//! A realisation's field stays on the host (generated in the prepare stage) and reaches the
//! device a time chunk at a time ([`GpuSettings::field_chunk`], [`GpuSettings::field_margin`];
//! src/gpu/wind.rs has the scheme): `advance` keeps every submission inside the chunks loaded
//! for it. A batch's field slots must fit one storage binding, which caps the realisations
//! per device batch ([`Simulator`]'s `realisations_per_batch`).

pub mod budget;
pub mod decomposition;
pub mod memory;
mod readback;
mod upload;

pub use budget::{HARDWARE_STEPS_PER_DISPATCH, trips_per_evaluation};
pub use decomposition::{Decomposition, LOADS_BYTES, REQUEST_BYTES};
pub use memory::{aero_state_bytes, memory_per_realisation};

use crate::ensemble::{Prepared, Raw, Runner, RunnerError};
use crate::gpu::buffers::{
    bind_group, compute_pipeline_with, encode_dispatches, entry, workgroups,
};
use crate::gpu::constants::{
    AERO_BINDING, AERO_BLOCKS, BEM_PHI_BINDING, ENVIRONMENT_GROUP, IO_GROUP, LINE_OUT_BINDING,
    MAX_CHANNELS, MAX_LINES, MODEL_GROUP, SERIES_BINDING, STATES_BINDING, STATS_BINDING,
    TURNING_BINDING, TURNING_META_BINDING,
};
use crate::gpu::context::{GpuContext, GpuError};
use crate::gpu::layout::SimParams;
use crate::gpu::layout::{SIM_DIVERGED, SIM_DONE, SimState};
use crate::gpu::morison::SeaData;
use crate::gpu::wind::FieldStream;
use crate::gpu::{kernels, simulation_source};
use crate::model::bem::Rotor;
use crate::model::coupled::{self, System};
use crate::model::wind::{Wind, WindSeries};
use crate::scenario::Scenario;
use crate::scenario::wind::WindSource;
use readback::Readback;
use upload::{Batch, Environment, initial_state, sim_params};

/// Dispatches per queue submission.
const DISPATCHES_PER_SUBMIT: u64 = 64;
/// Default bound on the turning points kept per fatigue channel and realisation.
pub const TURNING_CAPACITY: usize = 4096;
/// Realisations per batch when the user names none: one part file per 1024, enough to fill a
/// hardware GPU's dispatch.
const DEFAULT_BATCH: usize = 1024;
/// Realisations per batch of full fields when the user names none: the host holds each
/// realisation's whole field (24.3 MB for 600 s of the default grid, ≈ 67 MB at the peak of
/// its generation), so 128 hold ≈ 3.4 GB and peak near 8.6 GB (`Scenario::memory_estimate`);
/// 128 workgroups of 64 lanes still fill most of a hardware GPU.
const FIELD_BATCH: usize = 128;

/// Default length of a full field's time chunks, s ([`GpuSettings::field_chunk`]).
pub const FIELD_CHUNK: f64 = 10.0;
/// Default reach of the rotor apex along x from the field's x = 0 plane, m
/// ([`GpuSettings::field_margin`]): the NREL 5 MW's 5 m overhang, a spar's surge under rated
/// thrust and storm waves (OC3 Hywind: ≈ 20 m mean and ± 10 m) and the 90 m hub's sweep at
/// 10° pitch (16 m), rounded up.
pub const FIELD_MARGIN: f64 = 50.0;

/// How to run a batch on the GPU.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpuSettings {
    /// Turning points kept per fatigue channel (a realisation that needs more has its DELs
    /// of that channel reported as NaN).
    pub turning_capacity: usize,
    /// Derivative evaluations per dispatch; `None` sizes it for the adapter.
    pub evaluations_per_dispatch: Option<u32>,
    /// Simulated seconds per chunk of a full wind field streamed to the device (≥ 2 steps;
    /// src/gpu/wind.rs `FieldStream`).
    pub field_chunk: f64,
    /// How far along x the rotor apex may move from the field's x = 0 plane, m: a chunk
    /// holds the field that points this far plus the tip radius up- or downwind sample. A
    /// rotor that moves further stops with that cause.
    pub field_margin: f64,
}

impl Default for GpuSettings {
    fn default() -> Self {
        Self {
            turning_capacity: TURNING_CAPACITY,
            evaluations_per_dispatch: None,
            field_chunk: FIELD_CHUNK,
            field_margin: FIELD_MARGIN,
        }
    }
}

/// The compiled simulation kernel on one device.
#[derive(Debug, Clone)]
pub struct Simulator {
    ctx: GpuContext,
    pipeline: wgpu::ComputePipeline,
    /// The kernel with [`FLEXIBLE_BLADES`] on, compiled at the first scenario with blade DOFs
    /// (the blades' code makes lavapipe's compile minutes long, so the rigid blades' kernel
    /// goes without it).
    blades_pipeline: std::sync::Arc<std::sync::OnceLock<wgpu::ComputePipeline>>,
    /// The entry point and its decomposition's override, to compile the blades' kernel.
    entry: (&'static str, (&'static str, f64)),
    decomposition: Decomposition,
    settings: GpuSettings,
}

/// The kernels' pipeline-overridable switch of the flexible blades (`shaders/bem.wgsl`):
/// their code is compiled only into the kernel that runs them.
pub const FLEXIBLE_BLADES: &str = "FLEXIBLE_BLADES";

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
        let override_ = (constant.0, constant.1 as f64);
        let pipeline =
            compute_pipeline_with(ctx, "simulate", &simulation_source(entry), &[override_]);
        Self {
            ctx: ctx.clone(),
            pipeline,
            blades_pipeline: Default::default(),
            entry: (entry, override_),
            decomposition,
            settings: GpuSettings::default(),
        }
    }

    /// The kernel for a scenario with (`blades`) or without flexible blades.
    fn pipeline(&self, blades: bool) -> &wgpu::ComputePipeline {
        if !blades {
            return &self.pipeline;
        }
        self.blades_pipeline.get_or_init(|| {
            let (entry, constant) = self.entry;
            let source = simulation_source(entry);
            let overrides = [constant, (FLEXIBLE_BLADES, 1.0)];
            compute_pipeline_with(&self.ctx, "simulate with blades", &source, &overrides)
        })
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

    /// The most realisations whose turning points, and whose field slots (those of `batch`),
    /// fit one storage binding (the largest per-realisation buffers), and at most 65 535
    /// workgroups.
    fn realisations_per_batch(&self, batch: &[Prepared]) -> usize {
        let scenario = &batch[0].scenario;
        let limits = self.ctx.limits();
        let binding = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size) as usize;
        let chans = scenario.channels();
        let fatigue = chans.iter().filter(|c| c.fatigue).count().max(1);
        let capacity = self.settings.turning_capacity.max(2);
        let by_binding = binding / (fatigue * capacity * size_of::<f32>());
        let field = self.field_stream(batch).samples() / batch.len() * size_of::<f32>();
        let by_field = binding / field.max(1);
        let by_groups = limits.max_compute_workgroups_per_dimension as usize
            * self.decomposition.realisations_per_workgroup() as usize;
        by_binding.min(by_groups).min(by_field).max(1)
    }

    /// The full fields of `batch`, streamed with these settings.
    fn field_stream<'a>(&self, batch: &'a [Prepared]) -> FieldStream<'a> {
        let first = &batch[0];
        let tip = first.scenario.rotor.tip_radius;
        let fields = batch
            .iter()
            .map(|p| match &p.wind {
                Wind::Field(f) => Some(f.as_ref()),
                Wind::Hub(_) => None,
            })
            .collect();
        FieldStream::new(
            fields,
            self.settings.field_chunk,
            self.settings.field_margin + tip,
            first.scenario.simulation.dt,
        )
    }

    /// One batch that fits the device: the model of its first realisation (a study varies only
    /// the environment, so every realisation of a scenario shares it), each realisation's
    /// state, sea and wind.
    fn run_batch(&self, batch: &[Prepared], keep: &[bool]) -> Result<Vec<Raw>, GpuError> {
        let Some(first) = batch.first() else {
            return Ok(Vec::new());
        };
        let (params, readback) = self.run_device(batch, keep)?;
        Ok(readback::collect(&first.scenario, &params, &readback))
    }

    /// The dynamic-inflow filter's states ([`InflowState::to_array`], blade-major) of each
    /// realisation of `batch` (one device batch, none kept) at the end of its run: the
    /// parity tests compare them with the CPU's (tests/gpu_parity_inflow.rs). Empty without
    /// `model.aero.dynamic_inflow`.
    ///
    /// [`InflowState::to_array`]: crate::model::dynamic_inflow::InflowState::to_array
    pub fn final_inflow_states(&self, batch: &[Prepared]) -> Result<Vec<Vec<[f64; 4]>>, GpuError> {
        self.final_aero_states(batch, |r| r.dynamic_inflow.then_some(0))
    }

    /// The HGM unsteady airfoil's states ([`HgmState::to_array`], blade-major; zero for the
    /// elements without unsteady data) of each realisation of `batch` (one device batch, none
    /// kept) at the end of its run, for the parity tests (tests/gpu_parity_airfoil.rs). Empty
    /// without `model.aero.unsteady_airfoil`.
    ///
    /// [`HgmState::to_array`]: crate::model::unsteady_airfoil::HgmState::to_array
    pub fn final_airfoil_states(&self, batch: &[Prepared]) -> Result<Vec<Vec<[f64; 4]>>, GpuError> {
        // The airfoil's blocks follow the filter's (`upload::aero_options`).
        let position =
            |r: &Rotor| (!r.unsteady_airfoils.is_empty()).then_some(usize::from(r.dynamic_inflow));
        self.final_aero_states(batch, position)
    }

    /// The states of the aerodynamic option at `position(rotor)` among those on
    /// (`upload::aero_options`) of each element after `batch`'s run; empty when it is off.
    fn final_aero_states(
        &self,
        batch: &[Prepared],
        position: impl Fn(&Rotor) -> Option<usize>,
    ) -> Result<Vec<Vec<[f64; 4]>>, GpuError> {
        let Some(first) = batch.first() else {
            return Ok(Vec::new());
        };
        let rotor = &System::new(&first.scenario).rotor;
        let Some(o) = position(rotor) else {
            return Ok(Vec::new());
        };
        let (_, readback) = self.run_device(batch, &vec![false; batch.len()])?;
        let elements = rotor.num_blades * rotor.elements.len();
        let blocks = AERO_BLOCKS * upload::aero_options(rotor).len();
        Ok(readback
            .aero
            .chunks(blocks * elements)
            .map(|r| {
                let states = &r[o * AERO_BLOCKS * elements..][..elements];
                states.iter().map(|x| x.map(f64::from)).collect()
            })
            .collect())
    }

    /// The continuous states (the mechanical and the blades'; the aerodynamic ones are
    /// [`Self::final_inflow_states`]' and [`Self::final_airfoil_states`]') of each realisation
    /// of `batch` (one device batch, none kept) at the end of its run, f64 of the device's f32,
    /// for the parity tests (tests/gpu_parity_blade.rs).
    pub fn final_states(&self, batch: &[Prepared]) -> Result<Vec<coupled::State>, GpuError> {
        if batch.is_empty() {
            return Ok(Vec::new());
        }
        let (_, readback) = self.run_device(batch, &vec![false; batch.len()])?;
        Ok(readback.states.iter().map(|s| s.x.state()).collect())
    }

    /// [`Simulator::run_batch`]'s device run: its parameters and what came back.
    fn run_device(
        &self,
        batch: &[Prepared],
        keep: &[bool],
    ) -> Result<(SimParams, Readback), GpuError> {
        let first = &batch[0];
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
        // A realisation with a field never reads its hub record: a steady one stands in.
        let winds: Vec<WindSeries> = batch
            .iter()
            .map(|p| {
                p.wind
                    .hub_series()
                    .cloned()
                    .unwrap_or_else(|| WindSeries::steady(0.0))
            })
            .collect();
        let mut fields = self.field_stream(batch);
        let sea_data = SeaData::new(&self.ctx, &seas, 0.5 * scenario.simulation.dt)?;
        let trips = trips_per_evaluation(scenario, sea_data.most_components);
        params.evaluations = budget::evaluations_per_dispatch(&self.ctx, &self.settings, trips)?;
        if !fields.is_empty() {
            // So that a dispatch spans less than a chunk (`advance`).
            params.evaluations = params.evaluations.min(fields.evaluations_per_chunk());
        }
        let aero = upload::aero_start(batch, &sys);
        let upload = Batch {
            scenario,
            sys: &sys,
            params: &params,
            states: &states,
            seas: &sea_data,
            winds: &winds,
            kept,
            aero: &aero,
        };
        let readback = self.dispatch(&upload, &mut fields, batch)?;
        Ok((params, readback))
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
        if batch.is_empty() {
            return Ok(Vec::new());
        }
        let per_batch = self.realisations_per_batch(batch);
        let mut out = Vec::with_capacity(batch.len());
        for (part, keep) in batch.chunks(per_batch).zip(keep.chunks(per_batch)) {
            out.extend(self.run_batch(part, keep)?);
        }
        Ok(out)
    }

    /// [`DEFAULT_BATCH`], or [`FIELD_BATCH`] for full fields, which the host holds whole.
    fn default_batch(&self, scenario: &Scenario) -> usize {
        match scenario.wind.source {
            WindSource::Hub => DEFAULT_BATCH,
            WindSource::Field(_) | WindSource::Turbsim(_) => FIELD_BATCH,
        }
    }
}

impl Simulator {
    /// Uploads, dispatches until the end and reads back.
    fn dispatch(
        &self,
        b: &Batch,
        fields: &mut FieldStream,
        batch: &[Prepared],
    ) -> Result<Readback, GpuError> {
        let model = self.model_group(b)?;
        let environment = self.environment_group(b, fields)?;
        let out = self.outputs(b)?;
        let io = self.bind_group(
            b,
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
                entry(AERO_BINDING, &out.aero),
            ],
        );
        self.advance(
            b,
            fields,
            &environment,
            [(MODEL_GROUP, &model), (IO_GROUP, &io)],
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

    /// Batch `b`'s bind group `group` (of its kernel's layout, `layout: None`).
    fn bind_group(
        &self,
        b: &Batch,
        group: u32,
        label: &str,
        entries: &[wgpu::BindGroupEntry],
    ) -> wgpu::BindGroup {
        let pipeline = self.pipeline(b.sys.blades.is_some());
        bind_group(&self.ctx, pipeline, group, label, entries)
    }

    /// Dispatches until every realisation has had the loop iterations of the whole run:
    /// four stages a step (the first also the step's output sample), the last sample and one
    /// to finish. With full fields the host
    /// writes chunk c + 1 into the slot of chunk c − 1 as soon as the next dispatch starts in
    /// chunk c (no later work reads chunk c − 1: the realisations advance in lockstep, a
    /// dispatch spans less than a chunk, and the queue runs a write after the work submitted
    /// before it), so the device works on chunk c while chunk c + 1 is on its way.
    fn advance(
        &self,
        b: &Batch,
        fields: &mut FieldStream,
        environment: &Environment,
        groups: [(u32, &wgpu::BindGroup); 2],
    ) -> Result<(), GpuError> {
        let ctx = &self.ctx;
        let per_group = self.decomposition.realisations_per_workgroup();
        let workgroups = workgroups(ctx, b.states.len(), per_group)?;
        let schedule = Schedule::new(b.params);
        let evaluations = u64::from(b.params.evaluations);
        let iterations = schedule.iterations();
        let dispatches = iterations.div_ceil(evaluations);
        // The chunks of the first and the last iteration of dispatch d.
        let first_chunk = |d: u64| fields.chunk_of_step(schedule.step_of(d * evaluations));
        let last_chunk = |d: u64| {
            fields.chunk_of_step(schedule.step_of(((d + 1) * evaluations).min(iterations) - 1))
        };
        let final_chunk = last_chunk(dispatches - 1);
        let mut loads = vec![0];
        let mut loaded = 0;
        let mut submissions = Vec::new();
        let mut done = 0;
        while done < dispatches {
            while loaded < final_chunk && first_chunk(done) >= loaded {
                loaded += 1;
                loads.push(done);
            }
            let mut end = done + 1;
            assert!(
                last_chunk(done) <= loaded,
                "a dispatch spans more than a field chunk"
            );
            while end < dispatches
                && end - done < DISPATCHES_PER_SUBMIT
                && last_chunk(end) <= loaded
                && (loaded == final_chunk || first_chunk(end) < loaded)
            {
                end += 1;
            }
            submissions.push((done, end));
            done = end;
        }
        let groups = [
            groups[0],
            groups[1],
            (ENVIRONMENT_GROUP, &environment.group),
        ];
        let mut next_load = 0;
        for (start, end) in submissions {
            // Chunk k goes up before the submission that starts at dispatch loads[k].
            while next_load < loads.len() && loads[next_load] <= start {
                environment.load(ctx, fields, next_load as u64);
                next_load += 1;
            }
            let pipeline = self.pipeline(b.sys.blades.is_some());
            let encoder = encode_dispatches(ctx, pipeline, &groups, workgroups, end - start);
            ctx.queue.submit([encoder.finish()]);
        }
        Ok(())
    }
}

/// The kernel's loop iterations in order (shaders/kernels/simulate.wgsl): step n's four RK4
/// stages, the first also its output sample when one is due; after the last step its sample
/// and the iteration that finds the run done. All realisations that run are at the same
/// iteration.
struct Schedule {
    total_steps: u64,
}

impl Schedule {
    fn new(params: &SimParams) -> Self {
        Self {
            total_steps: u64::from(params.total_steps),
        }
    }

    /// Iterations before step n's first.
    fn start(&self, n: u64) -> u64 {
        4 * n
    }

    /// Iterations of the whole run, with one to spare.
    fn iterations(&self) -> u64 {
        self.start(self.total_steps) + 2
    }

    /// The step whose evaluations iteration i runs (the last step's end for those after it).
    fn step_of(&self, i: u64) -> u64 {
        let (mut lo, mut hi) = (0, self.total_steps);
        while lo < hi {
            let mid = (lo + hi).div_ceil(2);
            if self.start(mid) <= i {
                lo = mid;
            } else {
                hi = mid - 1;
            }
        }
        lo
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each step's four iterations (its stages, the first also its sample when due) map back
    /// to that step, in order, to the last step's final sample.
    #[test]
    fn the_schedule_maps_every_iteration_to_its_step() {
        let schedule = Schedule { total_steps: 10 };
        let mut i = 0;
        for n in 0..10 {
            for _ in 0..4 {
                assert_eq!(schedule.step_of(i), n, "iteration {i}");
                i += 1;
            }
        }
        assert_eq!(schedule.start(10), i);
        assert_eq!(schedule.step_of(i + 1), 10);
    }
}
