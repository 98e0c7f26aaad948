//! ROSCO 2.x's DISCON.IN and its rotor-performance file (`PerfFileName`), read into
//! [`RoscoParams`] for gale's built-in ROSCO (`[controller] kind = "rosco"`).
//!
//! DISCON.IN has one entry per line: the value or values, then `!`, the key and a
//! description. Lines that start with `!` are comments. Every key gale uses must be present;
//! a mode gale does not implement is an error that names the file, the key and its value.
//! The performance file has `#` comment lines, the pitch angles (deg), the tip-speed ratios,
//! the wind speeds, then the Cp, Ct and Cq tables, one row per tip-speed ratio.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::TurbineError;
use crate::kernel::rosco::{RoscoParams, Shutdown, Startup};

/// DISCON.IN's entries: key → (1-based line, value tokens).
struct Entries {
    origin: String,
    map: HashMap<String, (usize, Vec<String>)>,
}

impl Entries {
    fn parse(origin: &str, text: &str) -> Entries {
        let mut map = HashMap::new();
        for (n, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || line.starts_with('!') {
                continue;
            }
            let Some((values, comment)) = line.split_once('!') else {
                continue;
            };
            let Some(key) = comment.split_whitespace().next() else {
                continue;
            };
            let values = values
                .split_whitespace()
                .map(|t| t.trim_matches('"').to_string())
                .collect();
            map.entry(key.to_string()).or_insert((n + 1, values));
        }
        Entries {
            origin: origin.to_string(),
            map,
        }
    }

    fn err(&self, key: &str, message: String) -> TurbineError {
        TurbineError::Value {
            path: self.origin.clone(),
            field: key.to_string(),
            message,
        }
    }

    fn tokens(&self, key: &str) -> Result<&(usize, Vec<String>), TurbineError> {
        self.map
            .get(key)
            .ok_or_else(|| self.err(key, "missing (a ROSCO 2.x DISCON.IN has it)".into()))
    }

    fn floats(&self, key: &str, n: usize) -> Result<Vec<f32>, TurbineError> {
        let (line, t) = self.tokens(key)?;
        if t.len() < n {
            return Err(self.err(
                key,
                format!("line {line}: expected {n} values, found {}", t.len()),
            ));
        }
        t[..n]
            .iter()
            .map(|s| {
                s.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .map(|v| v as f32)
                    .ok_or_else(|| self.err(key, format!("line {line}: `{s}` is not a number")))
            })
            .collect()
    }

    fn float(&self, key: &str) -> Result<f32, TurbineError> {
        Ok(self.floats(key, 1)?[0])
    }

    fn int(&self, key: &str) -> Result<i64, TurbineError> {
        let (line, t) = self.tokens(key)?;
        let s = t
            .first()
            .ok_or_else(|| self.err(key, format!("line {line}: no value")))?;
        s.parse::<i64>()
            .ok()
            .or_else(|| {
                s.parse::<f64>()
                    .ok()
                    .filter(|v| v.fract() == 0.0)
                    .map(|v| v as i64)
            })
            .ok_or_else(|| self.err(key, format!("line {line}: `{s}` is not an integer")))
    }

    fn string(&self, key: &str) -> Result<String, TurbineError> {
        let (line, t) = self.tokens(key)?;
        t.first()
            .cloned()
            .ok_or_else(|| self.err(key, format!("line {line}: no value")))
    }

    /// A mode key whose value must be one of `allowed`; otherwise an error naming it.
    fn mode(&self, key: &str, allowed: &[i64], what: &str) -> Result<i64, TurbineError> {
        let v = self.int(key)?;
        if allowed.contains(&v) {
            Ok(v)
        } else {
            Err(self.err(
                key,
                format!("{key} = {v} is not implemented in gale's built-in ROSCO ({what}); use [controller] kind = \"dll\" with ROSCO's library for it"),
            ))
        }
    }

    /// A count key, then that many values of `key`.
    fn table(&self, count_key: &str, key: &str) -> Result<Vec<f32>, TurbineError> {
        let n = self.int(count_key)?;
        if !(1..=1000).contains(&n) {
            return Err(self.err(count_key, format!("expected 1 to 1000 entries, found {n}")));
        }
        self.floats(key, n as usize)
    }
}

/// Checks that `xs` increases strictly (ROSCO's tables must).
fn increasing(e: &Entries, key: &str, xs: &[f32]) -> Result<(), TurbineError> {
    if xs.windows(2).any(|w| w[1] <= w[0]) {
        return Err(e.err(key, "must increase strictly".into()));
    }
    Ok(())
}

/// Reads DISCON.IN at `path` (and its performance file, relative to it) into ROSCO's
/// parameters, refusing the modes gale's built-in ROSCO does not implement. With
/// `ignore_ipc`, an individual-pitch controller (IPC_ControlMode ≠ 0) is left out instead of
/// refused: gale pitches the blades together, as it averages a library's three demands.
pub fn read_discon(path: &Path, ignore_ipc: bool) -> Result<RoscoParams, TurbineError> {
    read_discon_with(path, ignore_ipc, &read_file)
}

/// A file's text, or an error naming it.
fn read_file(path: &Path) -> Result<String, TurbineError> {
    std::fs::read_to_string(path).map_err(|source| TurbineError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// [`read_discon`] with the files' texts from `read` (a built-in turbine's are embedded).
pub fn read_discon_with(
    path: &Path,
    ignore_ipc: bool,
    read: &dyn Fn(&Path) -> Result<String, TurbineError>,
) -> Result<RoscoParams, TurbineError> {
    let origin = path.display().to_string();
    let text = read(path)?;
    let e = Entries::parse(&origin, &text);
    // Modes that must be off: gale has no yaw, flap, cable or structural control, pitches the
    // blades together, and runs no open-loop or external inputs.
    for (key, what) in [
        ("Y_ControlMode", "yaw control"),
        ("PRC_Mode", "power reference control"),
        ("Fl_Mode", "floating feedback"),
        ("TD_Mode", "tower damper"),
        ("TRA_Mode", "tower resonance avoidance"),
        ("Flp_Mode", "flap control"),
        ("OL_Mode", "open-loop control"),
        ("PF_Mode", "pitch faults"),
        ("AWC_Mode", "active wake control"),
        ("Ext_Mode", "external controller"),
        ("ZMQ_Mode", "ZeroMQ"),
        ("CC_Mode", "cable control"),
        ("StC_Mode", "structural control"),
        ("VS_FBP", "fixed-pitch region-3 torque control"),
    ] {
        if e.map.contains_key(key) {
            e.mode(key, &[0], what)?;
        }
    }
    let ipc = if e.map.contains_key("IPC_ControlMode") {
        e.int("IPC_ControlMode")?
    } else {
        0
    };
    if ipc != 0 && !ignore_ipc {
        return Err(e.err(
            "IPC_ControlMode",
            format!("IPC_ControlMode = {ipc}: individual pitch is not implemented (gale pitches the blades together); set ignore_ipc = true in [controller] to run without it"),
        ));
    }
    let f_lpf_type = e.mode("F_LPFType", &[1, 2], "generator-speed filter")? as u32;
    let vs_control_mode = e.mode("VS_ControlMode", &[0, 1, 2, 3, 4], "torque control")? as u32;
    let vs_const_power = e.mode("VS_ConstPower", &[0, 1], "constant power")? == 1;
    e.mode("PC_ControlMode", &[1], "pitch control")?;
    let ss_on = e.mode("SS_Mode", &[0, 1], "setpoint smoothing")? == 1;
    let we_mode = e.mode("WE_Mode", &[0, 2], "wind-speed estimator")? as u32;
    let ps_on = e.mode("PS_Mode", &[0, 1], "peak shaving")? == 1;
    let sd = if e.mode("SD_Mode", &[0, 1], "shutdown")? == 1 {
        Some(shutdown(&e)?)
    } else {
        None
    };
    let su = if e.map.contains_key("SU_Mode") && e.mode("SU_Mode", &[0, 1], "start-up")? == 1 {
        Some(startup(&e)?)
    } else {
        None
    };
    let pa_mode = if e.map.contains_key("PA_Mode") {
        e.mode("PA_Mode", &[0, 1, 2], "pitch actuator")? as u32
    } else {
        0
    };

    let n_notch = e.int("F_NumNotchFilts")?;
    let n_gen_notch = e.int("F_GenSpdNotch_N")?;
    let mut gen_speed_notches = Vec::new();
    if n_gen_notch > 0 {
        if n_gen_notch > 4 || n_notch < 1 {
            return Err(e.err(
                "F_GenSpdNotch_N",
                format!("{n_gen_notch} generator-speed notches of {n_notch} filters: gale takes at most 4"),
            ));
        }
        let freqs = e.floats("F_NotchFreqs", n_notch as usize)?;
        let num = e.floats("F_NotchBetaNum", n_notch as usize)?;
        let den = e.floats("F_NotchBetaDen", n_notch as usize)?;
        for i in e.floats("F_GenSpdNotch_Ind", n_gen_notch as usize)? {
            let k = i as usize;
            if i.fract() != 0.0 || k < 1 || k > n_notch as usize {
                return Err(e.err(
                    "F_GenSpdNotch_Ind",
                    format!("index {i} outside 1..={n_notch}"),
                ));
            }
            gen_speed_notches.push((freqs[k - 1], num[k - 1], den[k - 1]));
        }
    }

    let pc_gs_angles = e.table("PC_GS_n", "PC_GS_angles")?;
    increasing(&e, "PC_GS_angles", &pc_gs_angles)?;
    let n = pc_gs_angles.len();
    for key in ["PC_GS_KD", "PC_GS_TF"] {
        if e.map.contains_key(key) && e.floats(key, n)?.iter().any(|&v| v != 0.0) {
            return Err(e.err(
                key,
                "nonzero derivative gains are not implemented in gale's built-in ROSCO".into(),
            ));
        }
    }
    let ps = if ps_on {
        let w = e.table("PS_BldPitchMin_N", "PS_WindSpeeds")?;
        increasing(&e, "PS_WindSpeeds", &w)?;
        let p = e.floats("PS_BldPitchMin", w.len())?;
        (w, p)
    } else {
        (Vec::new(), Vec::new())
    };

    let mut r = RoscoParams {
        f_lpf_type,
        f_lpf_corner: e.float("F_LPFCornerFreq")?,
        f_lpf_damping: e.float("F_LPFDamping")?,
        gen_speed_notches,
        f_ss_corner: e.float("F_SSCornerFreq")?,
        f_we_corner: e.float("F_WECornerFreq")?,
        f_vs_ref_corner: e.float("F_VSRefSpdCornerFreq")?,
        vs_control_mode,
        vs_const_power,
        pc_gs_kp: e.floats("PC_GS_KP", n)?,
        pc_gs_ki: e.floats("PC_GS_KI", n)?,
        pc_gs_angles,
        pc_max_pit: e.float("PC_MaxPit")?,
        pc_min_pit: e.float("PC_MinPit")?,
        pc_max_rat: e.float("PC_MaxRat")?,
        pc_min_rat: e.float("PC_MinRat")?,
        pc_ref_spd: e.float("PC_RefSpd")?,
        pc_fine_pit: e.float("PC_FinePit")?,
        pc_switch: e.float("PC_Switch")?,
        vs_gen_eff_pct: e.float("VS_GenEff")?,
        vs_ar_sat_tq: e.float("VS_ArSatTq")?,
        vs_max_rat: e.float("VS_MaxRat")?,
        vs_max_tq: e.float("VS_MaxTq")?,
        vs_min_tq: e.float("VS_MinTq")?,
        vs_min_om_spd: e.float("VS_MinOMSpd")?,
        vs_rgn2k: e.float("VS_Rgn2K")?,
        vs_rt_pwr: e.float("VS_RtPwr")?,
        vs_rt_tq: e.float("VS_RtTq")?,
        vs_ref_spd: e.float("VS_RefSpd")?,
        vs_kp: e.float("VS_KP")?,
        vs_ki: e.float("VS_KI")?,
        vs_tsr_opt: e.float("VS_TSRopt")?,
        ss_on,
        ss_vs_gain: e.float("SS_VSGain")?,
        ss_pc_gain: e.float("SS_PCGain")?,
        we_mode,
        we_blade_radius: e.float("WE_BladeRadius")?,
        we_gearbox_ratio: e.float("WE_GearboxRatio")?,
        we_jtot: e.float("WE_Jtot")?,
        we_rho_air: e.float("WE_RhoAir")?,
        ps_on,
        sd,
        su,
        ipc_ignored: ipc != 0,
        ps_wind_speeds: ps.0,
        ps_bld_pitch_min: ps.1,
        pa_mode,
        pa_corner: if pa_mode > 0 {
            e.float("PA_CornerFreq")?
        } else {
            0.0
        },
        pa_damping: if pa_mode == 2 {
            e.float("PA_Damping")?
        } else {
            0.0
        },
        ..RoscoParams::default()
    };
    for (key, v) in [
        ("VS_GenEff", r.vs_gen_eff_pct),
        ("VS_RtPwr", r.vs_rt_pwr),
        ("PC_RefSpd", r.pc_ref_spd),
        ("VS_RefSpd", r.vs_ref_spd),
        ("WE_BladeRadius", r.we_blade_radius),
        ("WE_GearboxRatio", r.we_gearbox_ratio),
        ("WE_Jtot", r.we_jtot),
        ("F_LPFCornerFreq", r.f_lpf_corner),
        ("PC_MaxRat", r.pc_max_rat),
        ("VS_MaxRat", r.vs_max_rat),
    ] {
        if v <= 0.0 {
            return Err(e.err(key, format!("must be positive, found {v}")));
        }
    }
    if r.vs_control_mode == 3 && r.vs_rgn2k <= 0.0 {
        return Err(e.err(
            "VS_Rgn2K",
            "VS_ControlMode 3 needs a positive VS_Rgn2K".into(),
        ));
    }
    if r.we_mode == 2 {
        r.we_fo_poles_v = e.table("WE_FOPoles_N", "WE_FOPoles_v")?;
        increasing(&e, "WE_FOPoles_v", &r.we_fo_poles_v)?;
        r.we_fo_poles = e.floats("WE_FOPoles", r.we_fo_poles_v.len())?;
        let size = e.floats("PerfTableSize", 2)?;
        if size
            .iter()
            .any(|&n| n.fract() != 0.0 || !(2.0..=1000.0).contains(&n))
        {
            return Err(e.err(
                "PerfTableSize",
                format!(
                    "expected two counts from 2 to 1000, found {} {}",
                    size[0], size[1]
                ),
            ));
        }
        let file = e.string("PerfFileName")?;
        let perf = resolve(path, &file);
        let t = cp_table(&perf, &read(&perf)?, size[0] as usize, size[1] as usize)?;
        r.perf_pitch_deg = t.pitch_deg;
        r.perf_tsr = t.tsr;
        r.cp = t.cp;
    }
    Ok(r)
}

/// ROSCO's shutdown keys (SD_Mode 1).
fn shutdown(e: &Entries) -> Result<Shutdown, TurbineError> {
    let flag = |key: &str| -> Result<bool, TurbineError> {
        Ok(e.mode(key, &[0, 1], "a shutdown trigger")? == 1)
    };
    let method = e.mode("SD_Method", &[1, 2], "shutdown stages")? as u32;
    let n = e.int("SD_Stage_N")?;
    if !(1..=100).contains(&n) {
        return Err(e.err("SD_Stage_N", format!("expected 1 to 100 stages, found {n}")));
    }
    let n = n as usize;
    Ok(Shutdown {
        time_activate: e.float("SD_TimeActivate")?,
        on_pitch: flag("SD_EnablePitch")?,
        max_pit: e.float("SD_MaxPit")?,
        pitch_corner: e.float("SD_PitchCornerFreq")?,
        on_yaw_error: flag("SD_EnableYawError")?,
        max_yaw_error_deg: e.float("SD_MaxYawError")?,
        on_gen_speed: flag("SD_EnableGenSpeed")?,
        max_gen_spd: e.float("SD_MaxGenSpd")?,
        gen_spd_corner: e.float("SD_GenSpdCornerFreq")?,
        on_time: flag("SD_EnableTime")?,
        time: e.float("SD_Time")?,
        method,
        stage_time: if method == 1 {
            e.floats("SD_StageTime", n)?
        } else {
            Vec::new()
        },
        stage_pitch: if method == 2 {
            e.floats("SD_StagePitch", n)?
        } else {
            Vec::new()
        },
        max_torque_rate: e.floats("SD_MaxTorqueRate", n)?,
        max_pitch_rate: e.floats("SD_MaxPitchRate", n)?,
    })
}

/// ROSCO's start-up keys (SU_Mode 1).
fn startup(e: &Entries) -> Result<Startup, TurbineError> {
    let n = e.int("SU_LoadStages_N")?;
    if !(1..=100).contains(&n) {
        return Err(e.err(
            "SU_LoadStages_N",
            format!("expected 1 to 100 load stages, found {n}"),
        ));
    }
    let n = n as usize;
    let ramp = e.floats("SU_LoadRampDuration", n)?;
    if let Some(d) = ramp.iter().find(|&&d| d <= 0.0 || d.is_nan()) {
        return Err(e.err(
            "SU_LoadRampDuration",
            format!(
                "every ramp must last longer than 0 s, found {d} s (ROSCO's ramp divides by it)"
            ),
        ));
    }
    let hold = e.floats("SU_LoadHoldDuration", n)?;
    if let Some(d) = hold.iter().find(|&&d| d < 0.0 || d.is_nan()) {
        return Err(e.err(
            "SU_LoadHoldDuration",
            format!("a hold cannot be negative, found {d} s"),
        ));
    }
    Ok(Startup {
        start_time: e.float("SU_StartTime")?,
        fw_min_duration: e.float("SU_FW_MinDuration")?,
        rotor_speed_thresh: e.float("SU_RotorSpeedThresh")?,
        rotor_speed_corner: e.float("SU_RotorSpeedCornerFreq")?,
        load_stages: e.floats("SU_LoadStages", n)?,
        ramp,
        hold,
    })
}

/// `file` relative to DISCON.IN's folder unless absolute (as ROSCO takes it).
fn resolve(discon: &Path, file: &str) -> PathBuf {
    let p = Path::new(file);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        discon.parent().unwrap_or(Path::new(".")).join(p)
    }
}

/// A rotor-performance file's power coefficients.
#[derive(Clone, Debug, PartialEq)]
pub struct CpTable {
    /// Pitch angles (deg), the columns.
    pub pitch_deg: Vec<f32>,
    /// Tip-speed ratios (-), the rows.
    pub tsr: Vec<f32>,
    /// Cp, row-major `[tsr][pitch]` (-).
    pub cp: Vec<f32>,
}

/// The performance file's pitch angles, tip-speed ratios and Cp table, with `n_pitch` and
/// `n_tsr` entries as DISCON.IN's PerfTableSize says.
pub fn read_cp_table(path: &Path, n_pitch: usize, n_tsr: usize) -> Result<CpTable, TurbineError> {
    cp_table(path, &read_file(path)?, n_pitch, n_tsr)
}

/// The Cp table of a performance file's `text`, read from `path`.
fn cp_table(
    path: &Path,
    text: &str,
    n_pitch: usize,
    n_tsr: usize,
) -> Result<CpTable, TurbineError> {
    let origin = path.display().to_string();
    let bad = |line: usize, message: String| TurbineError::Table {
        path: origin.clone(),
        line,
        message,
    };
    let lines = text.lines().count();
    let mut rows = text
        .lines()
        .enumerate()
        .filter(|(_, l)| {
            let l = l.trim();
            !l.is_empty() && !l.starts_with('#')
        })
        .map(|(n, l)| {
            let v: Result<Vec<f32>, _> = l
                .split_whitespace()
                .map(|t| {
                    t.parse::<f32>()
                        .map_err(|_| bad(n + 1, format!("`{t}` is not a number")))
                })
                .collect();
            v.map(|v| (n + 1, v))
        });
    // The next row, `what`, with `len` values (any number where `len` is None).
    let mut next = |what: &str, len: Option<usize>| -> Result<(usize, Vec<f32>), TurbineError> {
        let (line, v) = rows
            .next()
            .ok_or_else(|| bad(lines, format!("the file ends before {what}")))??;
        match len {
            Some(n) if v.len() != n => Err(bad(
                line,
                format!(
                    "{what}: expected {n} values (PerfTableSize), found {}",
                    v.len()
                ),
            )),
            _ => Ok((line, v)),
        }
    };
    let (pitch_line, pitch) = next("the pitch angles", Some(n_pitch))?;
    let (tsr_line, tsr) = next("the tip-speed ratios", Some(n_tsr))?;
    next("the wind speeds", None)?;
    let mut cp = Vec::with_capacity(n_pitch * n_tsr);
    for k in 0..n_tsr {
        cp.extend(next(&format!("row {} of the Cp table", k + 1), Some(n_pitch))?.1);
    }
    for (what, xs, line) in [
        ("pitch angles", &pitch, pitch_line),
        ("tip-speed ratios", &tsr, tsr_line),
    ] {
        if xs.windows(2).any(|w| w[1] <= w[0]) {
            return Err(bad(line, format!("the {what} must increase strictly")));
        }
    }
    Ok(CpTable {
        pitch_deg: pitch,
        tsr,
        cp,
    })
}
