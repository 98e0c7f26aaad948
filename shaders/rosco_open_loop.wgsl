// The built-in ROSCO fed recorded measurements, one instance per invocation: calls
// `ol.first .. ol.first + ol.n_calls` of every instance's history, in order (tests: the GPU
// twin against ROSCO's library and the CPU twin, open loop). Shared: shared/types.wgsl,
// shared/rosco.wgsl (whose bindings 10 and 11 hold the tables and the memories).

struct OpenLoop {
    n_instances: u32,
    calls: u32,
    first: u32,
    n_calls: u32,
    dt: f32,
    pad0: u32,
    pad1: u32,
    pad2: u32,
}

@group(0) @binding(0) var<storage, read> ol_measured: array<Measured>;
@group(0) @binding(1) var<storage, read_write> ol_demands: array<Demand>;
@group(0) @binding(2) var<uniform> ol: OpenLoop;

@compute @workgroup_size(64)
fn rosco_open_loop(@builtin(global_invocation_id) gid: vec3<u32>) {
    let inst = gid.x;
    if inst >= ol.n_instances {
        return;
    }
    for (var k = ol.first; k < ol.first + ol.n_calls; k++) {
        let i = inst * ol.calls + k;
        let o = rosco_update(rosco_states[inst], ol_measured[i], ol.dt);
        rosco_states[inst] = o.st;
        ol_demands[i] = o.d;
    }
}
