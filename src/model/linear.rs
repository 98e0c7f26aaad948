//! The coupled model's mass and stiffness matrices at one azimuth and pitch, as the kernels
//! integrate them: for eigen-analysis of the parked turbine and for tests.

use nalgebra::DMatrix;

use super::ModelData;
use crate::kernel::dynamics::coupling;
use crate::kernel::types::{MAX_BLADE_MODES, MAX_DOF};

/// Mass and stiffness matrices over the mass-matrix DOFs (tower modes, rotor, generator: the
/// first `n_dof`) followed by the blade coordinates of every blade (`n_blades ×
/// n_blade_modes`, blade-major), at rotor `azimuth` and `pitch` (rad) and rotor speed `omega`
/// (rad/s, for the blades' centrifugal stiffening). The drivetrain spring couples the rotor
/// with the generator, or holds the rotor when the generator is locked.
pub fn matrices(
    m: &ModelData,
    azimuth: f32,
    pitch: f32,
    omega: f32,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let p = &m.params;
    let na = p.n_dof as usize;
    let nt = p.n_tower_modes as usize;
    let nbm = p.n_blade_modes as usize;
    let nb = p.n_blades as usize * nbm;
    let n = na + nb;
    let c = coupling(p, azimuth, pitch);
    let blade = |i: usize| (i / nbm) * MAX_BLADE_MODES + i % nbm;
    let mut mass = DMatrix::zeros(n, n);
    let mut k = DMatrix::zeros(n, n);
    for r in 0..na {
        for col in 0..na {
            mass[(r, col)] = p.mass0[r * MAX_DOF + col] as f64;
        }
        for i in 0..nb {
            let v = c.b[r][blade(i)] as f64;
            mass[(r, na + i)] = v;
            mass[(na + i, r)] = v;
        }
    }
    for i in 0..nb {
        mass[(na + i, na + i)] = 1.0;
    }
    for i in 0..nt {
        k[(i, i)] = p.tower_modes[i].w2 as f64;
    }
    if na > nt {
        let ks = p.dt_stiffness as f64;
        if na > nt + 1 {
            k[(nt, nt)] = ks;
            k[(nt + 1, nt + 1)] = ks;
            k[(nt, nt + 1)] = -ks;
            k[(nt + 1, nt)] = -ks;
        } else if p.gen_locked != 0 {
            k[(nt, nt)] = ks;
        }
    }
    let w2 = (omega * omega) as f64;
    for i in 0..nb {
        for j in 0..nb {
            if i / nbm != j / nbm {
                continue;
            }
            let md = p.blade_modes[i % nbm];
            let mut v = md.kc[j % nbm] as f64 * w2;
            if i == j {
                v += md.w2 as f64;
            }
            k[(na + i, na + j)] = v;
        }
    }
    (mass, k)
}
