// Bound on the tangential induction factor |a'|. Rust twin: kernel::bem::AP_MAX.
const AP_MAX: f32 = 1.0;
// Bounds on the axial induction factor a. Rust twin: kernel::bem::A_MIN, A_MAX.
const A_MIN: f32 = -1.0;
const A_MAX: f32 = 1.5;

// Blade-element momentum theory for one element (Ning 2014).
// CPU twin: src/kernel/bem.rs (same names, same order of operations).
// Needs module-scope `polars: array<PolarRow>`.

const PHI_EPS: f32 = 1e-4;
const VY_MIN: f32 = 1e-3;

struct Coeffs {
    cl: f32,
    cd: f32,
}

struct PolarCell {
    lo: u32,
    hi: u32,
    t: f32,
}

fn polar_cell(start: u32, len: u32, alpha_in: f32) -> PolarCell {
    var alpha = alpha_in;
    if alpha > PI {
        alpha -= 2.0 * PI;
    }
    if alpha < -PI {
        alpha += 2.0 * PI;
    }
    var lo = 0u;
    var hi = len - 1u;
    for (var i = 0u; i < POLAR_SEARCH_STEPS; i++) {
        if hi - lo > 1u {
            let mid = (lo + hi) / 2u;
            if polars[start + mid].alpha <= alpha {
                lo = mid;
            } else {
                hi = mid;
            }
        }
    }
    let r0 = polars[start + lo];
    let r1 = polars[start + hi];
    return PolarCell(start + lo, start + hi, clamp((alpha - r0.alpha) / (r1.alpha - r0.alpha), 0.0, 1.0));
}

fn polar_lookup(start: u32, len: u32, alpha: f32) -> Coeffs {
    let c = polar_cell(start, len, alpha);
    let r0 = polars[c.lo];
    let r1 = polars[c.hi];
    return Coeffs(r0.cl + c.t * (r1.cl - r0.cl), r0.cd + c.t * (r1.cd - r0.cd));
}

fn polar_row(start: u32, len: u32, alpha: f32) -> PolarRow {
    let c = polar_cell(start, len, alpha);
    let r0 = polars[c.lo];
    let r1 = polars[c.hi];
    let t = c.t;
    return PolarRow(
        r0.alpha + t * (r1.alpha - r0.alpha),
        r0.cl + t * (r1.cl - r0.cl),
        r0.cd + t * (r1.cd - r0.cd),
        r0.cm + t * (r1.cm - r0.cm),
        r0.f_st + t * (r1.f_st - r0.f_st),
        r0.cl_fs + t * (r1.cl_fs - r0.cl_fs),
        r0.cl_inv + t * (r1.cl_inv - r0.cl_inv),
        0.0,
    );
}

fn prandtl(half_b: f32, r: f32, r_tip: f32, r_hub: f32, sphi_abs: f32) -> f32 {
    let ftip = half_b * (r_tip - r) / (r * sphi_abs);
    let fhub = half_b * (r - r_hub) / (r_hub * sphi_abs);
    let f = loss_factor(ftip) * loss_factor(fhub);
    return max(f, 1e-6);
}

const LOSS_SATURATED: f32 = 17.0;

fn loss_factor(f: f32) -> f32 {
    var a = FRAC_PI_2;
    if f <= LOSS_SATURATED {
        a = acos_k(exp_k(-f));
    }
    return (2.0 / PI) * a;
}

struct Induction {
    residual: f32,
    a: f32,
    ap: f32,
    cn: f32,
    ct: f32,
}

struct ElementInflow {
    vx: f32,
    vy: f32,
    theta: f32,
    hint: f32,
}

// The rotor's constants of an element solve. Rust twin: kernel::bem::BemRotor.
struct BemRotor {
    half_b: f32,
    r_tip: f32,
    r_hub: f32,
    rho: f32,
    axial_drag: f32,
    tangential_drag: f32,
}

// kernel::bem::BemRotor::of.
fn bem_rotor(p: Params) -> BemRotor {
    var axial = 1.0;
    if (p.aero_flags & AERO_NO_AXIAL_DRAG) != 0u {
        axial = 0.0;
    }
    var tangential = 1.0;
    if (p.aero_flags & AERO_NO_TANGENTIAL_DRAG) != 0u {
        tangential = 0.0;
    }
    return BemRotor(0.5 * f32(p.n_blades), p.r_tip, p.r_hub, p.rho, axial, tangential);
}

fn induction(el: Element, rotor: BemRotor, inflow: ElementInflow, phi: f32) -> Induction {
    let sc = sincos_k(phi);
    let sphi = sc.x;
    let cphi = sc.y;
    let c = polar_lookup(el.polar_start, el.polar_len, phi - inflow.theta);
    let cn = c.cl * cphi + c.cd * sphi;
    let ct = c.cl * sphi - c.cd * cphi;
    // The induction's coefficients, with or without the drag (kernel::bem::induction_v).
    let cn_i = c.cl * cphi + rotor.axial_drag * c.cd * sphi;
    let ct_i = c.cl * sphi - rotor.tangential_drag * c.cd * cphi;
    let sphi_abs = max(abs(sphi), PHI_EPS);
    let f = prandtl(rotor.half_b, el.r, rotor.r_tip, rotor.r_hub, sphi_abs);
    let k = el.sigma_p * cn_i / (4.0 * f * sphi * sphi);
    let kp = el.sigma_p * ct_i / (4.0 * f * sphi * cphi);
    var a = 0.0;
    if phi > 0.0 {
        if k <= 2.0 / 3.0 {
            a = k / (1.0 + k);
        } else {
            let g1 = 2.0 * f * k - (10.0 / 9.0 - f);
            let g2 = max(2.0 * f * k - f * (4.0 / 3.0 - f), 0.0);
            let g3 = 2.0 * f * k - (25.0 / 9.0 - 2.0 * f);
            if g1 >= 0.0 {
                a = (2.0 * f * k - 4.0 / 9.0) / (g1 + sqrt(g2));
            } else {
                a = (g1 - sqrt(g2)) / g3;
            }
        }
    } else if k > 1.0 {
        a = k / (k - 1.0);
    }
    let lambda_r = max(inflow.vy, VY_MIN) / inflow.vx;
    var residual = sphi * (1.0 - k) - cphi / lambda_r * (1.0 - kp);
    if phi > 0.0 {
        residual = sphi / (1.0 - a) - cphi / lambda_r * (1.0 - kp);
    }
    // |a'| <= AP_MAX: see kernel::bem (tangential induction near phi = 0 or 90 deg).
    return Induction(residual, a, clamp(kp / (1.0 - kp), -AP_MAX, AP_MAX), cn, ct);
}

struct ElementSolution {
    phi: f32,
    ind: Induction,
    f_n: f32,
    f_t: f32,
}

// Rust twin: kernel::bem::END_NODE_M
const END_NODE_M: f32 = 2e-4;

// A node on the tip or hub radius, where Prandtl's loss factor is zero: kernel::bem::is_end_node.
fn is_end_node(r: f32, r_tip: f32, r_hub: f32) -> bool {
    return r >= r_tip - END_NODE_M || r <= r_hub + END_NODE_M;
}

fn solve_element(el: Element, rotor: BemRotor, inflow: ElementInflow) -> ElementSolution {
    let rho = rotor.rho;
    // An end node takes no solve: inflow angle 0, a = 1, a' = 0, the coefficients at
    // alpha = -theta (AeroDyn 15's values where the loss factor is zero; kernel::bem).
    if is_end_node(el.r, rotor.r_tip, rotor.r_hub) {
        let c = polar_lookup(el.polar_start, el.polar_len, -inflow.theta);
        let q0 = 0.5 * rho * (inflow.vy * inflow.vy) * el.chord;
        return ElementSolution(0.0, Induction(0.0, 1.0, 0.0, c.cl, -c.cd), q0 * c.cl, q0 * -c.cd);
    }
    let cold_lo = PHI_EPS;
    let cold_hi = 0.5 * PI - PHI_EPS;
    // Warm start from a hint in (0, pi/2): see kernel::bem::solve_lanes.
    let h = inflow.hint;
    let hinted = h > cold_lo && h < cold_hi;
    var lo = cold_lo;
    var hi = cold_hi;
    var flo: Induction;
    var fhi: Induction;
    if hinted {
        // The hint, then a step towards the root as the residual's sign there says.
        hi = h;
        fhi = induction(el, rotor, inflow, hi);
        if fhi.residual < 0.0 {
            lo = min(h + BEM_WARM_RAD, cold_hi);
        } else {
            lo = max(h - BEM_WARM_RAD, cold_lo);
        }
        flo = induction(el, rotor, inflow, lo);
    } else {
        flo = induction(el, rotor, inflow, lo);
        fhi = induction(el, rotor, inflow, hi);
    }
    let warm = hinted && flo.residual * fhi.residual <= 0.0;
    if hinted && !warm {
        lo = cold_lo;
        hi = cold_hi;
        flo = induction(el, rotor, inflow, lo);
        fhi = induction(el, rotor, inflow, hi);
    }
    if flo.residual * fhi.residual > 0.0 {
        lo = -0.25 * PI;
        hi = -PHI_EPS;
        flo = induction(el, rotor, inflow, lo);
        fhi = induction(el, rotor, inflow, hi);
        if flo.residual * fhi.residual > 0.0 {
            lo = 0.5 * PI + PHI_EPS;
            hi = PI - PHI_EPS;
            flo = induction(el, rotor, inflow, lo);
            fhi = induction(el, rotor, inflow, hi);
        }
    }
    var rlo = flo.residual;
    for (var it = 0u; it < BEM_ITERATIONS; it++) {
        let bisect = !warm && it < BEM_BISECTIONS;
        let den = fhi.residual - rlo;
        var x = 0.5 * (lo + hi);
        if !bisect && den != 0.0 {
            x = hi - fhi.residual * (hi - lo) / den;
        }
        let fx = induction(el, rotor, inflow, x);
        if fx.residual * fhi.residual < 0.0 {
            lo = hi;
            rlo = fhi.residual;
        } else if !bisect {
            rlo *= 0.5;
        }
        let step = abs(x - hi);
        hi = x;
        fhi = fx;
        if step <= BEM_TOL {
            break;
        }
    }
    var ind = fhi;
    // A_MIN <= a <= A_MAX once the root is found: see kernel::bem (momentum theory's
    // a = k/(1+k) as k nears -1).
    ind.a = clamp(ind.a, A_MIN, A_MAX);
    let u = inflow.vx * (1.0 - ind.a);
    let v = inflow.vy * (1.0 + ind.ap);
    let q = 0.5 * rho * (u * u + v * v) * el.chord;
    return ElementSolution(hi, ind, q * ind.cn, q * ind.ct);
}
