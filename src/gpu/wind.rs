//! The wind of every realisation on the GPU: `shaders/wind.wgsl`, the f32 port of
//! [`WindSeries::speed_at`], as the pure WGSL function `hub_speed(realisation, t) -> f32`
//! that the fused kernel calls, and its standalone kernel `shaders/kernels/wind.wgsl` for the
//! parity test; and of [`WindField::velocity`] (`field_velocity`), fed by [`FieldStream`].
//!
//! The per-realisation environment is [`WindTables`]: one [`WindGpu`] per realisation at
//! [`WINDS_BINDING`] of the [`ENVIRONMENT_GROUP`] and all records' samples, concatenated in
//! realisation order, at [`WIND_SAMPLES_BINDING`] (both read-only storage). A 600 s record at 0.05 s is 12 001
//! samples (48 kB): one binding of 128 MiB (lavapipe's limit) holds ~2 800 realisations.
//!
//! # Full fields, streamed in time chunks
//! A realisation's whole field does not sit on the device (600 s of the default 13 × 13 grid
//! are 24.3 MB). Simulated time is cut into chunks of `chunk` seconds; chunk c is the field
//! steps that the rotor may sample while the simulation is in `[c T, (c + 1) T)`: those of
//! the times `[c T − dt, (c + 1) T + dt]` (the RK4 stages of the chunk's last step reach one
//! step beyond it) at every x within `reach` of the field's x = 0 plane (frozen turbulence
//! shifts the field time by `(x₀ − x)/V`), plus a step for the time interpolation and one
//! for rounding at either end. Each realisation has two slots of
//! [`FieldStream::slot_steps`] steps; chunk c goes to slot c mod 2, so the kernel reads
//! chunk c while chunk c + 1 is already there, and the host writes chunk c + 2 over chunk c
//! only once no submitted work needs chunk c any more (the simulation loop of
//! [`crate::gpu::simulation`]). The realisations of a batch advance in lockstep, so one
//! schedule serves them all. A rotor that reaches beyond `reach` (a platform that surges
//! further than the margin allows) would sample outside its slots: the kernel stops that
//! realisation with that cause (`SIM_CAUSE_FIELD_WINDOW`) and never reads other memory.
//!
//! # Time in f32
//! `t` reaches the kernel as f32, whose ulp at 600 s is 2⁻¹⁴ s ≈ 6.1e-5 s; the speed it gives
//! is off by up to half that times the record's slope. tests/gpu_parity_wind.rs derives and
//! checks the whole bound.

use crate::gpu::buffers::{entry, storage};
use crate::gpu::constants::{ENVIRONMENT_GROUP, WIND_SAMPLES_BINDING, WINDS_BINDING};
use crate::gpu::context::{GpuContext, GpuError};
use crate::gpu::layout::{FIELD_SLOT_EMPTY, FieldGpu};
use crate::gpu::layout::{WindGpu, WindQuery};
use crate::gpu::standalone::Standalone;
use crate::gpu::wind_kernel_source;
use crate::model::wind::WindSeries;
use crate::model::wind_field::WindField;

/// The wind records of a batch of realisations, ready for upload.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WindTables {
    /// One record per realisation, in realisation order.
    pub winds: Vec<WindGpu>,
    /// Every record's hub-height speeds, m/s, concatenated in the same order.
    pub samples: Vec<f32>,
}

impl WindTables {
    /// The records of `series`, one per realisation.
    ///
    /// # Panics
    /// If a series has no samples, a step that is not finite and > 0, or the samples
    /// together number 2³² or more.
    pub fn new(series: &[WindSeries]) -> Self {
        let mut tables = Self::default();
        for w in series {
            assert!(
                !w.speeds.is_empty() && w.dt > 0.0 && w.dt.is_finite(),
                "a wind series needs ≥ 1 sample and a finite dt > 0"
            );
            let index = |n: usize| u32::try_from(n).expect("fewer than 2³² wind samples");
            tables.winds.push(WindGpu {
                first_sample: index(tables.samples.len()),
                samples: index(w.speeds.len()),
                inverse_dt: (1.0 / w.dt) as f32,
                _pad0: 0,
            });
            tables.samples.extend(w.speeds.iter().map(|&v| v as f32));
        }
        tables
    }
}

/// The standalone wind kernel with the realisations' records resident on the device.
#[derive(Debug)]
pub struct WindKernel {
    kernel: Standalone,
    environment: wgpu::BindGroup,
    realisations: usize,
}

impl WindKernel {
    /// Compiles the kernel and uploads the records of `series` (one per realisation). Fails
    /// with [`GpuError::BatchTooLarge`] when the samples exceed the device's binding size.
    ///
    /// # Panics
    /// As [`WindTables::new`].
    pub fn new(ctx: &GpuContext, series: &[WindSeries]) -> Result<Self, GpuError> {
        let mut tables = WindTables::new(series);
        let limits = ctx.limits();
        let binding = limits
            .max_storage_buffer_binding_size
            .min(limits.max_buffer_size);
        let bytes = (tables.samples.len() * size_of::<f32>()) as u64;
        if bytes > binding {
            return Err(GpuError::BatchTooLarge {
                what: "wind sample bytes",
                value: bytes,
                limit: binding,
            });
        }
        // Empty storage bindings are not allowed; a zero record is never read.
        if tables.winds.is_empty() {
            tables.winds.push(WindGpu::default());
            tables.samples.push(0.0);
        }
        let kernel = Standalone::new(ctx, "wind", wind_kernel_source());
        let winds = storage(&ctx.device, "winds", &tables.winds);
        let samples = storage(&ctx.device, "wind samples", &tables.samples);
        let environment = kernel.bind_group(
            ctx,
            ENVIRONMENT_GROUP,
            &[
                entry(WINDS_BINDING, &winds),
                entry(WIND_SAMPLES_BINDING, &samples),
            ],
        );
        Ok(Self {
            kernel,
            environment,
            realisations: series.len(),
        })
    }

    /// The hub-height speed (m/s) of every query. Fails with [`GpuError::BatchTooLarge`]
    /// when the batch exceeds a device limit; split it then.
    ///
    /// # Panics
    /// If a query names a realisation that [`WindKernel::new`] was not given.
    pub fn run(&self, ctx: &GpuContext, queries: &[WindQuery]) -> Result<Vec<f32>, GpuError> {
        if let Some(q) = queries
            .iter()
            .find(|q| q.realisation as usize >= self.realisations)
        {
            panic!(
                "query for realisation {} of {}",
                q.realisation, self.realisations
            );
        }
        // Group 0 stays unset: the kernel's derived layout has it empty, and wgpu needs no
        // bind group for an empty layout.
        self.kernel
            .run(ctx, &[(ENVIRONMENT_GROUP, &self.environment)], queries)
    }
}

/// The full fields of a batch's realisations, streamed to the device a chunk at a time (module
/// docs): the [`FieldGpu`] table and the samples of each chunk's slot.
#[derive(Debug, Clone)]
pub struct FieldStream<'a> {
    fields: Vec<Option<&'a WindField>>,
    table: Vec<FieldGpu>,
    slot_steps: usize,
    slot_samples: usize,
    chunk: f64,
    reach: f64,
    dt: f64,
}

impl<'a> FieldStream<'a> {
    /// The stream of `fields` (one per realisation, `None` for one without a field) in chunks
    /// of `chunk` seconds of a simulation at step `dt` (s), for rotors that sample within
    /// `reach` (m) of the fields' x = 0 plane. No slot is loaded yet ([`FieldStream::load`]).
    ///
    /// # Panics
    /// If `chunk` is not at least four simulation steps or `reach` is negative.
    pub fn new(fields: Vec<Option<&'a WindField>>, chunk: f64, reach: f64, dt: f64) -> Self {
        assert!(
            chunk >= 4.0 * dt && dt > 0.0 && reach >= 0.0,
            "a field chunk of {chunk} s needs ≥ 4 steps of {dt} s and a reach ≥ 0 (not {reach} m)"
        );
        let window = |f: &WindField| {
            let span = chunk + 2.0 * dt + 2.0 * reach / f.mean_speed;
            (span / f.dt).ceil() as usize + 4
        };
        let slot_steps = fields
            .iter()
            .flatten()
            .map(|f| window(f))
            .max()
            .unwrap_or(0);
        let points = fields
            .iter()
            .flatten()
            .map(|f| f.ny * f.nz)
            .max()
            .unwrap_or(0);
        let slot_samples = slot_steps * points * 3;
        let n = fields.len();
        let table = fields
            .iter()
            .enumerate()
            .map(|(r, f)| {
                f.map_or_else(FieldGpu::default, |f| {
                    field_gpu(f, slot_steps, r, n, slot_samples)
                })
            })
            .collect();
        Self {
            fields,
            table,
            slot_steps,
            slot_samples,
            chunk,
            reach,
            dt,
        }
    }

    /// Whether any realisation has a field.
    pub fn is_empty(&self) -> bool {
        self.slot_samples == 0
    }

    /// The per-realisation table, with the slots loaded so far.
    pub fn table(&self) -> &[FieldGpu] {
        &self.table
    }

    /// Steps a slot holds.
    pub fn slot_steps(&self) -> usize {
        self.slot_steps
    }

    /// Samples (f32) of both slots of every realisation.
    pub fn samples(&self) -> usize {
        2 * self.fields.len() * self.slot_samples
    }

    /// The most derivative evaluations a dispatch may run so that it spans less than a chunk:
    /// four a step (the RK4 stages; the output sample is stage 1's evaluation) over all but two
    /// of a chunk's steps.
    pub fn evaluations_per_chunk(&self) -> u32 {
        let steps = (self.chunk / self.dt).floor() as u32;
        4 * (steps - 2)
    }

    /// The chunk that simulation step `step` lies in.
    pub fn chunk_of_step(&self, step: u64) -> u64 {
        if self.is_empty() {
            return 0;
        }
        (step as f64 * self.dt / self.chunk).floor() as u64
    }

    /// Loads chunk `c` into slot c mod 2 of every realisation: returns the first sample's
    /// index and the samples to write there (the table then says so).
    pub fn load(&mut self, c: u64) -> (usize, Vec<f32>) {
        let slot = (c % 2) as usize;
        let mut samples = vec![0f32; self.fields.len() * self.slot_samples];
        for (r, f) in self.fields.iter().enumerate() {
            let Some(f) = f else { continue };
            let first = self.window_start(f, c);
            let plane = f.ny * f.nz * 3;
            let out = &mut samples[r * self.slot_samples..];
            for k in 0..self.slot_steps {
                let step = field_step(f, first + k as i64);
                out[k * plane..(k + 1) * plane]
                    .copy_from_slice(&f.velocity[step * plane..(step + 1) * plane]);
            }
            let first = i32::try_from(first).expect("a field step index fits an i32");
            let entry = &mut self.table[r];
            if slot == 0 {
                entry.slot0_first = first;
            } else {
                entry.slot1_first = first;
            }
        }
        (slot * samples.len(), samples)
    }

    /// The first step (unwrapped) of chunk c's window of field `f`: the time cell of the
    /// earliest time at the farthest downwind point, less a step for rounding.
    fn window_start(&self, f: &WindField, c: u64) -> i64 {
        let t = c as f64 * self.chunk - self.dt;
        let x0 = if f.periodic {
            0.0
        } else {
            0.5 * (f.ny - 1) as f64 * f.dy
        };
        let s = (t + (x0 - self.reach) / f.mean_speed) / f.dt;
        let s = if f.periodic {
            s
        } else {
            s.clamp(0.0, (f.nt - 1) as f64)
        };
        s.floor() as i64 - 1
    }
}

/// The stored step of unwrapped step k: k mod nt for a periodic field, else k held to the
/// record.
fn field_step(f: &WindField, k: i64) -> usize {
    let nt = f.nt as i64;
    if f.periodic {
        k.rem_euclid(nt) as usize
    } else {
        k.clamp(0, nt - 1) as usize
    }
}

/// The geometry of field `f` of realisation r of n, its slots of `slot_steps` steps
/// (`slot_samples` samples) empty.
fn field_gpu(
    f: &WindField,
    slot_steps: usize,
    r: usize,
    n: usize,
    slot_samples: usize,
) -> FieldGpu {
    let index = |v: usize| u32::try_from(v).expect("fewer than 2³² field samples");
    let half_width = 0.5 * (f.ny - 1) as f64 * f.dy;
    FieldGpu {
        ny: index(f.ny),
        nz: index(f.nz),
        nt: index(f.nt),
        periodic: f.periodic as u32,
        slot_steps: index(slot_steps),
        slot0_first: FIELD_SLOT_EMPTY,
        slot1_first: FIELD_SLOT_EMPTY,
        sample_offset: index(r * slot_samples),
        slot_stride: index(n * slot_samples),
        inverse_dy: (1.0 / f.dy) as f32,
        inverse_dz: (1.0 / f.dz) as f32,
        inverse_dt: (1.0 / f.dt) as f32,
        inverse_speed: (1.0 / f.mean_speed) as f32,
        half_width: half_width as f32,
        z_bottom: f.z_bottom as f32,
        x0: if f.periodic { 0.0 } else { half_width as f32 },
        hub_height: f.hub_height as f32,
        ..Default::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A field of `nt` steps at 0.05 s whose every sample is its step index.
    fn indexed(nt: usize, periodic: bool, mean_speed: f64) -> WindField {
        WindField {
            ny: 3,
            nz: 2,
            nt,
            dy: 60.0,
            dz: 120.0,
            dt: 0.05,
            z_bottom: 30.0,
            hub_height: 90.0,
            mean_speed,
            periodic,
            velocity: (0..nt).flat_map(|k| [k as f32; 18]).collect(),
        }
    }

    /// Every point within `reach` at every time of a chunk finds both steps of its time cell
    /// in that chunk's slot, with the field's steps in it (the stored step k mod nt, or held
    /// at the ends): the window the kernel checks (`field_window_holds`) and reads.
    #[test]
    fn a_chunk_holds_every_sample_within_reach_of_its_times() {
        let (chunk, reach, dt) = (1.0, 40.0, 0.05);
        for (periodic, speed) in [(true, 11.4), (true, 3.0), (false, 25.0)] {
            let f = indexed(100, periodic, speed);
            let mut stream = FieldStream::new(vec![None, Some(&f)], chunk, reach, dt);
            let x0 = if periodic { 0.0 } else { 60.0 };
            for c in 0..8u64 {
                let (offset, samples) = stream.load(c);
                let entry = stream.table()[1];
                let first = i64::from(if c % 2 == 0 {
                    entry.slot0_first
                } else {
                    entry.slot1_first
                });
                assert_eq!(offset, (c % 2) as usize * samples.len(), "chunk {c}'s slot");
                // The chunk's steps and its last step's RK4 stages, one step beyond.
                for k in 0..=21 {
                    let t = c as f64 * chunk + k as f64 * dt;
                    for x in [-reach, -7.0, 0.0, 13.0, reach] {
                        let s = (t + (x0 - x) / speed) / f.dt;
                        let s = if periodic { s } else { s.clamp(0.0, 99.0) };
                        let i0 = (s.floor() as i64).min(if periodic { i64::MAX } else { 98 });
                        for i in [i0, i0 + 1] {
                            let local = (i - first) as usize;
                            assert!(
                                i >= first && local < stream.slot_steps(),
                                "chunk {c}, t {t}, x {x}: step {i} outside {first}.."
                            );
                            let stored = samples[stream.slot_samples + local * 18];
                            let want = if periodic {
                                i.rem_euclid(100)
                            } else {
                                i.clamp(0, 99)
                            };
                            assert_eq!(stored, want as f32, "chunk {c}, step {i}");
                        }
                    }
                }
            }
        }
    }
}
