//! A ROSCO-compatible controller (NREL's Reference Open-Source Controller, 2.x), one discrete
//! update, in f32: the algorithms of ROSCO 2.10 for the modes the reference turbines'
//! DISCON.IN files use, written from ROSCO's documentation and its published description
//! (Abbas et al. 2022, "A reference open-source controller for fixed and floating offshore
//! wind turbines", Wind Energ. Sci. 7, 53–73), and checked against ROSCO's own library
//! (`tests/rosco_builtin.rs`).
//!
//! The order of one update is ROSCO's: measurements, filters, wind-speed estimate, set
//! points, state machine, setpoint smoothing, torque, then pitch. Every filter is the
//! bilinear (Tustin) discretisation ROSCO uses, reset to its input on the first call.
//!
//! What is covered: generator-speed low-pass filters (F_LPFType 1, 2) and notch filters; the
//! torque laws of VS_ControlMode 0–4 with VS_ConstPower 0 and 1; the gain-scheduled PI pitch
//! controller (PC_ControlMode 1); setpoint smoothing (SS_Mode 1); peak shaving (PS_Mode 1,
//! the minimum-pitch table); the wind-speed estimator (WE_Mode 0, the filtered hub-height
//! wind, and 2, the extended Kalman filter on the Cp table); rate and saturation limits; the
//! pitch actuator (PA_Mode 1, 2); ROSCO's shutdown (SD_Mode 1: triggers on pitch, yaw error,
//! generator speed or time; stages by time or by pitch); ROSCO's start-up (SU_Mode 1: held
//! before SU_StartTime, free-wheeling, then load stages, through the speed and torque
//! ratings PRC_R_Speed and PRC_R_Torque). Every other mode is refused when DISCON.IN is read
//! ([`crate::turbine::discon`]).
//!
//! The state lives in [`RoscoState`], the parameters in [`RoscoParams`]. This is the CPU
//! twin of `shaders/shared/rosco.wgsl` (same names, same order of operations; the GPU reads
//! the parameters packed by [`super::rosco_tables`]).

use bytemuck::{Pod, Zeroable};

/// A first-order low-pass filter's memory (bilinear discretisation): last input and output.
/// Keep in sync with `Lpf1` in `shaders/shared/rosco.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Lpf1 {
    /// Last input (signal units).
    pub x: f32,
    /// Last output (signal units).
    pub y: f32,
}

impl Lpf1 {
    /// One step of H(s) = ω / (s + ω) at corner `w` (rad/s) and step `dt` (s); `reset` sets
    /// the memory to `init` first.
    pub fn step(&mut self, u: f32, dt: f32, w: f32, reset: bool, init: f32) -> f32 {
        if reset {
            self.x = init;
            self.y = init;
        }
        // ROSCO's y = ((2 − ωΔt) y₋₁ + ωΔt (u + u₋₁)) / (2 + ωΔt), written as an increment
        // on y₋₁: the same in exact arithmetic, and exactly unit gain at DC in f32.
        let g = w * dt / (2.0 + w * dt);
        let y = self.y + g * (u + self.x - 2.0 * self.y);
        self.x = u;
        self.y = y;
        y
    }
}

/// A second-order filter's memory: the last two inputs and outputs. Keep in sync with
/// `Biquad` in `shaders/shared/rosco.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Biquad {
    /// Inputs one and two steps back.
    pub x: [f32; 2],
    /// Outputs one and two steps back.
    pub y: [f32; 2],
}

impl Biquad {
    fn run(&mut self, u: f32, b: [f32; 3], a: [f32; 2], reset: bool) -> f32 {
        if reset {
            self.x = [u; 2];
            self.y = [u; 2];
        }
        // y = Σ bᵢ xᵢ − a₀ y₋₁ − a₁ y₋₂ with Σ bᵢ = 1 + a₀ + a₁ (unit gain at DC, true of the
        // low-pass and the notch), written as an increment on y₋₁: the same in exact
        // arithmetic, but without the cancellation that leaves f32 a DC error of order
        // ε / (ωΔt)² when the poles sit near z = 1 (0.61 % for ROSCO's pitch filter at
        // 0.39 rad/s and Δt = 0.0125 s, 0.03 % at ωΔt = 0.015).
        let y0 = self.y[0];
        let y = y0 + b[0] * (u - y0) + b[1] * (self.x[0] - y0) + b[2] * (self.x[1] - y0)
            - a[1] * (self.y[1] - y0);
        self.x = [u, self.x[0]];
        self.y = [y, self.y[0]];
        y
    }

    /// One step of the low-pass H(s) = ω² / (s² + 2ζωs + ω²), bilinear, at corner `w`
    /// (rad/s) and damping `z` (-).
    pub fn low_pass(&mut self, u: f32, dt: f32, w: f32, z: f32, reset: bool) -> f32 {
        let w2 = dt * dt * w * w;
        let a2 = w2 + 4.0 + 4.0 * z * w * dt;
        let a1 = 2.0 * w2 - 8.0;
        let a0 = w2 + 4.0 - 4.0 * z * w * dt;
        self.run(
            u,
            [w2 / a2, 2.0 * w2 / a2, w2 / a2],
            [a1 / a2, a0 / a2],
            reset,
        )
    }

    /// One step of the notch H(s) = (s² + 2β_num ωs + ω²) / (s² + 2β_den ωs + ω²), bilinear,
    /// at `w` (rad/s).
    pub fn notch(&mut self, u: f32, dt: f32, w: f32, b_num: f32, b_den: f32, reset: bool) -> f32 {
        let k = 2.0 / dt;
        let den = k * k + 2.0 * w * b_den * k + w * w;
        let b2 = (k * k + 2.0 * w * b_num * k + w * w) / den;
        let b1 = (2.0 * w * w - 2.0 * k * k) / den;
        let b0 = (k * k - 2.0 * w * b_num * k + w * w) / den;
        let a0 = (k * k - 2.0 * w * b_den * k + w * w) / den;
        self.run(u, [b2, b1, b0], [b1, a0], reset)
    }
}

/// ROSCO's parameters, from DISCON.IN and its rotor-performance file (SI units, radians; the
/// performance table's pitch in degrees, as ROSCO keeps it).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RoscoParams {
    /// F_LPFType: 1 first-order, 2 second-order generator-speed filter (-).
    pub f_lpf_type: u32,
    /// F_LPFCornerFreq (rad/s).
    pub f_lpf_corner: f32,
    /// F_LPFDamping (-), second-order filter only.
    pub f_lpf_damping: f32,
    /// Notch filters on the generator speed: (frequency rad/s, β_num, β_den).
    pub gen_speed_notches: Vec<(f32, f32, f32)>,
    /// F_SSCornerFreq (rad/s).
    pub f_ss_corner: f32,
    /// F_WECornerFreq (rad/s).
    pub f_we_corner: f32,
    /// F_VSRefSpdCornerFreq (rad/s).
    pub f_vs_ref_corner: f32,
    /// VS_ControlMode (0–4).
    pub vs_control_mode: u32,
    /// VS_ConstPower: 1 constant power above rated, 0 constant torque.
    pub vs_const_power: bool,
    /// PC_GS_angles (rad).
    pub pc_gs_angles: Vec<f32>,
    /// PC_GS_KP (s).
    pub pc_gs_kp: Vec<f32>,
    /// PC_GS_KI (-).
    pub pc_gs_ki: Vec<f32>,
    /// PC_MaxPit (rad).
    pub pc_max_pit: f32,
    /// PC_MinPit (rad).
    pub pc_min_pit: f32,
    /// PC_MaxRat (rad/s).
    pub pc_max_rat: f32,
    /// PC_MinRat (rad/s, negative).
    pub pc_min_rat: f32,
    /// PC_RefSpd: generator speed set point of the pitch controller (rad/s).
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
    /// VS_KP (first entry) (N·m·s/rad).
    pub vs_kp: f32,
    /// VS_KI (first entry) (N·m/rad).
    pub vs_ki: f32,
    /// VS_TSRopt (-).
    pub vs_tsr_opt: f32,
    /// SS_Mode 1: setpoint smoothing on.
    pub ss_on: bool,
    /// SS_VSGain (-).
    pub ss_vs_gain: f32,
    /// SS_PCGain (-).
    pub ss_pc_gain: f32,
    /// WE_Mode: 0 filtered hub-height wind, 2 extended Kalman filter.
    pub we_mode: u32,
    /// WE_BladeRadius (m).
    pub we_blade_radius: f32,
    /// WE_GearboxRatio (-).
    pub we_gearbox_ratio: f32,
    /// WE_Jtot: drivetrain inertia on the low-speed shaft (kg·m²).
    pub we_jtot: f32,
    /// WE_RhoAir (kg/m³).
    pub we_rho_air: f32,
    /// WE_FOPoles_v (m/s).
    pub we_fo_poles_v: Vec<f32>,
    /// WE_FOPoles (1/s).
    pub we_fo_poles: Vec<f32>,
    /// PS_Mode 1: minimum pitch from the peak-shaving table.
    pub ps_on: bool,
    /// PS_WindSpeeds (m/s).
    pub ps_wind_speeds: Vec<f32>,
    /// PS_BldPitchMin (rad).
    pub ps_bld_pitch_min: Vec<f32>,
    /// PA_Mode: 0 none, 1 first-order, 2 second-order pitch actuator.
    pub pa_mode: u32,
    /// PA_CornerFreq (rad/s).
    pub pa_corner: f32,
    /// PA_Damping (-).
    pub pa_damping: f32,
    /// SD_Mode 1: ROSCO's shutdown, with its triggers and stages.
    pub sd: Option<Shutdown>,
    /// SU_Mode 1: ROSCO's start-up, with its free-wheeling and load stages.
    pub su: Option<Startup>,
    /// Whether DISCON.IN asked for individual pitch (IPC_ControlMode ≠ 0) and it was left out
    /// (`ignore_ipc`).
    pub ipc_ignored: bool,
    /// Performance table pitch angles (deg), the columns of `cp`.
    pub perf_pitch_deg: Vec<f32>,
    /// Performance table tip-speed ratios (-), the rows of `cp`.
    pub perf_tsr: Vec<f32>,
    /// Power coefficient, row-major `[tsr][pitch]` (-).
    pub cp: Vec<f32>,
}

/// ROSCO's shutdown (SD_Mode 1): what triggers it and how fast pitch and torque then move.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Shutdown {
    /// SD_TimeActivate: no trigger before this time (s).
    pub time_activate: f32,
    /// SD_EnablePitch, with SD_MaxPit (rad) on the pitch filtered at SD_PitchCornerFreq.
    pub on_pitch: bool,
    /// SD_MaxPit (rad).
    pub max_pit: f32,
    /// SD_PitchCornerFreq (rad/s).
    pub pitch_corner: f32,
    /// SD_EnableYawError, with SD_MaxYawError (deg); gale's yaw error is 0.
    pub on_yaw_error: bool,
    /// SD_MaxYawError (deg).
    pub max_yaw_error_deg: f32,
    /// SD_EnableGenSpeed, with SD_MaxGenSpd (rad/s) on the generator speed filtered at
    /// SD_GenSpdCornerFreq.
    pub on_gen_speed: bool,
    /// SD_MaxGenSpd (rad/s).
    pub max_gen_spd: f32,
    /// SD_GenSpdCornerFreq (rad/s).
    pub gen_spd_corner: f32,
    /// SD_EnableTime, at SD_Time (s).
    pub on_time: bool,
    /// SD_Time (s).
    pub time: f32,
    /// SD_Method: 1 stages by time (SD_StageTime), 2 by pitch (SD_StagePitch).
    pub method: u32,
    /// SD_StageTime (s), method 1.
    pub stage_time: Vec<f32>,
    /// SD_StagePitch (rad), method 2.
    pub stage_pitch: Vec<f32>,
    /// SD_MaxTorqueRate per stage (N·m/s).
    pub max_torque_rate: Vec<f32>,
    /// SD_MaxPitchRate per stage (rad/s).
    pub max_pitch_rate: Vec<f32>,
}

/// ROSCO's start-up (SU_Mode 1). Before `start_time` the pitch is held and the generator
/// is off; then the rotor free-wheels (the generator still off, the pitch controller's speed
/// set point lowered to `rotor_speed_thresh` at the generator, WE_GearboxRatio times it) until its
/// filtered speed has stayed above 0.95 `rotor_speed_thresh` for `fw_min_duration`; then
/// each load stage ramps the torque rating (PRC_R_Torque) to its fraction of rated torque
/// over its ramp duration (a smooth cubic step, ROSCO's `sigma`) and holds it; the first
/// stage also ramps the speed rating (PRC_R_Speed) to 1.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Startup {
    /// SU_StartTime (s).
    pub start_time: f32,
    /// SU_FW_MinDuration (s).
    pub fw_min_duration: f32,
    /// SU_RotorSpeedThresh (rad/s, compared with the rotor speed).
    pub rotor_speed_thresh: f32,
    /// SU_RotorSpeedCornerFreq (rad/s).
    pub rotor_speed_corner: f32,
    /// SU_LoadStages: each stage's torque as a fraction of rated (-).
    pub load_stages: Vec<f32>,
    /// SU_LoadRampDuration per stage (s, > 0).
    pub ramp: Vec<f32>,
    /// SU_LoadHoldDuration per stage (s).
    pub hold: Vec<f32>,
}

impl RoscoParams {
    /// VS_MinOMTq: the region-2 law's torque at the minimum speed (N·m).
    pub fn vs_min_om_tq(&self) -> f32 {
        self.vs_rgn2k * self.vs_min_om_spd * self.vs_min_om_spd
    }

    /// VS_MaxOMTq: the region-2 law's torque at rated speed (N·m).
    pub fn vs_max_om_tq(&self) -> f32 {
        self.vs_rgn2k * self.vs_ref_spd * self.vs_ref_spd
    }

    /// The power coefficient at pitch `pitch_deg` (deg) and tip-speed ratio `tsr` (-):
    /// bilinear, held at the table's edges (-).
    pub fn cp_at(&self, pitch_deg: f32, tsr: f32) -> f32 {
        let (i, fi) = cell(&self.perf_tsr, tsr);
        let (j, fj) = cell(&self.perf_pitch_deg, pitch_deg);
        let n = self.perf_pitch_deg.len();
        let at = |r: usize, c: usize| self.cp[r * n + c];
        let r0 = at(i, j) + (at(i, j + 1) - at(i, j)) * fj;
        let r1 = at(i + 1, j) + (at(i + 1, j + 1) - at(i + 1, j)) * fj;
        r0 + (r1 - r0) * fi
    }
}

/// The cell of increasing `xs` holding `x` and the fraction across it, held at the ends.
fn cell(xs: &[f32], x: f32) -> (usize, f32) {
    let n = xs.len();
    if n < 2 || x.is_nan() || x <= xs[0] {
        return (0, 0.0);
    }
    if x >= xs[n - 1] {
        return (n - 2, 1.0);
    }
    let i = xs.partition_point(|&v| v < x).clamp(1, n - 1) - 1;
    (i, (x - xs[i]) / (xs[i + 1] - xs[i]))
}

/// Linear interpolation in the table (`xs` increasing), held at its ends (ROSCO's
/// `interp1d`).
pub fn interp1(xs: &[f32], ys: &[f32], x: f32) -> f32 {
    if xs.is_empty() {
        return 0.0;
    }
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[xs.len() - 1] {
        return ys[xs.len() - 1];
    }
    let (i, f) = cell(xs, x);
    ys[i] + (ys[i + 1] - ys[i]) * f
}

/// The extended Kalman filter's state: rotor speed, turbulent and mean wind, and the 3×3
/// covariance and gain. Keep in sync with `Ekf` in `shaders/shared/rosco.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Ekf {
    /// Estimated rotor speed (rad/s).
    pub om_r: f32,
    /// Turbulent wind component (m/s).
    pub v_t: f32,
    /// Mean wind component (m/s).
    pub v_m: f32,
    /// Covariance, row-major.
    pub p: [f32; 9],
    /// Kalman gain.
    pub k: [f32; 3],
}

impl Ekf {
    /// The hub wind the filter sees, turbulent plus mean (m/s).
    pub fn v_h(&self) -> f32 {
        self.v_t + self.v_m
    }
}

/// What ROSCO measures at one call (SI units). Keep in sync with `Measured` in
/// `shaders/shared/rosco.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Measured {
    /// Generator speed (rad/s), `avrSWAP(20)`.
    pub gen_speed: f32,
    /// Rotor speed (rad/s), `avrSWAP(21)`.
    pub rot_speed: f32,
    /// Electrical power (W), `avrSWAP(15)`.
    pub gen_power: f32,
    /// Hub-height wind speed (m/s), `avrSWAP(27)`.
    pub hub_wind: f32,
    /// Collective blade pitch (rad), `avrSWAP(4)`: read on the first call only (afterwards the
    /// controller takes its own last command as the pitch, as ROSCO does).
    pub pitch: f32,
    /// Simulation time (s), `avrSWAP(2)`.
    pub time: f32,
}

/// ROSCO's memory between calls for one turbine; all zero before the first call. Keep in
/// sync with `RoscoState` in `shaders/shared/rosco.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct RoscoState {
    /// Whether the first call has been made (0 or 1).
    pub started: u32,
    /// Generator-speed filter (first-order).
    pub f_gen: Lpf1,
    /// Rotor-speed filter (first-order).
    pub f_rot: Lpf1,
    /// Generator-speed filter (second-order).
    pub f_gen2: Biquad,
    /// Rotor-speed filter (second-order).
    pub f_rot2: Biquad,
    /// Generator-speed notch filters (at most four).
    pub f_notch: [Biquad; 4],
    /// Filter of the wind-speed estimate for peak shaving.
    pub f_we_vw: Lpf1,
    /// Filter of the last torque command, for the estimator.
    pub f_trq: Biquad,
    /// Filter of the pitch, for the gain schedule.
    pub f_pitch: Biquad,
    /// Filter of the measured hub-height wind.
    pub f_hub: Lpf1,
    /// Filter of the torque controller's speed reference.
    pub f_vs_ref: Lpf1,
    /// Filter of the setpoint smoother's speed shift.
    pub f_ss: Lpf1,
    /// Pitch actuator (first- or second-order).
    pub f_pa1: Lpf1,
    /// Pitch actuator (second-order).
    pub f_pa2: Biquad,
    /// Integral terms: torque (TSR tracking or above rated), torque below rated, pitch.
    pub i_vs: f32,
    /// Integral term of the below-rated torque PI (VS_ControlMode 1) (N·m).
    pub i_vs_br: f32,
    /// Integral term of the pitch PI (rad).
    pub i_pc: f32,
    /// Rate limiters' last outputs: torque (N·m), collective pitch, blade pitch, actuator
    /// pitch (rad).
    pub rl: [f32; 4],
    /// The estimator.
    pub ekf: Ekf,
    /// Wind-speed estimate (m/s).
    pub we_vw: f32,
    /// Whether the estimator's inputs were within its table at the last call (0 or 1).
    pub we_op: u32,
    /// The previous call's minimum pitch (rad).
    pub pc_min_pit: f32,
    /// Speed shift of the setpoint smoother (rad/s).
    pub ss_del_omega: f32,
    /// Last torque command (N·m).
    pub gen_tq: f32,
    /// Last electrical power measured (W).
    pub last_gen_pwr: f32,
    /// Last pitch command after the actuator (rad).
    pub pitch_act: f32,
    /// Torque PIs of VS_ControlMode 1, above and below rated (N·m).
    pub gen_ar_tq: f32,
    /// Below-rated torque PI output (N·m).
    pub gen_br_tq: f32,
    /// Shutdown: what triggered it (ROSCO's SD_Trigger: 0 none, 1 pitch, 2 yaw error, 3
    /// generator speed, 4 time).
    pub sd_trigger: u32,
    /// Shutdown stage (0 before it starts).
    pub sd_stage: u32,
    /// When the stage began (s).
    pub sd_stage_start: f32,
    /// The stage's pitch rate (rad/s) and torque rate (N·m/s).
    pub sd_rates: [f32; 2],
    /// Shutdown's pitch and torque commands (rad, N·m).
    pub sd_com: [f32; 2],
    /// Shutdown's filters of the pitch and the generator speed.
    pub f_sd: [Lpf1; 2],
    /// Start-up stage (ROSCO's SU_Stage): −1 before SU_StartTime, 1 free-wheeling, 2… the
    /// load stages, 0 done (and without a start-up).
    pub su_stage: i32,
    /// When the start-up's stage began (s).
    pub su_stage_start: f32,
    /// Start-up's filter of the rotor speed.
    pub f_su: Lpf1,
}

/// The demands of one call. Keep in sync with `Demand` in `shaders/shared/rosco.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Demand {
    /// Generator torque (N·m), never negative.
    pub gen_torque: f32,
    /// Collective blade pitch (rad).
    pub pitch: f32,
}

fn sat(x: f32, lo: f32, hi: f32) -> f32 {
    x.max(lo).min(hi)
}

/// ROSCO's PI controller with its integral saturated to the output's limits; on `reset`
/// the integral and the output are `i0`.
#[allow(clippy::too_many_arguments)]
fn pi(
    i: &mut f32,
    err: f32,
    kp: f32,
    ki: f32,
    lo: f32,
    hi: f32,
    dt: f32,
    i0: f32,
    reset: bool,
) -> f32 {
    if reset {
        *i = i0;
        return i0;
    }
    *i = sat(*i + dt * ki * err, lo, hi);
    sat(kp * err + *i, lo, hi)
}

/// A rate limit on `u` (from `lo` to `hi` per second); on `reset` the output is `init`.
fn rate_limit(last: &mut f32, u: f32, lo: f32, hi: f32, dt: f32, reset: bool, init: f32) -> f32 {
    if reset {
        *last = init;
        return init;
    }
    let y = *last + sat((u - *last) / dt, lo, hi) * dt;
    *last = y;
    y
}

/// The estimator's update: ROSCO's WE_Mode 2 (extended Kalman filter on the rotor's speed,
/// with a turbulent and a mean wind state) or WE_Mode 0 (the filtered hub wind).
#[allow(clippy::too_many_arguments)]
fn wind_estimate(
    r: &RoscoParams,
    st: &mut RoscoState,
    rot_f: f32,
    trq_f: f32,
    pitch: f32,
    hub: f32,
    dt: f32,
    first: bool,
) {
    let floor_speed = 0.25 * r.vs_min_om_spd / r.we_gearbox_ratio;
    let speed = if rot_f < floor_speed {
        floor_speed + f32::EPSILON
    } else {
        rot_f
    };
    let max_pitch = if r.we_mode > 0 {
        r.perf_pitch_deg.last().copied().unwrap_or(0.0).to_radians()
    } else {
        0.0
    };
    let pitch_in = sat(pitch, r.pc_min_pit, max_pitch);
    let trq_in = if trq_f < 1e-4 * r.vs_rt_tq {
        1e-4 * r.vs_rt_tq
    } else {
        trq_f
    };
    let op_last = st.we_op;
    st.we_op = (pitch_in == pitch && trq_in == trq_f && speed == rot_f) as u32;
    let mut restart = first;
    if r.we_mode > 0 && st.we_op != op_last {
        restart = true;
    }
    let hub_f = st
        .f_hub
        .step(hub, dt, r.f_we_corner / 10.0, restart, st.we_vw);
    if r.we_mode != 2 || st.we_op == 0 {
        st.we_vw = hub_f;
        return;
    }
    let e = &mut st.ekf;
    if restart {
        e.om_r = speed;
        e.v_t = 0.0;
        e.v_m = hub_f.max(3.0);
        e.p = [0.01, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0, 1.0];
        e.k = [0.0; 3];
        st.we_vw = e.v_h();
        return;
    }
    let v_h = e.v_h();
    let l = 6.0 * r.we_blade_radius;
    let ti = 0.18f32;
    let r_m = 0.02f32;
    let a_op = interp1(&r.we_fo_poles_v, &r.we_fo_poles, v_h);
    let tsr = speed.max(f32::EPSILON) * r.we_blade_radius / v_h;
    let cp_op = r.cp_at(pitch_in.to_degrees(), tsr).max(0.0);
    let area = std::f32::consts::PI * r.we_blade_radius * r.we_blade_radius;
    let f12 = 1.0 / (2.0 * r.we_jtot) * r.we_rho_air * area / e.om_r * 3.0 * cp_op * v_h * v_h;
    let pi_l = std::f32::consts::PI / (2.0 * l);
    // F (row-major): [a_op, f12, f12; 0, -π v_m / 2L, -π v_t / 2L; 0, 0, 0].
    let f = [
        a_op,
        f12,
        f12,
        0.0,
        -pi_l * e.v_m,
        -pi_l * e.v_t,
        0.0,
        0.0,
        0.0,
    ];
    let q = [
        1e-5,
        std::f32::consts::PI * e.v_m.powi(3) * ti * ti / l,
        4.0 / 600.0,
    ];
    // The aerodynamic torque at the last estimate (ROSCO's AeroDynTorque).
    let vw = st.we_vw.max(f32::EPSILON);
    let cp_tau = r.cp_at(pitch_in.to_degrees(), speed * r.we_blade_radius / vw);
    let tau_r = (0.5 * r.we_rho_air * area * st.we_vw.powi(3) / speed * cp_tau).max(0.0);
    let a = pi_l * e.v_m;
    let mut xh = [
        e.om_r + dt * (tau_r - r.we_gearbox_ratio * trq_in) / r.we_jtot,
        e.v_t + dt * (-a * e.v_t),
        e.v_m,
    ];
    // P += dt (F P + P Fᵀ + Q − K R Kᵀ).
    let p = e.p;
    let mut pn = [0.0f32; 9];
    for i in 0..3 {
        for j in 0..3 {
            let mut fp = 0.0;
            let mut pf = 0.0;
            for k in 0..3 {
                fp += f[i * 3 + k] * p[k * 3 + j];
                pf += p[i * 3 + k] * f[j * 3 + k];
            }
            let qij = if i == j { q[i] } else { 0.0 };
            pn[i * 3 + j] = p[i * 3 + j] + dt * (fp + pf + qij - e.k[i] * r_m * e.k[j]);
        }
    }
    let s = pn[0] + r_m;
    let k = [pn[0] / s, pn[3] / s, pn[6] / s];
    let innovation = speed - e.om_r;
    for i in 0..3 {
        xh[i] += k[i] * innovation;
    }
    // P = (I − K H) P with H = [1, 0, 0].
    let mut pu = [0.0f32; 9];
    for i in 0..3 {
        for j in 0..3 {
            pu[i * 3 + j] = pn[i * 3 + j] - k[i] * pn[j];
        }
    }
    e.p = pu;
    e.k = k;
    e.om_r = xh[0].max(f32::EPSILON);
    e.v_t = xh[1];
    e.v_m = xh[2];
    if e.v_h().is_nan() {
        e.om_r = speed;
        e.v_t = 0.0;
        e.v_m = hub;
    }
    st.we_vw = e.v_h();
}

/// ROSCO's shutdown block: the triggers, then the stage and its rates.
#[allow(clippy::too_many_arguments)]
fn shutdown(
    sd: &Shutdown,
    r: &RoscoParams,
    st: &mut RoscoState,
    m: &Measured,
    pitch: f32,
    dt: f32,
    first: bool,
) {
    if first {
        st.sd_trigger = 0;
    }
    let pitch_f = st.f_sd[0].step(pitch, dt, sd.pitch_corner, first, pitch);
    let gen_f = st.f_sd[1].step(m.gen_speed, dt, sd.gen_spd_corner, first, m.gen_speed);
    // The nacelle vane (yaw error) is 0 in gale, and so is its filtered value.
    let yaw_error_deg = 0.0f32;
    if st.sd_trigger == 0 && m.time >= sd.time_activate {
        if sd.on_pitch && pitch_f > sd.max_pit {
            st.sd_trigger = 1;
        }
        if sd.on_yaw_error && yaw_error_deg.abs() > sd.max_yaw_error_deg {
            st.sd_trigger = 2;
        }
        if sd.on_gen_speed && gen_f > sd.max_gen_spd {
            st.sd_trigger = 3;
        }
        if sd.on_time && m.time > sd.time {
            st.sd_trigger = 4;
        }
    }
    let n = sd.max_pitch_rate.len() as u32;
    if st.sd_stage == 0 {
        if st.sd_trigger > 0 {
            st.sd_stage = 1;
            st.sd_stage_start = m.time;
        }
        st.sd_rates = [0.0, 0.0];
        return;
    }
    if sd.method == 2 {
        for (i, &p) in sd.stage_pitch.iter().enumerate() {
            if pitch >= p {
                st.sd_stage = i as u32 + 2;
            }
        }
    }
    if st.sd_stage > n {
        st.sd_rates = [r.pc_max_rat, r.vs_max_rat];
    } else {
        let k = (st.sd_stage - 1) as usize;
        st.sd_rates = [sd.max_pitch_rate[k], sd.max_torque_rate[k]];
        if sd.method == 1 && m.time >= st.sd_stage_start + sd.stage_time[k] {
            st.sd_stage += 1;
            st.sd_stage_start = m.time;
        }
    }
}

/// ROSCO's smooth step `sigma` from `y0` at `x0` to `y1` at `x1` (x1 > x0): the cubic with
/// zero slope at both ends, 3s² − 2s³ in s = (x − x0)/(x1 − x0). ROSCO expands it in powers
/// of x, which in f32 at x ≈ 100 s would lose every digit; the value is the same.
fn sigma(x: f32, x0: f32, x1: f32, y0: f32, y1: f32) -> f32 {
    if x < x0 {
        return y0;
    }
    if x > x1 {
        return y1;
    }
    let s = (x - x0) / (x1 - x0);
    y0 + (y1 - y0) * (s * s * (3.0 - 2.0 * s))
}

/// ROSCO's start-up block: advances the stage and gives the speed and torque ratings
/// `[PRC_R_Speed, PRC_R_Torque]` (-) of this call.
fn startup(
    su: &Startup,
    r: &RoscoParams,
    st: &mut RoscoState,
    m: &Measured,
    dt: f32,
    first: bool,
) -> [f32; 2] {
    let rot_f = st
        .f_su
        .step(m.rot_speed, dt, su.rotor_speed_corner, first, m.rot_speed);
    if first {
        st.su_stage = -1;
    }
    let n = su.load_stages.len() as i32;
    if st.su_stage == -1 && m.time > su.start_time {
        st.su_stage = 1;
    }
    if st.su_stage == 1 && rot_f < 0.95 * su.rotor_speed_thresh {
        st.su_stage_start = m.time;
    }
    if st.su_stage == 1 && m.time >= su.fw_min_duration + st.su_stage_start {
        st.su_stage_start = m.time;
        st.su_stage = 2;
    }
    if st.su_stage >= 2 && st.su_stage <= n + 1 {
        let k = (st.su_stage - 2) as usize;
        if m.time >= st.su_stage_start + su.ramp[k] + su.hold[k] {
            st.su_stage += 1;
            st.su_stage_start = m.time;
        }
    }
    let (mut r_speed, mut r_torque) = (1.0f32, 1.0f32);
    let mut prev = 0.0f32;
    // The threshold as a generator speed over the pitch controller's set point (ROSCO
    // 2.10.6; 2.10.3 left out the gearbox ratio).
    let low = su.rotor_speed_thresh * r.we_gearbox_ratio / r.pc_ref_spd;
    if st.su_stage == 1 {
        r_speed = low;
    } else if st.su_stage == 2 {
        r_speed = sigma(
            m.time,
            st.su_stage_start,
            st.su_stage_start + su.ramp[0],
            low,
            1.0,
        );
    } else if st.su_stage >= 3 && st.su_stage <= n + 1 {
        prev = su.load_stages[(st.su_stage - 3) as usize];
    } else if st.su_stage == n + 2 {
        st.su_stage = 0;
    }
    if st.su_stage == 1 || st.su_stage == -1 {
        r_torque = 0.0;
    } else if st.su_stage >= 2 && st.su_stage <= n + 1 {
        let k = (st.su_stage - 2) as usize;
        let end = st.su_stage_start + su.ramp[k];
        r_torque = if m.time < end {
            sigma(m.time, st.su_stage_start, end, prev, su.load_stages[k])
        } else {
            su.load_stages[k]
        };
    }
    [r_speed, r_torque]
}

/// One call of the controller at step `dt` (s) with measurements `m`: updates `st` and gives
/// the demands. The first call (`st.started` 0) initialises every filter and integrator
/// from the measurements, as ROSCO's first call does.
pub fn rosco_update(r: &RoscoParams, st: &mut RoscoState, m: &Measured, dt: f32) -> Demand {
    let first = st.started == 0;
    let eff = r.vs_gen_eff_pct / 100.0;
    let mut gen_power = m.gen_power;
    if first {
        st.started = 1;
        st.pitch_act = m.pitch;
        st.we_vw = m.hub_wind;
        st.we_op = 1;
        st.ss_del_omega = 0.0;
        st.gen_tq = if m.gen_speed > 0.98 * r.pc_ref_spd {
            r.vs_rt_tq
        } else {
            r.vs_rt_tq.min(r.vs_rgn2k * m.gen_speed * m.gen_speed)
        };
        gen_power = st.gen_tq * m.gen_speed * eff;
    }
    let pitch = st.pitch_act;

    // Measurement filters.
    let (mut gen_f, rot_f) = if r.f_lpf_type == 2 {
        (
            st.f_gen2
                .low_pass(m.gen_speed, dt, r.f_lpf_corner, r.f_lpf_damping, first),
            st.f_rot2
                .low_pass(m.rot_speed, dt, r.f_lpf_corner, r.f_lpf_damping, first),
        )
    } else {
        (
            st.f_gen
                .step(m.gen_speed, dt, r.f_lpf_corner, first, m.gen_speed),
            st.f_rot
                .step(m.rot_speed, dt, r.f_lpf_corner, first, m.rot_speed),
        )
    };
    for (f, &(w, bn, bd)) in st.f_notch.iter_mut().zip(&r.gen_speed_notches) {
        gen_f = f.notch(gen_f, dt, w, bn, bd, first);
    }
    let we_vw_f = st
        .f_we_vw
        .step(st.we_vw, dt, r.f_we_corner, first, st.we_vw);
    let trq_f = st.f_trq.low_pass(st.gen_tq, dt, r.f_lpf_corner, 0.7, first);
    let pitch_f = st
        .f_pitch
        .low_pass(pitch, dt, r.f_lpf_corner * 0.25, 0.7, first);

    if let Some(sd) = &r.sd {
        shutdown(sd, r, st, m, pitch, dt, first);
    }
    wind_estimate(r, st, rot_f, trq_f, pitch, m.hub_wind, dt, first);
    // The start-up's speed and torque ratings (1 and 1 without one, as ROSCO's power
    // reference control sets them with PRC_Mode 0).
    let [r_speed, r_torque] = match &r.su {
        Some(su) => startup(su, r, st, m, dt, first),
        None => [1.0, 1.0],
    };
    let held = r.su.is_some() && st.su_stage == -1;

    // Set points.
    let pc_ref_prc = r.pc_ref_spd * r_speed;
    let pc_ref = if st.ss_del_omega < 0.0 {
        pc_ref_prc - st.ss_del_omega
    } else {
        pc_ref_prc
    };
    let pc_err = pc_ref - gen_f;
    let vs_ref_tsr = match r.vs_control_mode {
        2 => r.vs_tsr_opt * st.we_vw / r.we_blade_radius * r.we_gearbox_ratio,
        3 => (gen_power.max(0.0) / eff / r.vs_rgn2k).cbrt(),
        4 => (st.gen_tq.max(0.0) / r.vs_rgn2k).sqrt(),
        _ => r.vs_ref_spd,
    };
    let mut vs_ref = st
        .f_vs_ref
        .step(vs_ref_tsr, dt, r.f_vs_ref_corner, first, vs_ref_tsr);
    vs_ref = sat(vs_ref, r.vs_min_om_spd, r.vs_ref_spd * r_speed);
    if st.ss_del_omega > 0.0 {
        vs_ref -= st.ss_del_omega;
    }
    vs_ref = vs_ref.max(r.vs_min_om_spd);
    let vs_err = vs_ref - gen_f;
    let vs_err_br = r.vs_min_om_spd - gen_f;
    let rgn3_pitch = st.pc_min_pit + r.pc_switch;

    // State machine: whether the pitch controller is on, and the torque controller's region
    // (ROSCO's VS_State: 1 = 1½, 2, 3 = 2½, 4 constant torque, 5 constant power, 0
    // undefined), both found anew at every call.
    let (ctq, cpw) = (4, 5);
    let (pc_on, vs_state) = if first {
        if pitch >= rgn3_pitch {
            (true, if r.vs_const_power { cpw } else { ctq })
        } else {
            (false, 2)
        }
    } else {
        let region = if pitch >= rgn3_pitch {
            if r.vs_const_power { cpw } else { ctq }
        } else if st.gen_ar_tq >= r.vs_max_om_tq() * 1.01 {
            3
        } else if gen_f < r.vs_ref_spd && st.gen_br_tq >= r.vs_min_om_tq() {
            2
        } else if st.gen_br_tq < r.vs_min_om_tq() {
            1
        } else {
            0
        };
        (true, region)
    };

    // Setpoint smoothing.
    st.ss_del_omega = if r.ss_on {
        let d = ((pitch - st.pc_min_pit) / 0.524 * r.ss_vs_gain
            - (r.vs_rt_pwr * (r_speed * r_torque) - st.last_gen_pwr) / r.vs_rt_pwr * r.ss_pc_gain)
            * r.pc_ref_spd;
        st.f_ss.step(d, dt, r.f_ss_corner, first, d)
    } else {
        0.0
    };

    // Torque.
    let komega2 = r.vs_rgn2k * gen_f * gen_f;
    let const_pwr_tq = r.vs_rt_pwr / eff / gen_f * r_torque;
    let max_tq = if r.vs_const_power {
        const_pwr_tq.min(r.vs_max_tq)
    } else {
        r.vs_rt_tq * r_torque
    };
    let mut tq = match r.vs_control_mode {
        2..=4 => pi(
            &mut st.i_vs,
            vs_err,
            r.vs_kp,
            r.vs_ki,
            r.vs_min_tq,
            max_tq,
            dt,
            st.gen_tq,
            first,
        ),
        1 => {
            let (lo, hi) = (r.vs_min_om_tq(), r.vs_max_om_tq());
            st.gen_ar_tq = pi(
                &mut st.i_vs,
                vs_err,
                r.vs_kp,
                r.vs_ki,
                hi,
                r.vs_ar_sat_tq,
                dt,
                hi,
                first,
            );
            st.gen_br_tq = pi(
                &mut st.i_vs_br,
                vs_err_br,
                r.vs_kp,
                r.vs_ki,
                r.vs_min_tq,
                lo,
                dt,
                lo,
                first,
            );
            match vs_state {
                1 => st.gen_br_tq,
                2 => komega2,
                3 => st.gen_ar_tq,
                4 => r.vs_rt_tq,
                5 => const_pwr_tq,
                _ => st.gen_tq,
            }
        }
        _ => 0.0,
    };
    if st.sd_trigger == 0 {
        st.sd_com[1] = tq;
    } else {
        st.sd_com[1] = sat(st.sd_com[1] - st.sd_rates[1] * dt, r.vs_min_tq, r.vs_max_tq);
        tq = st.sd_com[1];
    }
    tq = sat(tq, r.vs_min_tq, r.vs_max_tq.min(max_tq));
    tq = rate_limit(
        &mut st.rl[0],
        tq,
        -r.vs_max_rat,
        r.vs_max_rat,
        dt,
        first,
        tq,
    );
    st.gen_tq = tq;
    st.last_gen_pwr = gen_power;

    // Pitch.
    let mut max_pit = if pc_on { r.pc_max_pit } else { r.pc_fine_pit };
    let mut min_pit = st.pc_min_pit;
    if held {
        // Before the start-up begins the pitch is held where it is.
        (min_pit, max_pit) = (pitch, pitch);
    }
    let kp = interp1(&r.pc_gs_angles, &r.pc_gs_kp, pitch_f);
    let ki = interp1(&r.pc_gs_angles, &r.pc_gs_ki, pitch_f);
    let mut com = pi(
        &mut st.i_pc,
        pc_err,
        kp,
        ki,
        min_pit,
        max_pit,
        dt,
        pitch,
        first,
    );
    st.pc_min_pit = if r.ps_on {
        interp1(&r.ps_wind_speeds, &r.ps_bld_pitch_min, we_vw_f).max(r.pc_fine_pit)
    } else {
        r.pc_fine_pit
    };
    com = sat(com, st.pc_min_pit, r.pc_max_pit);
    com = rate_limit(
        &mut st.rl[1],
        com,
        r.pc_min_rat,
        r.pc_max_rat,
        dt,
        first,
        pitch,
    );
    let mut blade = sat(com, st.pc_min_pit, r.pc_max_pit);
    blade = rate_limit(
        &mut st.rl[2],
        blade,
        r.pc_min_rat,
        r.pc_max_rat,
        dt,
        first,
        pitch,
    );
    if st.sd_trigger == 0 {
        st.sd_com[0] = blade;
    } else {
        st.sd_com[0] += st.sd_rates[0] * dt;
        blade = st.sd_com[0];
    }
    let mut act = match r.pa_mode {
        1 => st.f_pa1.step(blade, dt, r.pa_corner, first, blade),
        2 => st
            .f_pa2
            .low_pass(blade, dt, r.pa_corner, r.pa_damping, first),
        _ => blade,
    };
    act = sat(act, r.pc_min_pit, r.pc_max_pit);
    act = rate_limit(
        &mut st.rl[3],
        act,
        r.pc_min_rat,
        r.pc_max_rat,
        dt,
        first,
        pitch,
    );
    st.pitch_act = act;
    Demand {
        gen_torque: tq.max(0.0),
        pitch: act,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The start-up's ramp equals ROSCO's `sigma` as ROSCO writes it (the cubic expanded in
    /// powers of x with a3 = 2/(x0 − x1)³, a2 = −3(x0 + x1)/(x0 − x1)³, a1 = 6 x1 x0/(x0 − x1)³,
    /// a0 = (x0 − 3 x1) x0²/(x0 − x1)³, evaluated here in f64) within f32 rounding, across a
    /// ramp at 100–120 s; and it holds its end values outside the ramp.
    #[test]
    fn startup_ramp_is_roscos_sigma() {
        let (x0, x1, y0, y1) = (100.0f64, 120.0f64, 0.2f64, 1.0f64);
        let d3 = (x0 - x1).powi(3);
        let (a3, a2, a1, a0) = (
            2.0 / d3,
            -3.0 * (x0 + x1) / d3,
            6.0 * x1 * x0 / d3,
            (x0 - 3.0 * x1) * x0 * x0 / d3,
        );
        for k in 0..=40 {
            let x = x0 + 0.5 * k as f64;
            let rosco = (a3 * x.powi(3) + a2 * x * x + a1 * x + a0) * (y1 - y0) + y0;
            let ours = sigma(x as f32, x0 as f32, x1 as f32, y0 as f32, y1 as f32) as f64;
            assert!((ours - rosco).abs() < 1e-6, "{x}: {ours} against {rosco}");
        }
        assert_eq!(sigma(99.0, 100.0, 120.0, 0.2, 1.0), 0.2);
        assert_eq!(sigma(121.0, 100.0, 120.0, 0.2, 1.0), 1.0);
    }

    /// The first-order filter's step response after one time constant is 1 − e⁻¹ within the
    /// bilinear discretisation's error (analytic: y(t) = 1 − exp(−ωt)).
    #[test]
    fn first_order_filter_follows_its_step_response() {
        let (w, dt) = (2.0f32, 0.001f32);
        let mut f = Lpf1::default();
        f.step(0.0, dt, w, true, 0.0);
        let mut y = 0.0;
        for _ in 0..500 {
            y = f.step(1.0, dt, w, false, 0.0);
        }
        assert!((y - (1.0 - (-1.0f32).exp())).abs() < 1e-3, "{y}");
    }

    /// The second-order low-pass at ζ = 0.7 passes DC with gain 1 and a notch removes its
    /// own frequency: a sine at ω through the notch (β_num 0, β_den 0.25) falls below 2 %
    /// of its amplitude once settled (analytic: |H(jω)| = 0 at the notch).
    #[test]
    fn second_order_filters_have_their_gains() {
        let dt = 0.01f32;
        let mut lp = Biquad::default();
        let mut y = 0.0;
        for k in 0..3000 {
            y = lp.low_pass(3.0, dt, 1.5, 0.7, k == 0);
        }
        assert!((y - 3.0).abs() < 1e-4);
        let w = 5.0f32;
        let mut n = Biquad::default();
        let mut peak = 0.0f32;
        for k in 0..20000 {
            let t = k as f32 * dt;
            let out = n.notch((w * t).sin(), dt, w, 0.0, 0.25, k == 0);
            if t > 150.0 {
                peak = peak.max(out.abs());
            }
        }
        // The bilinear map moves the notch to (2/dt) tan(ω dt / 2): 0.02 % off at 5 rad/s.
        assert!(peak < 0.02, "{peak}");
    }

    #[test]
    fn interpolation_holds_at_the_ends() {
        let xs = [0.0, 1.0, 3.0];
        let ys = [10.0, 20.0, 40.0];
        assert_eq!(interp1(&xs, &ys, -1.0), 10.0);
        assert_eq!(interp1(&xs, &ys, 5.0), 40.0);
        assert!((interp1(&xs, &ys, 2.0) - 30.0).abs() < 1e-6);
        assert!((interp1(&xs, &ys, 0.5) - 15.0).abs() < 1e-6);
    }
}
