// Standalone Morison kernel for the parity tests: the strip loads of a batch of realisations,
// realisation i in sea i (shaders/morison.wgsl's `morison_loads`). Its I/O is the kernel group
// (1); common.wgsl, waves.wgsl and morison.wgsl are prepended by src/gpu/mod.rs.

@group(1) @binding(0) var<storage, read> inputs: array<MorisonInput>;
@group(1) @binding(1) var<storage, read_write> outputs: array<MorisonOutput>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x < morison.realisations {
        outputs[id.x] = morison_loads(inputs[id.x], id.x);
    }
}
