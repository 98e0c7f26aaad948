//! Inverse trigonometric functions written out in f32 arithmetic: CPU twin of
//! `shaders/shared/mathf.wgsl`.
//!
//! GPU built-ins of `atan2` and `acos` are approximations whose accuracy the APIs leave wide
//! (Vulkan allows 4096 ulp for `atan`); on lavapipe (Mesa 22.3.6) `atan2` was measured 3.1e-6 rad
//! and `acos` 1.6e-4 rad from the exact values (`cargo test --test gpu_math -- --nocapture`).
//! Built from `+ − × ÷` and `sqrt`, which are correctly rounded on both sides, the twins compute
//! the same values on every device (on lavapipe bit for bit, `tests/gpu_math.rs`), within 3e-7
//! rad of the exact function, about one f32 ulp of π (`tests/kernel_math.rs`).

use std::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// tan(π/8): above it, the argument is reduced by atan(t) = π/4 + atan((t − 1)/(t + 1)).
const TAN_PI_8: f32 = 0.414_213_57;

/// atan(t) (rad) for 0 ≤ t ≤ 1: reduced to |u| ≤ tan(π/8), then the Taylor series to u¹⁵
/// (truncation below u¹⁷/17 < 2e-8); the coefficients are the f32 values of 1/(2k + 1), written
/// as the same literals in the WGSL.
pub fn atan_unit(t: f32) -> f32 {
    let mut u = t;
    let mut base = 0.0f32;
    if t > TAN_PI_8 {
        u = (t - 1.0) / (t + 1.0);
        base = FRAC_PI_4;
    }
    let u2 = u * u;
    let mut s = -0.066_666_67f32;
    s = s * u2 + 0.07692308;
    s = s * u2 - 0.09090909;
    s = s * u2 + 0.11111111;
    s = s * u2 - 0.14285715;
    s = s * u2 + 0.2;
    s = s * u2 - 0.33333334;
    s = s * u2 + 1.0;
    base + u * s
}

/// Angle of the vector (x, y) from the x axis, -π..π (rad), like `y.atan2(x)`; 0 at the origin.
pub fn atan2_k(y: f32, x: f32) -> f32 {
    let ax = x.abs();
    let ay = y.abs();
    let mx = ax.max(ay);
    let mn = ax.min(ay);
    let mut r = 0.0f32;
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
    r
}

/// acos(x) (rad) for -1 ≤ x ≤ 1, as atan2(√((1 − x)(1 + x)), x).
pub fn acos_k(x: f32) -> f32 {
    atan2_k(((1.0 - x) * (1.0 + x)).max(0.0).sqrt(), x)
}
