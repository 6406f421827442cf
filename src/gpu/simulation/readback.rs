//! What comes back from the device for a batch — each realisation's final state and status,
//! Welford statistics per channel, turning points of the fatigue channels and the kept
//! series — as the pipeline's raw output ([`Raw`]), the divergence causes worded as the CPU
//! words them. The statistics and turning-point buffers are field-major (item k of
//! realisation r at `k * n + r`, `shaders/kernels/simulate.wgsl`'s `field_major`); the kept
//! series realisation-major.

use super::Simulator;
use super::upload::Outputs;
use crate::ensemble::Raw;
use crate::gpu::buffers::{read_back, staging_for};
use crate::gpu::context::GpuError;
use crate::gpu::layout::{
    ChannelStats, SIM_CAUSE_FIELD_WINDOW, SIM_CAUSE_HEAVE, SIM_CAUSE_MOORING, SIM_CAUSE_NOT_FINITE,
    SIM_CAUSE_PITCH, SIM_CAUSE_ROLL, SIM_CAUSE_ROTOR_SPEED, SIM_DIVERGED, SIM_NOT_KEPT, SimParams,
    SimState, TurningMeta,
};
use crate::model::coupled;
use crate::model::divergence::Absurd;
use crate::output::{Record, Status};
use crate::scenario::Scenario;
use crate::stats::running::Running;

/// What the device hands back for a batch.
pub(super) struct Readback {
    pub states: Vec<SimState>,
    pub stats: Vec<ChannelStats>,
    pub turning: Vec<f32>,
    pub meta: Vec<TurningMeta>,
    pub series: Vec<f32>,
    /// The aerodynamic states' buffer (`upload::aero_start`'s layout).
    pub aero: Vec<[f32; 4]>,
}

impl Simulator {
    /// Copies the outputs to mapped buffers and reads them.
    pub(super) fn read(&self, out: &Outputs) -> Result<Readback, GpuError> {
        let ctx = &self.ctx;
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        let [states, stats, turning, meta, series, aero] = [
            &out.states,
            &out.stats,
            &out.turning,
            &out.meta,
            &out.series,
            &out.aero,
        ]
        .map(|b| staging_for(&ctx.device, &mut encoder, b));
        ctx.queue.submit([encoder.finish()]);
        Ok(Readback {
            states: read_back(ctx, &states)?,
            stats: read_back(ctx, &stats)?,
            turning: read_back(ctx, &turning)?,
            meta: read_back(ctx, &meta)?,
            series: read_back(ctx, &series)?,
            aero: read_back(ctx, &aero)?,
        })
    }
}

/// The divergence message of a realisation the device stopped, worded as the CPU words it.
fn cause(s: &SimState, draft: f64) -> String {
    let value = s.cause_value as f64;
    match s.cause {
        SIM_CAUSE_NOT_FINITE => Absurd::NotFinite(value as usize).to_string(),
        SIM_CAUSE_ROLL | SIM_CAUSE_PITCH => Absurd::Tilt {
            dof: if s.cause == SIM_CAUSE_ROLL {
                "roll"
            } else {
                "pitch"
            },
            degrees: value,
        }
        .to_string(),
        SIM_CAUSE_HEAVE => Absurd::Heave {
            metres: value,
            draft,
        }
        .to_string(),
        SIM_CAUSE_ROTOR_SPEED => Absurd::RotorSpeed { rpm: value }.to_string(),
        SIM_CAUSE_MOORING => format!("mooring: line {} could not be solved", value as usize + 1),
        SIM_CAUSE_FIELD_WINDOW => format!(
            "wind field: at t = {value} s the rotor reaches beyond the field chunk loaded on \
             the device (raise GpuSettings::field_margin, the apex's reach along x)"
        ),
        _ => coupled::Failure::Singular.to_string(),
    }
}

/// The raw output of each realisation of a finished batch, in batch order.
pub(super) fn collect(scenario: &Scenario, params: &SimParams, rb: &Readback) -> Vec<Raw> {
    let chans = scenario.channels();
    let draft = -scenario.spar.z[0];
    let n = rb.states.len();
    rb.states
        .iter()
        .enumerate()
        .map(|(r, s)| {
            let status = if s.status == SIM_DIVERGED {
                Status::Diverged {
                    time: s.fail_step as f64 * scenario.simulation.dt,
                    cause: cause(s, draft),
                }
            } else {
                Status::Ok
            };
            Raw {
                status,
                stats: statistics(
                    (0..chans.len()).map(|c| rb.stats[c * n + r]),
                    s,
                    params.window_start,
                ),
                turning: turning_points(params, rb, r, n),
                series: (s.keep_slot != SIM_NOT_KEPT).then(|| series(&chans, params, rb, s)),
            }
        })
        .collect()
}

/// One realisation's channel statistics from the device's Welford parts, which hold the
/// samples from `window_start` on.
fn statistics(
    stats: impl Iterator<Item = ChannelStats>,
    s: &SimState,
    window_start: u32,
) -> Vec<Running> {
    let count = s.samples.saturating_sub(window_start) as u64;
    stats
        .map(|c| {
            if count == 0 {
                Running::default()
            } else {
                Running::from_parts(
                    count,
                    c.min as f64,
                    c.max as f64,
                    c.mean as f64,
                    c.m2 as f64,
                )
            }
        })
        .collect()
}

/// Realisation `r`'s (of `n`) turning points per fatigue channel; `None` where its buffer
/// overflowed.
fn turning_points(params: &SimParams, rb: &Readback, r: usize, n: usize) -> Vec<Option<Vec<f64>>> {
    let capacity = params.turning_capacity as usize;
    (0..params.fatigue as usize)
        .map(|f| {
            let m = rb.meta[f * n + r];
            (m.overflowed == 0).then(|| {
                (0..m.count as usize)
                    .map(|j| rb.turning[(f * capacity + j) * n + r] as f64)
                    .collect()
            })
        })
        .collect()
}

/// The kept series of a realisation (sample-major on the device), as columns.
fn series(
    chans: &[crate::channels::Channel],
    params: &SimParams,
    rb: &Readback,
    s: &SimState,
) -> Record {
    let channels = chans.len();
    let base = s.keep_slot as usize * params.samples as usize * channels;
    let taken = s.samples as usize;
    Record {
        channels: chans.to_vec(),
        columns: (0..channels)
            .map(|c| {
                (0..taken)
                    .map(|k| rb.series[base + k * channels + c] as f64)
                    .collect()
            })
            .collect(),
    }
}
