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
//! - Beddoes–Leishman equilibrium ([`ua_equilibrium`]): the lift and drag that AeroDyn's
//!   unsteady aerodynamics (UA_Mod 3, Minnema/Pierce, with its f-lookup) settles to in steady
//!   flow. They differ from the static polar wherever the polar's normal force lies above the
//!   attached-flow line of the airfoil's `C_nalpha` and `alpha0` (the model clips the
//!   separation function at 1 there). The loads then take this lift and drag, and Øye's lag
//!   adds its dynamic part on top, (f - f_st)(C_l,inv - C_l,fs).

use super::clampf;
use super::lanes::V;
use super::mathf::{atan2_v, sincos_k, sincos_v};
use super::types::{AERO_STATES, Element, Params, PolarRow};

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
pub fn wake_derivative(
    p: &Params,
    y: &[f32; AERO_STATES],
    wqs: [f32; 2],
    tau: [f32; 2],
) -> [f32; 4] {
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
    row.cl + stall_lift(row, f)
}

/// Dynamic part of the lift coefficient (-), (f - f_st)(C_l,inv - C_l,fs), for the separation
/// function `f` (-): what Øye's lag adds to the equilibrium lift.
pub fn stall_lift(row: &PolarRow, f: f32) -> f32 {
    (f - row.f_st) * (row.cl_inv - row.cl_fs)
}

/// Largest Mach number of the compressibility factor of [`ua_equilibrium`] (-): keeps
/// 1/√(1 - M²) finite; AeroDyn stops a run at M ≥ 1.
pub const UA_MACH_MAX: f32 = 0.95;
/// Angle of attack from which [`ua_equilibrium`] blends back to the static polar (rad),
/// 40°: AeroDyn's default `UACutout` of 45° less its 5° blend.
pub const UA_BLEND_FROM: f32 = 0.698_131_7;
/// Angle of attack from which only the static polar holds (rad), AeroDyn's default
/// `UACutout`, 45°.
pub const UA_CUTOUT: f32 = std::f32::consts::FRAC_PI_4;
/// Relative speed below which only the static polar holds (m/s), AeroDyn's `UA_u_min`.
pub const UA_U_MIN: f32 = 0.01;
/// Relative speed above which the model holds fully (m/s); between [`UA_U_MIN`] and this
/// it blends as AeroDyn's does.
pub const UA_U_FULL: f32 = 1.0;
/// Offset of Gonzalez's chordwise separation function (-): AeroDyn's `Gonzalez_factor`.
pub const UA_FC_OFFSET: f32 = 0.2;

/// 0 at `x <= lo`, 1 at `x >= hi`, and ½(1 - cos(π (x - lo)/(hi - lo))) between (-).
fn blend_cosine(x: f32, lo: f32, hi: f32) -> f32 {
    if x >= hi {
        1.0
    } else if x <= lo {
        0.0
    } else {
        0.5 * (1.0 - sincos_k((x - lo) / (hi - lo) * std::f32::consts::PI)[1])
    }
}

/// Weight (-) of AeroDyn's unsteady aerodynamics against the static polar at the angle of
/// attack `alpha` (rad) and relative speed `w` (m/s): 1, but for cosine blends to 0 from
/// |α| = 40° to 45° ([`UA_BLEND_FROM`], [`UA_CUTOUT`]) and below 1 m/s ([`UA_U_FULL`]).
pub fn ua_weight(alpha: f32, w: f32) -> f32 {
    (1.0 - blend_cosine(alpha.abs(), UA_BLEND_FROM, UA_CUTOUT))
        * blend_cosine(w.abs(), UA_U_MIN, UA_U_FULL)
}

/// Lift and drag coefficients `[C_l, C_d]` (-) of the Beddoes–Leishman model in equilibrium,
/// as AeroDyn's UA_Mod 3 (Minnema/Pierce, `FLookup` true) settles in steady flow, for the
/// static polar `row` interpolated at the angle of attack `row.alpha` (rad, -π..π) and the
/// relative speed `w` (m/s), with the element's coefficients `ua_alpha0`, `ua_cn_alpha` and
/// `ua_cd0` (Leishman and Beddoes 1989; Pierce 1996; Damiani and Hayman 2019, NREL/TP-5000-73248).
///
/// - Static normal and chordwise force about the zero-lift drag:
///   C_n = C_l cos α + (C_d - C_d0) sin α, C_c = C_l sin α - (C_d - C_d0) cos α.
/// - Attached-flow line with Prandtl–Glauert's factor: C_n,pot = C_nα / √(1 - M²) (α - α0),
///   M = w / a (at most [`UA_MACH_MAX`]), α - α0 taken within ±π.
/// - Separation function f = min(1, (2 √r - 1)²), r = max(0, C_n / C_n,pot). In equilibrium
///   the model's normal force is f C_n,pot + (1 - f) C_n,fs with C_n,fs chosen to return C_n:
///   the static C_n where f < 1, the line C_n,pot where f = 1 (r ≥ 1, or r = 0). Between the
///   file's α0 and the polar's own zero lift (r < 0) that puts a jump into C_l, as in
///   AeroDyn v5.0.0 (`Get_f_from_Lookup`, docs/validation.md).
/// - Chordwise: C_c,pot = C_n,pot tan α, f_c = min(1.44, (C_c / C_c,pot + 0.2)²) (1.44
///   where C_c,pot = 0), and C_c = C_c,pot (√f_c - 0.2): the static C_c where
///   0 ≤ C_c / C_c,pot + 0.2 < 1.2, the line C_c,pot beyond.
/// - C_l = C_n cos α + C_c sin α and C_d = C_n sin α - C_c cos α + C_d0, blended towards the
///   static polar by cosine weights from |α| = 40° to 45° and below 1 m/s, as AeroDyn does.
///
/// Both selections are made without the square roots, and the lift and drag are written as
/// the static ones plus the changes, so that the static polar comes back unrounded where the
/// model returns it.
///
/// Not modelled: the vortex lift that AeroDyn adds once the lagged normal force passes
/// `Cn1` (up to 0.042 in C_l on the NREL 5-MW's innermost DU 40 node in steady wind,
/// `tests/aerodyn_elements.rs`). Where `ua_cn_alpha` is 0 the static polar is returned.
pub fn ua_equilibrium(p: &Params, el: &Element, row: &PolarRow, w: f32) -> [f32; 2] {
    let alpha = row.alpha;
    let weight = ua_weight(alpha, w);
    if el.ua_cn_alpha == 0.0 || weight == 0.0 {
        return [row.cl, row.cd];
    }
    let [sa, ca] = sincos_k(alpha);
    let cd0 = el.ua_cd0;
    let cn = row.cl * ca + (row.cd - cd0) * sa;
    let cc = row.cl * sa - (row.cd - cd0) * ca;
    let mach = (w / p.sound_speed).min(UA_MACH_MAX);
    let mut ae = alpha - el.ua_alpha0;
    if ae > std::f32::consts::PI {
        ae -= 2.0 * std::f32::consts::PI;
    }
    if ae < -std::f32::consts::PI {
        ae += 2.0 * std::f32::consts::PI;
    }
    let cn_pot = el.ua_cn_alpha / (1.0 - mach * mach).sqrt() * ae;
    // f = min(1, (2√r - 1)²) with r = max(0, C_n / C_n,pot) is 1 exactly where r ≥ 1 or
    // r = 0: there the model returns the line, elsewhere the static C_n. Compared without the
    // division and the root.
    let saturated = cn * cn_pot <= 0.0 || cn.abs() >= cn_pot.abs();
    let cn_ua = if saturated { cn_pot } else { cn };
    // √f_c - 0.2 = min(|g|, 1.2) - 0.2 with g = C_c / C_c,pot + 0.2: the static C_c where
    // g lies in 0..1.2, the line C_c,pot above, -C_c - 0.4 C_c,pot below 0.
    let cc_pot = cn_pot * sa / ca;
    let cc_ua = if cc_pot.abs() > 1e-9 {
        let g = cc / cc_pot + UA_FC_OFFSET;
        if g >= 1.0 + UA_FC_OFFSET || g <= -(1.0 + UA_FC_OFFSET) {
            cc_pot
        } else if g >= 0.0 {
            cc
        } else {
            -cc - 2.0 * UA_FC_OFFSET * cc_pot
        }
    } else {
        cc_pot
    };
    // C_l = C_n cos α + C_c sin α and C_d = C_n sin α - C_c cos α + C_d0, written as the
    // static C_l and C_d plus the model's changes of C_n and C_c (the same sums: the static
    // pair satisfies them), so that the static polar returns unrounded where it holds.
    let (dn, dc) = (cn_ua - cn, cc_ua - cc);
    [
        row.cl + weight * (dn * ca + dc * sa),
        row.cd + weight * (dn * sa - dc * ca),
    ]
}

/// Rate of the separation function (1/s) towards `f_st` for chord `chord` (m) and relative
/// speed `w` (m/s, held at 1 or more).
pub fn stall_derivative(p: &Params, f: f32, f_st: f32, chord: f32, w: f32) -> f32 {
    (f_st - f) * w.max(1.0) / (p.ds_chords * chord)
}
