// Inverse trigonometric functions in f32 arithmetic, the same values on every device.
// CPU twin: src/kernel/mathf.rs (same names and order; why they exist is written there).

const TAN_PI_8: f32 = 0.41421357;
const FRAC_PI_2: f32 = 1.5707964;
const FRAC_PI_4: f32 = 0.7853982;

fn atan_unit(t: f32) -> f32 {
    var u = t;
    var base = 0.0;
    if t > TAN_PI_8 {
        u = (t - 1.0) / (t + 1.0);
        base = FRAC_PI_4;
    }
    let u2 = u * u;
    var s = -0.06666667;
    s = s * u2 + 0.07692308;
    s = s * u2 - 0.09090909;
    s = s * u2 + 0.11111111;
    s = s * u2 - 0.14285715;
    s = s * u2 + 0.2;
    s = s * u2 - 0.33333334;
    s = s * u2 + 1.0;
    return base + u * s;
}

fn atan2_k(y: f32, x: f32) -> f32 {
    let ax = abs(x);
    let ay = abs(y);
    let mx = max(ax, ay);
    let mn = min(ax, ay);
    var r = 0.0;
    if mx > 0.0 {
        r = atan_unit(mn / mx);
    }
    if ay > ax {
        r = FRAC_PI_2 - r;
    }
    if x < 0.0 {
        r = PI - r;
    }
    if y < 0.0 {
        r = -r;
    }
    return r;
}

fn acos_k(x: f32) -> f32 {
    return atan2_k(sqrt(max((1.0 - x) * (1.0 + x), 0.0)), x);
}
