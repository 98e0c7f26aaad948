// Stages built without ROSCO: no ROSCO bindings, and a controller step that changes nothing
// (their Params never set CTRL_ROSCO). The ROSCO stages take shared/rosco_step.wgsl instead.

fn rosco_control(p: Params, s_in: InstanceState, inst: u32, step: u32, wind: f32) -> InstanceState {
    return s_in;
}
