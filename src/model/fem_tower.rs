//! The FEM tower in the time domain (CPU only): the finite-element reference the modal tower
//! is measured against, on the whole turbine (the paper's section 5 and Table 2).
//!
//! The tower keeps every free DOF of its FEM beam (six per node above the clamped base), with
//! the consistent mass of the tower and the tower-top body, the beam's stiffness, and the
//! damping that gives every natural mode the beam's damping ratio, C = M Φ diag(2ζω s) Φᵀ M
//! (Φ all mass-normalised modes, s the factor of the turbine's damping basis,
//! [`super::tower::DampingScale`]). The rest of the turbine is the kernels' model: the rotor,
//! drivetrain, blades and aerodynamics see the tower through its top node, so the kernel runs
//! with six "pseudo-modes", the top node's unit translations and rotations, whose coordinates
//! are the top node's DOFs; [`FemTower::evaluate`] takes the kernel's generalized forces
//! (`dynamics::forces`), adds the FEM's internal forces and the tower drag at the FEM nodes,
//! and solves the coupled mass matrix over every FEM DOF, the rotor, the generator and the
//! blade coordinates exactly (the constant part factored once, the azimuth-dependent part of
//! rank at most 8 by the Woodbury identity).
//!
//! The FEM's highest modes (axial and local bending of short elements, up to 3.9 kHz for the
//! NREL 5-MW) bound the RK4 step: [`FemTower::max_stable_dt`]. This is why the modal tower exists.

#![allow(
    clippy::needless_range_loop,
    reason = "index loops over DOFs, as in the kernels"
)]

use nalgebra::{DMatrix, DVector};

use super::ModelError;
use super::channels::index_of;
use super::tower::{GRAVITY, TowerData};
use crate::kernel::aero::{Buffers, RotorLoads, node_drag};
use crate::kernel::dynamics::{Evaluation, N_STATE, blade_dof, finish, forces, modal_load, pack};
use crate::kernel::step::{end_step, field_time, rk4_stage, write_sample};
use crate::kernel::types::{
    AERO_TOWER_DRAG, CTRL_BASELINE, CaseInput, Dispatch, InstanceState, MAX_DOF, MAX_TOWER_MODES,
    N_BLADE_DOF, N_CHANNELS, STATUS_OK, TowerMode, TowerNode,
};
use crate::structure::turbine::{TOWER_ELEMENTS, TopMass, tower_fem};
use crate::structure::{BeamFem, NODE_DOF, RX, RY, UX, UY, generalized_eigen};
use crate::turbine::Turbine;

/// The RK4 stability limit on the imaginary axis, ω dt ≤ 2√2 (-), less a 10 % margin for the
/// modes' damping and the coupling with the rotor.
const RK4_LIMIT: f64 = 2.0 * std::f64::consts::SQRT_2 * 0.9;

/// The FEM tower's matrices and the factored coupled mass matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct FemTower {
    /// Free DOFs of the FEM tower (-).
    pub n: usize,
    /// Free-DOF index of the top node's UX, UY, UZ, RX, RY, RZ.
    pub top: [usize; 6],
    /// Kernel mass-matrix DOFs: the six pseudo-modes, then rotor and generator (-).
    n_dof: usize,
    /// Stiffness over the free DOFs.
    k: DMatrix<f64>,
    /// Its inverse (flexibility), for static deflections.
    k_inv: DMatrix<f64>,
    /// Damping over the free DOFs.
    c: DMatrix<f64>,
    /// Inverse of the constant coupled mass matrix over the free DOFs, rotor and generator.
    a0_inv: DMatrix<f64>,
    /// A0⁻¹ P, P the columns of the kernel DOFs.
    w: DMatrix<f64>,
    /// Pᵀ A0⁻¹ P.
    z: DMatrix<f64>,
    /// Tower-base moments `[mx, my]` of the inertial loads per unit acceleration of each free
    /// DOF (N·m per m/s² or rad/s²).
    base: [DVector<f64>; 2],
    /// For each tower aerodynamic node, the free UX indices of the FEM nodes below and above
    /// it (`usize::MAX` at the clamped base) and their weights; UY is the next index.
    drag_map: Vec<[(usize, f64); 2]>,
    /// The FEM tower's highest natural frequency, clamped at the base with the tower-top body
    /// (Hz).
    pub highest_hz: f64,
    /// Largest RK4 step of the FEM tower (s).
    pub max_stable_dt: f64,
    /// Channel indices of TwrBsMxt and TwrBsMyt.
    twr: [usize; 2],
}

/// The FEM tower's state: displacements and velocities of the free DOFs.
#[derive(Clone, Debug, PartialEq)]
pub struct FemState {
    /// Displacements (m, rad).
    pub x: DVector<f64>,
    /// Velocities (m/s, rad/s).
    pub v: DVector<f64>,
}

/// The FEM beam of `turbine`'s tower carrying the tower-top body less the rotor's spin
/// inertia (as the modal tower's), and the kernel's six pseudo-modes: unit translations and
/// rotations of the top node, with the tower-top body's inertial-moment coefficients and
/// weight. The tower nodes' mode shapes stay zero: the FEM takes the tower drag itself.
pub fn pseudo_modes(turbine: &Turbine) -> Result<(TowerData, BeamFem), ModelError> {
    let err = |message: String| ModelError::Setting {
        field: "model.tower",
        message,
    };
    let top = turbine.tower_top.as_ref().ok_or_else(|| {
        err("the FEM tower needs the [tower] and [tower_top] sections of turbine.toml".into())
    })?;
    let fem = tower_fem(turbine, TopMass::NacelleWithSpinningRotor, TOWER_ELEMENTS)
        .map_err(|e| err(e.to_string()))?;
    let top_node = fem.mesh.nodes.len() - 1;
    let body = super::tower::top_body(turbine, top, top_node);
    let c = top.cm_offset_m;
    let mut modes = [TowerMode::default(); MAX_TOWER_MODES];
    for (d, mode) in modes.iter_mut().enumerate() {
        let unit = |k: usize| if k == d { 1.0f32 } else { 0.0 };
        // Vertical displacement of the body's centre of mass: u_z + (θ × r_cm)_z.
        let dz_cm = unit(2) as f64 + unit(3) as f64 * c[1] - unit(4) as f64 * c[0];
        *mode = TowerMode {
            ux: unit(0),
            uy: unit(1),
            uz: unit(2),
            rx: unit(3),
            ry: unit(4),
            rz: unit(5),
            top_mx: body[RX][d] as f32,
            top_my: body[RY][d] as f32,
            gravity: (-top.mass_kg * GRAVITY * dz_cm) as f32,
            ..TowerMode::default()
        };
    }
    let kinds = ["top UX", "top UY", "top UZ", "top RX", "top RY", "top RZ"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let data = TowerData {
        modes,
        modal: None,
        kinds,
        height: fem.mesh.nodes[top_node],
    };
    Ok((data, fem))
}

/// Row of kernel mass-matrix DOF `r` in the coupled FEM system: the top node's DOF for the six
/// pseudo-modes, then rotor and generator after the `n` free DOFs.
fn kernel_index(top: &[usize; 6], n: usize, r: usize) -> usize {
    if r < MAX_TOWER_MODES {
        top[r]
    } else {
        n + r - MAX_TOWER_MODES
    }
}

impl FemTower {
    /// The FEM tower of `fem` coupled through the kernel mass matrix `mass` (over the six
    /// pseudo-modes, rotor and generator, from `tower::mass_matrix`), with the tower
    /// aerodynamic nodes `nodes`.
    pub fn new(
        fem: &BeamFem,
        mass: &DMatrix<f64>,
        nodes: &[TowerNode],
        scale: &super::tower::DampingScale,
    ) -> Result<Self, ModelError> {
        let err = |message: String| ModelError::Setting {
            field: "model.tower",
            message,
        };
        let n = fem.dof();
        let n_dof = mass.nrows();
        let n_rigid = n_dof - MAX_TOWER_MODES;
        let top_node = fem.mesh.nodes.len() - 1;
        let free_index = |g: usize| fem.free.iter().position(|&f| f == g);
        let mut top = [0usize; 6];
        for (d, t) in top.iter_mut().enumerate() {
            *t = free_index(top_node * NODE_DOF + d)
                .ok_or_else(|| err("the tower's top node is not free".into()))?;
        }
        let eig = generalized_eigen(&fem.k, &fem.m, &fem.name).map_err(|e| err(e.to_string()))?;
        let mphi = &fem.m * &eig.vectors;
        let zeta_w = DVector::from_iterator(
            n,
            eig.omega.iter().enumerate().map(|(i, w)| {
                let v = eig.vectors.column(i).into_owned();
                2.0 * fem.damping_ratio * w * scale.factor(fem, &v)
            }),
        );
        let c = &mphi * DMatrix::from_diagonal(&zeta_w) * mphi.transpose();
        let highest = eig.omega.iter().copied().fold(0.0, f64::max);
        let total = n + n_rigid;
        let kernel_index = |r: usize| kernel_index(&top, n, r);
        let mut a0 = DMatrix::zeros(total, total);
        a0.view_mut((0, 0), (n, n)).copy_from(&fem.m);
        for r in 0..n_dof {
            for col in 0..n_dof {
                let identity = if r == col && r < MAX_TOWER_MODES {
                    1.0
                } else {
                    0.0
                };
                a0[(kernel_index(r), kernel_index(col))] += mass[(r, col)] - identity;
            }
        }
        let a0_inv = a0
            .cholesky()
            .ok_or_else(|| err("the coupled FEM mass matrix is not positive definite".into()))?
            .inverse();
        let mut w = DMatrix::zeros(total, n_dof);
        for r in 0..n_dof {
            w.set_column(r, &a0_inv.column(kernel_index(r)));
        }
        let z = DMatrix::from_fn(n_dof, n_dof, |r, col| w[(kernel_index(r), col)]);
        // Base moments of the nodal inertial loads L = M a: mx = Σ (−z L_y + L_rx),
        // my = Σ (z L_x + L_ry), over every free DOF.
        let mut arm = [DVector::zeros(n), DVector::zeros(n)];
        for (i, &g) in fem.free.iter().enumerate() {
            let z = fem.mesh.nodes[g / NODE_DOF];
            match g % NODE_DOF {
                UY => arm[0][i] = -z,
                RX => arm[0][i] = 1.0,
                UX => arm[1][i] = z,
                RY => arm[1][i] = 1.0,
                _ => {}
            }
        }
        let base = [&fem.m * &arm[0], &fem.m * &arm[1]];
        let drag_map = nodes
            .iter()
            .map(|node| {
                let (k, t) = super::tower::bracket(&fem.mesh.nodes, node.z as f64);
                let at = |node: usize| free_index(node * NODE_DOF + UX).unwrap_or(usize::MAX);
                [(at(k - 1), 1.0 - t), (at(k), t)]
            })
            .collect();
        let highest_hz = highest / (2.0 * std::f64::consts::PI);
        let k_inv = fem
            .k
            .clone()
            .cholesky()
            .ok_or_else(|| err("the FEM tower's stiffness is not positive definite".into()))?
            .inverse();
        Ok(FemTower {
            n,
            top,
            n_dof,
            k: fem.k.clone(),
            k_inv,
            c,
            a0_inv,
            w,
            z,
            base,
            drag_map,
            highest_hz,
            max_stable_dt: RK4_LIMIT / highest,
            twr: [
                index_of("TwrBsMxt").unwrap_or(0),
                index_of("TwrBsMyt").unwrap_or(0),
            ],
        })
    }

    /// Tower-base moments `[mx, my]` of the inertial loads of the accelerations `a` of the
    /// free DOFs (N·m).
    pub fn base_inertia(&self, a: &DVector<f64>) -> [f64; 2] {
        [self.base[0].dot(a), self.base[1].dot(a)]
    }

    /// Adds the tower drag at field time `x_t` to the forces `r` on the free DOFs, each
    /// aerodynamic node's force shared between the FEM nodes below and above it; the node
    /// moves with the FEM velocities `v` interpolated the same way (at rest where `None`).
    fn add_drag(
        &self,
        m: &Buffers,
        wind: &[f32],
        x_t: f32,
        v0: f32,
        v: Option<&DVector<f64>>,
        r: &mut DVector<f64>,
    ) {
        if m.p.aero_flags & AERO_TOWER_DRAG == 0 {
            return;
        }
        for (node, map) in m.tower.iter().zip(&self.drag_map) {
            let mut vel = [0.0f32; 2];
            if let Some(v) = v {
                for &(i, wgt) in map {
                    if i != usize::MAX {
                        vel[0] += (wgt * v[i]) as f32;
                        vel[1] += (wgt * v[i + 1]) as f32;
                    }
                }
            }
            let [fx, fy] = node_drag(m.p, wind, node, x_t, v0, vel);
            for &(i, wgt) in map {
                if i != usize::MAX {
                    r[i] += wgt * fx as f64;
                    r[i + 1] += wgt * fy as f64;
                }
            }
        }
    }

    /// Static deflection of the free DOFs under the aerodynamic loads `loads` at the rotor
    /// centre, the tower-top body's weight and the tower drag of the steady wind `v0` (m/s).
    pub fn static_deflection(&self, m: &Buffers, loads: &RotorLoads, v0: f32) -> DVector<f64> {
        let mut r = DVector::zeros(self.n);
        self.add_drag(m, &[], 0.0, v0, None, &mut r);
        for i in 0..MAX_TOWER_MODES {
            r[self.top[i]] += modal_load(m.p, loads, 0.0, i) as f64;
        }
        &self.k_inv * r
    }

    /// Evaluates the coupled equations at kernel state `y` (whose tower slots hold the top
    /// node's DOFs of `st`) and FEM state `st`: the kernel's evaluation and the accelerations
    /// of the free DOFs.
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate(
        &self,
        m: &Buffers,
        wind_speed: f32,
        wind: &[f32],
        aero: &mut [f32],
        y: &[f32; N_STATE],
        st: &FemState,
        pitch: f32,
        gen_tq: f32,
        x_t: f32,
        stage: u32,
    ) -> (Evaluation, DVector<f64>) {
        let p = m.p;
        let fo = forces(
            m, wind_speed, wind, aero, y, pitch, gen_tq, x_t, stage, None,
        );
        let nd = self.n_dof;
        let nbd = blade_dof(p);
        let total = self.n + nd - MAX_TOWER_MODES;
        let kernel_index = |r: usize| kernel_index(&self.top, self.n, r);
        let mut r = DVector::zeros(total);
        let internal = -(&self.k * &st.x) - &self.c * &st.v;
        r.rows_mut(0, self.n).copy_from(&internal);
        self.add_drag(m, wind, x_t, wind_speed, Some(&st.v), &mut r);
        let b = |row: usize, k: usize| fo.c.b[row][k] as f64;
        for row in 0..nd {
            let mut g = fo.f[row] as f64;
            for k in 0..nbd {
                g -= b(row, k) * fo.fb[k] as f64;
            }
            r[kernel_index(row)] += g;
        }
        // (A0 + P S Pᵀ) a = r with S = 2G e_rotor e_rotorᵀ − B Bᵀ: a = a0 − W (I + S Z)⁻¹ S Pᵀ a0.
        let a0 = &self.a0_inv * &r;
        let mut s = DMatrix::from_fn(nd, nd, |i, j| {
            -(0..nbd).map(|k| b(i, k) * b(j, k)).sum::<f64>()
        });
        if nd > MAX_TOWER_MODES {
            s[(MAX_TOWER_MODES, MAX_TOWER_MODES)] += 2.0 * fo.spin[0] as f64;
        }
        let a0_kernel = DVector::from_fn(nd, |i, _| a0[kernel_index(i)]);
        let lhs = DMatrix::identity(nd, nd) + &s * &self.z;
        let corr = lhs
            .lu()
            .solve(&(&s * a0_kernel))
            .unwrap_or_else(|| DVector::zeros(nd));
        let a = a0 - &self.w * corr;
        let mut acc = [0.0f32; MAX_DOF];
        for i in 0..nd {
            acc[i] = a[kernel_index(i)] as f32;
        }
        let mut blade_acc = [0.0f32; N_BLADE_DOF];
        for k in 0..nbd {
            let mut v = fo.fb[k] as f64;
            for row in 0..nd {
                v -= b(row, k) * a[kernel_index(row)];
            }
            blade_acc[k] = v as f32;
        }
        let ev = finish(p, y, &fo, &acc, &blade_acc, pitch);
        (ev, a.rows(0, self.n).into_owned())
    }

    /// Writes the top node's DOFs of `st` into the kernel state's tower slots.
    fn top_into(&self, st: &FemState, y: &mut [f32; N_STATE]) {
        for i in 0..MAX_TOWER_MODES {
            y[4 + i] = st.x[self.top[i]] as f32;
            y[4 + MAX_TOWER_MODES + i] = st.v[self.top[i]] as f32;
        }
    }

    /// Advances one instance over the steps of a dispatch, as `kernel::step::step_instance`
    /// does, the FEM tower's DOFs in f64 beside the kernel's states.
    #[allow(clippy::too_many_arguments)]
    pub fn step_instance(
        &self,
        m: &Buffers,
        case: &CaseInput,
        wind: &[f32],
        aero: &mut [f32],
        s: &mut InstanceState,
        st: &mut FemState,
        d: &Dispatch,
        out: &mut [f32],
    ) {
        let p = m.p;
        let dt = p.dt;
        for i in 0..d.n_steps {
            let step = d.step0 + i;
            let record = d.record != 0 && i % p.decimation == 0;
            let base = (d.slot0 + i / p.decimation) as usize * N_CHANNELS;
            if s.status != STATUS_OK {
                if record {
                    out[base..base + N_CHANNELS].fill(f32::NAN);
                }
                continue;
            }
            if p.ctrl_mode == CTRL_BASELINE && step.is_multiple_of(p.ctrl_every) {
                crate::kernel::controller::controller_update(p, s);
            }
            let mut y0 = pack(s);
            self.top_into(st, &mut y0);
            let x0 = st.clone();
            let mut ys = y0;
            let mut xs = st.clone();
            let mut ksum = [0.0f32; N_STATE];
            let mut kx = DVector::zeros(self.n);
            let mut kv = DVector::zeros(self.n);
            for stage in 0..4u32 {
                let [frac, h, weight] = rk4_stage(dt, stage);
                let xt = if p.wind_mode == 1 {
                    field_time(p, d, step, frac)
                } else {
                    0.0
                };
                let (ev, a) = self.evaluate(
                    m,
                    case.wind_speed,
                    wind,
                    aero,
                    &ys,
                    &xs,
                    s.pitch,
                    s.gen_tq,
                    xt,
                    stage,
                );
                if stage == 0 && record {
                    // The kernel's tower-base moments hold the loads through the top node;
                    // the inertial loads of the tower's own DOFs come from the FEM.
                    write_sample(p, s, &ev, &y0, out, base);
                    let inertia = self.base_inertia(&a);
                    for (c, mi) in self.twr.iter().zip(inertia) {
                        out[base + c] -= (0.001 * mi) as f32;
                    }
                }
                for k in 0..N_STATE {
                    ksum[k] = if stage == 0 { 0.0 } else { ksum[k] } + weight * ev.dy[k];
                    ys[k] = y0[k] + h * ev.dy[k];
                }
                kx.axpy(weight as f64, &xs.v, 1.0);
                kv.axpy(weight as f64, &a, 1.0);
                xs.x = &x0.x + &xs.v * h as f64;
                xs.v = &x0.v + a * h as f64;
                self.top_into(&xs, &mut ys);
            }
            let mut y1 = [0.0f32; N_STATE];
            let mut finite = true;
            for k in 0..N_STATE {
                y1[k] = y0[k] + dt / 6.0 * ksum[k];
                finite = finite && y1[k].is_finite();
            }
            st.x = &x0.x + kx * (dt as f64 / 6.0);
            st.v = &x0.v + kv * (dt as f64 / 6.0);
            finite = finite && st.x.iter().chain(st.v.iter()).all(|v| v.is_finite());
            self.top_into(st, &mut y1);
            end_step(p, &mut y1, finite, s);
        }
    }
}
