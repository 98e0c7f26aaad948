//! Aerodynamics at the level of the rotor: steady performance coefficients from the BEM
//! kernel (the per-element BEM itself lives in `kernel::bem`, twinned with WGSL).

pub mod stall;

use crate::kernel::aero::{RotorInput, STAGE_READ, rotor_loads};
use crate::kernel::types::SHEAR_NONE;
use crate::model::ModelData;

/// Steady rotor coefficients at one operating point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotorCoefficients {
    /// Power coefficient P / (½ ρ A V³) (-).
    pub cp: f64,
    /// Thrust coefficient T / (½ ρ A V²) (-).
    pub ct: f64,
    /// Torque coefficient Q / (½ ρ A V² R) (-).
    pub cq: f64,
}

/// Cp, Ct and Cq of the rigid rotor at tip-speed ratio `tsr` (-), collective pitch `pitch`
/// (rad) and wind speed `wind` (m/s), from the same BEM the kernels run: uniform wind along
/// the shaft (no shear, tilt or inflow angles, so that the rotor is axisymmetric and one
/// azimuth gives the mean), precone as the turbine has it, the quasi-steady induction and the
/// static polars (the unsteady corrections are at their equilibrium in steady flow), and no
/// tower: the performance of the rotor alone.
pub fn rotor_coefficients(m: &ModelData, tsr: f64, pitch: f64, wind: f64) -> RotorCoefficients {
    let steady = crate::kernel::types::Params {
        wind_mode: 0,
        shear_law: SHEAR_NONE,
        tilt: 0.0,
        flow_h: 0.0,
        flow_v: 0.0,
        aero_flags: 0,
        aero_stride: 0,
        ..m.params
    };
    let p = &steady;
    let r = p.r_tip as f64;
    let omega = tsr * wind / r;
    let buffers = crate::kernel::aero::Buffers { p, ..m.buffers() };
    let l = rotor_loads(
        &buffers,
        &[],
        &mut [],
        &RotorInput {
            wind_speed: wind as f32,
            omega: omega as f32,
            pitch: pitch as f32,
            stage: STAGE_READ,
            ..RotorInput::default()
        },
    );
    let q = 0.5 * p.rho as f64 * std::f64::consts::PI * r * r * wind * wind;
    RotorCoefficients {
        cp: l.torque as f64 * omega / (q * wind),
        ct: l.thrust as f64 / q,
        cq: l.torque as f64 / (q * r),
    }
}
