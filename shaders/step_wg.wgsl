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
    let dt = p.dt;
    let out0 = inst * p.chunk_samples * N_CHANNELS;
    let wbase = inst * p.wind_slices * p.wind_ny * p.wind_nz * 3u;
    let abase = inst * p.aero_stride;
    for (var i = 0u; i < d.n_steps; i++) {
        let gstep = d.step0 + i;
        let record = d.record != 0u && i % p.decimation == 0u;
        let base = out0 + (d.slot0 + i / p.decimation) * N_CHANNELS;
        if s.status != STATUS_OK {
            if record && lead {
                for (var c = 0u; c < N_CHANNELS; c++) {
                    outputs[base + c] = bitcast<f32>(0x7fc00000u);
                }
            }
            continue;
        }
        if p.ctrl_mode == CTRL_BASELINE && gstep % p.ctrl_every == 0u {
            s = controller_update(p, s);
        }
        let w = case_in.wind_speed;
        let y0 = pack(s);
        var ys = y0;
        var ksum = array<f32, 34>();
        for (var stage = 0u; stage < 4u; stage++) {
            let rs = rk4_stage(dt, stage);
            let frac = rs.x;
            let h = rs.y;
            let weight = rs.z;
            var xt = 0.0;
            if p.wind_mode == 1u {
                xt = field_time(p, d, gstep, frac);
            }
            let ev = evaluate(p, w, wbase, abase, ys, s.pitch, s.gen_tq, xt, stage);
            if stage == 0u && record && lead {
                write_sample(p, s, ev, y0, base);
            }
            for (var k = 0u; k < N_STATE; k++) {
                if stage == 0u {
                    ksum[k] = ev.dy[k];
                } else {
                    ksum[k] += weight * ev.dy[k];
                }
                ys[k] = y0[k] + h * ev.dy[k];
            }
        }
        var y1 = array<f32, 34>();
        var finite = true;
        for (var k = 0u; k < N_STATE; k++) {
            y1[k] = y0[k] + dt / 6.0 * ksum[k];
            finite = finite && is_finite(y1[k]);
        }
        s = end_step(p, y1, finite, s);
    }
    if lead {
        states[inst] = s;
    }
}
