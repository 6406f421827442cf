//! Device memory per realisation: what one realisation occupies on the device (its series,
//! kept for a few realisations only, not counted), a full field's two chunk slots included.

use crate::gpu::constants::AERO_BLOCKS;
use crate::gpu::layout::{
    ChannelStats, FieldGpu, LineOutput, SeaGpu, SimState, TurningMeta, WaveComponentGpu, WindGpu,
};

/// Device bytes one realisation needs (its series not counted): its state (672 B: the start
/// of the step, the RK4 sum and the last stage's derivative, each with the blades' 18 states
/// vec4-padded, 288 B of the 672 whether the blades are on or not), statistics of
/// `channels`, turning points of `fatigue` channels, the mooring scratch of `lines`, the BEM
/// warm start of `blade_elements`, `components` wave components and `wind_samples` f32 of
/// wind: a hub-point record's samples, or a full field's two chunk slots
/// ([`FieldStream::samples`](crate::gpu::wind::FieldStream::samples) per realisation) and
/// the one-sample record that stands in for the series.
pub fn memory_per_realisation(
    channels: usize,
    fatigue: usize,
    lines: usize,
    blade_elements: usize,
    components: usize,
    wind_samples: usize,
    turning_capacity: usize,
) -> usize {
    size_of::<SimState>()
        + blade_elements * size_of::<f32>()
        + channels * size_of::<ChannelStats>()
        + fatigue * (turning_capacity * size_of::<f32>() + size_of::<TurningMeta>())
        + lines * size_of::<LineOutput>()
        + components * size_of::<WaveComponentGpu>()
        + size_of::<SeaGpu>()
        + size_of::<WindGpu>()
        + wind_samples * size_of::<f32>()
        + size_of::<FieldGpu>()
}

/// Device bytes one realisation adds with `options` of the aerodynamic state options on
/// (`model.aero.dynamic_inflow`, `model.aero.unsteady_airfoil`; `shaders/bem.wgsl`'s `aero`):
/// [`AERO_BLOCKS`] vec4 per blade element and option (its four states, their RK4 sum and last
/// derivative, the element's input to them: W_qs; α and W), 3 264 B an option for the NREL
/// 5 MW's 51 elements; none with both off.
pub fn aero_state_bytes(blade_elements: usize, options: usize) -> usize {
    options * blade_elements * AERO_BLOCKS * size_of::<[f32; 4]>()
}
