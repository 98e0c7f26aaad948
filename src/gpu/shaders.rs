//! WGSL sources. WGSL has no imports: each stage is its shared files followed by the stage
//! file, concatenated in a fixed order.

use super::layout::Layout;

/// `shaders/shared/types.wgsl`: structs mirrored from `kernel::types`.
pub const TYPES: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/shared/types.wgsl"
));
/// `shaders/shared/mathf.wgsl`: twin of `kernel::mathf`.
pub const MATHF: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/shared/mathf.wgsl"
));
/// `shaders/shared/layout.wgsl`: twin of `gpu::layout` (the per-instance buffers' layout).
pub const LAYOUT: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/shared/layout.wgsl"
));
/// `shaders/shared/bem.wgsl`: twin of `kernel::bem`.
pub const BEM: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/shared/bem.wgsl"
));
/// `shaders/shared/controller.wgsl`: twin of `kernel::controller`.
pub const CONTROLLER: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/shared/controller.wgsl"
));
/// `shaders/shared/inflow.wgsl`: twin of `kernel::inflow`.
pub const INFLOW: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/shared/inflow.wgsl"
));
/// `shaders/shared/tower.wgsl`: twin of `kernel::tower`.
pub const TOWER: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/shared/tower.wgsl"
));
/// `shaders/shared/unsteady.wgsl`: twin of `kernel::unsteady`.
pub const UNSTEADY: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/shared/unsteady.wgsl"
));
/// `shaders/shared/hgm.wgsl`: twin of `kernel::hgm`.
pub const HGM: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/shared/hgm.wgsl"
));
/// `shaders/shared/aero.wgsl`: twin of `kernel::aero`.
pub const AERO: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/shared/aero.wgsl"
));
/// `shaders/shared/dynamics.wgsl`: twin of `kernel::dynamics`.
pub const DYNAMICS: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/shared/dynamics.wgsl"
));
/// `shaders/shared/rosco.wgsl`: twin of `kernel::rosco` (the built-in ROSCO's update).
pub const ROSCO: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/shared/rosco.wgsl"
));
/// `shaders/shared/rosco_step.wgsl`: the built-in ROSCO at a controller step of the step stage.
pub const ROSCO_STEP: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/shared/rosco_step.wgsl"
));
/// `shaders/shared/rosco_off.wgsl`: the controller step of stages built without ROSCO.
pub const ROSCO_OFF: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/shared/rosco_off.wgsl"
));
/// `shaders/rosco_open_loop.wgsl`: the built-in ROSCO fed recorded measurements (tests).
pub const ROSCO_OPEN_LOOP: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/rosco_open_loop.wgsl"
));
/// `shaders/shared/aero_wg.wgsl`: the rotor loads with the elements across a workgroup.
pub const AERO_WG: &str = include_str!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/shaders/shared/aero_wg.wgsl"
));
/// `shaders/step_wg.wgsl`: the entry point of the workgroup-per-instance stage.
pub const STEP_WG: &str =
    include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/step_wg.wgsl"));
/// `shaders/step.wgsl`: twin of `kernel::step`.
pub const STEP: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/shaders/step.wgsl"));

/// `shaders/shared/layout.wgsl` for `layout`.
fn layout_source(layout: Layout) -> String {
    LAYOUT.replace(super::layout::SOURCE_LINE, layout.source_line())
}

/// The full source of the step stage, with the per-instance buffers laid out by `layout`,
/// without the built-in ROSCO.
pub fn step_source(layout: Layout) -> String {
    step_source_with(layout, false)
}

/// The full source of the step stage laid out by `layout`; with `rosco`, with the built-in
/// ROSCO and its bindings 10 and 11 (`Params::ctrl_mode` `CTRL_ROSCO`).
pub fn step_source_with(layout: Layout, rosco: bool) -> String {
    let lay = layout_source(layout);
    let rosco = if rosco {
        format!("{ROSCO}\n{ROSCO_STEP}")
    } else {
        ROSCO_OFF.to_string()
    };
    [
        TYPES, MATHF, &lay, BEM, CONTROLLER, INFLOW, TOWER, UNSTEADY, HGM, AERO, DYNAMICS, &rosco,
        STEP,
    ]
    .join("\n")
}

/// The stage that feeds the built-in ROSCO recorded measurements (`rosco_open_loop`).
pub fn rosco_open_loop_source() -> String {
    [TYPES, ROSCO, ROSCO_OPEN_LOOP].join("\n")
}

/// Markers around the entry point of `shaders/step.wgsl`.
const ENTRY_BEGIN: &str = "// BEGIN entry point";
const ENTRY_END: &str = "// END entry point";

/// The full source of the workgroup-per-instance step stage (entry point `main_wg`): the step
/// stage without its entry point, with the evaluation's rotor loads taken by
/// `rotor_loads_wg`, and `shaders/step_wg.wgsl`, with the per-instance buffers laid out by
/// `layout`. It has no built-in ROSCO (a ROSCO ensemble runs one invocation per instance).
pub fn step_wg_source(layout: Layout) -> String {
    let call = "rotor_loads(p, wbase, inst, inp)";
    assert_eq!(
        DYNAMICS.matches(call).count(),
        1,
        "dynamics.wgsl calls rotor_loads once"
    );
    let dynamics = DYNAMICS.replace(call, "rotor_loads_wg(p, wbase, inst, inp)");
    let (a, b) = (
        STEP.find(ENTRY_BEGIN)
            .expect("step.wgsl marks its entry point"),
        STEP.find(ENTRY_END)
            .expect("step.wgsl marks its entry point"),
    );
    let step = format!("{}{}", &STEP[..a], &STEP[b + ENTRY_END.len()..]);
    let lay = layout_source(layout);
    [
        TYPES, MATHF, &lay, BEM, CONTROLLER, INFLOW, TOWER, UNSTEADY, HGM, AERO, AERO_WG,
        &dynamics, ROSCO_OFF, &step, STEP_WG,
    ]
    .join("\n")
}

/// Every stage in both layouts as (name, full source), for validation.
pub fn stages() -> Vec<(&'static str, String)> {
    vec![
        ("step", step_source(Layout::Interleaved)),
        ("step_wg", step_wg_source(Layout::Interleaved)),
        ("step (instance-major)", step_source(Layout::InstanceMajor)),
        (
            "step_wg (instance-major)",
            step_wg_source(Layout::InstanceMajor),
        ),
        (
            "step with ROSCO",
            step_source_with(Layout::Interleaved, true),
        ),
        (
            "step with ROSCO (instance-major)",
            step_source_with(Layout::InstanceMajor, true),
        ),
        ("rosco_open_loop", rosco_open_loop_source()),
    ]
}
