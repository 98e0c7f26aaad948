//! The NREL 5-MW baseline controller, one discrete update: CPU twin of
//! `shaders/shared/controller.wgsl`.
//!
//! Jonkman et al. (2009), NREL/TP-500-38060, ch. 7: a single-pole low-pass filter on
//! generator speed; a variable-speed torque law with regions 1, 1½, 2, 2½ and 3, limited in
//! torque and torque rate; a gain-scheduled PI collective-pitch law with angle and rate
//! limits. The order of operations follows the baseline DISCON routine: filter, torque,
//! then pitch, with the region-3 test and the gain schedule using the previous pitch command.

use super::clampf;
use super::types::{InstanceState, Params};

/// Generator torque of the variable-speed law before limits (N·m), for a filtered generator
/// speed `gs` (rad/s) and the previous pitch command (rad).
pub fn torque_law(p: &Params, gs: f32, pitch: f32) -> f32 {
    let mut trq = p.vs_slope25 * (gs - p.vs_sy_sp);
    if gs >= p.vs_rtgn_sp || pitch >= p.vs_rgn3_mp {
        trq = p.vs_rt_pwr / gs;
    } else if gs <= p.vs_ctin_sp {
        trq = 0.0;
    } else if gs < p.vs_rgn2_sp {
        trq = p.vs_slope15 * (gs - p.vs_ctin_sp);
    } else if gs < p.vs_trgn_sp {
        trq = p.vs_rgn2_k * gs * gs;
    }
    trq.min(p.vs_max_tq)
}

/// One controller update at the current rotor speed: advances the filter and sets the
/// generator torque and pitch commands held until the next update.
pub fn controller_update(p: &Params, s: &mut InstanceState) {
    let gen_speed = (s.omega - s.torsion_rate) * p.gear_ratio;
    s.speed_filt = (1.0 - p.filt_alpha) * gen_speed + p.filt_alpha * s.speed_filt;
    let gs = s.speed_filt;

    let trq = torque_law(p, gs, s.pitch);
    let trq_rate = clampf((trq - s.gen_tq) / p.ctrl_dt, -p.vs_max_rat, p.vs_max_rat);
    s.gen_tq += trq_rate * p.ctrl_dt;

    let gk = 1.0 / (1.0 + s.pitch / p.pc_kk);
    let spd_err = gs - p.pc_ref_spd;
    s.int_err = clampf(
        s.int_err + spd_err * p.ctrl_dt,
        p.pc_min_pit / (gk * p.pc_ki),
        p.pc_max_pit / (gk * p.pc_ki),
    );
    let pit_com = clampf(
        gk * p.pc_kp * spd_err + gk * p.pc_ki * s.int_err,
        p.pc_min_pit,
        p.pc_max_pit,
    );
    let pit_rate = clampf((pit_com - s.pitch) / p.ctrl_dt, -p.pc_max_rat, p.pc_max_rat);
    s.pitch = clampf(s.pitch + pit_rate * p.ctrl_dt, p.pc_min_pit, p.pc_max_pit);
}
