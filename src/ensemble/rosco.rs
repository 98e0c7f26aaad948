//! gale's built-in ROSCO (`[controller] kind = "rosco"`) on the CPU backend: each instance
//! keeps its own [`RoscoState`] and is updated at every controller step with the
//! measurements a Bladed-style library would get through `avrSWAP` (the same ones
//! [`super::dll::DllController::step`] hands over), so that the library and the built-in
//! controller can be swapped and compared.

use std::sync::Arc;

use crate::kernel::rosco::{Measured, RoscoParams, RoscoState, rosco_update};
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
