//! [`RoscoParams`] packed for the GPU: the scalars in one `#[repr(C)]` header and every table
//! (schedules, notches, shutdown and start-up stages, the Cp table) in one array of f32 that the header
//! points into by offset. `shaders/shared/rosco.wgsl` reads them as `RoscoTab`.

use bytemuck::{Pod, Zeroable};

use super::rosco::RoscoParams;

/// The scalars of [`RoscoParams`] and where its tables lie in [`RoscoTables::data`]
/// (offsets `*_off` and lengths `*_n` in f32 words). Units as in [`RoscoParams`]; flags are
/// 0 or 1. Keep in sync with `RoscoHeader` in `shaders/shared/rosco.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct RoscoHeader {
    /// F_LPFType (-).
    pub f_lpf_type: u32,
    /// F_LPFCornerFreq (rad/s).
    pub f_lpf_corner: f32,
    /// F_LPFDamping (-).
    pub f_lpf_damping: f32,
    /// Notch filters on the generator speed (at most 4).
    pub notch_n: u32,
    /// Offset of the notches, three words each: frequency (rad/s), β_num, β_den (-).
    pub notch_off: u32,
    /// F_SSCornerFreq (rad/s).
    pub f_ss_corner: f32,
    /// F_WECornerFreq (rad/s).
    pub f_we_corner: f32,
    /// F_VSRefSpdCornerFreq (rad/s).
    pub f_vs_ref_corner: f32,
    /// VS_ControlMode (0–4).
    pub vs_control_mode: u32,
    /// VS_ConstPower (0 or 1).
    pub vs_const_power: u32,
    /// Entries of the pitch gain schedule.
    pub gs_n: u32,
    /// Offset of PC_GS_angles (rad).
    pub gs_angles_off: u32,
    /// Offset of PC_GS_KP (s).
    pub gs_kp_off: u32,
    /// Offset of PC_GS_KI (-).
    pub gs_ki_off: u32,
    /// PC_MaxPit (rad).
    pub pc_max_pit: f32,
    /// PC_MinPit (rad).
    pub pc_min_pit: f32,
    /// PC_MaxRat (rad/s).
    pub pc_max_rat: f32,
    /// PC_MinRat (rad/s).
    pub pc_min_rat: f32,
    /// PC_RefSpd (rad/s).
    pub pc_ref_spd: f32,
    /// PC_FinePit (rad).
    pub pc_fine_pit: f32,
    /// PC_Switch (rad).
    pub pc_switch: f32,
    /// VS_GenEff (%).
    pub vs_gen_eff_pct: f32,
    /// VS_ArSatTq (N·m).
    pub vs_ar_sat_tq: f32,
    /// VS_MaxRat (N·m/s).
    pub vs_max_rat: f32,
    /// VS_MaxTq (N·m).
    pub vs_max_tq: f32,
    /// VS_MinTq (N·m).
    pub vs_min_tq: f32,
    /// VS_MinOMSpd (rad/s).
    pub vs_min_om_spd: f32,
    /// VS_Rgn2K (N·m·s²/rad²).
    pub vs_rgn2k: f32,
    /// VS_RtPwr (W).
    pub vs_rt_pwr: f32,
    /// VS_RtTq (N·m).
    pub vs_rt_tq: f32,
    /// VS_RefSpd (rad/s).
    pub vs_ref_spd: f32,
    /// VS_KP (N·m·s/rad).
    pub vs_kp: f32,
    /// VS_KI (N·m/rad).
    pub vs_ki: f32,
    /// VS_TSRopt (-).
    pub vs_tsr_opt: f32,
    /// SS_Mode 1 (0 or 1).
    pub ss_on: u32,
    /// SS_VSGain (-).
    pub ss_vs_gain: f32,
    /// SS_PCGain (-).
    pub ss_pc_gain: f32,
    /// WE_Mode (0 or 2).
    pub we_mode: u32,
    /// WE_BladeRadius (m).
    pub we_blade_radius: f32,
    /// WE_GearboxRatio (-).
    pub we_gearbox_ratio: f32,
    /// WE_Jtot (kg·m²).
    pub we_jtot: f32,
    /// WE_RhoAir (kg/m³).
    pub we_rho_air: f32,
    /// Entries of the estimator's pole table.
    pub we_n: u32,
    /// Offset of WE_FOPoles_v (m/s).
    pub we_v_off: u32,
    /// Offset of WE_FOPoles (1/s).
    pub we_poles_off: u32,
    /// PS_Mode 1 (0 or 1).
    pub ps_on: u32,
    /// Entries of the peak-shaving table.
    pub ps_n: u32,
    /// Offset of PS_WindSpeeds (m/s).
    pub ps_ws_off: u32,
    /// Offset of PS_BldPitchMin (rad).
    pub ps_pitch_off: u32,
    /// PA_Mode (0–2).
    pub pa_mode: u32,
    /// PA_CornerFreq (rad/s).
    pub pa_corner: f32,
    /// PA_Damping (-).
    pub pa_damping: f32,
    /// SD_Mode 1 (0 or 1).
    pub sd_on: u32,
    /// SD_TimeActivate (s).
    pub sd_time_activate: f32,
    /// SD_EnablePitch (0 or 1).
    pub sd_on_pitch: u32,
    /// SD_MaxPit (rad).
    pub sd_max_pit: f32,
    /// SD_PitchCornerFreq (rad/s).
    pub sd_pitch_corner: f32,
    /// SD_EnableYawError (0 or 1).
    pub sd_on_yaw_error: u32,
    /// SD_MaxYawError (deg).
    pub sd_max_yaw_error_deg: f32,
    /// SD_EnableGenSpeed (0 or 1).
    pub sd_on_gen_speed: u32,
    /// SD_MaxGenSpd (rad/s).
    pub sd_max_gen_spd: f32,
    /// SD_GenSpdCornerFreq (rad/s).
    pub sd_gen_spd_corner: f32,
    /// SD_EnableTime (0 or 1).
    pub sd_on_time: u32,
    /// SD_Time (s).
    pub sd_time: f32,
    /// SD_Method (1 or 2).
    pub sd_method: u32,
    /// Entries of SD_StageTime.
    pub sd_stage_time_n: u32,
    /// Offset of SD_StageTime (s).
    pub sd_stage_time_off: u32,
    /// Entries of SD_StagePitch.
    pub sd_stage_pitch_n: u32,
    /// Offset of SD_StagePitch (rad).
    pub sd_stage_pitch_off: u32,
    /// Stages with rates (entries of SD_MaxPitchRate).
    pub sd_rates_n: u32,
    /// Offset of SD_MaxTorqueRate (N·m/s).
    pub sd_torque_rate_off: u32,
    /// Offset of SD_MaxPitchRate (rad/s).
    pub sd_pitch_rate_off: u32,
    /// SU_Mode 1 (0 or 1).
    pub su_on: u32,
    /// SU_StartTime (s).
    pub su_start_time: f32,
    /// SU_FW_MinDuration (s).
    pub su_fw_min_duration: f32,
    /// SU_RotorSpeedThresh (rad/s).
    pub su_rotor_speed_thresh: f32,
    /// SU_RotorSpeedCornerFreq (rad/s).
    pub su_rotor_speed_corner: f32,
    /// Load stages of the start-up.
    pub su_n: u32,
    /// Offset of SU_LoadStages (-).
    pub su_load_off: u32,
    /// Offset of SU_LoadRampDuration (s).
    pub su_ramp_off: u32,
    /// Offset of SU_LoadHoldDuration (s).
    pub su_hold_off: u32,
    /// Pitch angles of the performance table.
    pub perf_pitch_n: u32,
    /// Offset of the performance table's pitch angles (deg).
    pub perf_pitch_off: u32,
    /// Tip-speed ratios of the performance table.
    pub perf_tsr_n: u32,
    /// Offset of the performance table's tip-speed ratios (-).
    pub perf_tsr_off: u32,
    /// Offset of Cp, row-major `[tsr][pitch]` (-).
    pub cp_off: u32,
}

/// [`RoscoParams`] as the GPU reads them: the header, then the tables.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RoscoTables {
    /// The scalars and the tables' places.
    pub header: RoscoHeader,
    /// Every table, one after another (units as in [`RoscoParams`]).
    pub data: Vec<f32>,
}

impl RoscoTables {
    /// The buffer's bytes: the header, then the tables (at least one word of them).
    pub fn bytes(&self) -> Vec<u8> {
        let mut b = bytemuck::bytes_of(&self.header).to_vec();
        b.extend_from_slice(bytemuck::cast_slice(&self.data));
        if self.data.is_empty() {
            b.extend_from_slice(&[0u8; 4]);
        }
        b
    }

    /// An upper bound on the loop trips of one controller update in
    /// `shaders/shared/rosco.wgsl`, for lavapipe's loop limiter: each table lookup scans its
    /// table (the gain schedule twice, the peak-shaving and pole tables once, two Cp lookups
    /// of two cells each), the notches, the shutdown's stages, and the estimator's loops
    /// (P's update: 3 + 9 + 27 trips; the state's correction: 3; P = (I − KH)P: 3 + 9).
    pub fn loop_trips(&self) -> u32 {
        let h = &self.header;
        let cp = 2 * (h.perf_tsr_n + h.perf_pitch_n);
        let ekf = (3 + 9 + 27) + 3 + (3 + 9);
        2 * h.gs_n + h.ps_n + h.we_n + cp + h.notch_n + h.sd_stage_pitch_n + ekf
    }
}

fn flag(b: bool) -> u32 {
    b as u32
}

/// Packs `r` for the GPU.
pub fn pack(r: &RoscoParams) -> RoscoTables {
    let mut data: Vec<f32> = Vec::new();
    let mut put = |xs: &[f32]| -> u32 {
        let off = data.len() as u32;
        data.extend_from_slice(xs);
        off
    };
    let notches: Vec<f32> = r
        .gen_speed_notches
        .iter()
        .take(4)
        .flat_map(|&(w, bn, bd)| [w, bn, bd])
        .collect();
    let notch_off = put(&notches);
    let gs_angles_off = put(&r.pc_gs_angles);
    let gs_kp_off = put(&r.pc_gs_kp);
    let gs_ki_off = put(&r.pc_gs_ki);
    let we_v_off = put(&r.we_fo_poles_v);
    let we_poles_off = put(&r.we_fo_poles);
    let ps_ws_off = put(&r.ps_wind_speeds);
    let ps_pitch_off = put(&r.ps_bld_pitch_min);
    let sd = r.sd.clone().unwrap_or_default();
    let sd_stage_time_off = put(&sd.stage_time);
    let sd_stage_pitch_off = put(&sd.stage_pitch);
    let sd_torque_rate_off = put(&sd.max_torque_rate);
    let sd_pitch_rate_off = put(&sd.max_pitch_rate);
    let su = r.su.clone().unwrap_or_default();
    let su_load_off = put(&su.load_stages);
    let su_ramp_off = put(&su.ramp);
    let su_hold_off = put(&su.hold);
    let perf_pitch_off = put(&r.perf_pitch_deg);
    let perf_tsr_off = put(&r.perf_tsr);
    let cp_off = put(&r.cp);
    let header = RoscoHeader {
        f_lpf_type: r.f_lpf_type,
        f_lpf_corner: r.f_lpf_corner,
        f_lpf_damping: r.f_lpf_damping,
        notch_n: (notches.len() / 3) as u32,
        notch_off,
        f_ss_corner: r.f_ss_corner,
        f_we_corner: r.f_we_corner,
        f_vs_ref_corner: r.f_vs_ref_corner,
        vs_control_mode: r.vs_control_mode,
        vs_const_power: flag(r.vs_const_power),
        gs_n: r.pc_gs_angles.len() as u32,
        gs_angles_off,
        gs_kp_off,
        gs_ki_off,
        pc_max_pit: r.pc_max_pit,
        pc_min_pit: r.pc_min_pit,
        pc_max_rat: r.pc_max_rat,
        pc_min_rat: r.pc_min_rat,
        pc_ref_spd: r.pc_ref_spd,
        pc_fine_pit: r.pc_fine_pit,
        pc_switch: r.pc_switch,
        vs_gen_eff_pct: r.vs_gen_eff_pct,
        vs_ar_sat_tq: r.vs_ar_sat_tq,
        vs_max_rat: r.vs_max_rat,
        vs_max_tq: r.vs_max_tq,
        vs_min_tq: r.vs_min_tq,
        vs_min_om_spd: r.vs_min_om_spd,
        vs_rgn2k: r.vs_rgn2k,
        vs_rt_pwr: r.vs_rt_pwr,
        vs_rt_tq: r.vs_rt_tq,
        vs_ref_spd: r.vs_ref_spd,
        vs_kp: r.vs_kp,
        vs_ki: r.vs_ki,
        vs_tsr_opt: r.vs_tsr_opt,
        ss_on: flag(r.ss_on),
        ss_vs_gain: r.ss_vs_gain,
        ss_pc_gain: r.ss_pc_gain,
        we_mode: r.we_mode,
        we_blade_radius: r.we_blade_radius,
        we_gearbox_ratio: r.we_gearbox_ratio,
        we_jtot: r.we_jtot,
        we_rho_air: r.we_rho_air,
        we_n: r.we_fo_poles_v.len().min(r.we_fo_poles.len()) as u32,
        we_v_off,
        we_poles_off,
        ps_on: flag(r.ps_on),
        ps_n: r.ps_wind_speeds.len().min(r.ps_bld_pitch_min.len()) as u32,
        ps_ws_off,
        ps_pitch_off,
        pa_mode: r.pa_mode,
        pa_corner: r.pa_corner,
        pa_damping: r.pa_damping,
        sd_on: flag(r.sd.is_some()),
        sd_time_activate: sd.time_activate,
        sd_on_pitch: flag(sd.on_pitch),
        sd_max_pit: sd.max_pit,
        sd_pitch_corner: sd.pitch_corner,
        sd_on_yaw_error: flag(sd.on_yaw_error),
        sd_max_yaw_error_deg: sd.max_yaw_error_deg,
        sd_on_gen_speed: flag(sd.on_gen_speed),
        sd_max_gen_spd: sd.max_gen_spd,
        sd_gen_spd_corner: sd.gen_spd_corner,
        sd_on_time: flag(sd.on_time),
        sd_time: sd.time,
        sd_method: sd.method,
        sd_stage_time_n: sd.stage_time.len() as u32,
        sd_stage_time_off,
        sd_stage_pitch_n: sd.stage_pitch.len() as u32,
        sd_stage_pitch_off,
        sd_rates_n: sd.max_pitch_rate.len().min(sd.max_torque_rate.len()) as u32,
        sd_torque_rate_off,
        sd_pitch_rate_off,
        su_on: flag(r.su.is_some()),
        su_start_time: su.start_time,
        su_fw_min_duration: su.fw_min_duration,
        su_rotor_speed_thresh: su.rotor_speed_thresh,
        su_rotor_speed_corner: su.rotor_speed_corner,
        su_n: su.load_stages.len().min(su.ramp.len()).min(su.hold.len()) as u32,
        su_load_off,
        su_ramp_off,
        su_hold_off,
        perf_pitch_n: r.perf_pitch_deg.len() as u32,
        perf_pitch_off,
        perf_tsr_n: r.perf_tsr.len() as u32,
        perf_tsr_off,
        cp_off,
    };
    RoscoTables { header, data }
}
