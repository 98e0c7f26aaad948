//! The BEM solve converges for every element of the NREL 5-MW at every wind speed 3–25 m/s,
//! pitch 0–30° and rotor speed over and beyond the operating range: started cold, and started
//! warm from hints near the root, just beyond the warm bracket and far off. (A solve stops at
//! a step below `BEM_TOL` or after `BEM_ITERATIONS` steps.) A NaN angle fails the test. The
//! residual has one root in (0, π/2) wherever it has one there (sign changes on a grid of
//! 2,000 angles), so a warm start there cannot land on another root than the cold solve's.
//!
//! Reference: the same residual R(φ) (Ning 2014, eq. 19–20) solved by 60 bisection steps in
//! the same bracket, i.e. to f32 resolution of φ, independently of the kernel's bisection and
//! Illinois steps. The kernel's φ must agree within 1e-6 rad: a few f32 ulps of φ (1.2e-7 at
//! φ = 1 rad), since both end on neighbouring f32 values of the same root.
//!
//! This test found that Buhl's formula (g1 - √g2)/g3 loses all f32 digits next to g3 = 0
//! (errors of 3e-4 rad near the tip); the kernel now uses the rearranged form.

mod common;

use gale::kernel::bem::{BemRotor, ElementInflow, PHI_EPS, is_end_node, residual, solve_element};

use std::f32::consts::PI;

fn bisection(f: impl Fn(f32) -> f32, mut lo: f32, mut hi: f32) -> f32 {
    let flo = f(lo);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == (flo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn converges_over_the_whole_operating_envelope() {
    let m = common::nrel5mw_model();
    let p = m.params;
    let rotor = BemRotor::of(&p);
    let mut worst = (0.0f32, String::new());
    let mut count = 0;
    let mut multi = 0;
    for wind10 in (30..=250).step_by(10) {
        let wind = wind10 as f32 / 10.0;
        for pitch_deg in (0..=30).step_by(2) {
            for rpm in [3.0f32, 6.9, 9.0, 12.1, 15.0] {
                let omega = rpm * PI / 30.0;
                for el in &m.elements {
                    if is_end_node(el.r, p.r_tip, p.r_hub) {
                        // No solve: AeroDyn's values where the loss factor is zero.
                        let inflow = ElementInflow {
                            vx: wind,
                            vy: omega * el.r,
                            theta: el.twist,
                            hint: f32::NAN,
                        };
                        let sol = solve_element(el, &m.polars, &rotor, &inflow);
                        assert_eq!((sol.phi, sol.ind.a, sol.ind.ap), (0.0, 1.0, 0.0));
                        continue;
                    }
                    let inflow = ElementInflow {
                        vx: wind,
                        vy: omega * el.r,
                        theta: el.twist + (pitch_deg as f32).to_radians(),
                        hint: f32::NAN,
                    };
                    let f = |phi| residual(el, &m.polars, &rotor, &inflow, phi);
                    let brackets = [
                        (PHI_EPS, 0.5 * PI - PHI_EPS),
                        (-0.25 * PI, -PHI_EPS),
                        (0.5 * PI + PHI_EPS, PI - PHI_EPS),
                    ];
                    let Some(&(lo, hi)) = brackets.iter().find(|(a, b)| f(*a) * f(*b) <= 0.0)
                    else {
                        panic!(
                            "no bracket at {wind} m/s, {pitch_deg} deg, {rpm} rpm, r {}",
                            el.r
                        );
                    };
                    let reference = bisection(f, lo, hi);
                    // Roots in the first bracket, by sign changes on a fine grid.
                    let grid = 2000;
                    let mut roots = 0;
                    let mut last = f(PHI_EPS);
                    for i in 1..=grid {
                        let x = PHI_EPS + (0.5 * PI - 2.0 * PHI_EPS) * i as f32 / grid as f32;
                        let r = f(x);
                        if r * last < 0.0 {
                            roots += 1;
                        }
                        last = r;
                    }
                    if roots > 1 {
                        multi += 1;
                        eprintln!(
                            "{roots} roots: {wind} m/s, {pitch_deg} deg, {rpm} rpm, r {}",
                            el.r
                        );
                    }
                    // Cold, then warm from hints inside the warm bracket (either side of the
                    // root), just outside it (the lane falls back to a cold start) and far
                    // off (in another of Ning's brackets where the root is in the first).
                    for offset in [f32::NAN, 0.004, -0.009, 0.03, -0.6] {
                        let inflow = ElementInflow {
                            hint: reference + offset,
                            ..inflow
                        };
                        let sol = solve_element(el, &m.polars, &rotor, &inflow);
                        let err = (sol.phi - reference).abs();
                        count += 1;
                        if err > worst.0 || err.is_nan() {
                            worst = (
                                err,
                                format!(
                                    "{wind} m/s, {pitch_deg} deg, {rpm} rpm, r {} m, hint offset {offset}: kernel {} reference {}",
                                    el.r, sol.phi, reference
                                ),
                            );
                        }
                    }
                }
            }
        }
    }
    // A warm start inside (0, π/2) finds the cold solve's root where that root is the only
    // one there: pinned here for the whole envelope.
    assert_eq!(multi, 0, "cases with several roots in (0, π/2)");
    eprintln!(
        "{count} element solves; largest inflow-angle error {:.2e} rad at {}",
        worst.0, worst.1
    );
    assert!(
        worst.0 < 1e-6,
        "BEM solve not converged: {:.3e} rad at {}",
        worst.0,
        worst.1
    );
}
