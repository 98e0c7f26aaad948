//! The Campbell diagram: natural frequencies of the coupled turbine against rotor speed, from
//! the kernels' own equations of motion.
//!
//! At each rotor speed Ω the state derivative of `kernel::dynamics::evaluate` (no
//! aerodynamics: air density 0; generator held at the rotor's speed, as in
//! `gale modes --coupled`; pitch 0) is linearised by central differences about the
//! undeflected turbine spinning at Ω, at `AZIMUTHS` rotor azimuths. The blade coordinates are
//! taken to multi-blade coordinates (Bir 2008, "Multi-blade coordinate transformation and its
//! application to wind turbine analysis", AIAA 2008-1300): each blade mode j becomes a
//! collective q₀ and two cyclic coordinates (q_c, q_s) with q_b = q₀ + q_c cos ψ_b + q_s sin ψ_b,
//! so that the fixed-frame system matrix A_F = T⁻¹(A T − Ṫ) is nearly constant; its azimuth
//! average is the time-invariant system whose eigenvalues λ give the natural frequency |λ|/2π
//! and the damping ratio −Re λ/|λ|. A cyclic pair splits into a forward and a backward whirl
//! (about the blade frequency ± Ω in the fixed frame), told apart by the phase of q_s against q_c.
//! Everything the kernels integrate is in it: centrifugal stiffening and spin softening of
//! the blades, the gyroscopic and Coriolis terms of the rotor–tower coupling.

use nalgebra::{Complex, DMatrix, DVector};

use super::ModelData;
use super::initial::initial_aero;
use crate::kernel::aero::{Buffers, STAGE_READ};
use crate::kernel::dynamics::{BQ, BQD, N_STATE, evaluate};
use crate::kernel::types::{InstanceState, MAX_BLADE_MODES, MAX_TOWER_MODES, Params};

/// Rotor azimuths over one revolution at which the fixed-frame matrix is averaged.
pub const AZIMUTHS: usize = 24;

/// One mode at one rotor speed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CampbellMode {
    /// Rotor speed (rpm).
    pub rpm: f64,
    /// Mode number at this rotor speed, in frequency order from 1.
    pub mode: usize,
    /// Natural frequency |λ|/2π (Hz).
    pub frequency_hz: f64,
    /// Damping ratio −Re λ/|λ| (structural damping only: no aerodynamics).
    pub damping_ratio: f64,
    /// What it mostly is: a tower mode's label, `drivetrain`, `collective edge` (the blades'
    /// edge against the rotor on the shaft spring), or a blade mode's label with
    /// `collective`, `FW` (forward whirl) or `BW` (backward whirl).
    pub kind: String,
}

/// The linear states: torsion, rotor-speed perturbation, tower q and q̇, blade coordinates
/// and velocities (blade-major); each a set of indices into the kernel state it perturbs.
struct StateMap {
    nt: usize,
    nbm: usize,
    nb: usize,
    /// For each linear state, the kernel state indices it moves (the rotor-speed perturbation
    /// moves both the rotor speed and the torsion rate: the generator's speed is held).
    cols: Vec<Vec<usize>>,
    /// For each linear state, the kernel derivative index that is its rate.
    rows: Vec<usize>,
}

impl StateMap {
    fn new(p: &Params) -> StateMap {
        let nt = p.n_tower_modes as usize;
        let nbm = p.n_blade_modes as usize;
        let nb = p.n_blades as usize;
        let mut cols = vec![vec![2], vec![1, 3]];
        let mut rows = vec![2, 1];
        for i in 0..nt {
            cols.push(vec![4 + i]);
            rows.push(4 + i);
        }
        for i in 0..nt {
            cols.push(vec![4 + MAX_TOWER_MODES + i]);
            rows.push(4 + MAX_TOWER_MODES + i);
        }
        for base in [BQ, BQD] {
            for b in 0..nb {
                for j in 0..nbm {
                    cols.push(vec![base + b * MAX_BLADE_MODES + j]);
                    rows.push(base + b * MAX_BLADE_MODES + j);
                }
            }
        }
        StateMap {
            nt,
            nbm,
            nb,
            cols,
            rows,
        }
    }

    fn n(&self) -> usize {
        self.cols.len()
    }

    /// First blade coordinate among the linear states.
    fn blade0(&self) -> usize {
        2 + 2 * self.nt
    }
}

/// Perturbation of every linear state (rad, rad/s, modal units): small against the
/// equations' curvature (they are linear in the elastic states apart from the velocity
/// products), large against the kernel's f32 resolution of the forces.
const STEP: f64 = 1e-2;

/// The linearised rotating-frame system matrix at azimuth `psi` (rad) and rotor speed
/// `omega` (rad/s).
fn jacobian(m: &ModelData, p: &Params, map: &StateMap, psi: f32, omega: f32) -> DMatrix<f64> {
    let b = Buffers { p, ..m.buffers() };
    let s = InstanceState {
        omega,
        azimuth: psi,
        ..InstanceState::default()
    };
    let aero0 = initial_aero(m, 0.0, &s);
    let mut y0 = [0.0f32; N_STATE];
    y0[0] = psi;
    y0[1] = omega;
    let n = map.n();
    let mut a = DMatrix::zeros(n, n);
    for k in 0..n {
        let h = STEP;
        let mut d = [[0.0f32; N_STATE]; 2];
        for (sgn, out) in [(1.0f32, 0usize), (-1.0, 1)] {
            let mut y = y0;
            for &c in &map.cols[k] {
                y[c] += sgn * h as f32;
            }
            let mut aero = aero0.clone();
            d[out] = evaluate(&b, 0.0, &[], &mut aero, &y, 0.0, 0.0, 0.0, STAGE_READ, None).dy;
        }
        for r in 0..n {
            let i = map.rows[r];
            a[(r, k)] = (d[0][i] as f64 - d[1][i] as f64) / (2.0 * h);
        }
    }
    a
}

/// The multi-blade transformation x = T z at azimuth `psi` and its rate Ṫ at speed `omega`:
/// the non-rotating states map to themselves; blade b's coordinate of mode j is
/// q₀ + q_c cos ψ_b + q_s sin ψ_b, and its velocity adds Ω (−q_c sin ψ_b + q_s cos ψ_b).
fn mbc(map: &StateMap, psi: f64, omega: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = map.n();
    let b0 = map.blade0();
    let nbc = map.nb * map.nbm;
    let mut t = DMatrix::zeros(n, n);
    let mut td = DMatrix::zeros(n, n);
    for i in 0..b0 {
        t[(i, i)] = 1.0;
    }
    let (pos, vel) = (b0, b0 + nbc);
    for bl in 0..map.nb {
        let psi_b = psi + 2.0 * std::f64::consts::PI * bl as f64 / map.nb as f64;
        let (s, c) = psi_b.sin_cos();
        let t1 = [1.0, c, s];
        let t2 = [0.0, -s, c];
        let t3 = [0.0, -c, -s];
        for j in 0..map.nbm {
            let r = bl * map.nbm + j;
            for k in 0..3 {
                let z = 3 * j + k;
                t[(pos + r, pos + z)] = t1[k];
                t[(vel + r, vel + z)] = t1[k];
                t[(vel + r, pos + z)] = omega * t2[k];
                td[(pos + r, pos + z)] = omega * t2[k];
                td[(vel + r, vel + z)] = omega * t2[k];
                td[(vel + r, pos + z)] = omega * omega * t3[k];
            }
        }
    }
    (t, td)
}

/// The azimuth-averaged fixed-frame system matrix at `rpm`.
fn fixed_frame(m: &ModelData, p: &Params, map: &StateMap, rpm: f64) -> DMatrix<f64> {
    let omega = rpm * std::f64::consts::PI / 30.0;
    let n = map.n();
    let mut avg = DMatrix::zeros(n, n);
    for i in 0..AZIMUTHS {
        let psi = 2.0 * std::f64::consts::PI * i as f64 / AZIMUTHS as f64;
        let a = jacobian(m, p, map, psi as f32, omega as f32);
        let (t, td) = mbc(map, psi, omega);
        let ti = t
            .clone()
            .try_inverse()
            .expect("the multi-blade transformation is invertible");
        avg += ti * (a * &t - td);
    }
    avg / AZIMUTHS as f64
}

/// An eigenvector of `a` for the eigenvalue `lambda`, by two steps of inverse iteration.
fn eigenvector(a: &DMatrix<f64>, lambda: Complex<f64>) -> DVector<Complex<f64>> {
    let n = a.nrows();
    let shift = lambda + Complex::new(1e-9 * lambda.norm().max(1.0), 1e-9);
    let mut m: DMatrix<Complex<f64>> = a.map(|v| Complex::new(v, 0.0));
    for i in 0..n {
        m[(i, i)] -= shift;
    }
    let lu = m.lu();
    let mut v = DVector::from_fn(n, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.3));
    for _ in 0..3 {
        if let Some(x) = lu.solve(&v) {
            let norm = x.norm();
            v = x / Complex::new(norm, 0.0);
        }
    }
    v
}

/// What the mode of eigenvector `v` (fixed-frame states) at `freq_hz` mostly is, named as
/// `linear::natural_modes` names the parked modes: where a fifth of its kinetic-energy
/// measure is the rotor's torsion, `drivetrain` below 1 Hz and `collective edge` above;
/// otherwise the tower mode or the blade mode (collective, FW or BW) that holds most of it.
fn label(m: &ModelData, map: &StateMap, v: &DVector<Complex<f64>>, freq_hz: f64) -> String {
    let p = &m.params;
    let b0 = map.blade0();
    // Kinetic-energy measures: the rotor's inertia times its angle², each mass-normalised
    // modal coordinate², a collective coordinate over every blade, a cyclic pair over half.
    let rotor = p.inertia_rotor as f64 * v[0].norm_sqr();
    let mut total = rotor;
    let mut best = (f64::NEG_INFINITY, String::new());
    for i in 0..map.nt {
        let e = v[2 + i].norm_sqr();
        total += e;
        if e > best.0 {
            best = (e, m.tower_labels.get(i).cloned().unwrap_or_default());
        }
    }
    let nb = map.nb as f64;
    for j in 0..map.nbm {
        let name = m.blade_labels.get(j).cloned().unwrap_or_default();
        let (q0, qc, qs) = (v[b0 + 3 * j], v[b0 + 3 * j + 1], v[b0 + 3 * j + 2]);
        let coll = nb * q0.norm_sqr();
        let cyc = nb / 2.0 * (qc.norm_sqr() + qs.norm_sqr());
        total += coll + cyc;
        if coll > best.0 {
            best = (coll, format!("{name} collective"));
        }
        if cyc > best.0 {
            // q_s lagging q_c by a quarter period (q_s/q_c ≈ −i for e^{iωt}) is a deflection
            // peak that travels with the rotor: forward whirl.
            let r = if qc.norm() > 1e-12 {
                qs / qc
            } else {
                Complex::new(0.0, 0.0)
            };
            let dir = if r.im < 0.0 { "FW" } else { "BW" };
            best = (cyc, format!("{name} {dir}"));
        }
    }
    if rotor > 0.2 * total {
        return if freq_hz < 1.0 {
            "drivetrain".into()
        } else {
            "collective edge".into()
        };
    }
    best.1
}

/// The modes of the coupled turbine at `rpm` (rotor speed, rpm), in frequency order, as
/// the module doc describes. `m` must hold the generator (`gen_locked`), as
/// `linear::parked_model` builds it, and have three blades (the transformation here is the
/// three-bladed one).
pub fn campbell(m: &ModelData, rpm: f64) -> Result<Vec<CampbellMode>, String> {
    if m.params.n_blades != 3 {
        return Err(format!(
            "the Campbell diagram needs a three-bladed rotor, this one has {} blades",
            m.params.n_blades
        ));
    }
    if m.params.gen_locked == 0 {
        return Err(
            "the Campbell diagram holds the generator: build the model with gen_locked".into(),
        );
    }
    let p = Params {
        rho: 0.0,
        wind_mode: 0,
        aero_flags: 0,
        ..m.params
    };
    let map = StateMap::new(&p);
    let a = fixed_frame(m, &p, &map, rpm);
    let eig = a.complex_eigenvalues();
    let mut out: Vec<(f64, f64, String)> = eig
        .iter()
        .filter(|l| l.im > 1e-6)
        .map(|l| {
            let wn = l.norm();
            let v = eigenvector(&a, *l);
            let f = wn / (2.0 * std::f64::consts::PI);
            (f, -l.re / wn, label(m, &map, &v, f))
        })
        .collect();
    out.sort_by(|x, y| x.0.total_cmp(&y.0));
    Ok(out
        .into_iter()
        .enumerate()
        .map(|(i, (f, z, kind))| CampbellMode {
            rpm,
            mode: i + 1,
            frequency_hz: f,
            damping_ratio: z,
            kind,
        })
        .collect())
}

/// The controller's rotor-speed range (rpm): from the generator's cut-in speed to the
/// rated speed, over the gearbox ratio.
pub fn operating_range_rpm(p: &Params) -> (f64, f64) {
    let to_rpm = 30.0 / std::f64::consts::PI / p.gear_ratio as f64;
    (p.vs_ctin_sp as f64 * to_rpm, p.pc_ref_spd as f64 * to_rpm)
}
