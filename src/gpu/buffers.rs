//! Buffer plumbing shared by every kernel: storage buffers from slices, output buffers,
//! mappable staging copies and the blocking read-back (`map_async` + poll, as in wgpu's
//! examples/standalone/01_hello_compute).

use crate::gpu::context::{GpuContext, GpuError};
use bytemuck::Pod;
use wgpu::util::DeviceExt;

/// A read-only storage buffer holding `data`.
pub fn storage<T: Pod>(device: &wgpu::Device, label: &str, data: &[T]) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytemuck::cast_slice(data),
        usage: wgpu::BufferUsages::STORAGE,
    })
}

/// A read-write storage buffer holding `data`, copyable to a staging buffer.
pub fn readable_storage<T: Pod>(device: &wgpu::Device, label: &str, data: &[T]) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytemuck::cast_slice(data),
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
    })
}

/// A read-only storage buffer of `count` values of type T (zero) that the host rewrites
/// between submissions (`Queue::write_buffer`).
pub fn streamed_storage<T: Pod>(device: &wgpu::Device, label: &str, count: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: (count.max(1) * size_of::<T>()) as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// A bind-group entry binding the whole of `buffer`.
pub fn entry(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry {
        binding,
        resource: buffer.as_entire_binding(),
    }
}

/// A storage buffer for `count` outputs of type T, copyable to a staging buffer.
pub fn output_buffer<T: Pod>(device: &wgpu::Device, label: &str, count: usize) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: (count * size_of::<T>()) as u64,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    })
}

/// A mappable copy of `source`, filled by `encoder`.
pub fn staging_for(
    device: &wgpu::Device,
    encoder: &mut wgpu::CommandEncoder,
    source: &wgpu::Buffer,
) -> wgpu::Buffer {
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: source.size(),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    encoder.copy_buffer_to_buffer(source, 0, &staging, 0, source.size());
    staging
}

/// Maps `staging` and copies it out (`map_async`, then a blocking poll, as in wgpu's
/// examples/standalone/01_hello_compute).
pub fn read_back<T: Pod>(ctx: &GpuContext, staging: &wgpu::Buffer) -> Result<Vec<T>, GpuError> {
    let (sender, receiver) = std::sync::mpsc::channel();
    staging.map_async(wgpu::MapMode::Read, .., move |result| {
        // The receiver outlives the poll below; a send error cannot happen.
        let _ = sender.send(result);
    });
    ctx.device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| GpuError::Readback(e.to_string()))?;
    receiver
        .recv()
        .map_err(|e| GpuError::Readback(e.to_string()))?
        .map_err(|e| GpuError::Readback(e.to_string()))?;
    let data = {
        let view = staging
            .get_mapped_range(..)
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        bytemuck::cast_slice(&view).to_vec()
    };
    staging.unmap();
    Ok(data)
}

/// A uniform buffer holding one `value`.
pub fn uniform<T: Pod>(device: &wgpu::Device, label: &str, value: &T) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytemuck::bytes_of(value),
        usage: wgpu::BufferUsages::UNIFORM,
    })
}

/// The compute pipeline of `source`'s `main`, its bind-group layouts derived from the shader
/// (only the bindings `main` uses appear in them).
pub fn compute_pipeline(ctx: &GpuContext, label: &str, source: &str) -> wgpu::ComputePipeline {
    compute_pipeline_with(ctx, label, source, &[])
}

/// [`compute_pipeline`] with values for the shader's `override` constants.
pub fn compute_pipeline_with(
    ctx: &GpuContext,
    label: &str,
    source: &str,
    constants: &[(&str, f64)],
) -> wgpu::ComputePipeline {
    let module = ctx
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
    ctx.device
        .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(label),
            layout: None,
            module: &module,
            entry_point: Some("main"),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants,
                ..Default::default()
            },
            cache: None,
        })
}

/// Fails with [`GpuError::BatchTooLarge`] when `bytes` exceed the device's storage binding
/// size.
pub fn check_binding_size(
    ctx: &GpuContext,
    what: &'static str,
    bytes: usize,
) -> Result<(), GpuError> {
    let limits = ctx.limits();
    let limit = limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size);
    if bytes as u64 > limit {
        return Err(GpuError::BatchTooLarge {
            what,
            value: bytes as u64,
            limit,
        });
    }
    Ok(())
}

/// The workgroup count of `n` invocations, `size` per workgroup, within the device's limit.
pub fn workgroups(ctx: &GpuContext, n: usize, size: u32) -> Result<u32, GpuError> {
    let groups = n.div_ceil(size as usize) as u64;
    let limit = u64::from(ctx.limits().max_compute_workgroups_per_dimension);
    if groups > limit {
        return Err(GpuError::BatchTooLarge {
            what: "workgroups",
            value: groups,
            limit,
        });
    }
    Ok(groups as u32)
}

/// A bind group of `pipeline`'s group `group` (its layout derived from the shader).
pub fn bind_group(
    ctx: &GpuContext,
    pipeline: &wgpu::ComputePipeline,
    group: u32,
    label: &str,
    entries: &[wgpu::BindGroupEntry<'_>],
) -> wgpu::BindGroup {
    ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout: &pipeline.get_bind_group_layout(group),
        entries,
    })
}

/// An encoder holding `dispatches` dispatches of `workgroups` workgroups of `pipeline` with
/// the `(group index, bind group)` pairs of `groups` bound; the caller adds its copies and
/// submits it.
pub fn encode_dispatches(
    ctx: &GpuContext,
    pipeline: &wgpu::ComputePipeline,
    groups: &[(u32, &wgpu::BindGroup)],
    workgroups: u32,
    dispatches: u64,
) -> wgpu::CommandEncoder {
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(pipeline);
        for &(index, group) in groups {
            pass.set_bind_group(index, group, &[]);
        }
        for _ in 0..dispatches {
            pass.dispatch_workgroups(workgroups, 1, 1);
        }
    }
    encoder
}
