// One instance per invocation advanced over a dispatch of fixed RK4 steps.
// CPU twin: src/kernel/step.rs (same names, same order of operations).
// Prepended at load time: shared/types.wgsl, shared/mathf.wgsl, shared/bem.wgsl,
// shared/controller.wgsl, shared/inflow.wgsl, shared/tower.wgsl, shared/unsteady.wgsl,
// shared/aero.wgsl.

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

fn rotor_accel(p: Params, aero_torque: f32, gen_tq: f32) -> f32 {
    return (aero_torque - p.gear_ratio * gen_tq) / p.inertia_total;
}

fn write_sample(p: Params, s: InstanceState, loads: RotorLoads, accel: f32, base: u32) {
    let rpm = 30.0 / PI;
    outputs[base] = s.omega * rpm;
    outputs[base + 1u] = s.omega * p.gear_ratio * rpm;
    outputs[base + 2u] = s.gen_tq * s.omega * p.gear_ratio * p.gen_eff * 0.001;
    outputs[base + 3u] = s.gen_tq * 0.001;
    outputs[base + 4u] = s.pitch * (180.0 / PI);
    outputs[base + 5u] = loads.thrust * 0.001;
    outputs[base + 6u] = (loads.torque - p.inertia_rotor * accel) * 0.001;
    outputs[base + 7u] = loads.root_mxc1 * 0.001;
    outputs[base + 8u] = loads.root_myc1 * 0.001;
    outputs[base + 9u] = loads.tower_fx * 0.001;
    outputs[base + 10u] = loads.tower_my * 0.001;
}

fn field_time(p: Params, d: Dispatch, step: u32, frac: f32) -> f32 {
    return (f32(step) * p.dt + frac * p.dt) / p.wind_dt - f32(d.wind_slice0);
}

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
    let dt = p.dt;
    let out0 = inst * p.chunk_samples * N_CHANNELS;
    let wbase = inst * p.wind_slices * p.wind_ny * p.wind_nz * 3u;
    let abase = inst * p.aero_stride;
    for (var i = 0u; i < d.n_steps; i++) {
        let gstep = d.step0 + i;
        let record = d.record != 0u && i % p.decimation == 0u;
        let base = out0 + (d.slot0 + i / p.decimation) * N_CHANNELS;
        if s.status != STATUS_OK {
            if record {
                for (var c = 0u; c < N_CHANNELS; c++) {
                    outputs[base + c] = bitcast<f32>(0x7fc00000u);
                }
            }
            continue;
        }
        if p.ctrl_mode == CTRL_BASELINE && gstep % p.ctrl_every == 0u {
            s = controller_update(p, s);
        }
        let az0 = s.azimuth;
        let om0 = s.omega;
        var x1 = 0.0;
        var x2 = 0.0;
        var x4 = 0.0;
        if p.wind_mode == 1u {
            x1 = field_time(p, d, gstep, 0.0);
            x2 = field_time(p, d, gstep, 0.5);
            x4 = field_time(p, d, gstep, 1.0);
        }
        var inp = RotorInput(case_in.wind_speed, x1, om0, az0, s.pitch, vec3<f32>(0.0, 0.0, 0.0), 0u, dt);
        var l1 = rotor_loads(p, wbase, abase, inp);
        let a1 = rotor_accel(p, l1.torque, s.gen_tq);
        if record {
            if (p.aero_flags & AERO_TOWER_DRAG) != 0u {
                let td = tower_drag(p, wbase, x1, case_in.wind_speed);
                l1.tower_fx = td.x;
                l1.tower_my = td.y;
            }
            write_sample(p, s, l1, a1, base);
        }
        let om2 = om0 + 0.5 * dt * a1;
        inp.x_t = x2;
        inp.omega = om2;
        inp.azimuth = az0 + 0.5 * dt * om0;
        inp.stage = 1u;
        let l2 = rotor_loads(p, wbase, abase, inp);
        let a2 = rotor_accel(p, l2.torque, s.gen_tq);
        let om3 = om0 + 0.5 * dt * a2;
        inp.omega = om3;
        inp.azimuth = az0 + 0.5 * dt * om2;
        inp.stage = 2u;
        let l3 = rotor_loads(p, wbase, abase, inp);
        let a3 = rotor_accel(p, l3.torque, s.gen_tq);
        let om4 = om0 + dt * a3;
        inp.x_t = x4;
        inp.omega = om4;
        inp.azimuth = az0 + dt * om3;
        inp.stage = 3u;
        let l4 = rotor_loads(p, wbase, abase, inp);
        let a4 = rotor_accel(p, l4.torque, s.gen_tq);
        s.omega = om0 + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        var az = az0 + dt / 6.0 * (om0 + 2.0 * om2 + 2.0 * om3 + om4);
        if az >= 2.0 * PI {
            az -= 2.0 * PI;
        }
        s.azimuth = az;
        s.steps_done += 1u;
        if !(is_finite(s.omega) && is_finite(s.pitch) && is_finite(s.gen_tq)) {
            s.status = STATUS_NON_FINITE;
        } else if s.omega > p.overspeed {
            s.status = STATUS_OVERSPEED;
        }
    }
    states[inst] = s;
}
