//! Equations of motion of the coupled turbine at one state: CPU twin of
//! `shaders/shared/dynamics.wgsl`.
//!
//! Degrees of freedom: the tower's modal coordinates (modes of the tower carrying the nacelle
//! and the rigid rotor's mass, mass-normalised), the rotor azimuth relative to the nacelle,
//! with a torsional drivetrain the generator azimuth relative to the nacelle (in
//! low-speed-shaft terms), and the modal coordinates of each blade (mass-normalised modes of
//! the blade clamped at the hub, in the blade's pitched axes). Kinetic energy: ½ Σ q̇ᵢ² for the
//! tower with its top body, the spinning parts about the shaft, ½ J_r (ψ̇_r + θ̇ₑ)² +
//! ½ J_g (N ψ̇_g + θ̇ₑ)², where θ̇ₑ = Σ rᵢ q̇ᵢ is the nacelle's roll rate about the shaft and N
//! the gearbox ratio, the blade modes' own ½ Σ ḃₖ², and their coupling with the rigid-body
//! motion carrying the blade, q̇ₐᵀ B(ψ, θ) ḃ: the hub's translation and the nacelle's rotation
//! through each tower mode, and the rotor's spin (paper eq. 1–8, linear in the modal
//! coordinates). The mass matrix [[A, B], [Bᵀ, I]] has a constant part A (`Params::mass0`)
//! and the coupling B, which turns with the azimuth; each evaluation solves it through the
//! Schur complement A − B Bᵀ (Cholesky, at most `MAX_DOF` rows). Velocity terms of Lagrange's
//! equations from B's dependence on the azimuth are kept (Ḃ q̇ and ∂T/∂ψ), and the blades'
//! centrifugal force and stiffening (spin softening included) at the rotor speed.
//!
//! Generalized forces: the rotor's aerodynamic force and moment at the rotor centre through
//! each tower mode's displacement and rotation there (which carries the aerodynamic torque
//! into the nacelle's roll), the tower drag, the weight of the tower-top body, modal
//! stiffness and damping; on the rotor the aerodynamic torque and the shaft's spring and
//! damper; on the generator the shaft and the generator torque; on the blade modes φᵀF of the
//! element loads, their weight and centrifugal force. Not modelled: the tower's gravity
//! softening, the Coriolis coupling of flap and edge through the precone (of order sin β),
//! and terms of second order in the modal coordinates.
//!
//! Loads by force summation: the moments at the yaw bearing and the tower base are those of
//! the aerodynamic loads, gravity and the inertial loads (modal accelerations times the
//! inertial moment coefficients of `TowerMode`, and the spin of rotor and generator).

#![allow(
    clippy::needless_range_loop,
    clippy::manual_memcpy,
    reason = "index loops kept comparable to the shader"
)]
use super::aero::{
    BladeFrame, Buffers, RotorInput, RotorLoads, blade_axes, blade_frame, cross, dot, rotor_loads,
    tower_drag,
};
use super::inflow::wind_lag;
use super::types::{
    AERO_TOWER_DRAG, DRIVETRAIN_TORSION, InstanceState, MAX_BLADE_MODES, MAX_DOF, MAX_TOWER_MODES,
    N_BLADE_DOF, Params,
};

/// Continuous states: azimuth, rotor speed, torsion, torsion rate, q (6), q̇ (6), blade
/// coordinates (9), blade velocities (9).
pub const N_STATE: usize = 4 + 2 * MAX_TOWER_MODES + 2 * N_BLADE_DOF;
/// First blade coordinate in the state vector.
pub const BQ: usize = 4 + 2 * MAX_TOWER_MODES;
/// First blade velocity in the state vector.
pub const BQD: usize = BQ + N_BLADE_DOF;

/// The continuous states of an instance as one vector.
pub fn pack(s: &InstanceState) -> [f32; N_STATE] {
    let mut y = [0.0f32; N_STATE];
    y[0] = s.azimuth;
    y[1] = s.omega;
    y[2] = s.torsion;
    y[3] = s.torsion_rate;
    for i in 0..MAX_TOWER_MODES {
        y[4 + i] = s.q[i];
        y[4 + MAX_TOWER_MODES + i] = s.qd[i];
    }
    for k in 0..N_BLADE_DOF {
        y[BQ + k] = s.bq[k];
        y[BQD + k] = s.bqd[k];
    }
    y
}

/// Writes the vector back into the instance's continuous states.
pub fn unpack(y: &[f32; N_STATE], s: &mut InstanceState) {
    s.azimuth = y[0];
    s.omega = y[1];
    s.torsion = y[2];
    s.torsion_rate = y[3];
    for i in 0..MAX_TOWER_MODES {
        s.q[i] = y[4 + i];
        s.qd[i] = y[4 + MAX_TOWER_MODES + i];
    }
    for k in 0..N_BLADE_DOF {
        s.bq[k] = y[BQ + k];
        s.bqd[k] = y[BQD + k];
    }
}

/// Everything one evaluation of the equations of motion yields.
#[derive(Clone, Copy, Debug)]
pub struct Evaluation {
    /// Time derivative of the state vector.
    pub dy: [f32; N_STATE],
    /// Aerodynamic loads on the rotor.
    pub loads: RotorLoads,
    /// Tower drag `[fx, fy, mx, my]` (N, N·m about the base).
    pub drag: [f32; 4],
    /// Accelerations of the mass-matrix degrees of freedom (tower modes, rotor, generator).
    pub acc: [f32; MAX_DOF],
    /// Tower-top translation (m).
    pub top_disp: [f32; 3],
    /// Drivetrain torque on the low-speed shaft (N·m).
    pub shaft_torque: f32,
    /// Angular acceleration of rotor and generator spin about the shaft, weighted by their
    /// inertias: J_r (ψ̈_r + θ̈ₑ) + J_g (N ψ̈_g + θ̈ₑ) (N·m).
    pub spin_moment: f32,
    /// Acceleration of the rotor centre (m/s²).
    pub hub_acc: [f32; 3],
    /// Angular acceleration of the nacelle (rad/s²).
    pub nacelle_acc: [f32; 3],
    /// Accelerations of the blade modal coordinates (modal units/s²).
    pub blade_acc: [f32; N_BLADE_DOF],
    /// Inertial force of the blades' elastic motion on the rotor centre (N), ground frame.
    pub flex_force: [f32; 3],
    /// Inertial moment of the blades' elastic motion about the rotor centre, and the moment of
    /// the weight of their deflected mass (N·m).
    pub flex_moment: [f32; 3],
    /// Collective pitch of the evaluation (rad).
    pub pitch: f32,
}

/// The azimuth-dependent part of the mass matrix: `b[r][k]` couples mass-matrix DOF r (tower
/// modes, rotor, generator) with blade coordinate k, and `db` is its derivative by the
/// azimuth (per rad).
#[derive(Clone, Copy, Debug)]
pub struct Coupling {
    /// B (units of the DOFs' inertia per modal unit).
    pub b: [[f32; N_BLADE_DOF]; MAX_DOF],
    /// ∂B/∂ψ (per rad).
    pub db: [[f32; N_BLADE_DOF]; MAX_DOF],
}

/// The generalized forces of one evaluation, before the mass matrix is solved: what
/// [`forces`] hands to the solve and to [`finish`].
#[derive(Clone, Copy, Debug)]
pub struct Forces {
    /// Aerodynamic loads on the rotor.
    pub loads: RotorLoads,
    /// Tower drag `[fx, fy, mx, my]` (N, N·m about the base).
    pub drag: [f32; 4],
    /// Generalized forces on the mass-matrix DOFs (tower modes, rotor, generator), velocity
    /// terms included (N·m per modal unit, N·m).
    pub f: [f32; MAX_DOF],
    /// Generalized forces on the blade coordinates (N·m per modal unit).
    pub fb: [f32; N_BLADE_DOF],
    /// The azimuth-dependent coupling of the mass matrix.
    pub c: Coupling,
    /// `[G, Ġ]` of [`spin_inertia`] (kg·m², kg·m²/s).
    pub spin: [f32; 2],
    /// Tower-top translation (m).
    pub top_disp: [f32; 3],
    /// Drivetrain spring and damper torque (N·m).
    pub shaft: f32,
    /// Aerodynamic torque about the shaft (N·m).
    pub q_aero: f32,
}

/// The vectors of blade mode `j` in the ground frame for blade axes `ax` (see
/// `aero::blade_axes`): `[g, h, s]` = the mode's Σ L, Σ r L and Σ s L along the axes.
pub fn mode_vectors(p: &Params, ax: &[[f32; 3]; 2], j: usize) -> [[f32; 3]; 3] {
    let md = p.blade_modes[j];
    let mut v = [[0.0f32; 3]; 3];
    for k in 0..3 {
        v[0][k] = md.ax * ax[0][k] + md.ay * ax[1][k];
        v[1][k] = md.bx * ax[0][k] + md.by * ax[1][k];
        v[2][k] = md.sx * ax[0][k] + md.sy * ax[1][k];
    }
    v
}

/// Derivative by the azimuth of the pitched blade axes of frame `fr` (per rad).
fn axes_derivative(p: &Params, fr: &BladeFrame, cp: f32, sp: f32) -> [[f32; 3]; 2] {
    let sb = p.precone.sin();
    let mut out = [[0.0f32; 3]; 2];
    for k in 0..3 {
        out[0][k] = cp * sb * fr.t[k] - sp * fr.d[k];
        out[1][k] = -cp * fr.d[k] - sp * sb * fr.t[k];
    }
    out
}

/// Blade coordinates that take part in the solve: every blade's `MAX_BLADE_MODES` slots when
/// the blades are modal, none when they are rigid.
pub fn blade_dof(p: &Params) -> usize {
    if p.n_blade_modes > 0 {
        p.n_blades as usize * MAX_BLADE_MODES
    } else {
        0
    }
}

/// Translation of the rotor centre per unit coordinate of tower mode `i` (m per modal unit).
pub fn hub_shape(p: &Params, i: usize) -> [f32; 3] {
    let rh = [p.hub_dx, 0.0, p.hub_dz];
    let g = cross(rot(p, i), rh);
    let a = trans(p, i);
    [a[0] + g[0], a[1] + g[1], a[2] + g[2]]
}

/// The coupling of the blade modes with the tower modes and the rotor at azimuth `azimuth`
/// and pitch `pitch` (rad): B[i][k] = a_i · Σ L + (r_i × e_b) · Σ r L for tower mode i with
/// hub translation a_i and rotation r_i, and (e × e_b) · Σ r L = cos β t · Σ r L for the
/// rotor.
pub fn coupling(p: &Params, azimuth: f32, pitch: f32) -> Coupling {
    let mut c = Coupling {
        b: [[0.0; N_BLADE_DOF]; MAX_DOF],
        db: [[0.0; N_BLADE_DOF]; MAX_DOF],
    };
    let nt = p.n_tower_modes as usize;
    let nbm = p.n_blade_modes as usize;
    let cp = pitch.cos();
    let sp = pitch.sin();
    let cb = p.precone.cos();
    let rotor_free = p.n_dof as usize > nt;
    for b in 0..p.n_blades as usize {
        let psi = azimuth + 2.0 * std::f32::consts::PI * b as f32 / p.n_blades as f32;
        let fr = blade_frame(p, psi);
        let ax = blade_axes(&fr, cp, sp);
        let dax = axes_derivative(p, &fr, cp, sp);
        let deb = [cb * fr.t[0], cb * fr.t[1], cb * fr.t[2]];
        for j in 0..nbm {
            let k = b * MAX_BLADE_MODES + j;
            let v = mode_vectors(p, &ax, j);
            let dv = mode_vectors(p, &dax, j);
            for i in 0..nt {
                let a = hub_shape(p, i);
                let re = cross(rot(p, i), fr.eb);
                let rde = cross(rot(p, i), deb);
                c.b[i][k] = dot(a, v[0]) + dot(re, v[1]);
                c.db[i][k] = dot(a, dv[0]) + dot(rde, v[1]) + dot(re, dv[1]);
            }
            if rotor_free {
                c.b[nt][k] = cb * dot(fr.t, v[1]);
            }
        }
    }
    c
}

/// Solves the coupled mass matrix [[A, B], [Bᵀ, I]] for the accelerations of the `n` DOFs
/// of A and the blade coordinates: A − B Bᵀ by Cholesky, then the blade part.
/// `rotor` adds `rotor_inertia` to A's diagonal at that row (`rotor >= n`: none); `nbd`
/// blade coordinates take part.
#[allow(clippy::too_many_arguments)]
fn solve(
    p: &Params,
    c: &Coupling,
    n: usize,
    nbd: usize,
    rotor: usize,
    rotor_inertia: f32,
    fa: &[f32; MAX_DOF],
    fb: &[f32; N_BLADE_DOF],
) -> ([f32; MAX_DOF], [f32; N_BLADE_DOF]) {
    let mut l = [0.0f32; MAX_DOF * MAX_DOF];
    let mut rhs = [0.0f32; MAX_DOF];
    for r in 0..n {
        let mut sum = fa[r];
        for k in 0..nbd {
            sum -= c.b[r][k] * fb[k];
        }
        rhs[r] = sum;
        for col in 0..n {
            let mut m = p.mass0[r * MAX_DOF + col];
            for k in 0..nbd {
                m -= c.b[r][k] * c.b[col][k];
            }
            if r == rotor && col == rotor {
                m += rotor_inertia;
            }
            l[r * MAX_DOF + col] = m;
        }
    }
    // In-place Cholesky: the lower triangle of `l` becomes L with L Lᵀ = A − B Bᵀ.
    for j in 0..n {
        let mut d = l[j * MAX_DOF + j];
        for k in 0..j {
            d -= l[j * MAX_DOF + k] * l[j * MAX_DOF + k];
        }
        let djj = d.max(1e-30).sqrt();
        l[j * MAX_DOF + j] = djj;
        for i in j + 1..n {
            let mut v = l[i * MAX_DOF + j];
            for k in 0..j {
                v -= l[i * MAX_DOF + k] * l[j * MAX_DOF + k];
            }
            l[i * MAX_DOF + j] = v / djj;
        }
    }
    let mut z = [0.0f32; MAX_DOF];
    for i in 0..n {
        let mut v = rhs[i];
        for k in 0..i {
            v -= l[i * MAX_DOF + k] * z[k];
        }
        z[i] = v / l[i * MAX_DOF + i];
    }
    let mut acc = [0.0f32; MAX_DOF];
    for ii in 0..n {
        let i = n - 1 - ii;
        let mut v = z[i];
        for k in i + 1..n {
            v -= l[k * MAX_DOF + i] * acc[k];
        }
        acc[i] = v / l[i * MAX_DOF + i];
    }
    let mut accb = [0.0f32; N_BLADE_DOF];
    for k in 0..nbd {
        let mut v = fb[k];
        for r in 0..n {
            v -= c.b[r][k] * acc[r];
        }
        accb[k] = v;
    }
    (acc, accb)
}

/// Unit vector of the shaft, downwind.
pub fn shaft_axis(p: &Params) -> [f32; 3] {
    [p.tilt.cos(), 0.0, -p.tilt.sin()]
}

/// Tower-top rotation per unit modal coordinate of mode `i` (rad).
fn rot(p: &Params, i: usize) -> [f32; 3] {
    let m = p.tower_modes[i];
    [m.rx, m.ry, m.rz]
}

/// Tower-top translation per unit modal coordinate of mode `i` (m).
fn trans(p: &Params, i: usize) -> [f32; 3] {
    let m = p.tower_modes[i];
    [m.ux, m.uy, m.uz]
}

/// External generalized force on tower mode `i` (N·m per modal unit): the rotor's aerodynamic
/// force through the mode's displacement of the rotor centre, its moment (aerodynamic torque
/// included) through the mode's rotation, the tower drag `drag` already projected on the mode,
/// and the weight of the tower-top body.
pub fn modal_load(p: &Params, loads: &RotorLoads, drag: f32, i: usize) -> f32 {
    dot(loads.force, hub_shape(p, i))
        + dot(loads.moment, rot(p, i))
        + drag
        + p.tower_modes[i].gravity
}

/// Generalized force on blade mode `j` of a blade with frame `fr` and axes `ax` besides the
/// aerodynamic one, at rotor speed `om` (rad/s), with the blade's coordinates `q` and
/// velocities `qd` (modal units): the centrifugal force Ω² cos β d · Σ r L, the weight
/// −g e_z · Σ L, the stiffness (with the centrifugal stiffening Ω² K_c) and the damping.
pub fn blade_mode_load(
    p: &Params,
    fr: &BladeFrame,
    ax: &[[f32; 3]; 2],
    om: f32,
    q: &[f32; MAX_BLADE_MODES],
    qd: &[f32; MAX_BLADE_MODES],
    j: usize,
) -> f32 {
    let md = p.blade_modes[j];
    let v = mode_vectors(p, ax, j);
    let mut f = om * om * p.precone.cos() * dot(fr.d, v[1]) - p.gravity * v[0][2];
    f -= md.w2 * q[j] + md.c * qd[j];
    for l in 0..p.n_blade_modes as usize {
        f -= om * om * md.kc[l] * q[l];
    }
    f
}

/// The blades' share of the rotor's spin inertia that their deflection adds, and its rate:
/// `[G, Ġ]` with G = Σ cos β (d · Σ r L) b − ½ bᵀ K_c b over every blade, the term of the
/// Lagrangian ½ ψ̇² · 2G (kg·m², kg·m²/s). It gives the centrifugal force on the blade modes
/// (∂/∂b) and, on the rotor, the inertia 2G and the Coriolis torque −2 ψ̇ Ġ.
pub fn spin_inertia(p: &Params, y: &[f32; N_STATE], pitch: f32) -> [f32; 2] {
    let nbm = p.n_blade_modes as usize;
    let cb = p.precone.cos();
    let cp = pitch.cos();
    let sp = pitch.sin();
    let mut g = 0.0f32;
    let mut gd = 0.0f32;
    for b in 0..p.n_blades as usize {
        let psi = y[0] + 2.0 * std::f32::consts::PI * b as f32 / p.n_blades as f32;
        let fr = blade_frame(p, psi);
        let ax = blade_axes(&fr, cp, sp);
        for j in 0..nbm {
            let k = b * MAX_BLADE_MODES + j;
            let v = mode_vectors(p, &ax, j);
            let c = cb * dot(fr.d, v[1]);
            g += c * y[BQ + k];
            gd += c * y[BQD + k];
            for l in 0..nbm {
                let kc = p.blade_modes[j].kc[l];
                let ql = y[BQ + b * MAX_BLADE_MODES + l];
                let qdl = y[BQD + b * MAX_BLADE_MODES + l];
                g -= 0.5 * y[BQ + k] * kc * ql;
                gd -= y[BQ + k] * kc * qdl;
            }
        }
    }
    [g, gd]
}

/// Evaluates the equations of motion at state `y` with the held pitch (rad) and generator
/// torque (N·m on the high-speed shaft): [`forces`], the mass matrix solved, then [`finish`].
/// The rotor's aerodynamic loads are evaluated anew, the element states advancing as `stage`
/// says (see `aero::rotor_loads`), or, with `held`, taken from an earlier evaluation and the
/// element states left as they are (`[aero] once_per_step`).
#[allow(clippy::too_many_arguments)]
pub fn evaluate(
    m: &Buffers,
    wind_speed: f32,
    wind: &[f32],
    aero: &mut [f32],
    y: &[f32; N_STATE],
    pitch: f32,
    gen_tq: f32,
    x_t: f32,
    stage: u32,
    held: Option<&RotorLoads>,
) -> Evaluation {
    let p = m.p;
    let fo = forces(
        m, wind_speed, wind, aero, y, pitch, gen_tq, x_t, stage, held,
    );
    let nt = p.n_tower_modes as usize;
    let (acc, blade_acc) = solve(
        p,
        &fo.c,
        p.n_dof as usize,
        blade_dof(p),
        nt,
        2.0 * fo.spin[0],
        &fo.f,
        &fo.fb,
    );
    finish(p, y, &fo, &acc, &blade_acc, pitch)
}

/// The generalized forces at state `y` with the held pitch (rad) and generator torque (N·m
/// on the high-speed shaft): the first half of [`evaluate`], with its `stage` and `held`.
#[allow(clippy::too_many_arguments)]
pub fn forces(
    m: &Buffers,
    wind_speed: f32,
    wind: &[f32],
    aero: &mut [f32],
    y: &[f32; N_STATE],
    pitch: f32,
    gen_tq: f32,
    x_t: f32,
    stage: u32,
    held: Option<&RotorLoads>,
) -> Forces {
    let p = m.p;
    let nt = p.n_tower_modes as usize;
    let nbm = p.n_blade_modes as usize;
    let nbd = blade_dof(p);
    let rh = [p.hub_dx, 0.0, p.hub_dz];
    let e = shaft_axis(p);
    let mut u = [0.0f32; 3];
    let mut th = [0.0f32; 3];
    let mut ud = [0.0f32; 3];
    let mut thd = [0.0f32; 3];
    for i in 0..nt {
        let q = y[4 + i];
        let qd = y[4 + MAX_TOWER_MODES + i];
        let a = trans(p, i);
        let r = rot(p, i);
        for k in 0..3 {
            u[k] += q * a[k];
            th[k] += q * r[k];
            ud[k] += qd * a[k];
            thd[k] += qd * r[k];
        }
    }
    let tr = cross(th, rh);
    let trd = cross(thd, rh);
    // `x_t` is the field time of the tower's axis; the rotor, upwind, sees the field ahead.
    let mut inp = RotorInput {
        wind_speed,
        x_t: x_t + wind_lag(p, wind_speed),
        omega: y[1],
        azimuth: y[0],
        pitch,
        hub_disp: [u[0] + tr[0], u[1] + tr[1], u[2] + tr[2]],
        hub_vel: [ud[0] + trd[0], ud[1] + trd[1], ud[2] + trd[2]],
        hub_omega: thd,
        stage,
        dt: p.dt,
        ..RotorInput::default()
    };
    for k in 0..N_BLADE_DOF {
        inp.blade_q[k] = y[BQ + k];
        inp.blade_qd[k] = y[BQD + k];
    }
    let loads = match held {
        Some(l) => *l,
        None => rotor_loads(m, wind, aero, &inp),
    };
    let mut modal_drag = [0.0f32; MAX_TOWER_MODES];
    let mut drag = [0.0f32; 4];
    if (p.aero_flags & AERO_TOWER_DRAG) != 0 {
        let mut qd = [0.0f32; MAX_TOWER_MODES];
        qd.copy_from_slice(&y[4 + MAX_TOWER_MODES..4 + 2 * MAX_TOWER_MODES]);
        drag = tower_drag(m, wind, x_t, wind_speed, &qd, &mut modal_drag);
    }
    let torsion = p.drivetrain == DRIVETRAIN_TORSION;
    let q_aero = dot(loads.moment, e);
    let tors_rate = y[3];
    let shaft = p.dt_stiffness * y[2] + p.dt_damping * tors_rate;
    let mut f = [0.0f32; MAX_DOF];
    for i in 0..nt {
        let md = p.tower_modes[i];
        f[i] = modal_load(p, &loads, modal_drag[i], i)
            - md.c * y[4 + MAX_TOWER_MODES + i]
            - md.w2 * y[4 + i];
    }
    let n_dof = p.n_dof as usize;
    let rotor_free = n_dof > nt;
    if rotor_free {
        if torsion {
            f[nt] = q_aero - shaft;
            if n_dof > nt + 1 {
                f[nt + 1] = shaft - p.gear_ratio * gen_tq / p.gear_eff;
            }
        } else {
            f[nt] = q_aero - p.gear_ratio * gen_tq / p.gear_eff;
        }
    }
    // Blade modes: their loads, and the velocity terms of the azimuth-dependent coupling.
    let om = y[1];
    let c = coupling(p, y[0], pitch);
    let cp = pitch.cos();
    let sp = pitch.sin();
    let mut fb = [0.0f32; N_BLADE_DOF];
    for b in 0..p.n_blades as usize {
        let psi = y[0] + 2.0 * std::f32::consts::PI * b as f32 / p.n_blades as f32;
        let fr = blade_frame(p, psi);
        let ax = blade_axes(&fr, cp, sp);
        let mut q = [0.0f32; MAX_BLADE_MODES];
        let mut qd = [0.0f32; MAX_BLADE_MODES];
        for j in 0..nbm {
            q[j] = y[BQ + b * MAX_BLADE_MODES + j];
            qd[j] = y[BQD + b * MAX_BLADE_MODES + j];
        }
        for j in 0..nbm {
            let k = b * MAX_BLADE_MODES + j;
            let mut v = loads.blade_force[k] + blade_mode_load(p, &fr, &ax, om, &q, &qd, j);
            for i in 0..nt {
                v -= om * c.db[i][k] * y[4 + MAX_TOWER_MODES + i];
            }
            fb[k] = v;
        }
    }
    let spin = spin_inertia(p, y, pitch);
    if rotor_free {
        f[nt] -= 2.0 * om * spin[1];
    }
    for i in 0..nt {
        let mut gyro = 0.0f32;
        for k in 0..nbd {
            gyro += c.db[i][k] * y[BQD + k];
        }
        f[i] -= om * gyro;
        if rotor_free {
            f[nt] += y[4 + MAX_TOWER_MODES + i] * gyro;
        }
    }
    Forces {
        loads,
        drag,
        f,
        fb,
        c,
        spin,
        top_disp: u,
        shaft,
        q_aero,
    }
}

/// The state derivative and the loads at state `y` from the forces `fo` and the solved
/// accelerations of the mass-matrix DOFs `acc` and of the blade coordinates `blade_acc`: the
/// second half of [`evaluate`].
pub fn finish(
    p: &Params,
    y: &[f32; N_STATE],
    fo: &Forces,
    acc: &[f32; MAX_DOF],
    blade_acc: &[f32; N_BLADE_DOF],
    pitch: f32,
) -> Evaluation {
    let nt = p.n_tower_modes as usize;
    let nbm = p.n_blade_modes as usize;
    let e = shaft_axis(p);
    let torsion = p.drivetrain == DRIVETRAIN_TORSION;
    let n_dof = p.n_dof as usize;
    let rotor_free = n_dof > nt;
    let tors_rate = y[3];
    let mut shaft = fo.shaft;
    let cp = pitch.cos();
    let sp = pitch.sin();
    let mut dy = [0.0f32; N_STATE];
    dy[0] = y[1];
    if rotor_free {
        dy[1] = acc[nt];
    }
    // Generator acceleration relative to the nacelle (low-speed-shaft terms).
    let mut gen_rel = dy[1];
    if torsion {
        dy[2] = tors_rate;
        gen_rel = 0.0;
        if n_dof > nt + 1 {
            gen_rel = acc[nt + 1];
        }
        dy[3] = dy[1] - gen_rel;
    }
    for i in 0..nt {
        dy[4 + i] = y[4 + MAX_TOWER_MODES + i];
        dy[4 + MAX_TOWER_MODES + i] = acc[i];
    }
    for k in 0..N_BLADE_DOF {
        dy[BQ + k] = y[BQD + k];
        dy[BQD + k] = blade_acc[k];
    }
    let mut roll_acc = 0.0f32;
    for i in 0..nt {
        roll_acc += acc[i] * dot(rot(p, i), e);
    }
    let gen_acc = p.gear_ratio * gen_rel + roll_acc;
    let spin_moment = p.inertia_rotor * (dy[1] + roll_acc) + p.inertia_gen * gen_acc;
    if !torsion {
        shaft = fo.q_aero - p.inertia_rotor * (dy[1] + roll_acc);
    }
    let mut hub_acc = [0.0f32; 3];
    let mut nacelle_acc = [0.0f32; 3];
    for i in 0..nt {
        let r = rot(p, i);
        let a = hub_shape(p, i);
        for k in 0..3 {
            hub_acc[k] += acc[i] * a[k];
            nacelle_acc[k] += acc[i] * r[k];
        }
    }
    // Inertial loads of the blades' elastic motion on the rotor centre, and the moment of the
    // weight of the deflected mass (Σ q Σ L) × (−g e_z), which moves with the deflection (the
    // rigid rotor's weight is the tower-top body's).
    let mut flex_force = [0.0f32; 3];
    let mut flex_moment = [0.0f32; 3];
    for b in 0..p.n_blades as usize {
        let psi = y[0] + 2.0 * std::f32::consts::PI * b as f32 / p.n_blades as f32;
        let fr = blade_frame(p, psi);
        let ax = blade_axes(&fr, cp, sp);
        for j in 0..nbm {
            let a = blade_acc[b * MAX_BLADE_MODES + j];
            let q = y[BQ + b * MAX_BLADE_MODES + j];
            let v = mode_vectors(p, &ax, j);
            let mo = cross(fr.eb, v[1]);
            let mw = cross(v[0], [0.0, 0.0, -p.gravity]);
            for k in 0..3 {
                flex_force[k] -= a * v[0][k];
                flex_moment[k] += q * mw[k] - a * mo[k];
            }
        }
    }
    Evaluation {
        dy,
        loads: fo.loads,
        drag: fo.drag,
        acc: *acc,
        top_disp: fo.top_disp,
        shaft_torque: shaft,
        spin_moment,
        hub_acc,
        nacelle_acc,
        blade_acc: *blade_acc,
        flex_force,
        flex_moment,
        pitch,
    }
}

/// Root moments `[in-plane, out-of-plane]` of blade `b` (N·m) by force summation over the
/// blade: its aerodynamic moments plus the moments of its weight and of its inertial loads.
/// Rigid-body motion of rotor and nacelle: −∫ s e_b × m (a_hub + α × r e_b − Ω² r cos β d) ds
/// with α the nacelle's angular acceleration plus the rotor's Ω̇ e, s from the root and
/// r = hub radius + s, through the blade's mass integrals S1 = ∫ m s ds and Srs = ∫ m s r ds.
/// Elastic motion δ = Σ φⱼ bⱼ: the modal accelerations' inertial loads −e_b × Σ b̈ⱼ Σ s L, the
/// centrifugal force on the deflected mass Ω² e_b × Σ bⱼ (Σ s L)_⊥ and of the undeflected mass
/// at the deflected arm Ω² cos β Σ bⱼ Σ r L × d, and the weight at the deflected arm. In-plane:
/// about the element normal n; out-of-plane: about −t.
pub fn blade_root_moments(p: &Params, ev: &Evaluation, y: &[f32; N_STATE], b: usize) -> [f32; 2] {
    let psi = y[0] + 2.0 * std::f32::consts::PI * b as f32 / p.n_blades as f32;
    let fr = blade_frame(p, psi);
    let e = shaft_axis(p);
    let om = y[1];
    let alpha = [
        ev.nacelle_acc[0] + ev.dy[1] * e[0],
        ev.nacelle_acc[1] + ev.dy[1] * e[1],
        ev.nacelle_acc[2] + ev.dy[1] * e[2],
    ];
    let ae = cross(alpha, fr.eb);
    let cb = p.precone.cos();
    let mut f = [0.0f32; 3];
    for k in 0..3 {
        // Per unit span moment arm: the load density ∫ m (…) folded into S1 and Srs.
        f[k] = -(p.blade_s1 * ev.hub_acc[k] + p.blade_srs * ae[k]
            - om * om * p.blade_srs * cb * fr.d[k]);
    }
    f[2] -= p.blade_s1 * p.gravity;
    let mut m = cross(fr.eb, f);
    let ax = blade_axes(&fr, ev.pitch.cos(), ev.pitch.sin());
    let mut arm_acc = [0.0f32; 3];
    let mut arm_cf = [0.0f32; 3];
    let mut defl_r = [0.0f32; 3];
    let mut defl_m = [0.0f32; 3];
    for j in 0..p.n_blade_modes as usize {
        let k = b * MAX_BLADE_MODES + j;
        let q = y[BQ + k];
        let v = mode_vectors(p, &ax, j);
        let se = dot(v[2], e);
        for c in 0..3 {
            arm_acc[c] += ev.blade_acc[k] * v[2][c];
            arm_cf[c] += q * (v[2][c] - se * e[c]);
            defl_r[c] += q * v[1][c];
            defl_m[c] += q * v[0][c];
        }
    }
    let m_acc = cross(fr.eb, arm_acc);
    let m_cf = cross(fr.eb, arm_cf);
    let m_arm = cross(defl_r, fr.d);
    let m_w = cross(defl_m, [0.0, 0.0, 1.0]);
    for c in 0..3 {
        m[c] += -m_acc[c] + om * om * (m_cf[c] + cb * m_arm[c]) - p.gravity * m_w[c];
    }
    [
        ev.loads.root_mxc[b] + dot(m, fr.nrm),
        ev.loads.root_myc[b] - dot(m, fr.t),
    ]
}

/// Tip deflections of blade `b` `[out-of-plane, in-plane]` (m): along the element normal n
/// (downwind) and along −t (towards the trailing edge), OpenFAST's OoPDefl and IPDefl.
pub fn tip_deflection(p: &Params, ev: &Evaluation, y: &[f32; N_STATE], b: usize) -> [f32; 2] {
    let cp = ev.pitch.cos();
    let sp = ev.pitch.sin();
    let mut out = [0.0f32; 2];
    for j in 0..p.n_blade_modes as usize {
        let md = p.blade_modes[j];
        let q = y[BQ + b * MAX_BLADE_MODES + j];
        out[0] += q * (md.tip_x * cp - md.tip_y * sp);
        out[1] -= q * (md.tip_x * sp + md.tip_y * cp);
    }
    out
}

/// Force (N) and moment about the rotor centre (N·m) of the rotor on the nacelle besides the
/// rigid rotor's weight and inertia: aerodynamic loads plus the blades' elastic inertia and
/// the moment of their deflected mass's weight (`Evaluation::flex_moment`).
pub fn hub_loads(ev: &Evaluation) -> ([f32; 3], [f32; 3]) {
    let mut f = [0.0f32; 3];
    let mut m = [0.0f32; 3];
    for k in 0..3 {
        f[k] = ev.loads.force[k] + ev.flex_force[k];
        m[k] = ev.loads.moment[k] + ev.flex_moment[k];
    }
    (f, m)
}

/// The rotor's force on the low-speed shaft along the shaft axis, positive downwind (N):
/// ElastoDyn's `RotThrust` (LSShftFxa). The aerodynamic thrust, the inertial force of the
/// blades' elastic motion, and the rotor's weight less its inertia as the rotor centre
/// accelerates (WGSL twin: `shaft_thrust` in `shaders/shared/dynamics.wgsl`).
pub fn shaft_thrust(p: &Params, ev: &Evaluation) -> f32 {
    let e = shaft_axis(p);
    let g = [0.0, 0.0, -p.gravity];
    let mut f = ev.loads.thrust + dot(ev.flex_force, e);
    for k in 0..3 {
        f += p.rotor_mass * (g[k] - ev.hub_acc[k]) * e[k];
    }
    f
}

/// Moments at the yaw bearing `[mx, my]` (N·m, about the tower-top axes x and y): the
/// aerodynamic loads moved from the rotor centre to the tower top, the weight of the tower-top
/// body, less its inertial loads and the spin of rotor and generator.
pub fn yaw_bearing_moments(p: &Params, ev: &Evaluation) -> [f32; 2] {
    let e = shaft_axis(p);
    let rh = [p.hub_dx, 0.0, p.hub_dz];
    let (force, moment) = hub_loads(ev);
    let ma = cross(rh, force);
    let mut mx = ma[0] + moment[0] - ev.spin_moment * e[0];
    let mut my = ma[1] + moment[1] + p.rna_cm_x * p.rna_mass * p.gravity;
    for i in 0..p.n_tower_modes as usize {
        mx -= p.tower_modes[i].top_mx * ev.acc[i];
        my -= p.tower_modes[i].top_my * ev.acc[i];
    }
    [mx, my]
}

/// Moments at the tower base `[mx, my]` (N·m): aerodynamic loads at the displaced rotor
/// centre, tower drag, the weight of the tower-top body at its displaced centre of mass, less
/// the inertial loads of the whole structure and the spin of rotor and generator.
pub fn tower_base_moments(p: &Params, ev: &Evaluation, y: &[f32; N_STATE]) -> [f32; 2] {
    let e = shaft_axis(p);
    let mut th = [0.0f32; 3];
    for i in 0..p.n_tower_modes as usize {
        let r = rot(p, i);
        for k in 0..3 {
            th[k] += y[4 + i] * r[k];
        }
    }
    let rh = [p.hub_dx, 0.0, p.hub_dz];
    let rc = [p.rna_cm_x, 0.0, p.rna_cm_z];
    let dh = cross(th, rh);
    let dc = cross(th, rc);
    let hub = [
        ev.top_disp[0] + rh[0] + dh[0],
        ev.top_disp[1] + rh[1] + dh[1],
        p.top_height + rh[2] + dh[2],
    ];
    let (force, moment) = hub_loads(ev);
    let ma = cross(hub, force);
    let w = p.rna_mass * p.gravity;
    let cx = ev.top_disp[0] + rc[0] + dc[0];
    let cy = ev.top_disp[1] + rc[1] + dc[1];
    let mut mx = ma[0] + moment[0] + ev.drag[2] - cy * w - ev.spin_moment * e[0];
    let mut my = ma[1] + moment[1] + ev.drag[3] + cx * w;
    for i in 0..p.n_tower_modes as usize {
        mx -= p.tower_modes[i].base_mx * ev.acc[i];
        my -= p.tower_modes[i].base_my * ev.acc[i];
    }
    [mx, my]
}
