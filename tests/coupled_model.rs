//! The coupled turbine (modal tower with nacelle and rotor on top, torsional drivetrain, modal
//! blades) against independent expectations: the parked turbine's natural frequencies
//! (NREL/TP-500-38060 Table 9-1 and the model's own eigenvalues), energy conservation at RK4's
//! order, the static balance of the tower-base moment, the blade's weight moment, its sag
//! against the FEM blade and its centrifugal stiffening against the rotating FEM blade.

mod common;

use common::{crossing_frequency, model, step_alone, structural};
use gale::kernel::dynamics::{N_STATE, pack};
use gale::kernel::step::step_instance;
use gale::kernel::types::{
    AERO_NONE, CTRL_FIXED, CaseInput, Dispatch, InstanceState, MAX_BLADE_MODES, MAX_TOWER_MODES,
    N_CHANNELS,
};
use gale::model::ModelData;
use gale::model::tower::StructureSettings;
use gale::turbine::Turbine;
use nalgebra::DVector;

fn channel(out: &[f32], name: &str) -> Vec<f64> {
    let c = gale::model::channels::index_of(name).expect("channel");
    out.iter()
        .skip(c)
        .step_by(N_CHANNELS)
        .map(|v| *v as f64)
        .collect()
}

/// Mass and stiffness matrices the kernel integrates, parked at azimuth 0 and pitch 0.
fn matrices(m: &ModelData) -> (nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>) {
    gale::model::linear::matrices(m, 0.0, 0.0, 0.0)
}

/// The coordinates of `s` in the order of `matrices` (tower modes, rotor, blades); the rotor
/// coordinate of the locked-generator model is the shaft's torsion.
fn coordinates(m: &ModelData, s: &InstanceState) -> DVector<f64> {
    let p = &m.params;
    let nt = p.n_tower_modes as usize;
    let nbm = p.n_blade_modes as usize;
    let mut x = Vec::new();
    for i in 0..nt {
        x.push(s.q[i] as f64);
    }
    x.push(s.torsion as f64);
    for b in 0..p.n_blades as usize {
        for j in 0..nbm {
            x.push(s.bq[b * MAX_BLADE_MODES + j] as f64);
        }
    }
    DVector::from_vec(x)
}

/// Parked, generator locked, no aerodynamics: free decay from each of the coupled model's
/// eigenvectors oscillates at that eigenvalue's frequency (the kernel integrates the model it
/// was built from: the mode's modal coordinate vᵀ M x(t) is followed step by step), and the
/// frequencies compare with the full-system natural frequencies of NREL/TP-500-38060 Table
/// 9-1 (FAST with 16 DOF, parked): tower fore-aft 1 0.324 Hz, side-side 1 0.312 Hz,
/// drivetrain torsion 0.620 Hz, first flap (asymmetric yaw and pitch, collective) 0.666,
/// 0.668, 0.699 Hz, first edge (asymmetric) 1.079, 1.090 Hz, second flap 1.934, 1.922,
/// 2.021 Hz, tower fore-aft 2 2.900 Hz, side-side 2 2.940 Hz. FAST's tower has no torsion,
/// so neither has this model's (`tower_torsion: false`): with it, the nacelle's yaw joins the
/// asymmetric flap modes and lowers the first to 0.640 Hz. Tolerances: 3 % for the first
/// modes, except 6 % for the second side-side mode, which lands at −5.0 % (−2.5 % with rigid
/// blades). The cause is not found; FAST builds its tower modes from polynomial shapes of a
/// tower with a point top mass, gale from the FEM tower carrying the nacelle and rigid rotor
/// as a body.
#[test]
fn parked_frequencies() {
    let dt = 0.01;
    let settings = StructureSettings {
        tower_modes: 5,
        drivetrain_torsion: true,
        gen_locked: true,
        blade_modes: 3,
        tower_torsion: false,
        tower_fem: false,
    };
    let mut m = model(dt, settings, AERO_NONE, 1);
    structural(&mut m);
    // Natural frequencies are undamped ones; with damping off the eigenvectors are exact normal
    // modes (the drivetrain damper alone couples them otherwise).
    m.params.dt_damping = 0.0;
    for md in m.params.tower_modes.iter_mut() {
        md.c = 0.0;
    }
    for md in m.params.blade_modes.iter_mut() {
        md.c = 0.0;
    }
    let (mass, _) = matrices(&m);
    let modes = gale::model::linear::natural_modes(&m, 0.0, 0.0, 0.0);
    let nt = 5;
    let nbm = 3;
    let mut table: Vec<(String, f64)> = Vec::new();
    for mode in &modes {
        let (f, v, label) = (&mode.frequency_hz, &mode.vector, mode.label.clone());
        // Free decay from this eigenvector.
        let mut s = InstanceState::default();
        let scale = 0.5 / v.amax();
        for i in 0..nt {
            s.q[i] = (v[i] * scale) as f32;
        }
        s.torsion = (v[nt] * scale) as f32;
        for b in 0..3 {
            for j in 0..nbm {
                s.bq[b * MAX_BLADE_MODES + j] = (v[nt + 1 + b * nbm + j] * scale) as f32;
            }
        }
        let steps = 3000;
        let mut signal = Vec::with_capacity(steps);
        for _ in 0..steps {
            signal.push((v.transpose() * &mass * coordinates(&m, &s))[(0, 0)]);
            step_alone(&m, &mut s, 1);
        }
        let measured = crossing_frequency(&signal, dt, 9);
        eprintln!("{label:12} eigenvalue {f:.4} Hz, free decay {measured:.4} Hz");
        assert!(
            (measured - f).abs() < 2e-3 * f,
            "{label}: free decay {measured} Hz vs eigenvalue {f} Hz"
        );
        table.push((label, *f));
    }
    let group = |name: &str| -> Vec<f64> {
        table
            .iter()
            .filter(|(l, _)| l == name)
            .map(|t| t.1)
            .collect()
    };
    for (name, reference, tol) in [
        ("fore-aft 1", &[0.324][..], 0.03),
        ("side-side 1", &[0.312][..], 0.03),
        ("drivetrain", &[0.620][..], 0.03),
        ("flap 1", &[0.666, 0.668, 0.699][..], 0.03),
        ("edge 1", &[1.079, 1.090][..], 0.03),
        ("flap 2", &[1.922, 1.934, 2.021][..], 0.03),
        ("fore-aft 2", &[2.900][..], 0.03),
        ("side-side 2", &[2.940][..], 0.06),
    ] {
        let got = group(name);
        eprintln!("{name}: {got:.4?} Hz vs Table 9-1 {reference:?} Hz");
        assert_eq!(got.len(), reference.len(), "{name}: {got:?}");
        for (f, r) in got.iter().zip(reference) {
            eprintln!("  {f:.4} vs {r} ({:+.1} %)", 100.0 * (f / r - 1.0));
            assert!((f / r - 1.0).abs() < tol, "{name}: {f} vs {r}");
        }
    }
}

/// Energy is conserved (damping, aerodynamics, gravity and generator torque off, generator
/// free) to the accuracy RK4 promises: for a linear system RK4's energy error over a fixed time
/// falls as dt⁵ (the amplification factor is 1 − (ωh)⁶/144 per step), and the state error as dt⁴
/// (checked against a run at dt/8).
#[test]
fn energy_conserved_at_rk4_order() {
    let t_end = 10.0;
    let run_at = |dt: f64| {
        let mut m = model(dt, StructureSettings::default(), AERO_NONE, 1);
        structural(&mut m);
        m.params.dt_damping = 0.0;
        for md in m.params.tower_modes.iter_mut() {
            md.c = 0.0;
        }
        for md in m.params.blade_modes.iter_mut() {
            md.c = 0.0;
        }
        // Tower-top displacements of some tens of centimetres in every mode, the shaft wound
        // up by 2 mrad, rotor and generator at rest: the oscillation energy, not a rotor spin
        // that would dwarf it.
        let mut s = InstanceState::default();
        let q0 = [300.0f32, -200.0, 50.0, 40.0, -30.0, 0.0];
        for (i, q) in q0.iter().enumerate().take(MAX_TOWER_MODES) {
            s.q[i] = *q;
            s.qd[i] = -0.5 * q;
        }
        s.torsion = 2e-3;
        s.torsion_rate = 1e-2;
        for b in 0..3 {
            for j in 0..3 {
                let k = b * MAX_BLADE_MODES + j;
                s.bq[k] = [40.0f32, 10.0, 5.0][j] * (1.0 + 0.3 * b as f32);
                s.bqd[k] = -0.3 * s.bq[k];
            }
        }
        // Kinetic energy with the mass matrix at the current azimuth, potential energy of the
        // springs; the blades' centrifugal terms ψ̇² G are kinetic (quadratic in the rates).
        let energy = |s: &InstanceState| {
            let (mass, k) = gale::model::linear::matrices(&m, s.azimuth, 0.0, 0.0);
            let p = &m.params;
            let nt = p.n_tower_modes as usize;
            let na = p.n_dof as usize;
            let n = mass.nrows();
            let mut v = DVector::zeros(n);
            let mut x = DVector::zeros(n);
            for i in 0..nt {
                v[i] = s.qd[i] as f64;
                x[i] = s.q[i] as f64;
            }
            v[nt] = s.omega as f64;
            v[nt + 1] = (s.omega - s.torsion_rate) as f64;
            x[nt] = s.torsion as f64;
            for i in 0..n - na {
                let kk = (i / 3) * MAX_BLADE_MODES + i % 3;
                v[na + i] = s.bqd[kk] as f64;
                x[na + i] = s.bq[kk] as f64;
            }
            let mut kt = k.clone();
            // The shaft spring acts on the torsion alone, held in x[nt].
            kt[(nt, nt + 1)] = 0.0;
            kt[(nt + 1, nt)] = 0.0;
            kt[(nt + 1, nt + 1)] = 0.0;
            // The blades' deflection adds 2G to the rotor's spin inertia (`spin_inertia`).
            let g = gale::kernel::dynamics::spin_inertia(p, &pack(s), 0.0)[0] as f64;
            0.5 * (v.transpose() * &mass * &v)[(0, 0)]
                + 0.5 * (x.transpose() * &kt * &x)[(0, 0)]
                + (s.omega as f64).powi(2) * g
        };
        let e0 = energy(&s);
        let steps = (t_end / dt).round() as u32;
        let d = Dispatch {
            n_steps: steps,
            record: 0,
            n_instances: 1,
            ..Dispatch::default()
        };
        step_instance(
            &m.buffers(),
            &CaseInput::default(),
            &[],
            &mut [],
            &mut s,
            &d,
            &mut [],
        );
        ((energy(&s) - e0).abs() / e0, pack(&s))
    };
    let dts = [0.02, 0.01, 0.005];
    let runs: Vec<(f64, [f32; N_STATE])> = dts.iter().map(|dt| run_at(*dt)).collect();
    let (_, fine) = run_at(0.005 / 8.0);
    let state_err = |y: &[f32; N_STATE]| {
        (4..N_STATE)
            .map(|k| (y[k] as f64 - fine[k] as f64).abs())
            .fold(0.0, f64::max)
    };
    for (dt, (e, y)) in dts.iter().zip(&runs) {
        eprintln!(
            "dt {dt}: relative energy error {e:.3e}, largest modal state error {:.3e}",
            state_err(y)
        );
    }
    for w in 0..2 {
        let order_e = (runs[w].0 / runs[w + 1].0).log2();
        let order_x = (state_err(&runs[w].1) / state_err(&runs[w + 1].1)).log2();
        eprintln!(
            "dt {} -> {}: energy order {order_e:.2}, state order {order_x:.2}",
            dts[w],
            dts[w + 1]
        );
        assert!(order_e > 4.5, "energy error order {order_e}");
        assert!(order_x > 3.5, "state error order {order_x}");
    }
}

/// Operating at 11 m/s in steady uniform wind, after the transient: the tower-base fore-aft
/// moment balances the rotor's thrust at the hub height less the overhang's lever, the weight
/// of the nacelle and rotor at its centre-of-mass offset (x = −0.414 m) and the tower drag
/// (hand sum from the channels' means), and the tower top has moved downwind by the static
/// deflection of the first fore-aft mode under that thrust.
#[test]
fn tower_base_moment_balances_the_mean_loads() {
    let mut m = model(
        0.0125,
        StructureSettings::default(),
        gale::kernel::types::AERO_ALL,
        1600,
    );
    let v = 11.0f32;
    let mut s = gale::model::initial_state(&m, v, &Default::default());
    let mut aero = gale::model::initial_aero(&m, v, &s);
    let case = CaseInput {
        wind_speed: v,
        ..CaseInput::default()
    };
    m.params.chunk_samples = 1600;
    let mut out = vec![0.0f32; 1600 * N_CHANNELS];
    let mut d = Dispatch {
        n_steps: 1600,
        record: 1,
        n_instances: 1,
        ..Dispatch::default()
    };
    step_instance(&m.buffers(), &case, &[], &mut aero, &mut s, &d, &mut out);
    d.step0 = 1600;
    step_instance(&m.buffers(), &case, &[], &mut aero, &mut s, &d, &mut out);
    let mean = |name: &str| {
        let x = channel(&out, name);
        x.iter().sum::<f64>() / x.len() as f64
    };
    let thrust = mean("RtAeroFxh"); // N, as AeroDyn writes it
    let my = mean("TwrBsMyt") * 1e3;
    let drag_my = mean("TwrAeroMyt") * 1e3;
    let p = &m.params;
    let tilt = p.tilt as f64;
    // Thrust along the tilted shaft at the hub: its x part at the hub height, its z part
    // (thrust · sin tilt, downwards) at the overhang's lever x_hub = −overhang · cos tilt.
    let hub_z = p.hub_height as f64;
    let hub_x = -(p.overhang as f64) * tilt.cos();
    let weight = 349_389.8 * 9.80665;
    let hand = thrust * tilt.cos() * hub_z
        + thrust * tilt.sin() * hub_x
        + weight * (-0.414 + mean("TTDspFA"))
        + drag_my;
    eprintln!(
        "11 m/s: TwrBsMyt {:.0} kN-m, hand {:.0} kN-m (thrust {:.1} kN, TTDspFA {:.3} m)",
        my * 1e-3,
        hand * 1e-3,
        thrust * 1e-3,
        mean("TTDspFA")
    );
    // The hand sum leaves out the rotor's aerodynamic tilting moment (shear-free, so small)
    // and the tilt of the tower top; 1 % covers them.
    assert!((my - hand).abs() < 0.01 * hand.abs(), "{my} vs {hand}");
    assert!(mean("TTDspFA") > 0.1 && mean("TTDspFA") < 1.0);
}

/// A slowly turning rigid blade (0.1 rad/s, no aerodynamics, rotor speed held) sees its weight
/// as a once-per-revolution in-plane root moment of amplitude g · S1 · cos(tilt), S1 the
/// blade's first mass moment about the root. Reference: NREL/TP-500-38060 Table 2-1, blade
/// first mass moment of inertia 363,231 kg·m (mass 17,740 kg, centre of mass 20.475 m from the
/// root); shaft tilt 5°. The model's own mass integral must agree with the table to 1 %, and the
/// kernel's moment amplitude with g · S1 · cos τ of the table to 1 %.
#[test]
fn gravity_gives_the_blade_weight_moment_once_per_revolution() {
    let settings = StructureSettings::rigid();
    let dt = 0.05;
    let omega = 0.1f32;
    let steps = (2.0 * std::f64::consts::PI / (omega as f64 * dt)).ceil() as u32;
    let mut m = model(dt, settings, AERO_NONE, steps);
    m.params.ctrl_mode = CTRL_FIXED;
    m.params.n_dof = 0;
    let s1_table = 363_231.0f64;
    let p = &m.params;
    eprintln!(
        "blade mass {:.1} kg, first mass moment {:.0} kg-m (table 17,740 kg, 363,231 kg-m)",
        p.blade_mass, p.blade_s1
    );
    assert!((p.blade_s1 as f64 / s1_table - 1.0).abs() < 0.01);
    let mut s = InstanceState {
        omega,
        ..InstanceState::default()
    };
    let out = step_alone(&m, &mut s, steps);
    let mx = channel(&out, "RootMxc1");
    let (lo, hi) = mx
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
    let amp = 0.5 * (hi - lo) * 1e3;
    let want = 9.80665 * s1_table * 5f64.to_radians().cos();
    let mean = 0.5 * (hi + lo) * 1e3;
    eprintln!(
        "RootMxc1 1P amplitude {amp:.0} N-m, g S1 cos(tilt) {want:.0} N-m, mean {mean:.0} N-m"
    );
    assert!((amp / want - 1.0).abs() < 0.01, "{amp} vs {want}");
    // Centripetal loads at 0.1 rad/s are negligible in plane: the cycle is centred on zero.
    assert!(mean.abs() < 1e-3 * want);
    // Blades 2 and 3 see the same moment 120° and 240° later.
    let mx2 = channel(&out, "RootMxc2");
    let k = (2.0 * std::f64::consts::PI / 3.0 / (omega as f64 * dt)).round() as usize;
    let lag = (0..mx.len() - k)
        .map(|i| (mx2[i] - mx[i + k]).abs())
        .fold(0.0, f64::max);
    assert!(
        lag < 0.02 * amp * 1e-3,
        "blade 2 lags blade 1 by a third of a turn: {lag}"
    );
}

/// Modal blades on a held rotor (no tower modes, no rotor DOF: `n_dof` 0, the rotor speed
/// stays what the state says), no aerodynamics, no controller; `steps` samples per chunk.
fn held_blades(dt: f64, steps: u32) -> ModelData {
    let settings = StructureSettings {
        gen_locked: true,
        drivetrain_torsion: false,
        tower_modes: 0,
        ..StructureSettings::default()
    };
    let mut m = model(dt, settings, AERO_NONE, steps);
    m.params.ctrl_mode = CTRL_FIXED;
    m.params.n_dof = 0;
    m
}

/// The FEM blade of the built-in NREL 5-MW, as `model::blade` reduces it.
fn fem_blade() -> gale::structure::BeamFem {
    gale::structure::turbine::blade_fem(
        &Turbine::nrel5mw(),
        gale::structure::turbine::BLADE_MAX_ELEMENT_M,
    )
    .unwrap()
}

/// A flexible blade held horizontal (azimuth 90°, rotor held, no aerodynamics) sags under its
/// own weight. The kernel's static tip deflection (its three blade modes settled with heavy
/// damping, f32) equals the three-mode static solution computed here in f64 from the FEM
/// blade's own modes, Σ φⱼ (φⱼᵀ M g)/ωⱼ², to 0.2 %; that modal solution converges to the full
/// FEM static solution K⁻¹ M g with 20 modes (0.2 %). Three modes, as in ElastoDyn, leave a
/// truncation error against the FEM, printed: the in-plane deflection needs the second edge
/// mode (−3.6 % out of plane, +6.2 % in plane when this test was written; bound 10 %). The
/// root moments by force summation match the moment of the blade's weight g·S1 about the root
/// (0.5 %: the deflected arm adds a second-order part).
#[test]
fn flexible_blade_sags_as_the_fem_blade() {
    let dt = 0.01;
    let steps = 3000;
    let mut m = held_blades(dt, steps);
    for md in m.params.blade_modes.iter_mut() {
        md.c = 1.4 * md.w2.sqrt();
    }
    let mut s = InstanceState {
        azimuth: std::f32::consts::FRAC_PI_2,
        ..InstanceState::default()
    };
    let out = step_alone(&m, &mut s, steps);
    let last = |name: &str| *channel(&out, name).last().unwrap();
    let (oop, ip) = (last("OoPDefl1"), last("IPDefl1"));
    // The FEM blade under the same weight, in the blade's axes (x along the coned blade's
    // normal, y along t at zero pitch).
    let fem = fem_blade();
    let fr = gale::kernel::aero::blade_frame(&m.params, std::f32::consts::FRAC_PI_2);
    let g = 9.80665;
    let gx = -g * fr.nrm[2] as f64;
    let gy = -g * fr.t[2] as f64;
    let rigid = DVector::from_iterator(
        fem.dof(),
        fem.free.iter().map(|&d| match d % 6 {
            0 => gx,
            1 => gy,
            _ => 0.0,
        }),
    );
    let weight = &fem.m * &rigid;
    let full = fem.expand(&fem.static_solve(&weight).unwrap());
    let tip = (fem.mesh.nodes.len() - 1) * 6;
    // Tip deflection [out of plane, in plane] of the first n modes' static solution.
    let modal = |n: usize| {
        let md =
            gale::structure::ModalData::reduce(&fem, gale::structure::Component::Blade, n).unwrap();
        let mut u = [0.0f64; 2];
        for j in 0..n {
            let phi: Vec<f64> = md.phi.iter().map(|r| r[j]).collect();
            let fj: f64 = fem
                .free
                .iter()
                .enumerate()
                .map(|(r, &d)| phi[d] * weight[r])
                .sum();
            let qj = fj / md.stiffness[j][j];
            u[0] += qj * phi[tip];
            u[1] -= qj * phi[tip + 1];
        }
        u
    };
    let fem_tip = [full[tip], -full[tip + 1]];
    let three = modal(3);
    let twenty = modal(20);
    eprintln!(
        "tip under its weight [out of plane, in plane] (m): kernel [{oop:.4}, {ip:.4}], 3 modes [{:.4}, {:.4}], 20 modes [{:.4}, {:.4}], FEM [{:.4}, {:.4}]",
        three[0], three[1], twenty[0], twenty[1], fem_tip[0], fem_tip[1]
    );
    for (k, got) in [oop, ip].into_iter().enumerate() {
        assert!(
            (got / three[k] - 1.0).abs() < 2e-3,
            "kernel {got} vs 3 modes {}",
            three[k]
        );
        assert!(
            (twenty[k] / fem_tip[k] - 1.0).abs() < 2e-3,
            "20 modes vs FEM"
        );
        let trunc = three[k] / fem_tip[k] - 1.0;
        eprintln!("  three-mode truncation error {:+.1} %", 100.0 * trunc);
        assert!(trunc.abs() < 0.10);
    }
    // Root moments: the blade's weight about the root.
    let s1 = m.params.blade_s1 as f64;
    let eb = fr.eb.map(|v| v as f64);
    let w = [0.0, 0.0, -g * s1];
    let mw = [
        eb[1] * w[2] - eb[2] * w[1],
        eb[2] * w[0] - eb[0] * w[2],
        eb[0] * w[1] - eb[1] * w[0],
    ];
    let dotv =
        |a: [f64; 3], b: [f32; 3]| a[0] * b[0] as f64 + a[1] * b[1] as f64 + a[2] * b[2] as f64;
    let (want_x, want_y) = (dotv(mw, fr.nrm), -dotv(mw, fr.t));
    let (mx, my) = (last("RootMxc1") * 1e3, last("RootMyc1") * 1e3);
    eprintln!(
        "root: RootMxc1 {mx:.0} N-m (weight {want_x:.0}), RootMyc1 {my:.0} N-m (weight {want_y:.0})"
    );
    assert!((mx / want_x - 1.0).abs() < 0.005, "{mx} vs {want_x}");
    assert!(
        (my - want_y).abs() < 0.005 * want_x.abs(),
        "{my} vs {want_y}"
    );
}

/// Centrifugal stiffening: blade 1 spinning at 12.1 rpm (rotor held at that speed, no
/// aerodynamics, gravity and damping off) oscillates in its first flap mode at the rotating
/// frequency of the full FEM blade, the eigenvalue of K + Ω² K_c (geometric stiffening less
/// spin softening) with M, to 1 %; the three-mode model the kernel integrates, to 0.2 %. The
/// frequency rises from the parked one by the stiffening.
#[test]
fn spinning_blade_flaps_at_the_stiffened_frequency() {
    let dt = 0.01;
    let steps = 3000;
    let mut m = held_blades(dt, steps);
    structural(&mut m);
    for md in m.params.blade_modes.iter_mut() {
        md.c = 0.0;
    }
    let om = 12.1 * std::f64::consts::PI / 30.0;
    let fem = fem_blade();
    let full = gale::structure::generalized_eigen(&fem.stiffness_at(om), &fem.m, "blade").unwrap();
    let parked = gale::structure::generalized_eigen(&fem.k, &fem.m, "blade").unwrap();
    let md =
        gale::structure::ModalData::reduce(&fem, gale::structure::Component::Blade, 3).unwrap();
    let reduced =
        gale::structure::generalized_eigen(&md.stiffness_matrix(om), &md.mass_matrix(), "3 modes")
            .unwrap();
    let two_pi = 2.0 * std::f64::consts::PI;
    let (f_full, f_parked, f_reduced) = (
        full.omega[0] / two_pi,
        parked.omega[0] / two_pi,
        reduced.omega[0] / two_pi,
    );
    let mut s = InstanceState {
        omega: om as f32,
        ..InstanceState::default()
    };
    let v = reduced.vectors.column(0);
    let scale = 50.0 / v.amax();
    for j in 0..3 {
        s.bq[j] = (v[j] * scale) as f32;
    }
    let out = step_alone(&m, &mut s, steps);
    let f = crossing_frequency(&channel(&out, "OoPDefl1"), dt, 9);
    eprintln!(
        "flap 1 at 12.1 rpm: kernel {f:.4} Hz, 3-mode model {f_reduced:.4} Hz, full FEM {f_full:.4} Hz (parked {f_parked:.4} Hz)"
    );
    assert!((f / f_reduced - 1.0).abs() < 2e-3);
    assert!((f / f_full - 1.0).abs() < 0.01);
    assert!(f > f_parked * 1.02, "the spinning blade is stiffer");
}
