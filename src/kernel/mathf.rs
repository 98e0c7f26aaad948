//! Inverse trigonometric functions, sine, cosine and the exponential written out in f32
//! arithmetic: CPU twin of `shaders/shared/mathf.wgsl`. Each is written once over `L` lanes
//! (`lanes::V`, branches as selections) for the batched BEM solve; the scalar form is its one-lane
//! case, so both give the same bits.
//!
//! GPU built-ins of `atan2` and `acos` are approximations whose accuracy the APIs leave wide
//! (Vulkan allows 4096 ulp for `atan`); on lavapipe (Mesa 22.3.6) `atan2` was measured 3.1e-6 rad
//! and `acos` 1.6e-4 rad from the exact values (`cargo test --test gpu_math -- --nocapture`).
//! Built from `+ − × ÷` and `sqrt`, which are correctly rounded on both sides, the twins compute
//! the same values on every device (on lavapipe bit for bit, `tests/gpu_math.rs`), within 3e-7
//! rad of the exact function, about one f32 ulp of π (`tests/kernel_math.rs`).

use std::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use super::lanes::V;

/// tan(π/8): above it, the argument is reduced by atan(t) = π/4 + atan((t − 1)/(t + 1)).
const TAN_PI_8: f32 = 0.414_213_57;

/// atan(t) (rad) for 0 ≤ t ≤ 1 in every lane: reduced to |u| ≤ tan(π/8), then the Taylor series
/// to u¹⁵ (truncation below u¹⁷/17 < 2e-8); the coefficients are the f32 values of 1/(2k + 1),
/// written as the same literals in the WGSL's `atan_unit`.
#[inline(always)]
pub fn atan_unit_v<const L: usize>(t: V<L>) -> V<L> {
    let big = t.gt(V::splat(TAN_PI_8));
    let u = big.select((t - 1.0) / (t + 1.0), t);
    let base = big.select(V::splat(FRAC_PI_4), V::splat(0.0));
    let u2 = u * u;
    let mut s = V::splat(-0.066_666_67f32);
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
    atan2_v(V([y]), V([x])).0[0]
}

/// [`atan2_k`] in every lane.
#[inline(always)]
pub fn atan2_v<const L: usize>(y: V<L>, x: V<L>) -> V<L> {
    let zero = V::splat(0.0);
    let ax = x.abs();
    let ay = y.abs();
    let mx = ax.max(ay);
    let mn = ax.min(ay);
    let mut r = mx.gt(zero).select(atan_unit_v(mn / mx), zero);
    r = ay.gt(ax).select(FRAC_PI_2 - r, r);
    r = x.lt(zero).select(PI - r, r);
    y.lt(zero).select(-r, r)
}

/// acos(x) (rad) for -1 ≤ x ≤ 1, as atan2(√((1 − x)(1 + x)), x).
pub fn acos_k(x: f32) -> f32 {
    acos_v(V([x])).0[0]
}

/// [`acos_k`] in every lane.
#[inline(always)]
pub fn acos_v<const L: usize>(x: V<L>) -> V<L> {
    atan2_v(((1.0 - x) * (1.0 + x)).max(V::splat(0.0)).sqrt(), x)
}

/// π/2 in three parts for the argument reduction of [`sincos_k`]: the first two have few
/// enough bits that j · part is exact for the small quadrant counts j of the kernels.
const PIO2_HI: f32 = 1.570_312_5;
/// Second part of π/2.
const PIO2_MID: f32 = 4.837_513e-4;
/// Third part of π/2.
const PIO2_LO: f32 = 7.549_79e-8;

/// `[sin x, cos x]` for |x| up to a few π: x reduced by the nearest multiple j of π/2 (Cody
/// and Waite), then the minimax polynomials of Cephes' `sinf` and `cosf` on |r| ≤ π/4, and
/// the quadrant j mod 4. Within 2e-7 of the exact values on -π..π (`tests/kernel_math.rs`).
pub fn sincos_k(x: f32) -> [f32; 2] {
    let [s, c] = sincos_v(V([x]));
    [s.0[0], c.0[0]]
}

/// [`sincos_k`] in every lane.
#[inline(always)]
pub fn sincos_v<const L: usize>(x: V<L>) -> [V<L>; 2] {
    let j = (x * std::f32::consts::FRAC_2_PI + 0.5).floor();
    let r = ((x - j * PIO2_HI) - j * PIO2_MID) - j * PIO2_LO;
    let z = r * r;
    let s = ((-1.951_529_6e-4 * z + 8.332_161e-3) * z - 0.166_666_55) * z * r + r;
    let c = ((2.443_315_7e-5 * z - 1.388_731_6e-3) * z + 4.166_664_6e-2) * z * z - 0.5 * z + 1.0;
    // j mod 4 from the mantissa of j + 1.5·2²³ (an integer there, ulp 1): the bits of
    // `(j as i32) & 3` without a conversion that would not vectorize.
    let q = (j + SHIFTER).map(|v| (v.to_bits() & 3) as f32);
    let is = |k: f32| q.test(V::splat(k), |a, b| a == b);
    let mut sin = s;
    let mut cos = c;
    sin = is(1.0).select(c, sin);
    cos = is(1.0).select(-s, cos);
    sin = is(2.0).select(-s, sin);
    cos = is(2.0).select(-c, cos);
    sin = is(3.0).select(-c, sin);
    cos = is(3.0).select(s, cos);
    [sin, cos]
}

/// ln 2 in two parts for [`exp_k`] (Cephes' split).
const LN2_HI: f32 = 0.693_359_4;
/// Second part of ln 2.
const LN2_LO: f32 = -2.121_944_4e-4;

/// e^x for -87 ≤ x ≤ 88 (clamped there): x = n ln 2 + r with |r| ≤ ½ ln 2, Cephes' `expf`
/// polynomial for e^r, and 2^n built in the exponent bits. Within 2 ulp of the exact value
/// (`tests/kernel_math.rs`).
pub fn exp_k(x: f32) -> f32 {
    exp_v(V([x])).0[0]
}

/// [`exp_k`] in every lane.
#[inline(always)]
pub fn exp_v<const L: usize>(x_in: V<L>) -> V<L> {
    let x = x_in.max(V::splat(-87.0)).min(V::splat(88.0));
    let n = (x * std::f32::consts::LOG2_E + 0.5).floor();
    let r = (x - n * LN2_HI) - n * LN2_LO;
    let z = r * r;
    let mut p = V::splat(1.987_569_1e-4f32);
    p = p * r + 1.398_2e-3;
    p = p * r + 8.333_452e-3;
    p = p * r + 4.166_579_6e-2;
    p = p * r + 0.166_666_65;
    p = p * r + 0.5;
    let e = p * z + r + 1.0;
    // 2ⁿ from the mantissa of n + 1.5·2²³, which holds 2²² + n.
    e * (n + SHIFTER)
        .map(|v| f32::from_bits(((v.to_bits() & 0x7f_ffff).wrapping_sub(0x40_0000 - 127)) << 23))
}

/// 1.5·2²³: a float of magnitude below 2²² added to it is rounded to an integer held in the
/// low mantissa bits (offset by 2²²).
const SHIFTER: f32 = 12_582_912.0;
