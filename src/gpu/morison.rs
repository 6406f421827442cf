//! Morison strip loads of a batch of realisations on the GPU: `shaders/morison.wgsl` with
//! `shaders/waves.wgsl`, the f32 port of [`crate::model::morison::morison_loads`] and
//! [`Sea::kinematics`], one invocation per realisation (the standalone parity kernel; the
//! workgroup simulation kernel shares the same `morison_sum` over its lanes).
//!
//! The spar's strips and every realisation's sea (its own components and current) are
//! uploaded once by [`MorisonKernel::new`]; each [`MorisonKernel::run`] uploads one
//! [`MorisonInput`] per realisation (motion and time) and maps back one [`MorisonOutput`]
//! (wrench, the 21 unique entries of the added-mass matrix, loop counts).
//!
//! # Time in f32
//! The phase −ω t of a component reaches ~3000 rad at t = 600 s (ω ≤ 5 ω_p), where one f32
//! ulp is 2.4e-4 rad: the fastest components, which carry a third or more of the fluid
//! acceleration, would be off by ~1e-4 relative. The kernel therefore gets
//! `t = step·τ + remainder` (`0 ≤ remainder < τ`, τ the kernel's time quantum, e.g. the RK4
//! half step) and per component `F = frac(ω τ/2π)·2⁶⁴` as an integer computed once in f64:
//! `frac(step·F)` is exact integer arithmetic on the device, so the time phase keeps
//! ≈ 2⁻²⁶ turn (1e-7 rad) at any t below `2³²·τ`. The remaining f32 phase error is that of
//! `k·s` (s the distance along the heading, up to ~50 m; k s ≤ ~140 rad, ulp 1.5e-5 rad).
//! Measured on lavapipe (tests/gpu_parity_morison.rs, OC3, JONSWAP Hs 1–8 m, Tp 6–14 s,
//! t ≤ 600 s): max force error 1.0e-6 of Σ|f_p| with this scheme, 4.9–5.4e-5 with ω t in f32.
//!
//! # Skipped deep terms
//! Component i's terms at depth z are at most `rᵢ e^{kᵢz}` times the sea's surface scales
//! `Σ ωa`, `Σ ω²a`, `Σ g a`, with the weight rᵢ of [`Sea::kinematics_along`]'s bound (its doc
//! derives it). Each component carries the depth `zᵢ = ln(ε/(N rᵢ))/kᵢ` (N the sea's
//! components, ε = [`WAVE_SKIP_TOLERANCE`]) below which `rᵢ e^{kᵢz} ≤ ε/N`; the kernel skips
//! the component's sin, cos and exp at points below it, so at every point the skipped part of
//! each sum is at most `N (ε/N)` = ε of its surface scale. The components are uploaded in
//! ascending order of zᵢ, so the kernel's loop stops at the first one a point may skip: a
//! per-lane `continue` saved nothing on lavapipe (measured: the ensemble's CPU time
//! unchanged), whose SIMD lanes run a branch's body masked, while a loop ends as soon as all
//! its lanes have left it. The depth is formed in f64 and rounded to f32 once, and compared
//! with the point's f32 depth: a rounding of either moves the boundary by ~1e-5 m, where the
//! factor changes by `e^{k·1e-5} − 1 ≲ 3e-5` of its own size ε/N.

use crate::gpu::buffers::{
    bind_group, check_binding_size, compute_pipeline, encode_dispatches, entry, output_buffer,
    read_back, staging_for, storage, uniform, workgroups,
};
use crate::gpu::constants::{
    ENVIRONMENT_GROUP, INPUT_BINDING, IO_GROUP, KERNEL_WORKGROUP_SIZE, MODEL_GROUP,
    MORISON_BINDING, OUTPUT_BINDING, SEAS_BINDING, STRIPS_BINDING, WAVE_COMPONENTS_BINDING,
};
use crate::gpu::context::{GpuContext, GpuError};
use crate::gpu::layout::{
    MorisonInput, MorisonOutput, MorisonParams, PoseInput, SeaGpu, StripGpu, WaveComponentGpu,
};
use crate::gpu::morison_source;
use crate::model::Environment;
use crate::model::frame::Motion;
use crate::model::morison::Morison;
use crate::model::waves::{ComponentConstants, CurrentProfile, Sea, WaveComponent};
use nalgebra::Matrix6;
use std::f64::consts::{PI, TAU};

/// lavapipe stops every shader loop after 65 535 iterations (nested loops share the count):
/// the most loop iterations one invocation may run, with a margin.
const MAX_LOOP_ITERATIONS: u64 = 65_000;

/// ε of the skipped deep terms (see the module doc): at every point the kernel leaves out at
/// most this fraction of the sea's surface scales. 2⁻²⁴, f32's unit roundoff: the kernel's
/// sums at the surface points, which dominate the loads (Σ|f_p| of
/// tests/gpu_parity_morison.rs), already round by at least half an ulp of their size ≈ 2⁻²⁴
/// of the scale each, and their f32 phases alone move each term by ~1e-7 relative; so the
/// skip adds at most one more such rounding per point, not a new order of error. The CPU's
/// 1e-10 (`SKIP_TOLERANCE`) would only push the skip depths ≈ 6.4/k (ln 600) lower, for
/// nothing in f32.
pub const WAVE_SKIP_TOLERANCE: f64 = 1.0 / 16_777_216.0;

/// The device records of `sea`'s components, with time quantum τ = `time_quantum` (s), in
/// ascending order of skip depth (NaN first): those a point needs are a prefix, so the kernel
/// stops at the first it may skip (module doc). The order changes only the f32 summation.
pub fn wave_components(sea: &Sea, time_quantum: f64) -> Vec<WaveComponentGpu> {
    let scales = sea.surface_scales();
    let mut out: Vec<WaveComponentGpu> = sea
        .components
        .iter()
        .zip(sea.component_constants())
        .map(|(c, k)| WaveComponentGpu::new(sea, c, &k, time_quantum, scales))
        .collect();
    let key = |c: &WaveComponentGpu| {
        if c.skip_depth.is_nan() {
            f32::NEG_INFINITY
        } else {
            c.skip_depth
        }
    };
    out.sort_by(|a, b| key(a).total_cmp(&key(b)));
    out
}

impl WaveComponentGpu {
    /// Component `c` of `sea` with its constants `k` ([`Sea::component_constants`]), time
    /// quantum τ = `time_quantum` (s) and the sea's `surface_scales`.
    pub fn new(
        sea: &Sea,
        c: &WaveComponent,
        k: &ComponentConstants,
        time_quantum: f64,
        scales: [f64; 3],
    ) -> Self {
        let turns = (c.omega * time_quantum / TAU).rem_euclid(1.0);
        // Saturates at 2⁶⁴ − 1 if the product rounds up to 2⁶⁴: an error of 2⁻⁶⁴ turn.
        let fixed = (turns * 2f64.powi(64)) as u64;
        Self {
            omega: c.omega as f32,
            k: c.k as f32,
            phase: ((c.phase + PI).rem_euclid(TAU) - PI) as f32,
            cos_direction: c.direction.cos() as f32,
            sin_direction: c.direction.sin() as f32,
            e2: k.e2 as f32,
            velocity_amplitude: k.velocity_amplitude as f32,
            pressure_amplitude: k.pressure_amplitude as f32,
            turns_hi: (fixed >> 32) as u32,
            turns_lo: fixed as u32,
            skip_depth: skip_depth(sea, c, k.e2, scales) as f32,
        }
    }
}

/// zᵢ = ln(ε/(N rᵢ))/kᵢ, below which component `c`'s terms are skipped (module doc), rᵢ its
/// [`Sea::skip_weight`]. A zero weight gives +∞ (never a term); a NaN (a sea of zero scales)
/// gives NaN, which the kernel's `z < zᵢ` never passes.
fn skip_depth(sea: &Sea, c: &WaveComponent, e2: f64, scales: [f64; 3]) -> f64 {
    let budget = WAVE_SKIP_TOLERANCE / sea.components.len() as f64;
    (budget / sea.skip_weight(c, e2, scales)).ln() / c.k
}

impl MorisonInput {
    /// Motion `m` at time `t` (s, ≥ 0, below `2³²·time_quantum`).
    pub fn new(m: &Motion, t: f64, time_quantum: f64) -> Self {
        let step = (t / time_quantum).floor().max(0.0);
        let pad = |v: &crate::model::frame::Vec3| [v.x as f32, v.y as f32, v.z as f32, 0.0];
        Self {
            pose: PoseInput::from_dofs(&m.pose.dofs()),
            velocity: pad(&m.velocity),
            angular_velocity: pad(&m.angular_velocity),
            step: step as u32,
            remainder: (t - step * time_quantum) as f32,
            _pad0: 0,
            _pad1: 0,
        }
    }
}

impl MorisonOutput {
    /// The added-mass matrix, symmetric, from its upper triangle.
    pub fn added_mass(&self) -> Matrix6<f64> {
        let mut a = Matrix6::zeros();
        let mut k = 0;
        for i in 0..6 {
            for j in i..6 {
                a[(i, j)] = self.added_mass[k] as f64;
                a[(j, i)] = self.added_mass[k] as f64;
                k += 1;
            }
        }
        a
    }
}

/// The realisations' seas on the device: the environment group of `shaders/waves.wgsl`,
/// [`SEAS_BINDING`] (one [`SeaGpu`] per realisation) and [`WAVE_COMPONENTS_BINDING`] (their
/// components, concatenated).
#[derive(Debug)]
pub struct SeaData {
    seas: wgpu::Buffer,
    components: wgpu::Buffer,
    /// Most components of any sea.
    pub most_components: usize,
}

impl SeaData {
    /// Uploads `seas` (one per realisation) with time quantum τ = `time_quantum` (s).
    pub fn new(ctx: &GpuContext, seas: &[Sea], time_quantum: f64) -> Result<Self, GpuError> {
        let mut components = Vec::new();
        let mut sea_params = Vec::with_capacity(seas.len());
        for sea in seas {
            sea_params.push(sea_gpu(sea, components.len() as u32));
            components.extend(wave_components(sea, time_quantum));
        }
        // Empty storage bindings are not allowed; a zero record is never read.
        if components.is_empty() {
            components.push(WaveComponentGpu::default());
        }
        check_binding_size(
            ctx,
            "wave component bytes",
            size_of_val(components.as_slice()),
        )?;
        Ok(Self {
            seas: storage(&ctx.device, "seas", &sea_params),
            components: storage(&ctx.device, "wave components", &components),
            most_components: seas.iter().map(|s| s.components.len()).max().unwrap_or(0),
        })
    }

    /// The environment-group entries of the seas.
    pub fn entries(&self) -> [wgpu::BindGroupEntry<'_>; 2] {
        [
            entry(SEAS_BINDING, &self.seas),
            entry(WAVE_COMPONENTS_BINDING, &self.components),
        ]
    }
}

impl MorisonParams {
    /// The strip model `morison` in `env`, for a batch of `realisations`.
    pub fn new(morison: &Morison, env: &Environment, realisations: usize) -> Self {
        let c = &morison.coefficients;
        Self {
            realisations: realisations as u32,
            strips: morison.strips.len() as u32,
            water_density: env.water_density as f32,
            drag: c.drag as f32,
            added_mass: c.added_mass as f32,
            keel_drag: c.keel_drag as f32,
            keel_z: morison.keel_z as f32,
            keel_area: morison.keel_area as f32,
            keel_added_volume: morison.keel_added_volume as f32,
            ..Default::default()
        }
    }
}

/// Loop trips of one `morison_loads` call: (strips + 1) × (components + 1) + 21.
pub fn morison_loop_trips(strips: usize, components: usize) -> u64 {
    (strips as u64 + 1) * (components as u64 + 1) + 21
}

/// The strips of `morison` as the device reads them (`shaders/morison.wgsl`, [`STRIPS_BINDING`]).
pub fn strips(ctx: &GpuContext, morison: &Morison) -> wgpu::Buffer {
    let strips: Vec<StripGpu> = morison.strips.iter().map(StripGpu::from).collect();
    storage(&ctx.device, "strips", &strips)
}

/// The Morison kernel with the spar and the realisations' seas resident on the device.
#[derive(Debug)]
pub struct MorisonKernel {
    pipeline: wgpu::ComputePipeline,
    params: MorisonParams,
    strips: wgpu::Buffer,
    seas: wgpu::BindGroup,
    time_quantum: f64,
}

impl MorisonKernel {
    /// Compiles the kernel and uploads `morison` and `seas` (one per realisation) with time
    /// quantum τ = `time_quantum` (s). Fails with [`GpuError::BatchTooLarge`] when a sea has
    /// so many components that an invocation's loops would exceed lavapipe's 65 535
    /// iterations, or the batch a device limit.
    pub fn new(
        ctx: &GpuContext,
        morison: &Morison,
        env: &Environment,
        seas: &[Sea],
        time_quantum: f64,
    ) -> Result<Self, GpuError> {
        let sea_data = SeaData::new(ctx, seas, time_quantum)?;
        let iterations = morison_loop_trips(morison.strips.len(), sea_data.most_components);
        if iterations > MAX_LOOP_ITERATIONS {
            return Err(GpuError::BatchTooLarge {
                what: "loop iterations per invocation ((strips + 1) × (components + 1) + 21)",
                value: iterations,
                limit: MAX_LOOP_ITERATIONS,
            });
        }
        let pipeline = compute_pipeline(ctx, "morison", &morison_source());
        let sea_group = bind_group(ctx, &pipeline, 2, "seas", &sea_data.entries());
        Ok(Self {
            pipeline,
            params: MorisonParams::new(morison, env, seas.len()),
            strips: strips(ctx, morison),
            seas: sea_group,
            time_quantum,
        })
    }

    /// The time quantum τ of [`MorisonInput::new`], s.
    pub fn time_quantum(&self) -> f64 {
        self.time_quantum
    }

    /// Morison loads of every realisation, `inputs[i]` in the sea `seas[i]` of
    /// [`MorisonKernel::new`].
    ///
    /// # Panics
    /// If `inputs` has not one entry per sea.
    pub fn run(
        &self,
        ctx: &GpuContext,
        inputs: &[MorisonInput],
    ) -> Result<Vec<MorisonOutput>, GpuError> {
        assert_eq!(
            inputs.len(),
            self.params.realisations as usize,
            "one input per realisation"
        );
        if inputs.is_empty() {
            return Ok(Vec::new());
        }
        check_binding_size(ctx, "input bytes", size_of_val(inputs))?;
        let workgroups = workgroups(ctx, inputs.len(), KERNEL_WORKGROUP_SIZE)?;
        let device = &ctx.device;
        let params = uniform(device, "morison params", &self.params);
        let input_buf = storage(device, "morison inputs", inputs);
        let output = output_buffer::<MorisonOutput>(device, "morison outputs", inputs.len());
        let pipeline = &self.pipeline;
        let model_entries = [
            entry(MORISON_BINDING, &params),
            entry(STRIPS_BINDING, &self.strips),
        ];
        let model = bind_group(ctx, pipeline, MODEL_GROUP, "morison model", &model_entries);
        let io_entries = [
            entry(INPUT_BINDING, &input_buf),
            entry(OUTPUT_BINDING, &output),
        ];
        let io = bind_group(ctx, pipeline, IO_GROUP, "morison io", &io_entries);
        let groups = [
            (MODEL_GROUP, &model),
            (IO_GROUP, &io),
            (ENVIRONMENT_GROUP, &self.seas),
        ];
        let mut encoder = encode_dispatches(ctx, pipeline, &groups, workgroups, 1);
        let staging = staging_for(device, &mut encoder, &output);
        ctx.queue.submit([encoder.finish()]);
        read_back(ctx, &staging)
    }
}

/// A sea's record, its components starting at `first`.
fn sea_gpu(sea: &Sea, first: u32) -> SeaGpu {
    let c = &sea.current;
    let exponent = match c.profile {
        CurrentProfile::Uniform => 0.0,
        CurrentProfile::PowerLaw { exponent } => exponent,
    };
    SeaGpu {
        first_component: first,
        components: sea.components.len() as u32,
        depth: sea.depth as f32,
        current_speed: c.speed as f32,
        current_exponent: exponent as f32,
        current_cos: c.direction.cos() as f32,
        current_sin: c.direction.sin() as f32,
        _pad0: 0,
    }
}
