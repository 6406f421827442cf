// One invocation per realisation (DESIGN.md §2's simpler decomposition): each invocation
// takes every blade element, line and strip of its realisation itself. Realisations stay in
// lockstep, so branches on the step and stage are uniform across a workgroup; only the
// iteration counts of Brent and Newton differ between lanes. kernels/simulate.wgsl and
// everything before it are prepended by src/gpu/mod.rs.

// Invocations per workgroup, set by the host for the adapter (src/gpu/simulation.rs).
override WORKGROUP_SIZE: u32 = 64u;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let r = id.x;
    if r >= sim.realisations {
        return;
    }
    var s = states[r];
    for (var e = 0u; e < sim.evaluations; e++) {
        let req = next_request(&s);
        if req.kind == REQUEST_NONE {
            break;
        }
        complete_request(r, &s, req, request_loads(r, req, 0u, 1u));
    }
    states[r] = s;
}
