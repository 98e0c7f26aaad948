//! The structural data of the coupled model: tower modes with the nacelle and rotor on top,
//! their inertial-load coefficients, and the inverse of the coupled mass matrix.

#![allow(
    clippy::needless_range_loop,
    reason = "index loops kept comparable to the shader"
)]
use nalgebra::{DMatrix, DVector};

use super::ModelError;
use crate::kernel::types::{MAX_DOF, MAX_TOWER_MODES, TowerMode, TowerNode};
use crate::structure::turbine::{TOWER_ELEMENTS, TopMass, tower_fem};
use crate::structure::{
    BeamFem, Component, ModalData, ModeKind, NODE_DOF, NodeMass, RX, RY, RZ, UX, UY, UZ, classify,
};
use crate::turbine::{DampingBasis, Turbine};

/// Standard gravity (m/s²).
pub const GRAVITY: f64 = 9.80665;

/// How the structure is modelled.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StructureSettings {
    /// Tower modes, 0 for a rigid tower (at most `MAX_TOWER_MODES`).
    pub tower_modes: usize,
    /// Torsion spring and damper between rotor and generator (else one rigid shaft).
    pub drivetrain_torsion: bool,
    /// The generator held by its brake (a parked turbine).
    pub gen_locked: bool,
    /// Modes per blade, 0 for rigid blades (at most `MAX_BLADE_MODES`).
    pub blade_modes: usize,
    /// Keep the tower's torsion modes among the tower modes (ElastoDyn's tower has none; drop
    /// them to compare with it).
    pub tower_torsion: bool,
    /// The tower as its full FEM beam in the time domain instead of modes (CPU only, see
    /// `model::fem_tower`); `tower_modes` and `tower_torsion` are then unused.
    pub tower_fem: bool,
}

impl Default for StructureSettings {
    /// Five tower modes (for the NREL 5-MW: first side-side and fore-aft, first torsion,
    /// second side-side and fore-aft), torsional drivetrain, free generator, three modes per
    /// blade (first flap, first edge, second flap, as ElastoDyn's).
    fn default() -> Self {
        StructureSettings {
            tower_modes: 5,
            drivetrain_torsion: true,
            gen_locked: false,
            blade_modes: 3,
            tower_torsion: true,
            tower_fem: false,
        }
    }
}

impl StructureSettings {
    /// Everything rigid: no tower modes, one rigid shaft, rigid blades, generator free (the
    /// rotor-only model of the aerodynamic tests and benchmarks).
    pub fn rigid() -> Self {
        StructureSettings {
            tower_modes: 0,
            drivetrain_torsion: false,
            gen_locked: false,
            blade_modes: 0,
            tower_torsion: true,
            tower_fem: false,
        }
    }
}

/// The tower part of the kernel data.
#[derive(Clone, Debug)]
pub struct TowerData {
    /// The modes, `MAX_TOWER_MODES` entries, unused ones zero.
    pub modes: [TowerMode; MAX_TOWER_MODES],
    /// Modal data of the tower (for reports and tests); it may hold more modes than were
    /// kept.
    pub modal: Option<ModalData>,
    /// Labels of the kept modes (`fore-aft 1` …), in order.
    pub kinds: Vec<String>,
    /// Tower height (m).
    pub height: f64,
}

/// Tower modes of `turbine`: the FEM tower carrying the `[tower_top]` body less the rotor's spin
/// inertia, reduced to its first `n` modes (without the torsion modes unless `torsion`);
/// `nodes` (the tower aerodynamic nodes) receive each mode's displacement at their heights.
pub fn tower_data(
    turbine: &Turbine,
    n: usize,
    torsion: bool,
    nodes: &mut [TowerNode],
) -> Result<TowerData, ModelError> {
    let mut modes = [TowerMode::default(); MAX_TOWER_MODES];
    let height = turbine.tower.as_ref().map_or(0.0, |t| t.length());
    if n == 0 {
        return Ok(TowerData {
            modes,
            modal: None,
            kinds: Vec::new(),
            height,
        });
    }
    let err = |message: String| ModelError::Setting {
        field: "model.tower",
        message,
    };
    if n > MAX_TOWER_MODES {
        return Err(err(format!(
            "at most {MAX_TOWER_MODES} tower modes, asked for {n}"
        )));
    }
    let top = turbine.tower_top.as_ref().ok_or_else(|| {
        err("a modal tower needs the [tower] and [tower_top] sections of turbine.toml".into())
    })?;
    let fem = tower_fem(turbine, TopMass::NacelleWithSpinningRotor, TOWER_ELEMENTS)
        .map_err(|e| err(e.to_string()))?;
    let extra = if torsion { 0 } else { 3 };
    let modal = ModalData::reduce(&fem, Component::Tower, (n + extra).min(fem.dof()))
        .map_err(|e| err(e.to_string()))?;
    let picked: Vec<usize> = (0..modal.modes())
        .filter(|&i| torsion || !modal.kinds[i].starts_with("torsion"))
        .take(n)
        .collect();
    if picked.len() < n {
        return Err(err(format!(
            "the tower has only {} modes without torsion among its first {}",
            picked.len(),
            modal.modes()
        )));
    }
    let top_node = fem.mesh.nodes.len() - 1;
    let body = top_body(turbine, top, top_node);
    let basis = DampingScale::new(turbine)?;
    for (i, mode) in modes.iter_mut().take(n).enumerate() {
        let src = picked[i];
        let phi: Vec<f64> = modal.phi.iter().map(|row| row[src]).collect();
        let at = |node: usize, dof: usize| phi[node * NODE_DOF + dof];
        let loads = inertial_loads(&fem, &phi);
        let (mut bmx, mut bmy) = (0.0, 0.0);
        for (node, z) in fem.mesh.nodes.iter().enumerate() {
            let l = &loads[node * NODE_DOF..(node + 1) * NODE_DOF];
            bmx += -z * l[UY] + l[RX];
            bmy += z * l[UX] + l[RY];
        }
        let shape: Vec<f64> = (0..NODE_DOF).map(|d| at(top_node, d)).collect();
        let body_load = |row: usize| (0..6).map(|c| body[row][c] * shape[c]).sum::<f64>();
        // Vertical displacement of the body's centre of mass per unit modal coordinate:
        // u_z + (θ × r_cm)_z.
        let c = top.cm_offset_m;
        let dz_cm = shape[UZ] + shape[RX] * c[1] - shape[RY] * c[0];
        *mode = TowerMode {
            w2: modal.stiffness[src][src] as f32,
            c: (modal.damping[src][src] * basis.factor(&fem, &free(&fem, &phi))) as f32,
            ux: shape[UX] as f32,
            uy: shape[UY] as f32,
            uz: shape[UZ] as f32,
            rx: shape[RX] as f32,
            ry: shape[RY] as f32,
            rz: shape[RZ] as f32,
            base_mx: bmx as f32,
            base_my: bmy as f32,
            top_mx: body_load(RX) as f32,
            top_my: body_load(RY) as f32,
            gravity: (-top.mass_kg * GRAVITY * dz_cm) as f32,
            ..TowerMode::default()
        };
        for node in nodes.iter_mut() {
            let z = node.z as f64;
            node.phi_x[i] = interpolate(&fem.mesh.nodes, &phi, UX, z) as f32;
            node.phi_y[i] = interpolate(&fem.mesh.nodes, &phi, UY, z) as f32;
        }
    }
    let kinds = picked.iter().map(|&i| modal.kinds[i].clone()).collect();
    Ok(TowerData {
        modes,
        modal: Some(modal),
        kinds,
        height,
    })
}

/// The 6 × 6 mass matrix of the tower-top body `top` at node `node`, less the rotor's spin
/// inertia (which the kernels carry about the shaft).
pub(crate) fn top_body(
    turbine: &Turbine,
    top: &crate::turbine::TowerTopSpec,
    node: usize,
) -> [[f64; 6]; 6] {
    let mut inertia = top.inertia_kg_m2;
    inertia[0] -= turbine.rotor.inertia_kg_m2;
    NodeMass {
        node,
        mass: top.mass_kg,
        offset: top.cm_offset_m,
        inertia,
    }
    .matrix()
}

/// The factor on a tower mode's modal damping 2 ζ ω that the turbine's damping basis asks
/// for: 1 for [`DampingBasis::CoupledMode`]; for [`DampingBasis::TowerAlone`] (ElastoDyn's
/// TwrFADmp and TwrSSDmp) √(m_bare / m) on the bending modes, where m and m_bare are the
/// mode's generalized masses on the tower with and without its top body, and 1 on the torsion
/// and axial modes (which ElastoDyn's tower does not have).
pub struct DampingScale {
    /// The mass matrix of the bare tower (free DOFs), for `TowerAlone`.
    bare: Option<DMatrix<f64>>,
}

impl DampingScale {
    /// The scale of `turbine`'s tower (whose FEM, with or without its top body, has
    /// `TOWER_ELEMENTS` elements).
    pub fn new(turbine: &Turbine) -> Result<Self, ModelError> {
        let bare = match turbine.tower_damping_basis {
            DampingBasis::CoupledMode => None,
            DampingBasis::TowerAlone => Some(
                tower_fem(turbine, TopMass::None, TOWER_ELEMENTS)
                    .map_err(|e| ModelError::Setting {
                        field: "model.tower",
                        message: e.to_string(),
                    })?
                    .m,
            ),
        };
        Ok(DampingScale { bare })
    }

    /// The factor for the mode with free-DOF shape `v` of `fem`, the tower with its top body.
    pub fn factor(&self, fem: &BeamFem, v: &DVector<f64>) -> f64 {
        match &self.bare {
            Some(bare)
                if matches!(
                    classify(fem, Component::Tower, v),
                    ModeKind::ForeAft | ModeKind::SideSide
                ) =>
            {
                (v.dot(&(bare * v)) / v.dot(&(&fem.m * v)))
                    .clamp(0.0, 1.0)
                    .sqrt()
            }
            _ => 1.0,
        }
    }
}

/// The free DOFs of a global shape `phi` (6 DOF per node) of `fem`.
fn free(fem: &BeamFem, phi: &[f64]) -> DVector<f64> {
    DVector::from_iterator(fem.free.len(), fem.free.iter().map(|&g| phi[g]))
}

/// Nodal inertial loads M φ of a mode shape `phi` (global DOF, 6 per node): the free-DOF
/// consistent mass (with the tower-top body) times the shape; the clamped root carries none.
pub(crate) fn inertial_loads(fem: &BeamFem, phi: &[f64]) -> Vec<f64> {
    let free: Vec<f64> = fem.free.iter().map(|&g| phi[g]).collect();
    let mut out = vec![0.0; phi.len()];
    for (r, &g) in fem.free.iter().enumerate() {
        out[g] = (0..free.len()).map(|c| fem.m[(r, c)] * free[c]).sum();
    }
    out
}

/// DOF `dof` of `phi` at height `z` (m), linear between FEM nodes.
pub(crate) fn interpolate(nodes: &[f64], phi: &[f64], dof: usize, z: f64) -> f64 {
    let (k, t) = bracket(nodes, z);
    phi[(k - 1) * NODE_DOF + dof] * (1.0 - t) + phi[k * NODE_DOF + dof] * t
}

/// The FEM nodes around height `z` (m): `(k, t)` with z between nodes k − 1 and k at fraction
/// t (clamped to the tower).
pub(crate) fn bracket(nodes: &[f64], z: f64) -> (usize, f64) {
    let k = nodes.partition_point(|x| *x <= z).clamp(1, nodes.len() - 1);
    let (a, b) = (nodes[k - 1], nodes[k]);
    (k, ((z - a) / (b - a)).clamp(0.0, 1.0))
}

/// The coupled mass matrix over (tower modes, rotor, generator) for the settings: identity for
/// the mass-normalised tower modes, plus the spin of rotor (J_r) and generator (J_g through
/// ratio N) about the shaft, which the nacelle's roll rθ̇ about the shaft adds to.
/// `roll[i]`: the roll about the shaft per unit coordinate of tower mode i (rad).
pub fn mass_matrix(
    roll: &[f64],
    j_rotor: f64,
    j_gen: f64,
    ratio: f64,
    s: &StructureSettings,
) -> DMatrix<f64> {
    let nt = roll.len();
    let rotor = !s.gen_locked || s.drivetrain_torsion;
    let generator = s.drivetrain_torsion && !s.gen_locked;
    let n = nt + rotor as usize + generator as usize;
    let mut m = DMatrix::zeros(n, n);
    for i in 0..nt {
        m[(i, i)] = 1.0;
        for j in 0..nt {
            m[(i, j)] += (j_rotor + j_gen) * roll[i] * roll[j];
        }
    }
    if rotor {
        let (jr, jt) = if s.drivetrain_torsion {
            (j_rotor, j_rotor)
        } else {
            (j_rotor + ratio * ratio * j_gen, j_rotor + ratio * j_gen)
        };
        m[(nt, nt)] = jr;
        for i in 0..nt {
            m[(i, nt)] = jt * roll[i];
            m[(nt, i)] = jt * roll[i];
        }
    }
    if generator {
        let g = nt + 1;
        m[(g, g)] = ratio * ratio * j_gen;
        for i in 0..nt {
            m[(i, g)] = ratio * j_gen * roll[i];
            m[(g, i)] = ratio * j_gen * roll[i];
        }
    }
    m
}

/// `MAX_DOF` × `MAX_DOF` row-major f32 copy of `m`, after checking that it is positive
/// definite (the kernel factors it, less the blade coupling, by Cholesky).
pub fn packed(m: &DMatrix<f64>) -> Result<[f32; MAX_DOF * MAX_DOF], ModelError> {
    if m.nrows() > 0 && m.clone().cholesky().is_none() {
        return Err(ModelError::Setting {
            field: "model",
            message: "the coupled mass matrix is not positive definite".into(),
        });
    }
    let mut out = [0.0f32; MAX_DOF * MAX_DOF];
    for r in 0..m.nrows() {
        for c in 0..m.ncols() {
            out[r * MAX_DOF + c] = m[(r, c)] as f32;
        }
    }
    Ok(out)
}
