//! gale's Beddoes–Leishman lags (`kernel::hgm`, `[aero] stall_model = "hgm"`) against AeroDyn's
//! own implementation of the same model: the UnsteadyAero driver of OpenFAST v5.0.0 with
//! UAMod 4 on the NREL 5-MW's DU25_A17 airfoil, chord 3 m, 40 m/s, the angle of attack
//! prescribed as mean + amplitude · sin(2π · 1 Hz · t) without pitching rate
//! (`tests/data/openfast/aerodyn_ua_hgm_du25.csv`, `scripts/make_ua_hgm.sh`). Case 1 stays
//! mostly attached (4 ± 2°, reduced frequency ω c / 2W = 0.24), case 2 swings into stall
//! (10 ± 6°).
//!
//! gale's side is the kernel's own derivative and output functions (`hgm_alpha_e`,
//! `hgm_derivative`, `hgm_change`) on gale's DU25 polar, integrated here by RK4 at the
//! driver's 1 ms step with the angle at each stage time; it is compared over the third cycle.
//!
//! Where the two may differ, and why:
//! - the effective angle α_E comes from the Wagner lags alone (the same constants, no polar):
//!   measured within 0.0001° in both cases (bound 0.001°);
//! - the lift: AeroDyn builds its separation function from its own lift slope (a fit
//!   between its `alphaLower` and `alphaUpper`) and the file's `alpha0`, gale from its
//!   least-squares slope within ±5° of its own zero-lift angle (`aero::stall`); and where
//!   AeroDyn's separation function is clipped at 1 its lift is the straight line, gale's the
//!   static polar (gale's steady state is the static polar exactly, AeroDyn's is not: 0.9511
//!   against the polar's 0.9520 at 4°). Measured: C_l within 0.0097 (case 1) and 0.0111
//!   (case 2), the hysteresis (C_l less the static C_l at the same angle) the same, C_d
//!   within 0.0001 and 0.0006. Bounds 0.015 for the lift and hysteresis, 0.002 for the drag.

mod common;

use gale::kernel::bem::polar_row_in;
use gale::kernel::hgm::{HGM_AF, hgm_alpha_e, hgm_change, hgm_derivative, hgm_equilibrium, hgm_tu};
use gale::kernel::types::{AERO_STATES, PolarRow};

const DATA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/openfast/aerodyn_ua_hgm_du25.csv"
);
/// The driver's chord (m) and relative speed (m/s).
const CHORD: f32 = 3.0;
const SPEED: f32 = 40.0;
/// The driver's step (s) and the prescribed motion's frequency (Hz).
const DT: f64 = 0.001;
const FREQ: f64 = 1.0;

/// One time series of gale's model: (time, α_E (deg), C_l, C_d, C_l static) every 10 ms.
fn gale_series(mean_deg: f64, amp_deg: f64) -> Vec<[f64; 5]> {
    let m = common::nrel5mw_model();
    // AeroDyn's node 10 of the 5-MW blade is DU25_A17 (NRELOffshrBsline5MW_AeroDyn_blade.dat).
    let el = m.elements[9];
    let row_at = |a: f32| -> PolarRow {
        polar_row_in(
            &m.polars,
            Some(&m.polar_index),
            el.polar_start,
            el.polar_len,
            a,
        )
    };
    let alpha = |t: f64| {
        ((mean_deg + amp_deg * (2.0 * std::f64::consts::PI * FREQ * t).sin()).to_radians()) as f32
    };
    let tu = hgm_tu(CHORD, SPEED, DT as f32);
    let deriv = |y: &[f32; AERO_STATES], a: f32| -> [f32; 4] {
        let ae = hgm_alpha_e(a, y);
        hgm_derivative(a, ae, y, row_at(y[HGM_AF]).f_st, tu)
    };
    let mut y = [0.0f32; AERO_STATES];
    let a0 = alpha(0.0);
    let eq = hgm_equilibrium(a0, row_at(a0).f_st);
    y[4..8].copy_from_slice(&eq);
    let steps = (3.0 / DT).round() as usize;
    let mut out = Vec::new();
    for n in 0..=steps {
        let t = n as f64 * DT;
        if n % 10 == 0 {
            let a = alpha(t);
            let row = row_at(a);
            let ae = hgm_alpha_e(a, &y);
            let [dl, dd] = hgm_change(&el, &row, &row_at(ae), ae, y[4], SPEED);
            out.push([
                t,
                (ae as f64).to_degrees(),
                (row.cl + dl) as f64,
                (row.cd + dd) as f64,
                row.cl as f64,
            ]);
        }
        // RK4 over the states 4..8 with the angle at each stage's time.
        let add = |y: &[f32; AERO_STATES], k: &[f32; 4], h: f64| {
            let mut z = *y;
            for i in 0..4 {
                z[4 + i] += (h as f32) * k[i];
            }
            z
        };
        let k1 = deriv(&y, alpha(t));
        let k2 = deriv(&add(&y, &k1, DT / 2.0), alpha(t + DT / 2.0));
        let k3 = deriv(&add(&y, &k2, DT / 2.0), alpha(t + DT / 2.0));
        let k4 = deriv(&add(&y, &k3, DT), alpha(t + DT));
        for i in 0..4 {
            y[4 + i] += (DT / 6.0) as f32 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    out
}

/// Largest differences over the third cycle (2..3 s) of case `case` of the driver's file:
/// (α_E (deg), C_l, C_d, hysteresis C_l − C_l,static).
fn compare(case: f64, mean_deg: f64, amp_deg: f64) -> [f64; 4] {
    let (h, rows) = common::csv_table(DATA);
    let c = |name: &str| h.iter().position(|x| x == name).unwrap();
    let ours = gale_series(mean_deg, amp_deg);
    let mut worst = [0.0f64; 4];
    let mut n = 0;
    for r in rows
        .iter()
        .filter(|r| r[c("case")] == case && r[c("time_s")] >= 2.0 - 1e-9)
    {
        let t = r[c("time_s")];
        let g = ours
            .iter()
            .find(|g| (g[0] - t).abs() < 1e-6)
            .expect("time in both");
        let d = [
            (g[1] - r[c("alpha_e_deg")]).abs(),
            (g[2] - r[c("cl")]).abs(),
            (g[3] - r[c("cd")]).abs(),
            ((g[2] - g[4]) - (r[c("cl")] - r[c("cl_qs")])).abs(),
        ];
        for i in 0..4 {
            worst[i] = worst[i].max(d[i]);
        }
        n += 1;
    }
    assert_eq!(n, 100, "the third cycle's samples, 2.00..2.99 s");
    println!(
        "case {case}: |Δα_E| ≤ {:.4}°, |ΔC_l| ≤ {:.4}, |ΔC_d| ≤ {:.4}, hysteresis |Δ| ≤ {:.4}",
        worst[0], worst[1], worst[2], worst[3]
    );
    worst
}

#[test]
fn static_polars_are_the_same_airfoil() {
    // The driver's static polar at the prescribed angle is gale's DU25 polar there.
    let m = common::nrel5mw_model();
    let el = m.elements[9];
    let (h, rows) = common::csv_table(DATA);
    let c = |name: &str| h.iter().position(|x| x == name).unwrap();
    for r in &rows {
        let a = (r[c("alpha_deg")] as f32).to_radians();
        let row = polar_row_in(
            &m.polars,
            Some(&m.polar_index),
            el.polar_start,
            el.polar_len,
            a,
        );
        assert!(
            (row.cl as f64 - r[c("cl_qs")]).abs() < 2e-4,
            "C_l at {} deg",
            r[c("alpha_deg")]
        );
        assert!(
            (row.cd as f64 - r[c("cd_qs")]).abs() < 2e-5,
            "C_d at {} deg",
            r[c("alpha_deg")]
        );
    }
}

#[test]
fn attached_flow_lags_as_aerodyn_hgm() {
    let [ae, cl, cd, hy] = compare(1.0, 4.0, 2.0);
    assert!(ae < 0.001, "effective angle {ae} deg");
    assert!(cl < 0.015, "lift {cl}");
    assert!(cd < 0.002, "drag {cd}");
    assert!(hy < 0.015, "hysteresis {hy}");
}

#[test]
fn dynamic_stall_lags_as_aerodyn_hgm() {
    let [ae, cl, cd, hy] = compare(2.0, 10.0, 6.0);
    assert!(ae < 0.001, "effective angle {ae} deg");
    assert!(cl < 0.015, "lift {cl}");
    assert!(cd < 0.002, "drag {cd}");
    assert!(hy < 0.015, "hysteresis {hy}");
}

/// The downwash memories follow the angle the short way round, so a memory that followed it
/// across the ±180° seam settles a turn away (x1/A1 = α + 2π, a state the lags hold: every
/// rate 0). The effective angle must not see the turn: summed as they stand, x1 + x2 would put
/// it 0.6π (108°) off the angle for good, as it did on inboard nodes after a start-up from
/// feathered idling (ROSCO's start-up ended at 0.88 of rated torque instead of 0.95,
/// `tests/rosco_builtin.rs`).
#[test]
fn a_memory_a_turn_away_leaves_the_effective_angle_alone() {
    use gale::kernel::hgm::{HGM_A1, HGM_A2, HGM_X1, HGM_X2, wrap_pi};
    let turn = 2.0 * std::f32::consts::PI;
    for alpha_deg in [-175.0f32, -30.0, 0.0, 12.0, 179.0] {
        let alpha = alpha_deg.to_radians();
        for (k1, k2) in [(1.0f32, 0.0f32), (0.0, 1.0), (-1.0, 1.0), (2.0, -1.0)] {
            let mut y = [0.0f32; AERO_STATES];
            y[4] = 1.0;
            y[HGM_X1] = HGM_A1 * (alpha + k1 * turn);
            y[HGM_X2] = HGM_A2 * (alpha + k2 * turn);
            y[HGM_AF] = alpha;
            let ae = hgm_alpha_e(alpha, &y);
            assert!(
                wrap_pi(ae - alpha).abs() < 2e-5,
                "alpha {alpha_deg} deg, turns ({k1}, {k2}): alpha_E {} deg",
                ae.to_degrees()
            );
            let k = hgm_derivative(alpha, ae, &y, 1.0, 0.01);
            assert!(k.iter().all(|r| r.abs() < 2e-2), "{k:?}");
        }
    }
}
