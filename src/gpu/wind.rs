//! STUB (not committed)
use crate::gpu::buffers::{entry, storage};
use crate::gpu::context::{GpuContext, GpuError};
use crate::model::wind::WindSeries;
use bytemuck::{Pod, Zeroable};
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
pub struct WindGpu { pub offset: u32, pub count: u32, pub dt: f32, pub _pad0: u32 }
pub struct WindData { winds: wgpu::Buffer, samples: wgpu::Buffer }
impl WindData {
    pub fn new(ctx: &GpuContext, series: &[WindSeries]) -> Result<Self, GpuError> {
        let mut winds = Vec::new(); let mut samples = Vec::new();
        for s in series { winds.push(WindGpu { offset: samples.len() as u32, count: s.speeds.len() as u32, dt: s.dt as f32, _pad0: 0 }); samples.extend(s.speeds.iter().map(|&v| v as f32)); }
        Ok(Self { winds: storage(&ctx.device, "winds", &winds), samples: storage(&ctx.device, "wind samples", &samples) })
    }
    pub fn entries(&self) -> [wgpu::BindGroupEntry<'_>; 2] { [entry(2, &self.winds), entry(3, &self.samples)] }
    pub fn bytes_per_realisation(samples: usize) -> usize { 16 + 4 * samples }
}
