//! Corrections of the quasi-steady BEM for skewed and unsteady inflow: CPU twin of
//! `shaders/shared/unsteady.wgsl`.
//!
//! - Skewed wake (Pitt and Peters, in Glauert's form as AeroDyn uses it): the axial induction
//!   grows towards the downwind side of a yawed or tilted disk,
//!   a(r, ψ) = a (1 + K (r/R) tan(χ/2) cos ψ_dw), with the wake skew χ = (0.6 a + 1) γ for an
//!   inflow skew γ (Burton et al., Wind Energy Handbook) and ψ_dw the azimuth from the most
//!   downwind point of the disk.
//! - Dynamic wake (Øye; Snel and Schepers 1995; Hansen, Aerodynamics of Wind Turbines): the
//!   quasi-steady induced velocity W_qs passes two first-order filters,
//!   W_int + τ1 dW_int/dt = W_qs + k τ1 dW_qs/dt and W + τ2 dW/dt = W_int, with
//!   τ1 = 1.1 / (1 - 1.3 a) · R / V0 (a at most 0.5), τ2 = (0.39 - 0.26 (r/R)²) τ1, k = 0.6.
//!   The state is h = W_int - k W_qs, so that no derivative of W_qs is needed:
//!   dh/dt = ((1 - k) W_qs - h) / τ1 and W_int = h + k W_qs.
//! - Dynamic stall (Øye 1991, as in Hansen et al. 2004, Risø-R-1354): C_l = f C_l,inv +
//!   (1 - f) C_l,fs with the separation function lagging its static value,
//!   df/dt = (f_st - f) / τ, τ = 4 c / W. The polar rows carry f_st, C_l,fs and C_l,inv
//!   (`aero::stall`), and the lift is written C_l,st + (f - f_st)(C_l,inv - C_l,fs), which
//!   equals Øye's form wherever the rows satisfy the static identity and returns the
//!   interpolated static polar exactly when f = f_st.

use super::clampf;
use super::lanes::V;
use super::mathf::{atan2_v, sincos_v};
use super::types::{Params, PolarRow};

/// Largest wake skew angle the correction takes (rad): tan(χ/2) stays finite.
pub const CHI_MAX: f32 = 1.4;

/// Factor (-) on the axial induction `a` (-) of an element at radius fraction `rr` (-) whose
/// blade points along the in-plane unit vector `d`, for the wind `w` (m/s) and the shaft axis
/// `ex` (unit, downwind): the one-lane case of [`skew_factor_v`].
pub fn skew_factor(p: &Params, a: f32, w: [f32; 3], ex: [f32; 3], d: [f32; 3], rr: f32) -> f32 {
    let v = |x: f32| V([x]);
    skew_factor_v(
        p,
        v(a),
        [v(w[0]), v(w[1]), v(w[2])],
        ex,
        [v(d[0]), v(d[1]), v(d[2])],
        v(rr),
    )
    .0[0]
}

/// [`skew_factor`] in every lane (the CPU computes every element's factor eight at a time):
/// the same operations, the wind along the shaft axis returning 1 by selection.
#[inline(always)]
pub fn skew_factor_v<const L: usize>(
    p: &Params,
    a: V<L>,
    w: [V<L>; 3],
    ex: [f32; 3],
    d: [V<L>; 3],
    rr: V<L>,
) -> V<L> {
    let wx = w[0] * ex[0] + w[1] * ex[1] + w[2] * ex[2];
    let ip = [w[0] - wx * ex[0], w[1] - wx * ex[1], w[2] - wx * ex[2]];
    let mag = (ip[0] * ip[0] + ip[1] * ip[1] + ip[2] * ip[2]).sqrt();
    let gamma = atan2_v(mag, wx);
    let a_c = a.max(V::splat(0.0)).min(V::splat(0.5));
    let chi = ((0.6 * a_c + 1.0) * gamma)
        .max(V::splat(0.0))
        .min(V::splat(CHI_MAX));
    let cos_dw = (d[0] * ip[0] + d[1] * ip[1] + d[2] * ip[2]) / mag;
    let [sh, ch] = sincos_v(0.5 * chi);
    let f = 1.0 + p.skew_factor * rr * (sh / ch) * cos_dw;
    mag.lt(V::splat(1e-6)).select(V::splat(1.0), f)
}

/// Time constants τ1 and τ2 (s) of the dynamic-wake filters for quasi-steady axial induction
/// `a` (-) at radius fraction `rr` (-) in a mean wind `v0` (m/s, held at 1 or more).
pub fn wake_time_constants(p: &Params, a: f32, rr: f32, v0: f32) -> [f32; 2] {
    let tau1 = 1.1 / (1.0 - 1.3 * clampf(a, 0.0, 0.5)) * p.r_tip / v0.max(1.0);
    [tau1, (0.39 - 0.26 * rr * rr) * tau1]
}

/// Derivatives of the dynamic-wake states `y` = (h axial, h tangential, W axial,
/// W tangential) (m/s) for the quasi-steady induced velocity `wqs` (m/s).
pub fn wake_derivative(p: &Params, y: &[f32; 5], wqs: [f32; 2], tau: [f32; 2]) -> [f32; 4] {
    let k = p.dw_k;
    [
        ((1.0 - k) * wqs[0] - y[0]) / tau[0],
        ((1.0 - k) * wqs[1] - y[1]) / tau[0],
        (y[0] + k * wqs[0] - y[2]) / tau[1],
        (y[1] + k * wqs[1] - y[3]) / tau[1],
    ]
}

/// Dynamic lift coefficient (-) for the separation function `f` (-) from the interpolated
/// polar `row`.
pub fn dynamic_lift(row: &PolarRow, f: f32) -> f32 {
    row.cl + (f - row.f_st) * (row.cl_inv - row.cl_fs)
}

/// Rate of the separation function (1/s) towards `f_st` for chord `chord` (m) and relative
/// speed `w` (m/s, held at 1 or more).
pub fn stall_derivative(p: &Params, f: f32, f_st: f32, chord: f32, w: f32) -> f32 {
    (f_st - f) * w.max(1.0) / (p.ds_chords * chord)
}
