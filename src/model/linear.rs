//! The coupled model's mass and stiffness matrices at one azimuth and pitch, as the kernels
//! integrate them: for eigen-analysis of the parked turbine and for tests.

use nalgebra::{DMatrix, DVector};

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

/// One natural mode of the coupled model.
#[derive(Clone, Debug)]
pub struct NaturalMode {
    /// Undamped natural frequency (Hz).
    pub frequency_hz: f64,
    /// What the mode mostly is: the tower or blade mode that holds most of its kinetic
    /// energy (summed over the three blades), `drivetrain` below 1 Hz when a fifth of it is in
    /// the rotor's coordinate, `collective edge` (the blades' edge against the hub on the
    /// shaft spring) above.
    pub label: String,
    /// Mode vector over the coordinates of [`matrices`].
    pub vector: DVector<f64>,
}

/// The natural modes of [`matrices`] at `azimuth`, `pitch` and `omega`, in frequency order,
/// from the symmetric problem L⁻¹ K L⁻ᵀ with M = L Lᵀ (undamped).
pub fn natural_modes(m: &ModelData, azimuth: f32, pitch: f32, omega: f32) -> Vec<NaturalMode> {
    let (mass, k) = matrices(m, azimuth, pitch, omega);
    let Some(chol) = mass.clone().cholesky() else {
        return Vec::new();
    };
    let li = match chol.l().try_inverse() {
        Some(li) => li,
        None => return Vec::new(),
    };
    let e = (&li * k * li.transpose()).symmetric_eigen();
    let p = &m.params;
    let nt = p.n_tower_modes as usize;
    let na = p.n_dof as usize;
    let nbm = p.n_blade_modes as usize;
    let mut out: Vec<NaturalMode> = (0..mass.nrows())
        .map(|i| {
            let f = e.eigenvalues[i].max(0.0).sqrt() / (2.0 * std::f64::consts::PI);
            let v = li.transpose() * e.eigenvectors.column(i);
            let mv = &mass * &v;
            let energy: Vec<f64> = (0..v.len()).map(|r| (v[r] * mv[r]).abs()).collect();
            let total: f64 = energy.iter().sum();
            // Groups: each tower mode, the rotor and generator, each blade mode over the blades.
            let mut group = vec![0.0; nt + 1 + nbm];
            for (r, en) in energy.iter().enumerate() {
                let g = if r < nt {
                    r
                } else if r < na {
                    nt
                } else {
                    nt + 1 + (r - na) % nbm.max(1)
                };
                group[g] += en;
            }
            let rotor = if na > nt { group[nt] } else { 0.0 };
            let dom = (0..group.len())
                .filter(|g| *g != nt)
                .max_by(|a, b| group[*a].total_cmp(&group[*b]))
                .unwrap_or(0);
            let label = if rotor > 0.2 * total && f < 1.0 {
                "drivetrain".to_string()
            } else if rotor > 0.2 * total {
                "collective edge".to_string()
            } else if dom < nt {
                m.tower_labels.get(dom).cloned().unwrap_or_default()
            } else {
                m.blade_labels
                    .get(dom - nt - 1)
                    .cloned()
                    .unwrap_or_default()
            };
            NaturalMode {
                frequency_hz: f,
                label,
                vector: v,
            }
        })
        .collect();
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    out
}

/// The parked coupled turbine of `gale modes --coupled`: generator locked, the default modal
/// tower, drivetrain and blades, with the tower's torsion modes where `tower_torsion` is set.
pub fn parked_model(
    turbine: &crate::turbine::Turbine,
    tower_torsion: bool,
) -> Result<ModelData, super::ModelError> {
    use super::{StepSettings, StructureSettings, build};
    let structure = StructureSettings {
        gen_locked: true,
        tower_torsion,
        ..StructureSettings::default()
    };
    build(
        turbine,
        &StepSettings {
            structure,
            ..StepSettings::default()
        },
    )
}

/// The natural modes of [`parked_model`] at azimuth 0 and pitch 0, at rest.
pub fn parked_modes(
    turbine: &crate::turbine::Turbine,
    tower_torsion: bool,
) -> Result<Vec<NaturalMode>, super::ModelError> {
    Ok(natural_modes(
        &parked_model(turbine, tower_torsion)?,
        0.0,
        0.0,
        0.0,
    ))
}
