//! Aerodynamics at the level of the rotor: steady performance coefficients from the BEM
//! kernel (the per-element BEM itself lives in `kernel::bem`, twinned with WGSL).

pub mod stall;

use crate::kernel::aero::{RotorInput, STAGE_READ, rotor_loads};
use crate::kernel::types::{AERO_INDUCTION_DRAG, AERO_UA_EQUILIBRIUM, SHEAR_NONE, SHEAR_POWER};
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

/// Azimuths over one blade passage that [`rotor_coefficients`] averages (-).
pub const MAP_AZIMUTHS: u32 = 6;

/// Cp, Ct and Cq of the rigid rotor at tip-speed ratio `tsr` (-), collective pitch `pitch`
/// (rad) and wind speed `wind` (m/s), from the same BEM the kernels run: uniform horizontal
/// wind (no shear or inflow angles), the turbine's shaft tilt and precone, the quasi-steady
/// induction, and no tower: the performance of the rotor alone. The loads take the static
/// polars, or the Beddoes–Leishman equilibrium where the model has it on
/// ([`AERO_UA_EQUILIBRIUM`]); the other unsteady corrections are at their equilibrium in
/// steady flow. With tilt the loads vary
/// over the revolution; they are averaged over [`MAP_AZIMUTHS`] azimuths of one blade passage
/// (as CCBlade averages azimuthal sectors).
pub fn rotor_coefficients(m: &ModelData, tsr: f64, pitch: f64, wind: f64) -> RotorCoefficients {
    rotor_coefficients_sheared(m, tsr, pitch, wind, 0.0)
}

/// [`rotor_coefficients`] in a power-law shear V(z) = V_hub (z / z_hub)^α of exponent
/// `shear_exp` α (-) about the hub height, the coefficients still referred to the hub-height
/// wind `wind` (m/s). ROSCO's toolbox makes its rotor-performance tables with CCBlade in
/// α = 0.2 (`rosco.toolbox.turbine`, `shearExp`, fixed in the code), averaged over eight
/// azimuthal sectors. α = 0 is uniform wind.
pub fn rotor_coefficients_sheared(
    m: &ModelData,
    tsr: f64,
    pitch: f64,
    wind: f64,
    shear_exp: f64,
) -> RotorCoefficients {
    let steady = crate::kernel::types::Params {
        wind_mode: 0,
        shear_law: if shear_exp == 0.0 {
            SHEAR_NONE
        } else {
            SHEAR_POWER
        },
        shear_exp: shear_exp as f32,
        flow_h: 0.0,
        flow_v: 0.0,
        aero_flags: m.params.aero_flags & (AERO_UA_EQUILIBRIUM | AERO_INDUCTION_DRAG),
        aero_stride: 0,
        ..m.params
    };
    let p = &steady;
    let r = p.r_tip as f64;
    let omega = tsr * wind / r;
    let buffers = crate::kernel::aero::Buffers { p, ..m.buffers() };
    let (mut thrust, mut torque) = (0.0f64, 0.0f64);
    for k in 0..MAP_AZIMUTHS {
        let azimuth = 2.0 * std::f64::consts::PI * k as f64 / (MAP_AZIMUTHS * p.n_blades) as f64;
        let l = rotor_loads(
            &buffers,
            &[],
            &mut [],
            &RotorInput {
                wind_speed: wind as f32,
                omega: omega as f32,
                azimuth: azimuth as f32,
                pitch: pitch as f32,
                stage: STAGE_READ,
                ..RotorInput::default()
            },
        );
        thrust += l.thrust as f64 / MAP_AZIMUTHS as f64;
        torque += l.torque as f64 / MAP_AZIMUTHS as f64;
    }
    let q = 0.5 * p.rho as f64 * std::f64::consts::PI * r * r * wind * wind;
    RotorCoefficients {
        cp: torque * omega / (q * wind),
        ct: thrust / q,
        cq: torque / (q * r),
    }
}
