//! gale's built-in ROSCO (`[controller] kind = "rosco"`) on the CPU backend: each instance
//! keeps its own [`RoscoState`] and is updated at every controller step with the
//! measurements a Bladed-style library would get through `avrSWAP` (the same ones
//! [`super::dll::DllController::step`] hands over), so that the library and the built-in
//! controller can be swapped and compared.

use std::sync::Arc;

use crate::kernel::rosco::{Measured, RoscoParams, RoscoState, Shutdown, rosco_update};

use crate::kernel::types::{InstanceState, Params};

/// One instance's built-in ROSCO.
#[derive(Clone, Debug)]
pub struct RoscoController {
    params: Arc<RoscoParams>,
    /// Its memory between calls.
    pub state: RoscoState,
}

impl RoscoController {
    /// A controller with `params`, before its first call.
    pub fn new(params: Arc<RoscoParams>) -> RoscoController {
        RoscoController {
            params,
            state: RoscoState::default(),
        }
    }

    /// The measurements of instance state `s` at `time` (s) (what ROSCO reads from
    /// `avrSWAP`); `wind` is the hub-height wind speed handed over (m/s).
    pub fn measured(p: &Params, s: &InstanceState, time: f64, wind: f32) -> Measured {
        let gen_speed = (s.omega - s.torsion_rate) * p.gear_ratio;
        Measured {
            gen_speed,
            rot_speed: s.omega,
            gen_power: s.gen_tq * gen_speed * p.gen_eff,
            hub_wind: wind,
            pitch: s.pitch,
            time: time as f32,
        }
    }

    /// One controller step at `time` (s): the demands into `s` (generator torque in N·m,
    /// collective pitch in rad). A demand that is not finite fails the case with a message.
    pub fn step(
        &mut self,
        p: &Params,
        s: &mut InstanceState,
        time: f64,
        wind: f32,
    ) -> Result<(), String> {
        let m = RoscoController::measured(p, s, time, wind);
        let d = rosco_update(&self.params, &mut self.state, &m, p.ctrl_dt);
        if !(d.gen_torque.is_finite() && d.pitch.is_finite()) {
            return Err(format!(
                "the built-in ROSCO returned torque {} N·m and pitch {} rad",
                d.gen_torque, d.pitch
            ));
        }
        s.gen_tq = d.gen_torque;
        s.pitch = d.pitch;
        Ok(())
    }
}

/// The built-in ROSCO's parameters `r` for a normal shutdown (DLC 4.1) at `at` (s): ROSCO's
/// own shutdown (SD_Mode 1), triggered by time at the first call after `at`. Its stages and
/// rates are DISCON.IN's where it sets SD_Mode 1 (its other triggers stay on), else one
/// stage at the `[supervisory]` pitch and torque rates `sv`. `None` where neither defines a
/// shutdown.
pub fn shutdown_at(
    r: &RoscoParams,
    at: f64,
    sv: Option<&crate::turbine::SupervisorySpec>,
) -> Option<RoscoParams> {
    let mut p = r.clone();
    let sd = match p.sd.take() {
        Some(sd) => sd,
        None => {
            let sv = sv?;
            Shutdown {
                method: 1,
                // One stage, longer than any case.
                stage_time: vec![1e9],
                max_torque_rate: vec![sv.shutdown_torque_rate_nm_s as f32],
                max_pitch_rate: vec![sv.shutdown_pitch_rate_deg_s.to_radians() as f32],
                ..Shutdown::default()
            }
        }
    };
    p.sd = Some(Shutdown {
        on_time: true,
        time: at as f32,
        ..sd
    });
    Some(p)
}

/// The built-in ROSCO's parameters `r` for a start-up (DLC 3.1) at `at` (s): ROSCO's own
/// start-up (SU_Mode 1, which `r` must have) with SU_StartTime replaced by `at`, so that its
/// free-wheeling begins at the first call after `at`.
pub fn startup_at(r: &RoscoParams, at: f64) -> RoscoParams {
    let mut p = r.clone();
    if let Some(su) = p.su.as_mut() {
        su.start_time = at as f32;
    }
    p
}
