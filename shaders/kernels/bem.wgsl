// Standalone BEM kernel for the parity tests: the rotor loads of a batch of realisations
// (shaders/bem.wgsl's `rotor_loads`, cold-started) and, for the first `bem.element_outputs`,
// every element's solution. Its I/O is the kernel group (1); common.wgsl, airfoil.wgsl and bem.wgsl are
// prepended by src/gpu/mod.rs.

@group(IO_GROUP) @binding(INPUT_BINDING) var<storage, read> inputs: array<BemInput>;
@group(IO_GROUP) @binding(OUTPUT_BINDING) var<storage, read_write> outputs: array<BemOutput>;
@group(IO_GROUP) @binding(ELEMENT_OUT_BINDING) var<storage, read_write> element_out: array<ElementOutput>;

// Every element's solution of realisation `r`, blade-major.
fn write_elements(r: u32) {
    let input = inputs[r];
    let frame = rotor_frame(input);
    for (var blade = 0u; blade < bem.blades; blade++) {
        let axes = blade_axes_of(input, blade);
        for (var i = 0u; i < bem.elements; i++) {
            element_out[(r * bem.blades + blade) * bem.elements + i] =
                element_load(input, frame, axes, i, 0.0, false, InflowState(), HgmState(), ElementDeflection()).out;
        }
    }
}

// The free stream at the inertial point p: the standalone kernel's inputs carry the sheared
// profile only (src/model/wind.rs `Inflow::velocity_at`).
fn free_stream(inflow: InflowGpu, p: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(speed_at(inflow, p.z), 0.0, 0.0);
}

// Realisation-major per-realisation scratch (`bem_phi`, `line_out`): realisation r's item k of
// `per` at r * per + k, the order the host reads `line_out` back in.
fn scratch_slot(r: u32, k: u32, per: u32) -> u32 {
    return r * per + k;
}

@compute @workgroup_size(KERNEL_WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x < bem.realisations {
        outputs[id.x] = rotor_loads(inputs[id.x], id.x, false).out;
        if id.x < bem.element_outputs {
            write_elements(id.x);
        }
    }
}
