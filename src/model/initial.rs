//! Initial states: the steady operating point of the controlled rotor at a wind speed, so
//! that the transient before the analysed window is short.

use crate::kernel::aero::{Buffers, RotorInput, STAGE_INIT, STAGE_READ, rotor_loads, tower_drag};
use crate::kernel::aero::{RotorLoads, blade_axes, blade_frame};
use crate::kernel::controller::torque_law;
use crate::kernel::dynamics::{blade_mode_load, modal_load};
use crate::kernel::types::{
    AERO_DYNAMIC_STALL, AERO_DYNAMIC_WAKE, AERO_TOWER_DRAG, DRIVETRAIN_TORSION, InstanceState,
    MAX_BLADE_MODES, MAX_TOWER_MODES, N_BLADE_DOF, Params, STATUS_OK,
};
use nalgebra::{DMatrix, DVector};

/// The parameters of the quasi-steady aerodynamics in steady inflow: no element states.
fn quasi_steady(p: &Params) -> Params {
    Params {
        wind_mode: 0,
        aero_flags: p.aero_flags & !(AERO_DYNAMIC_WAKE | AERO_DYNAMIC_STALL),
        aero_stride: 0,
        ..*p
    }
}

use super::ModelData;
use super::fem_tower::FemState;

/// User-set initial conditions, overriding the steady operating point (as ElastoDyn's
/// `RotSpeed` and `BlPitch` do).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InitialOverride {
    /// Initial rotor speed (rad/s).
    pub rotor_speed: Option<f64>,
    /// Initial collective pitch (rad).
    pub pitch: Option<f64>,
    /// Initial generator torque (N·m), held where the kernel's controller is off
    /// (`CTRL_FIXED`: idling and parked cases set 0).
    pub gen_torque: Option<f64>,
}

/// The rotor speed (rad/s) at which the aerodynamic torque of the rotor at `pitch` (rad) is
/// zero in steady wind `wind` (m/s): where an idling rotor with its generator off settles.
/// 0 where the torque is not positive even at rest; at most a tip-speed ratio of 15.
pub fn idle_speed(m: &ModelData, wind: f32, pitch: f32) -> f32 {
    let p = &m.params;
    let lo = 1e-3;
    let hi = 15.0 * wind.max(1.0) / p.r_tip;
    let torque = |omega: f32| aero_torque(m, wind, omega, pitch);
    if torque(lo) <= 0.0 {
        return 0.0;
    }
    if torque(hi) > 0.0 {
        return hi;
    }
    bisect(lo, hi, torque)
}

/// Aerodynamic torque (N·m) at a rotor speed (rad/s) and pitch (rad), azimuth 0, of the
/// blades at their static deflection under the undeflected blades' loads (modal blades): the
/// elements sit at their deflected centres (`kernel::aero`), which changes the torque.
fn aero_torque(m: &ModelData, wind: f32, omega: f32, pitch: f32) -> f32 {
    // The operating point of the mean wind: steady inflow whatever the run uses, and the
    // quasi-steady aerodynamics (which the unsteady states equal in steady flow).
    let p = &m.params;
    let steady = quasi_steady(p);
    let buffers = Buffers {
        p: &steady,
        ..m.buffers()
    };
    let loads = steady_loads(&buffers, wind, omega, pitch, &[0.0; N_BLADE_DOF]);
    if p.n_blade_modes == 0 {
        return loads.torque;
    }
    let bq = blades_static(p, &loads, omega, 0.0, pitch);
    steady_loads(&buffers, wind, omega, pitch, &bq).torque
}

/// The aerodynamic element states an instance starts from (`aero_stride` values): every
/// element at its quasi-steady equilibrium at the instance's initial state, in the steady
/// inflow of the mean wind `wind` (m/s).
pub fn initial_aero(m: &ModelData, wind: f32, s: &InstanceState) -> Vec<f32> {
    let mut aero = vec![0.0f32; m.params.aero_stride as usize];
    if aero.is_empty() {
        return aero;
    }
    let steady = crate::kernel::types::Params {
        wind_mode: 0,
        ..m.params
    };
    let buffers = Buffers {
        p: &steady,
        ..m.buffers()
    };
    rotor_loads(
        &buffers,
        &[],
        &mut aero,
        &RotorInput {
            wind_speed: wind,
            omega: s.omega,
            azimuth: s.azimuth,
            pitch: s.pitch,
            stage: STAGE_INIT,
            blade_q: s.bq,
            ..RotorInput::default()
        },
    );
    aero
}

/// Bisection of `f` on `[lo, hi]` where `f(lo)` and `f(hi)` differ in sign.
fn bisect(mut lo: f32, mut hi: f32, f: impl Fn(f32) -> f32) -> f32 {
    let flo = f(lo);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == (flo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Steady operating point at `wind` (m/s): rotor speed (rad/s) and pitch (rad) where the
/// aerodynamic torque balances the controller's generator torque. Below rated, pitch is
/// zero and the speed follows the torque law; above rated, the speed is the pitch
/// controller's set point and the pitch delivers rated power.
pub fn steady_state(m: &ModelData, wind: f32) -> (f32, f32) {
    let p = &m.params;
    let n = p.gear_ratio;
    let balance = |omega: f32| {
        aero_torque(m, wind, omega, 0.0) - n * torque_law(p, omega * n, 0.0) / p.gear_eff
    };
    let lo = p.vs_ctin_sp / n;
    let hi = p.vs_rtgn_sp / n;
    if balance(lo) <= 0.0 {
        return (lo, 0.0);
    }
    if balance(hi) < 0.0 {
        return (bisect(lo, hi, balance), 0.0);
    }
    let omega = p.pc_ref_spd / n;
    let rated_torque = p.vs_rt_pwr / omega / p.gear_eff;
    let excess = |pitch: f32| aero_torque(m, wind, omega, pitch) - rated_torque;
    if excess(p.pc_min_pit) <= 0.0 {
        return (omega, p.pc_min_pit);
    }
    let pitch = bisect(p.pc_min_pit, 0.6f32.min(p.pc_max_pit), excess);
    (omega, pitch)
}

/// The state an instance starts from: the steady operating point, or the user's values,
/// with the controller's filter, torque and integrator consistent with it, the drivetrain
/// wound up by the generator torque, and the tower at its static deflection under the mean
/// aerodynamic loads and the weight of the tower-top body.
pub fn initial_state(m: &ModelData, wind: f32, over: &InitialOverride) -> InstanceState {
    let p = &m.params;
    let (omega_ss, pitch_ss) = steady_state(m, wind);
    let omega = over.rotor_speed.map_or(omega_ss, |v| v as f32);
    let pitch = over.pitch.map_or(pitch_ss, |v| v as f32);
    let gk = 1.0 / (1.0 + pitch / p.pc_kk);
    let gen_tq = over
        .gen_torque
        .map_or_else(|| torque_law(p, omega * p.gear_ratio, pitch), |t| t as f32);
    let mut s = InstanceState {
        azimuth: 0.0,
        omega,
        pitch,
        gen_tq,
        speed_filt: omega * p.gear_ratio,
        int_err: pitch / (gk * p.pc_ki),
        status: STATUS_OK,
        steps_done: 0,
        torsion: 0.0,
        torsion_rate: 0.0,
        q: [0.0; MAX_TOWER_MODES],
        qd: [0.0; MAX_TOWER_MODES],
        bq: [0.0; N_BLADE_DOF],
        bqd: [0.0; N_BLADE_DOF],
        sup_phase: 0,
    };
    if p.drivetrain == DRIVETRAIN_TORSION && p.dt_stiffness > 0.0 {
        s.torsion = p.gear_ratio * gen_tq / p.gear_eff / p.dt_stiffness;
    }
    if p.gen_locked != 0 {
        s.torsion_rate = s.omega;
        if p.drivetrain != DRIVETRAIN_TORSION {
            s.omega = 0.0;
        }
    }
    let nt = p.n_tower_modes as usize;
    let nbm = p.n_blade_modes as usize;
    if nt > 0 || nbm > 0 {
        let steady = quasi_steady(p);
        let buffers = Buffers {
            p: &steady,
            ..m.buffers()
        };
        // The blades' static deflection under the loads of the deflected blade: the
        // elements sit at their deflected centres (`kernel::aero`), so the loads are
        // evaluated again on the deflection, twice.
        let mut loads = steady_loads(&buffers, wind, s.omega, pitch, &s.bq);
        for _ in 0..if nbm > 0 { 2 } else { 0 } {
            s.bq = blades_static(p, &loads, s.omega, s.azimuth, pitch);
            loads = steady_loads(&buffers, wind, s.omega, pitch, &s.bq);
        }
        let mut drag = [0.0f32; MAX_TOWER_MODES];
        if (p.aero_flags & AERO_TOWER_DRAG) != 0 {
            tower_drag(&buffers, &[], 0.0, wind, &[0.0; MAX_TOWER_MODES], &mut drag);
        }
        if let (Some(fem), Some(st)) = (&m.fem_tower, initial_fem(m, wind, &s)) {
            for (q, &i) in s.q.iter_mut().zip(&fem.top) {
                *q = st.x[i] as f32;
            }
        } else {
            for (i, d) in drag.iter().enumerate().take(nt) {
                s.q[i] = modal_load(p, &loads, *d, i) / p.tower_modes[i].w2;
            }
        }
    }
    s
}

/// Quasi-steady aerodynamic loads of the rotor at azimuth 0 in the steady wind `wind` (m/s)
/// at rotor speed `omega` (rad/s) and pitch (rad) with the blades' modal coordinates `bq`;
/// `buffers` hold quasi-steady parameters.
fn steady_loads(
    buffers: &Buffers,
    wind: f32,
    omega: f32,
    pitch: f32,
    bq: &[f32; N_BLADE_DOF],
) -> RotorLoads {
    rotor_loads(
        buffers,
        &[],
        &mut [],
        &RotorInput {
            wind_speed: wind,
            omega,
            pitch,
            stage: STAGE_READ,
            blade_q: *bq,
            ..RotorInput::default()
        },
    )
}

/// The FEM tower's initial state for an instance starting from `s` in the mean wind `wind`
/// (m/s): at rest at its static deflection under the quasi-steady rotor loads, the tower-top
/// body's weight and the tower drag (as `initial_state` sets the modal tower); `None` without
/// a FEM tower.
pub fn initial_fem(m: &ModelData, wind: f32, s: &InstanceState) -> Option<FemState> {
    let fem = m.fem_tower.as_ref()?;
    let steady = quasi_steady(&m.params);
    let buffers = Buffers {
        p: &steady,
        ..m.buffers()
    };
    let loads = steady_loads(&buffers, wind, s.omega, s.pitch, &s.bq);
    let x = fem.static_deflection(&buffers, &loads, wind);
    Some(FemState {
        v: nalgebra::DVector::zeros(x.len()),
        x,
    })
}

/// Every blade's static deflection under `loads` (modal coordinates, blade-major; see
/// [`blade_static`]).
fn blades_static(
    p: &Params,
    loads: &RotorLoads,
    omega: f32,
    azimuth: f32,
    pitch: f32,
) -> [f32; N_BLADE_DOF] {
    let nbm = p.n_blade_modes as usize;
    let mut bq = [0.0f32; N_BLADE_DOF];
    for b in 0..p.n_blades as usize {
        bq[b * MAX_BLADE_MODES..b * MAX_BLADE_MODES + nbm]
            .copy_from_slice(&blade_static(p, loads, omega, azimuth, pitch, b));
    }
    bq
}

/// Static deflection of blade `b` (modal units, `n_blade_modes` values) under the aerodynamic
/// loads `loads`, its weight and centrifugal force at rotor speed `omega` (rad/s), azimuth
/// and pitch (rad): (diag ω² + Ω² K_c) b = F.
fn blade_static(
    p: &Params,
    loads: &RotorLoads,
    omega: f32,
    azimuth: f32,
    pitch: f32,
    b: usize,
) -> Vec<f32> {
    let n = p.n_blade_modes as usize;
    let psi = azimuth + 2.0 * std::f32::consts::PI * b as f32 / p.n_blades as f32;
    let fr = blade_frame(p, psi);
    let ax = blade_axes(&fr, pitch.cos(), pitch.sin());
    let zero = [0.0f32; MAX_BLADE_MODES];
    let w2 = (omega * omega) as f64;
    let k = DMatrix::from_fn(n, n, |i, j| {
        let md = p.blade_modes[i];
        md.kc[j] as f64 * w2 + if i == j { md.w2 as f64 } else { 0.0 }
    });
    let f = DVector::from_fn(n, |j, _| {
        (loads.blade_force[b * MAX_BLADE_MODES + j]
            + blade_mode_load(p, &fr, &ax, omega, &zero, &zero, j)) as f64
    });
    let x = k.lu().solve(&f).unwrap_or_else(|| DVector::zeros(n));
    x.iter().map(|v| *v as f32).collect()
}
