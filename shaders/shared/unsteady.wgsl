// Skewed-wake, dynamic-wake and dynamic-stall corrections.
// CPU twin: src/kernel/unsteady.rs (same names and order; the model equations are there).

const CHI_MAX: f32 = 1.4;

fn skew_factor(p: Params, a: f32, w: vec3<f32>, ex: vec3<f32>, d: vec3<f32>, rr: f32) -> f32 {
    let wx = w.x * ex.x + w.y * ex.y + w.z * ex.z;
    let ip = vec3<f32>(w.x - wx * ex.x, w.y - wx * ex.y, w.z - wx * ex.z);
    let mag = sqrt(ip.x * ip.x + ip.y * ip.y + ip.z * ip.z);
    if mag < 1e-6 {
        return 1.0;
    }
    let gamma = atan2_k(mag, wx);
    let chi = clamp((0.6 * clamp(a, 0.0, 0.5) + 1.0) * gamma, 0.0, CHI_MAX);
    let cos_dw = (d.x * ip.x + d.y * ip.y + d.z * ip.z) / mag;
    let sc = sincos_k(0.5 * chi);
    return 1.0 + p.skew_factor * rr * (sc.x / sc.y) * cos_dw;
}

fn wake_time_constants(p: Params, a: f32, rr: f32, v0: f32) -> vec2<f32> {
    let tau1 = 1.1 / (1.0 - 1.3 * clamp(a, 0.0, 0.5)) * p.r_tip / max(v0, 1.0);
    return vec2<f32>(tau1, (0.39 - 0.26 * rr * rr) * tau1);
}

fn wake_derivative(p: Params, y: array<f32, 5>, wqs: vec2<f32>, tau: vec2<f32>) -> vec4<f32> {
    let k = p.dw_k;
    return vec4<f32>(
        ((1.0 - k) * wqs.x - y[0]) / tau.x,
        ((1.0 - k) * wqs.y - y[1]) / tau.x,
        (y[0] + k * wqs.x - y[2]) / tau.y,
        (y[1] + k * wqs.y - y[3]) / tau.y,
    );
}

fn dynamic_lift(row: PolarRow, f: f32) -> f32 {
    return row.cl + (f - row.f_st) * (row.cl_inv - row.cl_fs);
}

fn stall_derivative(p: Params, f: f32, f_st: f32, chord: f32, w: f32) -> f32 {
    return (f_st - f) * max(w, 1.0) / (p.ds_chords * chord);
}
