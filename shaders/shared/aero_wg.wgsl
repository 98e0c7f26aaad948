// Rotor loads with the blade elements spread over the invocations of a workgroup, one
// workgroup per instance (the stage of shaders/step_wg.wgsl only). Every invocation then adds
// all elements' shares in element order, as rotor_loads does, so every invocation holds the
// same loads, bit for bit those of rotor_loads. CPU twin: kernel::aero::rotor_loads.
// Keep WG_LANES and WG_MAX_ELEMENTS in sync with gpu::step::{WG_LANES, WG_MAX_ELEMENTS}.

const WG_LANES: u32 = 64u;
const WG_MAX_ELEMENTS: u32 = 192u;

var<workgroup> wg_elements: array<ElementLoads, 192>;
// This invocation's index in its workgroup, set by the entry point.
var<private> wg_lane: u32;

fn rotor_loads_wg(p: Params, wbase: u32, inst: u32, inp: RotorInput) -> RotorLoads {
    var loads = no_rotor_loads();
    let on = (p.aero_flags & AERO_NONE) == 0u;
    let n = p.n_blades * p.n_elements;
    if on {
        let su = rotor_setup(p, inp);
        for (var k = 0u; k < WG_MAX_ELEMENTS / WG_LANES; k++) {
            let j = k * WG_LANES + wg_lane;
            if j < n {
                let b = j / p.n_elements;
                let e = j - b * p.n_elements;
                wg_elements[j] = element_loads(p, wbase, inst, inp, su, blade_frame_of(p, inp, b), b, e);
            }
        }
    }
    workgroupBarrier();
    if on {
        loads.hub_wind_x = undisturbed_wind(p, wbase, vec3<f32>(0.0, 0.0, p.hub_height), inp.x_t - wind_lag(p, inp.wind_speed), inp.wind_speed).x;
        for (var b = 0u; b < p.n_blades; b++) {
            for (var e = 0u; e < p.n_elements; e++) {
                loads = add_element(loads, b, wg_elements[b * p.n_elements + e]);
            }
        }
    }
    // Nobody overwrites the shares before everybody has added them.
    workgroupBarrier();
    return loads;
}
