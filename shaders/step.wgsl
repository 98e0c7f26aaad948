// One instance per invocation advanced over a dispatch of fixed RK4 steps.
// CPU twin: src/kernel/step.rs (same names, same order of operations).
// Prepended at load time: shared/types.wgsl, shared/mathf.wgsl, shared/bem.wgsl,
// shared/controller.wgsl, shared/inflow.wgsl, shared/tower.wgsl, shared/unsteady.wgsl,
// shared/layout.wgsl, shared/aero.wgsl, shared/dynamics.wgsl, and either shared/rosco.wgsl with
// shared/rosco_step.wgsl (the stage with the built-in ROSCO) or shared/rosco_off.wgsl.

@group(0) @binding(0) var<storage, read> params: Params;
@group(0) @binding(1) var<storage, read> elements: array<Element>;
@group(0) @binding(2) var<storage, read> polars: array<PolarRow>;
@group(0) @binding(3) var<storage, read> cases: array<CaseInput>;
@group(0) @binding(4) var<storage, read_write> states: array<InstanceState>;
@group(0) @binding(5) var<storage, read_write> outputs: array<f32>;
@group(0) @binding(6) var<uniform> disp: Dispatch;
@group(0) @binding(7) var<storage, read> wind: array<f32>;
@group(0) @binding(8) var<storage, read> tower: array<TowerNode>;
@group(0) @binding(9) var<storage, read_write> aero: array<f32>;

const WORKGROUP_SIZE: u32 = 64u;

fn is_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

// Index of channel `c` of output sample `slot` of instance `inst` (laid out by own_index).
fn out_index(p: Params, inst: u32, slot: u32, c: u32) -> u32 {
    return own_index(inst, slot * N_CHANNELS + c, p.chunk_samples * N_CHANNELS);
}

// Writes every channel of the sample: out[c] is channel c, written at out_index(…, c).
fn write_sample(p: Params, s: InstanceState, ev: Evaluation, y: array<f32, 34>, inst: u32, slot: u32) {
    var out = array<f32, N_CHANNELS>();
    let rpm = 30.0 / PI;
    let gen_speed = (s.omega - s.torsion_rate) * p.gear_ratio;
    let yaw = yaw_bearing_moments(p, ev);
    let twr = tower_base_moments(p, ev, y);
    out[0] = s.omega * rpm;
    out[1] = gen_speed * rpm;
    out[2] = s.gen_tq * gen_speed * p.gen_eff * 0.001;
    out[3] = s.gen_tq * 0.001;
    out[4] = s.pitch * (180.0 / PI);
    out[5] = shaft_thrust(p, ev) * 0.001;
    // ElastoDyn's RotTorq is the low-speed shaft's torque, LSShftTq.
    out[6] = ev.shaft_torque * 0.001;
    var root = array<vec2<f32>, 3>();
    for (var b = 0u; b < p.n_blades; b++) {
        root[b] = blade_root_moments(p, ev, y, b);
    }
    out[7] = root[0].x * 0.001;
    out[8] = root[0].y * 0.001;
    out[9] = ev.drag.x * 0.001;
    out[10] = ev.drag.w * 0.001;
    out[11] = ev.shaft_torque * 0.001;
    out[12] = twr.x * 0.001;
    out[13] = twr.y * 0.001;
    out[14] = yaw.x * 0.001;
    out[15] = yaw.y * 0.001;
    out[16] = ev.top_disp.x;
    out[17] = ev.top_disp.y;
    out[18] = root[1].x * 0.001;
    out[19] = root[2].x * 0.001;
    out[20] = root[1].y * 0.001;
    out[21] = root[2].y * 0.001;
    let cp = cos(s.pitch);
    let sp = sin(s.pitch);
    // ElastoDyn's b frame is the c frame turned by the pitch (see src/kernel/step.rs).
    out[22] = (root[0].x * cp - root[0].y * sp) * 0.001;
    out[23] = (root[0].x * sp + root[0].y * cp) * 0.001;
    let tip = tip_deflection(p, ev, y, 0u);
    out[24] = tip.x;
    out[25] = tip.y;
    out[26] = ev.loads.thrust;
    out[27] = ev.loads.torque;
    let v = ev.loads.disk_vx / f32(p.n_blades * p.n_elements);
    // The tip nodes' largest radius, else the coned tip (kernel::step).
    var rmax = p.r_tip * cos(p.precone);
    if ev.loads.r_max > 0.0 {
        rmax = ev.loads.r_max;
    }
    let q = 0.5 * p.rho * PI * rmax * rmax * v * v;
    var coeff = vec3<f32>(0.0, 0.0, 0.0);
    if abs(v) >= ROTOR_V_MIN {
        coeff = vec3<f32>(ev.loads.torque * s.omega / (q * v), ev.loads.thrust / q, s.omega * rmax / v);
    }
    out[28] = coeff.x;
    out[29] = coeff.y;
    out[30] = coeff.z;
    out[31] = ev.loads.hub_wind_x;
    out[32] = s.azimuth * (180.0 / PI);
    out[33] = tip.x;
    out[34] = tip.y;
    for (var c = 0u; c < N_CHANNELS; c++) {
        outputs[out_index(p, inst, slot, c)] = out[c];
    }
}

const ROTOR_V_MIN: f32 = 0.04;

fn rk4_stage(dt: f32, stage: u32) -> vec3<f32> {
    var frac = 0.5;
    var h = 0.5 * dt;
    var weight = 2.0;
    if stage == 0u {
        frac = 0.0;
        weight = 1.0;
    } else if stage == 2u {
        h = dt;
    } else if stage == 3u {
        frac = 1.0;
        weight = 1.0;
    }
    return vec3<f32>(frac, h, weight);
}

fn field_time(p: Params, d: Dispatch, step: u32, frac: f32) -> f32 {
    return (f32(step) * p.dt + frac * p.dt) / p.wind_dt + p.wind_shift - f32(d.wind_slice0);
}

// One RK4 step of the instance from state s_in at global step gstep (the controller first,
// where it is due); with record, the sample of the step's start is written as output sample
// `slot` of instance `inst`.
fn rk4_step(p: Params, d: Dispatch, w: f32, wbase: u32, inst: u32, s_in: InstanceState, gstep: u32, record: bool, slot: u32) -> InstanceState {
    var s = s_in;
    let dt = p.dt;
    if p.ctrl_mode == CTRL_BASELINE && gstep % p.ctrl_every == 0u {
        s = supervised_update(p, s, gstep);
    }
    let y0 = pack(s);
    // The four RK4 stages in one loop (one copy of the evaluation in the compiled code):
    // stage k is evaluated at ys, its derivative joins the weighted sum and sets the next
    // stage's state.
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
        let ev = evaluate(p, w, wbase, inst, ys, s.pitch, s.gen_tq, xt, stage);
        if stage == 0u && record {
            write_sample(p, s, ev, y0, inst, slot);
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
    return end_step(p, y1, finite, s);
}

// BEGIN entry point: one invocation per instance (left out of the workgroup-per-instance stage).
@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let inst = gid.x + gid.y * nwg.x * WORKGROUP_SIZE;
    let d = disp;
    if inst >= d.n_instances {
        return;
    }
    let p = params;
    let case_in = cases[inst];
    var s = states[inst];
    let wbase = inst * p.wind_slices * p.wind_ny * p.wind_nz * 3u;
    for (var i = 0u; i < d.n_steps; i++) {
        let gstep = d.step0 + i;
        let record = d.record != 0u && i % p.decimation == 0u;
        let slot = d.slot0 + i / p.decimation;
        if s.status == STATUS_OK && p.ctrl_mode == CTRL_ROSCO && gstep % p.ctrl_every == 0u {
            s = rosco_control(p, s, inst, gstep, case_in.wind_speed);
        }
        if s.status != STATUS_OK {
            if record {
                for (var c = 0u; c < N_CHANNELS; c++) {
                    outputs[out_index(p, inst, slot, c)] = bitcast<f32>(0x7fc00000u);
                }
            }
            continue;
        }
        s = rk4_step(p, d, case_in.wind_speed, wbase, inst, s, gstep, record, slot);
    }
    states[inst] = s;
}
// END entry point

fn end_step(p: Params, y1_in: array<f32, 34>, finite: bool, s_in: InstanceState) -> InstanceState {
    var y1 = y1_in;
    if y1[0] >= 2.0 * PI {
        y1[0] -= 2.0 * PI;
    }
    var s = unpack(y1, s_in);
    s.steps_done += 1u;
    if !(finite && is_finite(s.pitch) && is_finite(s.gen_tq)) {
        s.status = STATUS_NON_FINITE;
    } else if s.omega > p.overspeed {
        s.status = STATUS_OVERSPEED;
    }
    return s;
}
