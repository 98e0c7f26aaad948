// Where an instance's own floats lie in the per-instance buffers that the step loops over: the
// element states and hints (`aero`) and the outputs. Host twin: src/gpu/layout.rs (which lays
// out the uploads and reads back the outputs the same way).
//
// Interleaved (index = field * n_instances + instance): the invocations of a warp, one per
// instance, touch consecutive addresses when they touch the same field. Instance-major
// (index = instance * per_instance + field): each instance's floats together.
// gpu::layout::Layout::source_line sets this line when the stage is built; keep it verbatim.
const INTERLEAVED: bool = true;

// Index of float `field` of instance `inst` in a buffer of `per` floats per instance, among
// the dispatch's `disp.n_instances` instances.
fn own_index(inst: u32, field: u32, per: u32) -> u32 {
    if INTERLEAVED {
        return field * disp.n_instances + inst;
    }
    return inst * per + field;
}
