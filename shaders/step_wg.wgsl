// One workgroup per instance, advanced over a dispatch of fixed RK4 steps: every invocation
// steps the instance's equations of motion alike, the blade elements are spread over the
// invocations (shared/aero_wg.wgsl), and invocation 0 writes the outputs and the state.
// The rest of shaders/step.wgsl (without its entry point) comes before this file.
// CPU twin: src/kernel/step.rs (the same function; only who computes an element differs).

@compute @workgroup_size(64)
fn main_wg(@builtin(workgroup_id) wid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>, @builtin(local_invocation_index) lane: u32) {
    let inst = wid.x + wid.y * nwg.x;
    let d = disp;
    if inst >= d.n_instances {
        return;
    }
    wg_lane = lane;
    let lead = lane == 0u;
    let p = params;
    let case_in = cases[inst];
    var s = states[inst];
    let wbase = inst * p.wind_slices * p.wind_ny * p.wind_nz * 3u;
    for (var i = 0u; i < d.n_steps; i++) {
        let gstep = d.step0 + i;
        let record = d.record != 0u && i % p.decimation == 0u;
        let slot = d.slot0 + i / p.decimation;
        if s.status != STATUS_OK {
            if record && lead {
                for (var c = 0u; c < N_CHANNELS; c++) {
                    outputs[out_index(p, inst, slot, c)] = bitcast<f32>(0x7fc00000u);
                }
            }
            continue;
        }
        s = rk4_step(p, d, case_in.wind_speed, wbase, inst, s, gstep, record && lead, slot);
    }
    if lead {
        states[inst] = s;
    }
}
