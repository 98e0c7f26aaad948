//! Blade-element momentum theory for one element: CPU twin of `shaders/shared/bem.wgsl`.
//!
//! The inflow angle φ is the single unknown (Ning 2014, "A simple solution method for the
//! blade element momentum equations with guaranteed convergence", Wind Energy 17):
//! axial and tangential induction follow from φ in closed form, with Prandtl tip and hub
//! loss and Buhl's high-induction correction, and one residual R(φ) is bracketed and solved.
//! The solve takes a fixed [`BEM_ITERATIONS`] Illinois steps so GPU invocations stay in
//! lockstep. Read this file next to the WGSL: same names, same order of operations.

use super::clampf;
use super::mathf::acos_k;
use super::types::{BEM_BISECTIONS, BEM_ITERATIONS, Element, POLAR_SEARCH_STEPS, PolarRow};

use std::f32::consts::PI;

/// Bound on the tangential induction factor |a'| (-). WGSL twin: `AP_MAX`.
pub const AP_MAX: f32 = 1.0;

/// Smallest |sin φ| and bracket offset from 0 and π/2 (rad): keeps the loss factor and the
/// induction factors finite at the ends of the brackets.
pub const PHI_EPS: f32 = 1e-4;
/// Smallest tangential speed used in the residual (m/s), so that a parked rotor stays finite.
pub const VY_MIN: f32 = 1e-3;

/// Lift and drag coefficients (-).
#[derive(Clone, Copy, Debug, Default)]
pub struct Coeffs {
    /// Lift coefficient (-).
    pub cl: f32,
    /// Drag coefficient (-).
    pub cd: f32,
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
/// binary search.
pub fn polar_cell(polars: &[PolarRow], start: u32, len: u32, alpha_in: f32) -> PolarCell {
    let mut alpha = alpha_in;
    if alpha > PI {
        alpha -= 2.0 * PI;
    }
    if alpha < -PI {
        alpha += 2.0 * PI;
    }
    let mut lo = 0u32;
    let mut hi = len - 1;
    for _ in 0..POLAR_SEARCH_STEPS {
        if hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if polars[(start + mid) as usize].alpha <= alpha {
                lo = mid;
            } else {
                hi = mid;
            }
        }
    }
    let r0 = polars[(start + lo) as usize];
    let r1 = polars[(start + hi) as usize];
    PolarCell {
        lo: (start + lo) as usize,
        hi: (start + hi) as usize,
        t: clampf((alpha - r0.alpha) / (r1.alpha - r0.alpha), 0.0, 1.0),
    }
}

/// Lift and drag of a polar at `alpha` (rad), linearly interpolated.
pub fn polar_lookup(polars: &[PolarRow], start: u32, len: u32, alpha: f32) -> Coeffs {
    let c = polar_cell(polars, start, len, alpha);
    let r0 = polars[c.lo];
    let r1 = polars[c.hi];
    Coeffs {
        cl: r0.cl + c.t * (r1.cl - r0.cl),
        cd: r0.cd + c.t * (r1.cd - r0.cd),
    }
}

/// Every column of a polar at `alpha` (rad), linearly interpolated (the angle column is
/// `alpha` wrapped as the lookup wraps it).
pub fn polar_row(polars: &[PolarRow], start: u32, len: u32, alpha: f32) -> PolarRow {
    let c = polar_cell(polars, start, len, alpha);
    let r0 = polars[c.lo];
    let r1 = polars[c.hi];
    let t = c.t;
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
}

/// Prandtl tip and hub loss factor F (-), floored at 1e-6.
pub fn prandtl(half_b: f32, r: f32, r_tip: f32, r_hub: f32, sphi_abs: f32) -> f32 {
    let ftip = half_b * (r_tip - r) / (r * sphi_abs);
    let fhub = half_b * (r - r_hub) / (r_hub * sphi_abs);
    let f = loss_factor(ftip) * loss_factor(fhub);
    f.max(1e-6)
}

/// Loss exponent beyond which (2/π) acos(e^-f) is (2/π)·(π/2) in f32 exactly: e^-17 = 4.1e-8 is
/// below half an ulp of π/2 (6.0e-8), so `acos_k` returns π/2 to the bit. Skipping `exp` and
/// `acos_k` there changes no result and saves most of the hub loss on outboard elements and
/// the tip loss on inboard ones.
pub const LOSS_SATURATED: f32 = 17.0;

/// One Prandtl loss factor (2/π) acos(e^-f) (-).
pub fn loss_factor(f: f32) -> f32 {
    let mut a = std::f32::consts::FRAC_PI_2;
    if f <= LOSS_SATURATED {
        a = acos_k((-f).exp());
    }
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
}

/// Residual of Ning (2014), eq. 19 (momentum and empirical region, φ > 0) or eq. 20
/// (propeller-brake region, φ < 0), with the induction factors of eq. 14–18 and Buhl's
/// correction for k > 2/3 (rearranged to stay accurate in f32, see below).
pub fn induction(
    el: &Element,
    polars: &[PolarRow],
    half_b: f32,
    r_tip: f32,
    r_hub: f32,
    inflow: &ElementInflow,
    phi: f32,
) -> Induction {
    let sphi = phi.sin();
    let cphi = phi.cos();
    let c = polar_lookup(polars, el.polar_start, el.polar_len, phi - inflow.theta);
    let cn = c.cl * cphi + c.cd * sphi;
    let ct = c.cl * sphi - c.cd * cphi;
    let sphi_abs = sphi.abs().max(PHI_EPS);
    let f = prandtl(half_b, el.r, r_tip, r_hub, sphi_abs);
    let k = el.sigma_p * cn / (4.0 * f * sphi * sphi);
    let kp = el.sigma_p * ct / (4.0 * f * sphi * cphi);
    let mut a = 0.0f32;
    if phi > 0.0 {
        if k <= 2.0 / 3.0 {
            a = k / (1.0 + k);
        } else {
            let g1 = 2.0 * f * k - (10.0 / 9.0 - f);
            let g2 = (2.0 * f * k - f * (4.0 / 3.0 - f)).max(0.0);
            let g3 = 2.0 * f * k - (25.0 / 9.0 - 2.0 * f);
            // (g1 - √g2)/g3 is 0/0 where g3 → 0 and loses every digit of f32 near it;
            // multiplied through by (g1 + √g2) it is (2Fk - 4/9)/(g1 + √g2), exact and
            // well conditioned wherever g1 ≥ 0 (and g3 = 0 implies g1 = 5/3 - F > 0).
            if g1 >= 0.0 {
                a = (2.0 * f * k - 4.0 / 9.0) / (g1 + g2.sqrt());
            } else {
                a = (g1 - g2.sqrt()) / g3;
            }
        }
    } else if k > 1.0 {
        a = k / (k - 1.0);
    }
    let lambda_r = inflow.vy.max(VY_MIN) / inflow.vx;
    let mut residual = sphi * (1.0 - k) - cphi / lambda_r * (1.0 - kp);
    if phi > 0.0 {
        residual = sphi / (1.0 - a) - cphi / lambda_r * (1.0 - kp);
    }
    Induction {
        residual,
        a,
        // Momentum theory gives no meaningful tangential induction where φ nears 0 or 90°
        // (kp → 1): turbulent in-plane wind can bring an element there. |a'| ≤ AP_MAX keeps
        // the relative velocity bounded; the steady BEM, Cp/Ct and operating-point tests pass
        // with it as they did without.
        ap: clampf(kp / (1.0 - kp), -AP_MAX, AP_MAX),
        cn,
        ct,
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

/// Solves one element: picks the bracket of Ning (2014, section 2.3) whose ends have
/// residuals of opposite sign, then takes [`BEM_ITERATIONS`] steps: [`BEM_BISECTIONS`]
/// bisections, which shrink the bracket to where the residual is close to linear, then
/// Illinois (modified regula falsi) steps. Illinois alone can stall on the steep residual
/// near φ = 0 within a fixed budget.
#[allow(clippy::too_many_arguments)]
pub fn solve_element(
    el: &Element,
    polars: &[PolarRow],
    half_b: f32,
    r_tip: f32,
    r_hub: f32,
    rho: f32,
    inflow: &ElementInflow,
) -> ElementSolution {
    let mut lo = PHI_EPS;
    let mut hi = 0.5 * PI - PHI_EPS;
    let mut flo = induction(el, polars, half_b, r_tip, r_hub, inflow, lo);
    let mut fhi = induction(el, polars, half_b, r_tip, r_hub, inflow, hi);
    if flo.residual * fhi.residual > 0.0 {
        lo = -0.25 * PI;
        hi = -PHI_EPS;
        flo = induction(el, polars, half_b, r_tip, r_hub, inflow, lo);
        fhi = induction(el, polars, half_b, r_tip, r_hub, inflow, hi);
        if flo.residual * fhi.residual > 0.0 {
            lo = 0.5 * PI + PHI_EPS;
            hi = PI - PHI_EPS;
            flo = induction(el, polars, half_b, r_tip, r_hub, inflow, lo);
            fhi = induction(el, polars, half_b, r_tip, r_hub, inflow, hi);
        }
    }
    let mut rlo = flo.residual;
    for it in 0..BEM_ITERATIONS {
        let den = fhi.residual - rlo;
        let mut x = 0.5 * (lo + hi);
        if it >= BEM_BISECTIONS && den != 0.0 {
            x = hi - fhi.residual * (hi - lo) / den;
        }
        let fx = induction(el, polars, half_b, r_tip, r_hub, inflow, x);
        if fx.residual * fhi.residual < 0.0 {
            lo = hi;
            rlo = fhi.residual;
        } else if it >= BEM_BISECTIONS {
            rlo *= 0.5;
        }
        hi = x;
        fhi = fx;
    }
    let ind = fhi;
    let u = inflow.vx * (1.0 - ind.a);
    let v = inflow.vy * (1.0 + ind.ap);
    let q = 0.5 * rho * (u * u + v * v) * el.chord;
    ElementSolution {
        phi: hi,
        ind,
        f_n: q * ind.cn,
        f_t: q * ind.ct,
    }
}

/// Just the residual, for tests that check the solver.
pub fn residual(
    el: &Element,
    polars: &[PolarRow],
    half_b: f32,
    r_tip: f32,
    r_hub: f32,
    inflow: &ElementInflow,
    phi: f32,
) -> f32 {
    induction(el, polars, half_b, r_tip, r_hub, inflow, phi).residual
}
