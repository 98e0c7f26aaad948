//! The kernels' own elementary functions (`kernel::mathf`, twinned in WGSL) against f64 libm:
//! the inverse trigonometric ones must agree to 3e-7 rad everywhere, about one f32 ulp of π
//! (2.4e-7) plus the rounding of the final `π − r` (lavapipe's built-ins were 3e-6 for atan2
//! and 1.6e-4 for acos); sine and cosine to 2e-7 on -π..π (about two ulp of 1: f32 libm's
//! `sinf` is within one); the exponential to 2.5e-7 relative (two ulp) over the kernels'
//! range.

use gale::kernel::mathf::{acos_k, atan2_k, exp_k, sincos_k};

#[test]
fn atan2_matches_libm_on_every_quadrant() {
    let mut worst = 0.0f64;
    for i in 0..=400 {
        for j in 0..=400 {
            let y = -2.0 + 4.0 * i as f32 / 400.0;
            let x = -2.0 + 4.0 * j as f32 / 400.0;
            let e = (atan2_k(y, x) as f64 - (y as f64).atan2(x as f64)).abs();
            // The branch cut: at y = -0.0 libm gives -π, the twin +π (both the same angle).
            let e = e.min((e - 2.0 * std::f64::consts::PI).abs());
            worst = worst.max(e);
        }
    }
    assert!(worst < 3e-7, "atan2_k off by {worst:e} rad");
    assert_eq!(atan2_k(0.0, 0.0), 0.0);
    // Tiny and huge ratios.
    for (y, x) in [(1e-30f32, 1.0f32), (1.0, 1e-30), (-3e5, 2e-3), (7.0, -1e-6)] {
        let e = (atan2_k(y, x) as f64 - (y as f64).atan2(x as f64)).abs();
        assert!(e < 3e-7, "atan2_k({y}, {x}) off by {e:e}");
    }
}

#[test]
fn acos_matches_libm_from_minus_one_to_one() {
    let mut worst = 0.0f64;
    for i in 0..=20_000 {
        let x = -1.0 + 2.0 * i as f32 / 20_000.0;
        worst = worst.max((acos_k(x) as f64 - (x as f64).acos()).abs());
    }
    assert!(worst < 3e-7, "acos_k off by {worst:e} rad");
    assert_eq!(acos_k(1.0), 0.0);
}

#[test]
fn sincos_matches_libm_over_the_inflow_angles() {
    let mut worst = 0.0f64;
    let n = 200_000;
    for i in 0..=n {
        let x = -std::f32::consts::PI + 2.0 * std::f32::consts::PI * i as f32 / n as f32;
        let [s, c] = sincos_k(x);
        worst = worst
            .max((s as f64 - (x as f64).sin()).abs())
            .max((c as f64 - (x as f64).cos()).abs());
    }
    eprintln!("sincos_k: largest error {worst:.2e}");
    assert!(worst < 2e-7, "sincos_k off by {worst:e}");
    assert_eq!(sincos_k(0.0), [0.0, 1.0]);
}

#[test]
fn exp_matches_libm_over_the_loss_exponents() {
    let mut worst = 0.0f64;
    let n = 200_000;
    for i in 0..=n {
        let x = -40.0 + 45.0 * i as f32 / n as f32;
        let exact = (x as f64).exp();
        worst = worst.max(((exp_k(x) as f64 - exact) / exact).abs());
    }
    eprintln!("exp_k: largest relative error {worst:.2e}");
    assert!(worst < 2.5e-7, "exp_k off by {worst:e} relative");
    assert_eq!(exp_k(0.0), 1.0);
    assert!(exp_k(-200.0) >= 0.0 && exp_k(-200.0) < 1e-37);
}
