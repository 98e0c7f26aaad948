// The built-in ROSCO at a controller step of the step stage (stages built with ROSCO; the
// others take shared/rosco_off.wgsl). CPU twin: src/ensemble/rosco.rs (RoscoController::step):
// the same measurements, the demands into the instance, and a demand that is not finite stops
// the case with STATUS_CONTROLLER.

fn rosco_control(p: Params, s_in: InstanceState, inst: u32, step: u32, wind: f32) -> InstanceState {
    var s = s_in;
    let gen_speed = (s.omega - s.torsion_rate) * p.gear_ratio;
    let m = Measured(gen_speed, s.omega, s.gen_tq * gen_speed * p.gen_eff, wind, s.pitch, f32(step) * p.dt);
    let o = rosco_update(rosco_states[inst], m, p.ctrl_dt);
    rosco_states[inst] = o.st;
    if !(is_finite(o.d.gen_torque) && is_finite(o.d.pitch)) {
        s.status = STATUS_CONTROLLER;
        return s;
    }
    s.gen_tq = o.d.gen_torque;
    s.pitch = o.d.pitch;
    return s;
}
