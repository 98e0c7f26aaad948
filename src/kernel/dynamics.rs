//! Equations of motion of the coupled turbine at one state: CPU twin of
//! `shaders/shared/dynamics.wgsl`.
//!
//! Degrees of freedom: the tower's modal coordinates (modes of the tower carrying the nacelle
//! and the rotor's mass, mass-normalised), the rotor azimuth relative to the nacelle and, with
//! a torsional drivetrain, the generator azimuth relative to the nacelle (in low-speed-shaft
//! terms). Kinetic energy: ½ Σ q̇ᵢ² for the tower with its top body, plus the spinning parts
//! about the shaft, ½ J_r (ψ̇_r + θ̇ₑ)² + ½ J_g (N ψ̇_g + θ̇ₑ)², where θ̇ₑ = Σ rᵢ q̇ᵢ is the
//! nacelle's roll rate about the shaft and N the gearbox ratio. The mass matrix is therefore
//! constant; its inverse is computed once on the host (`Params::minv`). Generalized forces:
//! the rotor's aerodynamic force and moment at the rotor centre through each mode's
//! displacement and rotation there (which carries the aerodynamic torque into the nacelle's
//! roll), the tower drag, the weight of the tower-top body, modal stiffness and damping;
//! on the rotor the aerodynamic torque and the shaft's spring and damper; on the generator the
//! shaft and the generator torque. Linear in the modal coordinates, as the paper's models are;
//! gyroscopic coupling and the tower's gravity softening are not modelled yet.
//!
//! Loads by force summation: the moments at the yaw bearing and the tower base are those of
//! the aerodynamic loads, gravity and the inertial loads (modal accelerations times the
//! inertial moment coefficients of `TowerMode`, and the spin of rotor and generator).

#![allow(
    clippy::needless_range_loop,
    reason = "index loops kept comparable to the shader"
)]
use super::aero::{
    Buffers, RotorInput, RotorLoads, blade_frame, cross, dot, rotor_loads, tower_drag,
};
use super::types::{
    AERO_TOWER_DRAG, DRIVETRAIN_TORSION, InstanceState, MAX_DOF, MAX_TOWER_MODES, Params,
};

/// Continuous states: azimuth, rotor speed, torsion, torsion rate, q (6), q̇ (6).
pub const N_STATE: usize = 4 + 2 * MAX_TOWER_MODES;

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
}

/// Everything one evaluation of the equations of motion yields.
#[derive(Clone, Copy, Debug, Default)]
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
    let rh = [p.hub_dx, 0.0, p.hub_dz];
    let g = cross(rot(p, i), rh);
    let a = trans(p, i);
    let hub_shape = [a[0] + g[0], a[1] + g[1], a[2] + g[2]];
    dot(loads.force, hub_shape) + dot(loads.moment, rot(p, i)) + drag + p.tower_modes[i].gravity
}

/// Evaluates the equations of motion at state `y` with the held pitch (rad) and generator
/// torque (N·m on the high-speed shaft); the aerodynamic element states advance as `stage`
/// says (see `aero::rotor_loads`).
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
) -> Evaluation {
    let p = m.p;
    let nt = p.n_tower_modes as usize;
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
    let inp = RotorInput {
        wind_speed,
        x_t,
        omega: y[1],
        azimuth: y[0],
        pitch,
        hub_disp: [u[0] + tr[0], u[1] + tr[1], u[2] + tr[2]],
        hub_vel: [ud[0] + trd[0], ud[1] + trd[1], ud[2] + trd[2]],
        hub_omega: thd,
        stage,
        dt: p.dt,
    };
    let loads = rotor_loads(m, wind, aero, &inp);
    let mut modal_drag = [0.0f32; MAX_TOWER_MODES];
    let mut drag = [0.0f32; 4];
    if (p.aero_flags & AERO_TOWER_DRAG) != 0 {
        drag = tower_drag(m, wind, x_t, wind_speed, &mut modal_drag);
    }
    let torsion = p.drivetrain == DRIVETRAIN_TORSION;
    let q_aero = dot(loads.moment, e);
    let tors_rate = y[3];
    let mut shaft = p.dt_stiffness * y[2] + p.dt_damping * tors_rate;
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
                f[nt + 1] = shaft - p.gear_ratio * gen_tq;
            }
        } else {
            f[nt] = q_aero - p.gear_ratio * gen_tq;
        }
    }
    let mut acc = [0.0f32; MAX_DOF];
    for r in 0..n_dof {
        let mut sum = 0.0f32;
        for c in 0..n_dof {
            sum += p.minv[r * MAX_DOF + c] * f[c];
        }
        acc[r] = sum;
    }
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
    let mut roll_acc = 0.0f32;
    for i in 0..nt {
        roll_acc += acc[i] * dot(rot(p, i), e);
    }
    let gen_acc = p.gear_ratio * gen_rel + roll_acc;
    let spin = p.inertia_rotor * (dy[1] + roll_acc) + p.inertia_gen * gen_acc;
    if !torsion {
        shaft = q_aero - p.inertia_rotor * (dy[1] + roll_acc);
    }
    let mut hub_acc = [0.0f32; 3];
    let mut nacelle_acc = [0.0f32; 3];
    for i in 0..nt {
        let r = rot(p, i);
        let g = cross(r, rh);
        let a = trans(p, i);
        for k in 0..3 {
            hub_acc[k] += acc[i] * (a[k] + g[k]);
            nacelle_acc[k] += acc[i] * r[k];
        }
    }
    Evaluation {
        dy,
        loads,
        drag,
        acc,
        top_disp: u,
        shaft_torque: shaft,
        spin_moment: spin,
        hub_acc,
        nacelle_acc,
    }
}

/// Root moments `[in-plane, out-of-plane]` of blade `b` (N·m) by force summation over the
/// rigid blade: its aerodynamic moments plus the moments of its weight and of its inertial
/// loads in the rigid-body motion of rotor and nacelle, −∫ s e_b × m (a_hub + α × r e_b −
/// Ω² r cos β d) ds with α the nacelle's angular acceleration plus the rotor's Ω̇ e, s from the
/// root and r = hub radius + s. With the blade's mass integrals S1 = ∫ m s ds and
/// Srs = ∫ m s r ds. In-plane: about the element normal n; out-of-plane: about −t.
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
    let m = cross(fr.eb, f);
    [
        ev.loads.root_mxc[b] + dot(m, fr.nrm),
        ev.loads.root_myc[b] - dot(m, fr.t),
    ]
}

/// Moments at the yaw bearing `[mx, my]` (N·m, about the tower-top axes x and y): the
/// aerodynamic loads moved from the rotor centre to the tower top, the weight of the tower-top
/// body, less its inertial loads and the spin of rotor and generator.
pub fn yaw_bearing_moments(p: &Params, ev: &Evaluation) -> [f32; 2] {
    let e = shaft_axis(p);
    let rh = [p.hub_dx, 0.0, p.hub_dz];
    let ma = cross(rh, ev.loads.force);
    let mut mx = ma[0] + ev.loads.moment[0] - ev.spin_moment * e[0];
    let mut my = ma[1] + ev.loads.moment[1] + p.rna_cm_x * p.rna_mass * p.gravity;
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
    let ma = cross(hub, ev.loads.force);
    let w = p.rna_mass * p.gravity;
    let cx = ev.top_disp[0] + rc[0] + dc[0];
    let cy = ev.top_disp[1] + rc[1] + dc[1];
    let mut mx = ma[0] + ev.loads.moment[0] + ev.drag[2] - cy * w - ev.spin_moment * e[0];
    let mut my = ma[1] + ev.loads.moment[1] + ev.drag[3] + cx * w;
    for i in 0..p.n_tower_modes as usize {
        mx -= p.tower_modes[i].base_mx * ev.acc[i];
        my -= p.tower_modes[i].base_my * ev.acc[i];
    }
    [mx, my]
}
