//! One instance advanced over a dispatch of fixed RK4 steps: CPU twin of `shaders/step.wgsl`.
//!
//! Continuous states (`dynamics`): rotor azimuth and speed, drivetrain torsion and generator
//! speed, tower and blade modal coordinates and velocities. The controller's commands (generator torque,
//! collective pitch) are discrete states, updated every `ctrl_every` steps and held between
//! updates. The aerodynamic element states (dynamic wake and stall) advance with the same
//! RK4 stages inside `aero::rotor_loads`. Output samples are taken at the start of a step,
//! from the first RK4 stage.

#![expect(
    clippy::manual_is_multiple_of,
    reason = "kept comparable to the shader"
)]

use super::aero::{Buffers, RotorLoads, STAGE_EULER};
use super::controller::supervised_update;
use super::dynamics::{
    Evaluation, N_STATE, blade_root_moments, evaluate, pack, shaft_thrust, tip_deflection,
    tower_base_moments, unpack, yaw_bearing_moments,
};
use super::types::{
    AERO_ONCE_PER_STEP, CTRL_BASELINE, CaseInput, Dispatch, InstanceState, MAX_BLADES, N_CHANNELS,
    Params, STATUS_NON_FINITE, STATUS_OK, STATUS_OVERSPEED,
};

use std::f32::consts::PI;

/// Writes one output sample (OpenFAST channel names and units, see `model::channels`).
pub fn write_sample(
    p: &Params,
    s: &InstanceState,
    ev: &Evaluation,
    y: &[f32; N_STATE],
    out: &mut [f32],
    base: usize,
) {
    let rpm = 30.0 / PI;
    let gen_speed = (s.omega - s.torsion_rate) * p.gear_ratio;
    let yaw = yaw_bearing_moments(p, ev);
    let twr = tower_base_moments(p, ev, y);
    out[base] = s.omega * rpm;
    out[base + 1] = gen_speed * rpm;
    out[base + 2] = s.gen_tq * gen_speed * p.gen_eff * 0.001;
    out[base + 3] = s.gen_tq * 0.001;
    out[base + 4] = s.pitch * (180.0 / PI);
    out[base + 5] = shaft_thrust(p, ev) * 0.001;
    // ElastoDyn's RotTorq is the low-speed shaft's torque, LSShftTq.
    out[base + 6] = ev.shaft_torque * 0.001;
    let mut root = [[0.0f32; 2]; MAX_BLADES];
    for (b, r) in root.iter_mut().enumerate().take(p.n_blades as usize) {
        *r = blade_root_moments(p, ev, y, b);
    }
    out[base + 7] = root[0][0] * 0.001;
    out[base + 8] = root[0][1] * 0.001;
    out[base + 9] = ev.drag[0] * 0.001;
    out[base + 10] = ev.drag[3] * 0.001;
    out[base + 11] = ev.shaft_torque * 0.001;
    out[base + 12] = twr[0] * 0.001;
    out[base + 13] = twr[1] * 0.001;
    out[base + 14] = yaw[0] * 0.001;
    out[base + 15] = yaw[1] * 0.001;
    out[base + 16] = ev.top_disp[0];
    out[base + 17] = ev.top_disp[1];
    out[base + 18] = root[1][0] * 0.001;
    out[base + 19] = root[2][0] * 0.001;
    out[base + 20] = root[1][1] * 0.001;
    out[base + 21] = root[2][1] * 0.001;
    let cp = s.pitch.cos();
    let sp = s.pitch.sin();
    // ElastoDyn's b frame is the c frame turned by the pitch about the pitch axis:
    // Mxc = Mxb cos θ + Myb sin θ and Myc = −Mxb sin θ + Myb cos θ, so
    out[base + 22] = (root[0][0] * cp - root[0][1] * sp) * 0.001;
    out[base + 23] = (root[0][0] * sp + root[0][1] * cp) * 0.001;
    let tip = tip_deflection(p, ev, y, 0);
    out[base + 24] = tip[0];
    out[base + 25] = tip[1];
    // AeroDyn writes its rotor channels in N and N·m.
    out[base + 26] = ev.loads.thrust;
    out[base + 27] = ev.loads.torque;
    // AeroDyn's rotor coefficients: the disk-averaged inflow along the shaft, the rotor's
    // largest radius from the shaft axis (its tip nodes', deflected; the undeflected coned tip
    // where the elements have no tip node) and its swept area.
    let v = ev.loads.disk_vx / (p.n_blades * p.n_elements) as f32;
    let mut rmax = p.r_tip * p.precone.cos();
    if ev.loads.r_max > 0.0 {
        rmax = ev.loads.r_max;
    }
    let q = 0.5 * p.rho * PI * rmax * rmax * v * v;
    let mut coeff = [0.0f32; 3];
    if v.abs() >= ROTOR_V_MIN {
        coeff = [
            ev.loads.torque * s.omega / (q * v),
            ev.loads.thrust / q,
            s.omega * rmax / v,
        ];
    }
    out[base + 28] = coeff[0];
    out[base + 29] = coeff[1];
    out[base + 30] = coeff[2];
    out[base + 31] = ev.loads.hub_wind_x;
    out[base + 32] = s.azimuth * (180.0 / PI);
    out[base + 33] = tip[0];
    out[base + 34] = tip[1];
}

/// Disk-averaged inflow below which the rotor coefficients are written as 0 (m/s), as
/// AeroDyn does.
pub const ROTOR_V_MIN: f32 = 0.04;

/// The rotor's field time (in slices from the chunk's first slice) at simulation time
/// `step · dt + frac · dt` (s).
pub fn field_time(p: &Params, d: &Dispatch, step: u32, frac: f32) -> f32 {
    (step as f32 * p.dt + frac * p.dt) / p.wind_dt + p.wind_shift - d.wind_slice0 as f32
}

/// Stage `stage` (0..4) of a classical RK4 step of `dt` (s), as `[frac, h, weight]`: the
/// stage's time as a fraction of the step (-), the step from the start of the step to the
/// next stage's state (s), and the stage derivative's weight in the sum (-).
pub fn rk4_stage(dt: f32, stage: u32) -> [f32; 3] {
    let mut frac = 0.5f32;
    let mut h = 0.5 * dt;
    let mut weight = 2.0f32;
    if stage == 0 {
        frac = 0.0;
        weight = 1.0;
    } else if stage == 2 {
        h = dt;
    } else if stage == 3 {
        frac = 1.0;
        weight = 1.0;
    }
    [frac, h, weight]
}

/// Advances one instance over the steps of a dispatch; `out` is this instance's slice of the
/// output buffer (`chunk_samples * N_CHANNELS` values), `wind` its slice of the wind buffer
/// (empty in steady mode), `aero` its slice of the aerodynamic-state buffer (`aero_stride`
/// values).
pub fn step_instance(
    m: &Buffers,
    case: &CaseInput,
    wind: &[f32],
    aero: &mut [f32],
    s: &mut InstanceState,
    d: &Dispatch,
    out: &mut [f32],
) {
    step_instance_with(m, case, wind, aero, s, d, out, &mut |_, _| {});
}

/// [`step_instance`] with `before(step, state)` called before each step of an instance still
/// running (the CPU's hook for a controller library; the shader has none).
#[allow(clippy::too_many_arguments)]
pub fn step_instance_with(
    m: &Buffers,
    case: &CaseInput,
    wind: &[f32],
    aero: &mut [f32],
    s: &mut InstanceState,
    d: &Dispatch,
    out: &mut [f32],
    before: &mut dyn FnMut(u32, &mut InstanceState),
) {
    let p = m.p;
    for i in 0..d.n_steps {
        let step = d.step0 + i;
        let record = d.record != 0 && i % p.decimation == 0;
        let base = (d.slot0 + i / p.decimation) as usize * N_CHANNELS;
        if s.status == STATUS_OK {
            before(step, s);
        }
        if s.status != STATUS_OK {
            if record {
                for c in 0..N_CHANNELS {
                    out[base + c] = f32::NAN;
                }
            }
            continue;
        }
        rk4_step(
            m,
            case.wind_speed,
            wind,
            aero,
            s,
            d,
            step,
            record,
            out,
            base,
        );
    }
}

/// One RK4 step of the instance `s` at global step `step` (the controller first, where it is
/// due); with `record`, the sample of the step's start is written to `out` at `base`.
#[allow(clippy::too_many_arguments)]
pub fn rk4_step(
    m: &Buffers,
    w: f32,
    wind: &[f32],
    aero: &mut [f32],
    s: &mut InstanceState,
    d: &Dispatch,
    step: u32,
    record: bool,
    out: &mut [f32],
    base: usize,
) {
    let p = m.p;
    let dt = p.dt;
    if p.ctrl_mode == CTRL_BASELINE && step % p.ctrl_every == 0 {
        supervised_update(p, s, step);
    }
    let y0 = pack(s);
    // The four RK4 stages in one loop (one copy of the evaluation in the compiled shader):
    // stage k is evaluated at ys, its derivative joins the weighted sum and sets the next
    // stage's state.
    let mut ys = y0;
    let mut ksum = [0.0f32; N_STATE];
    let once = (p.aero_flags & AERO_ONCE_PER_STEP) != 0;
    let mut held: Option<RotorLoads> = None;
    for stage in 0..4u32 {
        let [frac, h, weight] = rk4_stage(dt, stage);
        let mut xt = 0.0f32;
        if p.wind_mode == 1 {
            xt = field_time(p, d, step, frac);
        }
        // Once per step: the rotor at the step's start (its element states over the whole
        // step), its loads held over the other stages.
        let st = if once && stage == 0 {
            STAGE_EULER
        } else {
            stage
        };
        let ev = evaluate(
            m,
            w,
            wind,
            aero,
            &ys,
            s.pitch,
            s.gen_tq,
            xt,
            st,
            held.as_ref(),
        );
        if once && stage == 0 {
            held = Some(ev.loads);
        }
        if stage == 0 && record {
            write_sample(p, s, &ev, &y0, out, base);
        }
        for k in 0..N_STATE {
            if stage == 0 {
                ksum[k] = ev.dy[k];
            } else {
                ksum[k] += weight * ev.dy[k];
            }
            ys[k] = y0[k] + h * ev.dy[k];
        }
    }
    let mut y1 = [0.0f32; N_STATE];
    let mut finite = true;
    for k in 0..N_STATE {
        y1[k] = y0[k] + dt / 6.0 * ksum[k];
        finite = finite && y1[k].is_finite();
    }
    end_step(p, &mut y1, finite, s);
}

/// Ends a step: the new state `y1` (azimuth wrapped into 0..2π) becomes the instance's, the
/// step is counted, and the instance stops where a state is not finite (`finite` covers
/// `y1`) or the rotor is beyond the overspeed limit.
pub fn end_step(p: &Params, y1: &mut [f32; N_STATE], finite: bool, s: &mut InstanceState) {
    if y1[0] >= 2.0 * PI {
        y1[0] -= 2.0 * PI;
    }
    unpack(y1, s);
    s.steps_done += 1;
    if !(finite && s.pitch.is_finite() && s.gen_tq.is_finite()) {
        s.status = STATUS_NON_FINITE;
    } else if s.omega > p.overspeed {
        s.status = STATUS_OVERSPEED;
    }
}
