//! One instance advanced over a dispatch of fixed RK4 steps: CPU twin of `shaders/step.wgsl`.
//!
//! Continuous states: rotor azimuth and speed. The controller's commands (generator torque,
//! collective pitch) are discrete states, updated every `ctrl_every` steps and held between
//! updates. The aerodynamic element states (dynamic wake and stall) advance with the same
//! RK4 stages inside `aero::rotor_loads`. Output samples are taken at the start of a step,
//! from the first RK4 stage.

#![expect(
    clippy::manual_is_multiple_of,
    reason = "kept comparable to the shader"
)]

use super::aero::{Buffers, RotorInput, RotorLoads, rotor_loads, tower_drag};
use super::controller::controller_update;
use super::types::{
    AERO_TOWER_DRAG, CTRL_BASELINE, CaseInput, Dispatch, InstanceState, N_CHANNELS, Params,
    STATUS_NON_FINITE, STATUS_OK, STATUS_OVERSPEED,
};

use std::f32::consts::PI;

/// Rotor angular acceleration (rad/s²) from aerodynamic torque (N·m) and generator torque on
/// the high-speed shaft (N·m), through a rigid lossless gearbox.
pub fn rotor_accel(p: &Params, aero_torque: f32, gen_tq: f32) -> f32 {
    (aero_torque - p.gear_ratio * gen_tq) / p.inertia_total
}

/// Writes one output sample (OpenFAST channel names and units, see `model::channels`).
pub fn write_sample(
    p: &Params,
    s: &InstanceState,
    loads: &RotorLoads,
    accel: f32,
    out: &mut [f32],
    base: usize,
) {
    let rpm = 30.0 / PI;
    out[base] = s.omega * rpm;
    out[base + 1] = s.omega * p.gear_ratio * rpm;
    out[base + 2] = s.gen_tq * s.omega * p.gear_ratio * p.gen_eff * 0.001;
    out[base + 3] = s.gen_tq * 0.001;
    out[base + 4] = s.pitch * (180.0 / PI);
    out[base + 5] = loads.thrust * 0.001;
    out[base + 6] = (loads.torque - p.inertia_rotor * accel) * 0.001;
    out[base + 7] = loads.root_mxc1 * 0.001;
    out[base + 8] = loads.root_myc1 * 0.001;
    out[base + 9] = loads.tower_fx * 0.001;
    out[base + 10] = loads.tower_my * 0.001;
}

/// Field time (in slices from the chunk's first slice) at simulation time
/// `step · dt + frac · dt` (s).
pub fn field_time(p: &Params, d: &Dispatch, step: u32, frac: f32) -> f32 {
    (step as f32 * p.dt + frac * p.dt) / p.wind_dt - d.wind_slice0 as f32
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
    let p = m.p;
    let dt = p.dt;
    for i in 0..d.n_steps {
        let step = d.step0 + i;
        let record = d.record != 0 && i % p.decimation == 0;
        let base = (d.slot0 + i / p.decimation) as usize * N_CHANNELS;
        if s.status != STATUS_OK {
            if record {
                for c in 0..N_CHANNELS {
                    out[base + c] = f32::NAN;
                }
            }
            continue;
        }
        if p.ctrl_mode == CTRL_BASELINE && step % p.ctrl_every == 0 {
            controller_update(p, s);
        }
        let az0 = s.azimuth;
        let om0 = s.omega;
        let (x1, x2, x4) = if p.wind_mode == 1 {
            (
                field_time(p, d, step, 0.0),
                field_time(p, d, step, 0.5),
                field_time(p, d, step, 1.0),
            )
        } else {
            (0.0, 0.0, 0.0)
        };
        let mut inp = RotorInput {
            wind_speed: case.wind_speed,
            x_t: x1,
            omega: om0,
            azimuth: az0,
            pitch: s.pitch,
            hub_vel: [0.0; 3],
            stage: 0,
            dt,
        };
        let mut l1 = rotor_loads(m, wind, aero, &inp);
        let a1 = rotor_accel(p, l1.torque, s.gen_tq);
        if record {
            if (p.aero_flags & AERO_TOWER_DRAG) != 0 {
                let td = tower_drag(m, wind, x1, case.wind_speed);
                l1.tower_fx = td[0];
                l1.tower_my = td[1];
            }
            write_sample(p, s, &l1, a1, out, base);
        }
        let om2 = om0 + 0.5 * dt * a1;
        inp.x_t = x2;
        inp.omega = om2;
        inp.azimuth = az0 + 0.5 * dt * om0;
        inp.stage = 1;
        let l2 = rotor_loads(m, wind, aero, &inp);
        let a2 = rotor_accel(p, l2.torque, s.gen_tq);
        let om3 = om0 + 0.5 * dt * a2;
        inp.omega = om3;
        inp.azimuth = az0 + 0.5 * dt * om2;
        inp.stage = 2;
        let l3 = rotor_loads(m, wind, aero, &inp);
        let a3 = rotor_accel(p, l3.torque, s.gen_tq);
        let om4 = om0 + dt * a3;
        inp.x_t = x4;
        inp.omega = om4;
        inp.azimuth = az0 + dt * om3;
        inp.stage = 3;
        let l4 = rotor_loads(m, wind, aero, &inp);
        let a4 = rotor_accel(p, l4.torque, s.gen_tq);
        s.omega = om0 + dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
        let mut az = az0 + dt / 6.0 * (om0 + 2.0 * om2 + 2.0 * om3 + om4);
        if az >= 2.0 * PI {
            az -= 2.0 * PI;
        }
        s.azimuth = az;
        s.steps_done += 1;
        if !(s.omega.is_finite() && s.pitch.is_finite() && s.gen_tq.is_finite()) {
            s.status = STATUS_NON_FINITE;
        } else if s.omega > p.overspeed {
            s.status = STATUS_OVERSPEED;
        }
    }
}
