//! The baseline controller against Jonkman et al. (2009), NREL/TP-500-38060, ch. 7.
//!
//! Independent values from the report: the region-2 optimal-mode gain 0.0255764 N·m/rpm²
//! (section 7.1), rated generator torque 43,093.55 N·m at the rated generator speed of
//! 1173.7 rpm (Table 1-1, section 7.1), maximum torque 47,402.91 N·m (10 % above rated),
//! pitch-rate limit 8 °/s, and the gain schedule whose gain has halved at
//! PC_KK = 6.302336° (section 7.2, Figure 7-3).

mod common;

use gale::kernel::controller::{controller_update, torque_law};
use gale::kernel::types::InstanceState;

fn params() -> gale::kernel::types::Params {
    common::nrel5mw_model().params
}

const RPM: f32 = std::f32::consts::PI / 30.0;

#[test]
fn torque_law_regions() {
    let p = params();
    // Region 2: K = 0.0255764 N·m/rpm² of the report, at 1000 rpm.
    let t2 = torque_law(&p, 1000.0 * RPM, 0.0);
    assert!(
        (t2 - 0.0255764 * 1000.0 * 1000.0).abs() < 5.0,
        "region 2: {t2}"
    );
    // Region 1: no torque below cut-in (670 rpm).
    assert_eq!(torque_law(&p, 600.0 * RPM, 0.0), 0.0);
    // Region 1½ rises linearly from zero at cut-in to the region-2 curve at 871 rpm.
    let at_cut_in = torque_law(&p, p.vs_ctin_sp + 1e-3, 0.0);
    assert!(at_cut_in.abs() < 1.0, "{at_cut_in}");
    let r2_start = torque_law(&p, p.vs_rgn2_sp, 0.0);
    assert!((r2_start - p.vs_rgn2_k * p.vs_rgn2_sp * p.vs_rgn2_sp).abs() < 1.0);
    // Region 3: rated torque 43,093.55 N·m at 1173.7 rpm (constant power).
    let t3 = torque_law(&p, 1173.7 * RPM, 0.1);
    assert!((t3 - 43_093.55).abs() < 10.0, "region 3: {t3}");
    // Region 2½ meets region 3 at the rated generator speed without a jump.
    let below = torque_law(&p, p.vs_rtgn_sp - 1e-3, 0.0);
    let above = torque_law(&p, p.vs_rtgn_sp, 0.0);
    assert!((below - above).abs() < 5.0, "{below} vs {above}");
    // Capped at 47,402.91 N·m.
    assert!(torque_law(&p, 500.0 * RPM, 0.2) <= 47_402.92);
}

#[test]
fn pitch_rate_and_gain_schedule() {
    let p = params();
    // Far overspeed: the pitch command saturates and the rate limit of 8 deg/s holds.
    let mut s = InstanceState {
        omega: 20.0 * RPM,
        speed_filt: 20.0 * RPM * 97.0,
        pitch: 0.05,
        gen_tq: 43_000.0,
        ..Default::default()
    };
    let before = s.pitch;
    controller_update(&p, &mut s);
    let rate = (s.pitch - before) / p.ctrl_dt;
    assert!((rate - 8f32.to_radians()).abs() < 1e-4, "rate {rate}");
    // Gain scheduling: at pitch = PC_KK (6.302336 deg) the proportional response to a given
    // speed error is half that at zero pitch.
    let kk = 6.302336f32.to_radians();
    assert!((p.pc_kk - kk).abs() < 1e-6);
    let response = |pitch: f32| {
        let gs = p.pc_ref_spd + 0.05;
        let mut s = InstanceState {
            omega: gs / p.gear_ratio,
            speed_filt: gs,
            pitch,
            gen_tq: 43_000.0,
            int_err: 0.0,
            ..Default::default()
        };
        let gk = 1.0 / (1.0 + pitch / p.pc_kk);
        s.int_err = pitch / (gk * p.pc_ki);
        controller_update(&p, &mut s);
        s.pitch - pitch
    };
    let r0 = response(0.0);
    let r1 = response(kk);
    assert!(r0 > 0.0 && ((r1 / r0) - 0.5).abs() < 0.01, "{r0} {r1}");
}

#[test]
fn filter_corner_is_a_quarter_hertz() {
    // A step of generator speed reaches 1 - 1/e of its size after 1/(2π 0.25 Hz) = 0.6366 s.
    let p = params();
    let mut s = InstanceState {
        omega: 1.0,
        speed_filt: 0.0,
        ..Default::default()
    };
    let tau = 1.0 / (2.0 * std::f32::consts::PI * 0.25);
    let steps = (tau / p.ctrl_dt).round() as usize;
    for _ in 0..steps {
        controller_update(&p, &mut s);
    }
    let frac = s.speed_filt / (p.gear_ratio * 1.0);
    assert!((frac - (1.0 - (-1.0f32).exp())).abs() < 0.01, "{frac}");
}
