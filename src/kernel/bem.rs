//! Blade-element momentum theory for one element: CPU twin of `shaders/shared/bem.wgsl`.
//!
//! The inflow angle φ is the single unknown (Ning 2014, "A simple solution method for the
//! blade element momentum equations with guaranteed convergence", Wind Energy 17):
//! axial and tangential induction follow from φ in closed form, with Prandtl tip and hub
//! loss and Buhl's high-induction correction, and one residual R(φ) is bracketed and solved.
//! A cold solve bisects, then takes Illinois steps; a solve warm-started from the element's
//! previous angle (its hint) takes Illinois steps at once in a narrow bracket around it. Either
//! stops at a step below [`BEM_TOL`] or after [`BEM_ITERATIONS`]. Read this file next to the WGSL: same names, same order of operations. The CPU
//! solves `L` elements at once in lanes (`lanes::V`, branches as selections, [`solve_batch`]);
//! the one-lane case is the scalar function the shader twins.

#![allow(
    clippy::needless_range_loop,
    reason = "lane loops are what the compiler vectorizes"
)]

use super::lanes::{M, V};
use super::mathf::{acos_v, exp_v, sincos_v};
use super::polar_index::PolarIndex;
use super::types::{
    AERO_NO_AXIAL_DRAG, AERO_NO_TANGENTIAL_DRAG, BEM_BISECTIONS, BEM_ITERATIONS, BEM_TOL,
    BEM_WARM_RAD, Element, POLAR_SEARCH_STEPS, Params, PolarRow,
};

use std::f32::consts::PI;

/// Bound on the tangential induction factor |a'| (-). WGSL twin: `AP_MAX`.
pub const AP_MAX: f32 = 1.0;

/// Smallest axial induction factor a of the loads (-). WGSL twin: `A_MIN`. Momentum
/// theory's a = k/(1+k) runs to -∞ as k nears -1 (a strongly negative normal force at φ near
/// 90°: a feathered rotor turning slowly), and the relative velocity V(1 - a) with it;
/// AeroDyn bounds a to -1..1.5 (`BEMT_MinInduction`, `BEMT_MaxInduction`) after its solve,
/// and so does gale, once the root is found. The residual keeps the unbounded a, so the root is
/// the same.
pub const A_MIN: f32 = -1.0;
/// Largest axial induction factor a of the loads (-). WGSL twin: `A_MAX`.
pub const A_MAX: f32 = 1.5;

/// Smallest |sin φ| and bracket offset from 0 and π/2 (rad): keeps the loss factor and the
/// induction factors finite at the ends of the brackets.
pub const PHI_EPS: f32 = 1e-4;
/// Smallest tangential speed used in the residual (m/s), so that a parked rotor stays finite.
pub const VY_MIN: f32 = 1e-3;

/// The rotor's constants of an element solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BemRotor {
    /// Half the number of blades, B/2 (-), of Prandtl's loss factors.
    pub half_b: f32,
    /// Tip radius (m).
    pub r_tip: f32,
    /// Hub radius (m).
    pub r_hub: f32,
    /// Air density (kg/m³).
    pub rho: f32,
    /// 1 where the axial induction takes the drag's share of the normal force, 0 where it
    /// takes the lift's alone (AeroDyn's `AIDrag`) (-).
    pub axial_drag: f32,
    /// 1 where the tangential induction takes the drag's share of the tangential force, 0
    /// where the lift's alone (AeroDyn's `TIDrag`) (-).
    pub tangential_drag: f32,
}

impl BemRotor {
    /// The constants of the model's parameters: drag in either induction unless
    /// [`AERO_NO_AXIAL_DRAG`] or [`AERO_NO_TANGENTIAL_DRAG`] is set.
    pub fn of(p: &Params) -> Self {
        let on = |bit: u32| if p.aero_flags & bit != 0 { 0.0 } else { 1.0 };
        BemRotor {
            half_b: 0.5 * p.n_blades as f32,
            r_tip: p.r_tip,
            r_hub: p.r_hub,
            rho: p.rho,
            axial_drag: on(AERO_NO_AXIAL_DRAG),
            tangential_drag: on(AERO_NO_TANGENTIAL_DRAG),
        }
    }
}

/// Distance of a node from the tip or hub radius within which it is an end node (m): its
/// Prandtl loss factor is zero. WGSL twin: `END_NODE_M`. Matches the turbine reader's
/// `END_NODE_M` (1e-4 m), with room for the radius's rounding to f32.
pub const END_NODE_M: f32 = 2e-4;

/// Whether an element at radius `r` (m) lies on the tip or the hub radius (within
/// [`END_NODE_M`]), where Prandtl's tip or hub loss factor is zero. AeroDyn 15 gives such a
/// node a = 1, a' = 0 and an inflow angle of 0 without a solve, and computes its loads from
/// the in-plane speed at the angle of attack −θ; so does [`solve_element`]. WGSL twin:
/// `is_end_node`.
#[inline(always)]
pub fn is_end_node(r: f32, r_tip: f32, r_hub: f32) -> bool {
    r >= r_tip - END_NODE_M || r <= r_hub + END_NODE_M
}

/// Where an angle of attack falls in a polar: the bracketing rows and the fraction between.
#[derive(Clone, Copy, Debug, Default)]
pub struct PolarCell {
    /// Index of the lower row in the polar table (-).
    pub lo: usize,
    /// Index of the upper row (-).
    pub hi: usize,
    /// Fraction from the lower to the upper row, 0..1 (-).
    pub t: f32,
}

/// Locates `alpha` (rad), wrapped into -π..π, in rows `start..start + len` by a fixed-step
/// binary search: the one-lane case of [`polar_cell_v`].
pub fn polar_cell(polars: &[PolarRow], start: u32, len: u32, alpha: f32) -> PolarCell {
    let c = polar_cell_v::<1, false>(polars, None, &[start], &[len], V([alpha]));
    PolarCell {
        lo: c.lo[0] as usize,
        hi: c.hi[0] as usize,
        t: c.t.0[0],
    }
}

/// Every column of a polar at `alpha` (rad), linearly interpolated (the angle column is
/// `alpha` wrapped as the lookup wraps it).
pub fn polar_row(polars: &[PolarRow], start: u32, len: u32, alpha: f32) -> PolarRow {
    polar_row_in(polars, None, start, len, alpha)
}

/// [`polar_row`], the cell found through `index` where one is given (the same cell).
pub fn polar_row_in(
    polars: &[PolarRow],
    index: Option<&PolarIndex>,
    start: u32,
    len: u32,
    alpha: f32,
) -> PolarRow {
    polar_rows_v::<1>(polars, index, &[start], &[len], V([alpha]))[0]
}

/// [`polar_row_in`] in every lane, each lane in its own polar (`start`, `len`).
pub fn polar_rows_v<const L: usize>(
    polars: &[PolarRow],
    index: Option<&PolarIndex>,
    start: &[u32; L],
    len: &[u32; L],
    alpha: V<L>,
) -> [PolarRow; L] {
    let c = polar_cell_v::<L, false>(polars, index, start, len, alpha);
    std::array::from_fn(|l| {
        let r0 = polars[c.lo[l] as usize];
        let r1 = polars[c.hi[l] as usize];
        let t = c.t.0[l];
        PolarRow {
            alpha: r0.alpha + t * (r1.alpha - r0.alpha),
            cl: r0.cl + t * (r1.cl - r0.cl),
            cd: r0.cd + t * (r1.cd - r0.cd),
            cm: r0.cm + t * (r1.cm - r0.cm),
            f_st: r0.f_st + t * (r1.f_st - r0.f_st),
            cl_fs: r0.cl_fs + t * (r1.cl_fs - r0.cl_fs),
            cl_inv: r0.cl_inv + t * (r1.cl_inv - r0.cl_inv),
            pad0: 0.0,
        }
    })
}

/// Prandtl tip and hub loss factor F (-), floored at 1e-6, in every lane.
#[inline(always)]
fn prandtl_v<const L: usize>(half_b: f32, r: V<L>, r_tip: f32, r_hub: f32, sphi_abs: V<L>) -> V<L> {
    let ftip = half_b * (r_tip - r) / (r * sphi_abs);
    let fhub = half_b * (r - r_hub) / (r_hub * sphi_abs);
    let f = loss_factor_skip(ftip) * loss_factor_skip(fhub);
    f.max(V::splat(1e-6))
}

/// [`loss_factor_v`], without its `exp` and `acos` where every lane is saturated (beyond
/// [`LOSS_SATURATED`]; a NaN lane counts as not saturated): the same bits, as the selection
/// would give the saturated value in every lane.
#[inline(always)]
fn loss_factor_skip<const L: usize>(f: V<L>) -> V<L> {
    let needed = f.test(V::splat(LOSS_SATURATED), |x, s| x <= s || x.is_nan());
    if needed.any() {
        loss_factor_v(f)
    } else {
        (2.0 / PI) * V::splat(std::f32::consts::FRAC_PI_2)
    }
}

/// Loss exponent beyond which (2/π) acos(e^-f) is (2/π)·(π/2) in f32 exactly: e^-17 = 4.1e-8 is
/// below half an ulp of π/2 (6.0e-8), so `acos_k` returns π/2 to the bit. The shader skips
/// `exp` and `acos_k` there, which changes no result.
pub const LOSS_SATURATED: f32 = 17.0;

/// One Prandtl loss factor (2/π) acos(e^-f) (-) in every lane.
#[inline(always)]
fn loss_factor_v<const L: usize>(f: V<L>) -> V<L> {
    let a = f
        .gt(V::splat(LOSS_SATURATED))
        .select(V::splat(std::f32::consts::FRAC_PI_2), acos_v(exp_v(-f)));
    (2.0 / PI) * a
}

/// Everything the residual at one inflow angle yields.
#[derive(Clone, Copy, Debug, Default)]
pub struct Induction {
    /// Residual R(φ) (-): zero at the BEM solution.
    pub residual: f32,
    /// Axial induction factor a (-).
    pub a: f32,
    /// Tangential induction factor a' (-).
    pub ap: f32,
    /// Normal-force coefficient, out of the rotor plane (-).
    pub cn: f32,
    /// Tangential-force coefficient, in the rotor plane (-).
    pub ct: f32,
}

/// Fixed inputs of one element solve.
#[derive(Clone, Copy, Debug, Default)]
pub struct ElementInflow {
    /// Axial inflow speed at the element, normal to the rotor plane (m/s).
    pub vx: f32,
    /// Tangential inflow speed, Ω·r plus any in-plane wind (m/s).
    pub vy: f32,
    /// Twist plus pitch (rad).
    pub theta: f32,
    /// Inflow angle of this element's previous solve (rad), where this one starts looking;
    /// outside (0, π/2), e.g. [`NO_HINT`](super::types::NO_HINT) or NaN, for a cold start over Ning's brackets.
    pub hint: f32,
}

/// Residual of Ning (2014), eq. 19 (momentum and empirical region, φ > 0) or eq. 20
/// (propeller-brake region, φ < 0), with the induction factors of eq. 14–18 and Buhl's
/// correction for k > 2/3 (rearranged to stay accurate in f32, see below).
pub fn induction(
    el: &Element,
    polars: &[PolarRow],
    rotor: &BemRotor,
    inflow: &ElementInflow,
    phi: f32,
) -> Induction {
    let e = ElementLanes::<1>::one(el, inflow);
    induction_v::<1, false>(polars, None, rotor, &e, V([phi])).lane(0)
}

/// The residual and its by-products in every lane of `e` at the angles `phi`: [`induction`]
/// with every branch of its formulas computed and the right one selected, the same values.
#[inline(always)]
fn induction_v<const L: usize, const G: bool>(
    polars: &[PolarRow],
    index: Option<&PolarIndex>,
    rotor: &BemRotor,
    e: &ElementLanes<L>,
    phi: V<L>,
) -> InductionV<L> {
    let zero = V::splat(0.0);
    let [sphi, cphi] = sincos_v(phi);
    let [cl, cd] =
        polar_lookup_v::<L, G>(polars, index, &e.polar_start, &e.polar_len, phi - e.theta);
    let cn = cl * cphi + cd * sphi;
    let ct = cl * sphi - cd * cphi;
    // The induction's force coefficients: with drag, or lift alone (AeroDyn's AIDrag and
    // TIDrag false); the returned cn and ct, the loads', keep the drag.
    let cn_i = cl * cphi + rotor.axial_drag * cd * sphi;
    let ct_i = cl * sphi - rotor.tangential_drag * cd * cphi;
    let sphi_abs = sphi.abs().max(V::splat(PHI_EPS));
    let f = prandtl_v(rotor.half_b, e.r, rotor.r_tip, rotor.r_hub, sphi_abs);
    let k = e.sigma_p * cn_i / (4.0 * f * sphi * sphi);
    let kp = e.sigma_p * ct_i / (4.0 * f * sphi * cphi);
    let g1 = 2.0 * f * k - (10.0 / 9.0 - f);
    let g2 = (2.0 * f * k - f * (4.0 / 3.0 - f)).max(zero);
    let g3 = 2.0 * f * k - (25.0 / 9.0 - 2.0 * f);
    // (g1 - √g2)/g3 is 0/0 where g3 → 0 and loses every digit of f32 near it; multiplied
    // through by (g1 + √g2) it is (2Fk - 4/9)/(g1 + √g2), exact and well conditioned wherever
    // g1 ≥ 0 (and g3 = 0 implies g1 = 5/3 - F > 0).
    let buhl = g1.ge(zero).select(
        (2.0 * f * k - 4.0 / 9.0) / (g1 + g2.sqrt()),
        (g1 - g2.sqrt()) / g3,
    );
    let a_pos = k.le(V::splat(2.0 / 3.0)).select(k / (1.0 + k), buhl);
    let a_neg = k.gt(V::splat(1.0)).select(k / (k - 1.0), zero);
    let positive = phi.gt(zero);
    let a = positive.select(a_pos, a_neg);
    let lambda_r = e.vy.max(V::splat(VY_MIN)) / e.vx;
    let tangential = cphi / lambda_r * (1.0 - kp);
    let residual = positive.select(sphi / (1.0 - a) - tangential, sphi * (1.0 - k) - tangential);
    InductionV {
        residual,
        a,
        // Momentum theory gives no meaningful tangential induction where φ nears 0 or 90°
        // (kp → 1): turbulent in-plane wind can bring an element there. |a'| ≤ AP_MAX keeps
        // the relative velocity bounded; the steady BEM, Cp/Ct and operating-point tests pass
        // with it as they did without.
        ap: (kp / (1.0 - kp))
            .max(V::splat(-AP_MAX))
            .min(V::splat(AP_MAX)),
        cn,
        ct,
    }
}

/// [`PolarCell`] in every lane: the rows (at most the last of the table) and the fraction.
struct PolarCellV<const L: usize> {
    lo: [u32; L],
    hi: [u32; L],
    t: V<L>,
}

/// [`polar_cell`] in every lane: `alpha` (rad) wrapped into -π..π, then the cell found with
/// the lanes innermost, each step reading every lane's candidate row and keeping or dropping
/// it by selection, so that the lanes search in lockstep: by the fixed-step binary search (the
/// shader's), or from the row of the angle's bin in `index` (the same cell, in fewer steps).
#[inline(always)]
fn polar_cell_v<const L: usize, const G: bool>(
    polars: &[PolarRow],
    index: Option<&PolarIndex>,
    start: &[u32; L],
    len: &[u32; L],
    alpha_in: V<L>,
) -> PolarCellV<L> {
    let mut alpha = alpha_in;
    alpha = alpha.gt(V::splat(PI)).select(alpha - 2.0 * PI, alpha);
    alpha = alpha.lt(V::splat(-PI)).select(alpha + 2.0 * PI, alpha);
    let last = polars.len().saturating_sub(1) as u32;
    let mut lo = [0u32; L];
    let mut hi = [0u32; L];
    if let Some(ix) = index {
        for l in 0..L {
            lo[l] = ix.first_row(start[l], ix.bin(alpha.0[l]));
        }
        for _ in 0..ix.steps() {
            let mut at = [0u32; L];
            for l in 0..L {
                at[l] = (start[l] + lo[l] + 1).min(last);
            }
            let row_alpha = gather::<L, G>(polars, &at, 0);
            for l in 0..L {
                if lo[l] + 2 < len[l] && row_alpha[l] <= alpha.0[l] {
                    lo[l] += 1;
                }
            }
        }
        for l in 0..L {
            hi[l] = lo[l] + 1;
        }
    } else {
        for l in 0..L {
            hi[l] = len[l] - 1;
        }
        for _ in 0..POLAR_SEARCH_STEPS {
            let mut mid = [0u32; L];
            let mut at = [0u32; L];
            for l in 0..L {
                mid[l] = (lo[l] + hi[l]) / 2;
                at[l] = (start[l] + mid[l]).min(last);
            }
            let row_alpha = gather::<L, G>(polars, &at, 0);
            for l in 0..L {
                let active = hi[l] - lo[l] > 1;
                let below = row_alpha[l] <= alpha.0[l];
                if active && below {
                    lo[l] = mid[l];
                }
                if active && !below {
                    hi[l] = mid[l];
                }
            }
        }
    }
    for l in 0..L {
        lo[l] = (start[l] + lo[l]).min(last);
        hi[l] = (start[l] + hi[l]).min(last);
    }
    let a0 = V(gather::<L, G>(polars, &lo, 0));
    let a1 = V(gather::<L, G>(polars, &hi, 0));
    let t = ((alpha - a0) / (a1 - a0))
        .max(V::splat(0.0))
        .min(V::splat(1.0));
    PolarCellV { lo, hi, t }
}

/// Lift and drag of a polar at `alpha` (rad), linearly interpolated, in every lane:
/// `[cl, cd]`.
#[inline(always)]
fn polar_lookup_v<const L: usize, const G: bool>(
    polars: &[PolarRow],
    index: Option<&PolarIndex>,
    start: &[u32; L],
    len: &[u32; L],
    alpha: V<L>,
) -> [V<L>; 2] {
    let c = polar_cell_v::<L, G>(polars, index, start, len, alpha);
    let field = |at: &[u32; L], f: usize| V(gather::<L, G>(polars, at, f));
    let (cl0, cl1) = (field(&c.lo, 1), field(&c.hi, 1));
    let (cd0, cd1) = (field(&c.lo, 2), field(&c.hi, 2));
    [cl0 + c.t * (cl1 - cl0), cd0 + c.t * (cd1 - cd0)]
}

/// Column `field` (0 angle, 1 lift, 2 drag) of the polar rows `at` (each at most the last
/// row). With `G` (set only in code compiled for AVX2, with eight lanes) one AVX2 gather.
#[inline(always)]
fn gather<const L: usize, const G: bool>(
    polars: &[PolarRow],
    at: &[u32; L],
    field: usize,
) -> [f32; L] {
    let mut out = [0.0f32; L];
    #[cfg(target_arch = "x86_64")]
    if G && L == 8 {
        use std::arch::x86_64::{
            __m256, __m256i, _mm256_i32gather_ps, _mm256_loadu_si256, _mm256_storeu_ps,
        };
        const ROW: u32 = (std::mem::size_of::<PolarRow>() / 4) as u32;
        let mut idx = [0u32; L];
        for l in 0..L {
            idx[l] = at[l] * ROW + field as u32;
        }
        // SAFETY: `G` is only set inside `solve_batch_avx2`, compiled for AVX2 and called
        // where the CPU has it; every index is a row at most the last times the row length
        // plus a column below it, inside `polars`; the arrays hold eight 32-bit lanes.
        unsafe {
            let v: __m256 = _mm256_i32gather_ps::<4>(
                polars.as_ptr() as *const f32,
                _mm256_loadu_si256(idx.as_ptr() as *const __m256i),
            );
            _mm256_storeu_ps(out.as_mut_ptr(), v);
        }
        return out;
    }
    for l in 0..L {
        let r = polars[at[l] as usize];
        out[l] = [r.alpha, r.cl, r.cd][field];
    }
    out
}

/// Lanes of the CPU's batched element solve ([`solve_batch`]): eight f32 lanes fill one AVX2
/// register.
pub const LANES: usize = 8;

/// The elements and inflows of `L` lanes of a batched solve, one element per lane.
#[derive(Clone, Copy, Debug)]
pub struct ElementLanes<const L: usize> {
    /// Radius (m).
    pub r: V<L>,
    /// Local solidity (-).
    pub sigma_p: V<L>,
    /// Chord (m).
    pub chord: V<L>,
    /// First polar row (-).
    pub polar_start: [u32; L],
    /// Polar rows (-).
    pub polar_len: [u32; L],
    /// Axial inflow speed (m/s).
    pub vx: V<L>,
    /// Tangential inflow speed (m/s).
    pub vy: V<L>,
    /// Twist plus pitch (rad).
    pub theta: V<L>,
    /// Inflow angle of the previous solve (rad); outside (0, π/2) for none.
    pub hint: V<L>,
}

impl<const L: usize> ElementLanes<L> {
    /// Every lane holding element `el` with inflow `inflow`.
    pub fn one(el: &Element, inflow: &ElementInflow) -> Self {
        ElementLanes {
            r: V::splat(el.r),
            sigma_p: V::splat(el.sigma_p),
            chord: V::splat(el.chord),
            polar_start: [el.polar_start; L],
            polar_len: [el.polar_len; L],
            vx: V::splat(inflow.vx),
            vy: V::splat(inflow.vy),
            theta: V::splat(inflow.theta),
            hint: V::splat(inflow.hint),
        }
    }

    /// Puts element `el` with inflow `inflow` in lane `l`.
    pub fn set(&mut self, l: usize, el: &Element, inflow: &ElementInflow) {
        self.r.0[l] = el.r;
        self.sigma_p.0[l] = el.sigma_p;
        self.chord.0[l] = el.chord;
        self.polar_start[l] = el.polar_start;
        self.polar_len[l] = el.polar_len;
        self.vx.0[l] = inflow.vx;
        self.vy.0[l] = inflow.vy;
        self.theta.0[l] = inflow.theta;
        self.hint.0[l] = inflow.hint;
    }
}

/// [`Induction`] in every lane.
#[derive(Clone, Copy, Debug)]
struct InductionV<const L: usize> {
    residual: V<L>,
    a: V<L>,
    ap: V<L>,
    cn: V<L>,
    ct: V<L>,
}

impl<const L: usize> InductionV<L> {
    /// Lane `l`.
    fn lane(&self, l: usize) -> Induction {
        Induction {
            residual: self.residual.0[l],
            a: self.a.0[l],
            ap: self.ap.0[l],
            cn: self.cn.0[l],
            ct: self.ct.0[l],
        }
    }

    /// Lanes where `m` holds from `a`, the others from `b`.
    #[inline(always)]
    fn select(m: M<L>, a: &Self, b: &Self) -> Self {
        InductionV {
            residual: m.select(a.residual, b.residual),
            a: m.select(a.a, b.a),
            ap: m.select(a.ap, b.ap),
            cn: m.select(a.cn, b.cn),
            ct: m.select(a.ct, b.ct),
        }
    }
}

/// Converged state of one element.
#[derive(Clone, Copy, Debug, Default)]
pub struct ElementSolution {
    /// Inflow angle φ (rad).
    pub phi: f32,
    /// Induction and force coefficients at φ.
    pub ind: Induction,
    /// Normal force per unit length, out of plane, positive downwind (N/m).
    pub f_n: f32,
    /// Tangential force per unit length, in plane, positive driving the rotor (N/m).
    pub f_t: f32,
}

/// Solves one element. Warm, where `inflow.hint` lies in (0, π/2): the bracket from the hint
/// to a step of [`BEM_WARM_RAD`] towards the root as the residual's sign at the hint says
/// (within (0, π/2)), if its ends' residuals differ in sign, and Illinois (modified regula
/// falsi) steps from the start. Cold otherwise: the bracket of Ning
/// (2014, section 2.3) whose ends have residuals of opposite sign, [`BEM_BISECTIONS`]
/// bisections, which shrink it to where the residual is close to linear (Illinois alone can
/// stall on the steep residual near φ = 0), then Illinois steps. Either stops after a step
/// of at most [`BEM_TOL`], or after [`BEM_ITERATIONS`] steps.
#[allow(clippy::too_many_arguments)]
pub fn solve_element(
    el: &Element,
    polars: &[PolarRow],
    rotor: &BemRotor,
    inflow: &ElementInflow,
) -> ElementSolution {
    let e = ElementLanes::<1>::one(el, inflow);
    solve_lanes::<1, false>(polars, None, rotor, &e)[0]
}

/// [`solve_element`] for the [`LANES`] elements of `e` at once, with the same values lane by
/// lane: on x86-64 with AVX2 (detected at run time) the lanes run in one vector register.
pub fn solve_batch(
    polars: &[PolarRow],
    index: &PolarIndex,
    rotor: &BemRotor,
    e: &ElementLanes<LANES>,
) -> [ElementSolution; LANES] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, checked just above.
        return unsafe { solve_batch_avx2(polars, index, rotor, e) };
    }
    solve_batch_portable(polars, index, rotor, e)
}

/// [`solve_batch`] as CPUs without AVX2 run it (no gather instruction; the compiler's own
/// vector width), exposed so that a test can pin that both give the same bits.
pub fn solve_batch_portable(
    polars: &[PolarRow],
    index: &PolarIndex,
    rotor: &BemRotor,
    e: &ElementLanes<LANES>,
) -> [ElementSolution; LANES] {
    solve_lanes::<LANES, false>(polars, Some(index), rotor, e)
}

/// [`solve_lanes`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn solve_batch_avx2(
    polars: &[PolarRow],
    index: &PolarIndex,
    rotor: &BemRotor,
    e: &ElementLanes<LANES>,
) -> [ElementSolution; LANES] {
    solve_lanes::<LANES, true>(polars, Some(index), rotor, e)
}

/// The solve of [`solve_element`] in `L` lanes: each lane takes the scalar path's steps (a
/// further bracket is tried where a lane's first has no sign change, and only then).
#[inline(always)]
fn solve_lanes<const L: usize, const G: bool>(
    polars: &[PolarRow],
    index: Option<&PolarIndex>,
    rotor: &BemRotor,
    e: &ElementLanes<L>,
) -> [ElementSolution; L] {
    let ind = |phi: V<L>| induction_v::<L, G>(polars, index, rotor, e, phi);
    let (r_tip, r_hub, rho) = (rotor.r_tip, rotor.r_hub, rotor.rho);
    let zero = V::splat(0.0);
    let (cold_lo, cold_hi) = (V::splat(PHI_EPS), V::splat(0.5 * PI - PHI_EPS));
    // A hint in Ning's first bracket (0, π/2), where the cold solve looks first, brackets the
    // root with a point BEM_WARM_RAD from it inside that bracket. A hint elsewhere is not
    // used: the residual can have a root in the first bracket and another in the
    // propeller-brake one, and the cold solve takes the first.
    let h = e.hint;
    let hinted = h.gt(cold_lo) & h.lt(cold_hi);
    // The hint first; then a step of BEM_WARM_RAD towards the root as the residual's sign at
    // the hint says (it is negative below the root of (0, π/2) and positive above).
    let x0 = hinted.select(h, cold_lo);
    let f0 = ind(x0);
    let up = f0.residual.lt(zero);
    let toward = up.select(
        (h + BEM_WARM_RAD).min(cold_hi),
        (h - BEM_WARM_RAD).max(cold_lo),
    );
    let x1 = hinted.select(toward, cold_hi);
    let f1 = ind(x1);
    // Warm lanes keep the hint as the latest point (`hi`), cold lanes take Ning's bracket.
    let mut lo = hinted.select(x1, x0);
    let mut hi = hinted.select(x0, x1);
    let mut flo = InductionV::select(hinted, &f1, &f0);
    let mut fhi = InductionV::select(hinted, &f0, &f1);
    let warm = hinted & (flo.residual * fhi.residual).le(zero);
    // A hint whose bracket holds no sign change: that lane starts cold.
    let retry = hinted & !warm;
    if retry.any() {
        let (glo, ghi) = (ind(cold_lo), ind(cold_hi));
        lo = retry.select(cold_lo, lo);
        hi = retry.select(cold_hi, hi);
        flo = InductionV::select(retry, &glo, &flo);
        fhi = InductionV::select(retry, &ghi, &fhi);
    }
    for (blo, bhi) in [(-0.25 * PI, -PHI_EPS), (0.5 * PI + PHI_EPS, PI - PHI_EPS)] {
        let need = (flo.residual * fhi.residual).gt(zero);
        if !need.any() {
            break;
        }
        let (blo, bhi) = (V::splat(blo), V::splat(bhi));
        let (glo, ghi) = (ind(blo), ind(bhi));
        lo = need.select(blo, lo);
        hi = need.select(bhi, hi);
        flo = InductionV::select(need, &glo, &flo);
        fhi = InductionV::select(need, &ghi, &fhi);
    }
    let mut rlo = flo.residual;
    // End nodes (`is_end_node`) take no solve.
    let end = e.r.ge(V::splat(r_tip - END_NODE_M)) | e.r.le(V::splat(r_hub + END_NODE_M));
    // Lanes whose last step was within BEM_TOL: they keep their values from then on, as the
    // one-lane solve stops there, and the batch stops when every lane has.
    let mut done = end;
    for it in 0..BEM_ITERATIONS {
        // Cold lanes bisect first; warm lanes start with Illinois steps.
        let bisect = if it < BEM_BISECTIONS {
            !warm
        } else {
            M([0; L])
        };
        let den = fhi.residual - rlo;
        let mid = 0.5 * (lo + hi);
        let secant = !bisect & den.ne(zero);
        let x = secant.select(hi - fhi.residual * (hi - lo) / den, mid);
        let fx = ind(x);
        let live = !done;
        let change = (fx.residual * fhi.residual).lt(zero);
        let kept = bisect.select(rlo, rlo * 0.5);
        lo = live.select(change.select(hi, lo), lo);
        rlo = live.select(change.select(fhi.residual, kept), rlo);
        let step = (x - hi).abs();
        hi = live.select(x, hi);
        fhi = InductionV::select(live, &fx, &fhi);
        done = done | step.le(V::splat(BEM_TOL));
        if done.all() {
            break;
        }
    }
    // The loads' induction bounded once the root is found (A_MIN, A_MAX).
    fhi.a = fhi.a.max(V::splat(A_MIN)).min(V::splat(A_MAX));
    // An end node: inflow angle 0, a = 1, a' = 0, and the coefficients at φ = 0 (normal
    // force C_l, tangential −C_d), as AeroDyn 15 has them where the loss factor is zero.
    if end.any() {
        let [cl0, cd0] =
            polar_lookup_v::<L, G>(polars, index, &e.polar_start, &e.polar_len, -e.theta);
        hi = end.select(zero, hi);
        fhi.a = end.select(V::splat(1.0), fhi.a);
        fhi.ap = end.select(zero, fhi.ap);
        fhi.residual = end.select(zero, fhi.residual);
        fhi.cn = end.select(cl0, fhi.cn);
        fhi.ct = end.select(-cd0, fhi.ct);
    }
    let u = e.vx * (1.0 - fhi.a);
    let v = e.vy * (1.0 + fhi.ap);
    let q = 0.5 * rho * (u * u + v * v) * e.chord;
    let f_n = q * fhi.cn;
    let f_t = q * fhi.ct;
    let mut out = [ElementSolution::default(); L];
    for l in 0..L {
        out[l] = ElementSolution {
            phi: hi.0[l],
            ind: fhi.lane(l),
            f_n: f_n.0[l],
            f_t: f_t.0[l],
        };
    }
    out
}

/// Just the residual, for tests that check the solver.
pub fn residual(
    el: &Element,
    polars: &[PolarRow],
    rotor: &BemRotor,
    inflow: &ElementInflow,
    phi: f32,
) -> f32 {
    induction(el, polars, rotor, inflow, phi).residual
}
