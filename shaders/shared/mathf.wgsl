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

const PIO2_HI: f32 = 1.5703125;
const PIO2_MID: f32 = 4.837513e-4;
const PIO2_LO: f32 = 7.54979e-8;

fn sincos_k(x: f32) -> vec2<f32> {
    let j = floor(x * 0.63661977 + 0.5);
    let r = ((x - j * PIO2_HI) - j * PIO2_MID) - j * PIO2_LO;
    let z = r * r;
    let s = ((-1.9515296e-4 * z + 8.332161e-3) * z - 0.16666655) * z * r + r;
    let c = ((2.4433157e-5 * z - 1.3887316e-3) * z + 4.1666646e-2) * z * z - 0.5 * z + 1.0;
    let q = i32(j) & 3;
    var out = vec2<f32>(s, c);
    if q == 1 {
        out = vec2<f32>(c, -s);
    }
    if q == 2 {
        out = vec2<f32>(-s, -c);
    }
    if q == 3 {
        out = vec2<f32>(-c, s);
    }
    return out;
}

const LN2_HI: f32 = 0.6933594;
const LN2_LO: f32 = -2.1219444e-4;

fn exp_k(x_in: f32) -> f32 {
    let x = clamp(x_in, -87.0, 88.0);
    let n = floor(x * 1.44269504 + 0.5);
    let r = (x - n * LN2_HI) - n * LN2_LO;
    let z = r * r;
    var p = 1.9875691e-4;
    p = p * r + 1.3982e-3;
    p = p * r + 8.333452e-3;
    p = p * r + 4.1665796e-2;
    p = p * r + 0.16666665;
    p = p * r + 0.5;
    let e = p * z + r + 1.0;
    return e * bitcast<f32>(u32(i32(n) + 127) << 23u);
}
