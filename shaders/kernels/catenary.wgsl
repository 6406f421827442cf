// Standalone catenary kernel for the parity tests: the mooring loads of a batch of poses, one
// invocation per pose (shaders/catenary.wgsl's `mooring_loads`). Its I/O is the kernel group
// (1); common.wgsl and catenary.wgsl are prepended by src/gpu/mod.rs.

@group(1) @binding(0) var<storage, read> poses: array<PoseInput>;
@group(1) @binding(1) var<storage, read_write> wrench_out: array<WrenchOutput>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x < mooring.realisations {
        wrench_out[id.x] = mooring_loads(id.x, poses[id.x], false);
    }
}
