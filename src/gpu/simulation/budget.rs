//! The loop budget of a dispatch: how many derivative evaluations one dispatch of the
//! simulation kernel may run. lavapipe stops a shader's loops after 65 535 iterations in all
//! (nested loops share the count) without an error, so on a software adapter the budget is
//! sized from the loop trips of one evaluation ([`trips_per_evaluation`]); a hardware GPU takes
//! [`HARDWARE_STEPS_PER_DISPATCH`] steps per dispatch.

use super::{GpuSettings, MAX_CHANNELS};
use crate::gpu::context::{GpuContext, GpuError};
use crate::gpu::morison::morison_loop_trips;
use crate::model::bem::BRENT_ITERATIONS;
use crate::model::catenary::{MAX_HALVINGS, MAX_ITERATIONS};
use crate::model::coupled::System;
use crate::scenario::Scenario;

/// lavapipe's silent cut-off of a shader's loop iterations, with a margin.
const MAX_LOOP_ITERATIONS: u64 = 65_000;
/// Steps per dispatch on a hardware GPU: long enough that launches are few, short enough that
/// a dispatch stays well below a second.
pub const HARDWARE_STEPS_PER_DISPATCH: u64 = 100;
/// Loop trips of one derivative evaluation and its bookkeeping, an upper bound: the BEM's
/// blades × elements × (Brent budget + bracketing and polar steps), the Morison strips ×
/// components, the catenary's lines × Newton × line-search budget, the hydrostatics, the
/// elevation, statistics and turning points of one sample, and a margin for the rigid body.
pub fn trips_per_evaluation(s: &Scenario, components: usize) -> u64 {
    let bem =
        (s.rotor.num_blades * s.rotor.elements.len()) as u64 * (BRENT_ITERATIONS as u64 + 100);
    let morison = morison_loop_trips(System::new(s).morison.strips.len(), components);
    let catenary = (s.mooring.lines.len() * MAX_ITERATIONS * (MAX_HALVINGS + 1)) as u64;
    // shaders/hydrostatics.wgsl: 2 trips per section for the edge roots, 3 for the submerged
    // moments, 5 for the band.
    let hydrostatics = 10 * s.spar.z.len() as u64;
    let sample = components as u64 + 2 * MAX_CHANNELS as u64;
    bem + morison + catenary + hydrostatics + sample + 500
}

/// Derivative evaluations per dispatch: the settings' value, else the most a software
/// adapter's loop cut-off allows for `trips` per evaluation, else four per step of
/// [`HARDWARE_STEPS_PER_DISPATCH`] steps (the RK4 stages; an output sample shares the first's
/// evaluation, shaders/kernels/simulate.wgsl).
pub fn evaluations_per_dispatch(
    ctx: &GpuContext,
    settings: &GpuSettings,
    trips: u64,
) -> Result<u32, GpuError> {
    match settings.evaluations_per_dispatch {
        Some(e) => Ok(e.max(1)),
        None if ctx.adapter.is_software() => {
            if trips > MAX_LOOP_ITERATIONS {
                return Err(GpuError::BatchTooLarge {
                    what: "loop iterations of one evaluation (lavapipe stops loops at 65 535)",
                    value: trips,
                    limit: MAX_LOOP_ITERATIONS,
                });
            }
            Ok((MAX_LOOP_ITERATIONS / trips) as u32)
        }
        None => Ok((HARDWARE_STEPS_PER_DISPATCH * 4) as u32),
    }
}
