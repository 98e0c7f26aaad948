//! The aerodynamic corrections against independent expectations: potential flow around a
//! cylinder, a quasi-steady azimuth sweep in shear, the closed-form step response of the
//! dynamic-wake filters, the hysteresis and slow limit of the dynamic-stall model, the
//! skewed-wake factor and the tower drag by hand. Each test states where its expected values
//! come from.

use gale::kernel::aero::{RotorInput, STAGE_READ, rotor_loads, state_index, tower_drag};
use gale::kernel::bem::{BemRotor, ElementInflow, polar_row, solve_element};
use gale::kernel::step::step_instance;
use gale::kernel::tower::{tower_shadow, wake_deficit};
use gale::kernel::types::{
    AERO_DYNAMIC_WAKE, AERO_TOWER_SHADOW, CTRL_FIXED, CaseInput, Dispatch, InstanceState,
    N_CHANNELS, Params,
};
use gale::kernel::unsteady::{dynamic_lift, skew_factor, stall_derivative, wake_time_constants};
use gale::model::{
    AeroSettings, InitialOverride, ModelData, Shear, StepSettings, build, initial_aero,
    initial_state,
};
use gale::turbine::Turbine;

const DT: f64 = 0.025;

/// The built-in NREL 5-MW with the given corrections, `samples` output samples per chunk.
fn model(aero: AeroSettings, samples: u32) -> ModelData {
    build(
        &Turbine::nrel5mw(),
        &StepSettings {
            dt: DT,
            controller_dt: DT,
            decimation: 1,
            chunk_samples: samples,
            wind: None,
            aero,
            structure: gale::model::StructureSettings::rigid(),
        },
    )
    .expect("model")
}

/// Holds the rotor at its speed and the pitch where it is: no controller, and the rotor taken
/// out of the mass matrix (the model here has a rigid tower and a rigid drivetrain, so the mass
/// matrix is the rotor's alone and nothing then accelerates it).
fn hold(m: &mut ModelData) {
    m.params.ctrl_mode = CTRL_FIXED;
    m.params.n_dof = 0;
}

/// Steps one instance `n` steps from `step0`, recording every step; returns the samples.
fn advance(
    m: &ModelData,
    case: &CaseInput,
    aero: &mut [f32],
    s: &mut InstanceState,
    step0: u32,
    n: u32,
) -> Vec<f32> {
    let mut out = vec![0.0f32; n as usize * N_CHANNELS];
    let d = Dispatch {
        step0,
        n_steps: n,
        record: 1,
        n_instances: 1,
        ..Dispatch::default()
    };
    step_instance(&m.buffers(), case, &[], aero, s, &d, &mut out);
    out
}

fn channel(out: &[f32], name: &str) -> Vec<f32> {
    let c = gale::model::channels::index_of(name).expect("channel");
    out.iter().skip(c).step_by(N_CHANNELS).copied().collect()
}

/// AeroDyn's tower table of the r-test NREL 5-MW (NRELOffshrBsline5MW_Onshore_AeroDyn.dat):
/// (TwrElev m, TwrDiam m, TwrCd), copied independently of `turbine.toml`.
const TOWER: [(f64, f64, f64); 12] = [
    (0.0, 6.0, 1.0),
    (8.5261, 5.787, 1.0),
    (17.053, 5.574, 1.0),
    (25.579, 5.361, 1.0),
    (34.105, 5.148, 1.0),
    (42.633, 4.935, 1.0),
    (51.158, 4.722, 1.0),
    (59.685, 4.509, 1.0),
    (68.211, 4.296, 1.0),
    (76.738, 4.083, 1.0),
    (85.268, 3.87, 1.0),
    (87.6, 3.87, 1.0),
];

fn tower_diameter(z: f64) -> f64 {
    let i = TOWER
        .iter()
        .rposition(|t| t.0 <= z)
        .unwrap()
        .min(TOWER.len() - 2);
    let (a, b) = (TOWER[i], TOWER[i + 1]);
    a.1 + (z - a.0) / (b.0 - a.0) * (b.1 - a.1)
}

/// Upwind of the tower the wind is the potential flow around a circular cylinder of the local
/// diameter. Expected values from the complex potential w(ζ) = U (ζ + R²/ζ) of a uniform
/// stream U past a cylinder of radius R: u − i v = dw/dζ = U (1 − R²/ζ²), evaluated here in
/// f64 complex arithmetic (not the kernel's real form).
#[test]
fn tower_shadow_is_potential_flow_around_the_local_cylinder() {
    let m = model(AeroSettings::default(), 1);
    let p = &m.params;
    let u0 = 11.0f64;
    let mut worst = 0.0f64;
    for z in [10.0f64, 45.0, 60.0, 80.0] {
        let r = tower_diameter(z) / 2.0;
        for (x, y) in [
            (-1.05 * r, 0.0),
            (-1.5 * r, 0.3 * r),
            (-5.0, -2.0),
            (-5.0, 6.0),
            (-12.0, 30.0),
            (-3.0, -0.5),
        ] {
            // dw/dζ = U (1 − R² / ζ²) with ζ = x + i y.
            let (zr, zi) = (x, y);
            let (sr, si) = (zr * zr - zi * zi, 2.0 * zr * zi); // ζ²
            let n2 = sr * sr + si * si;
            let (ir, ii) = (sr / n2, -si / n2); // 1/ζ²
            let du = u0 * (1.0 - r * r * ir);
            let dv = -(u0 * (-r * r * ii)); // v = −Im(dw/dζ)
            let got = tower_shadow(
                p,
                &m.tower,
                [x as f32, y as f32, z as f32],
                [u0 as f32, 0.0, 0.0],
            );
            let e = ((got[0] as f64 - du).abs()).max((got[1] as f64 - dv).abs()) / u0;
            worst = worst.max(e);
            assert!(
                e < 2e-6,
                "z {z} x {x} y {y}: kernel ({}, {}) vs potential flow ({du}, {dv})",
                got[0],
                got[1]
            );
        }
    }
    // Right in front of the tower the flow stagnates towards the cylinder: at x = −1.05 R the
    // axial speed is U (1 − 1/1.05²) = 0.093 U.
    let r = tower_diameter(45.0) / 2.0;
    let near = tower_shadow(
        p,
        &m.tower,
        [(-1.05 * r) as f32, 0.0, 45.0],
        [u0 as f32, 0.0, 0.0],
    );
    assert!((near[0] as f64 / u0 - (1.0 - 1.0 / 1.1025)).abs() < 1e-5);
    eprintln!("potential flow: largest difference {worst:.1e} of U");
}

/// Above the tower top the disturbance fades out over one top diameter (a documented model
/// choice that keeps the inflow continuous); below the top it is the full potential flow.
#[test]
fn tower_shadow_fades_out_above_the_top() {
    let m = model(AeroSettings::default(), 1);
    let p = &m.params;
    let (x, y) = (-5.0f32, 3.0f32);
    let top = p.tower_height;
    let d_top = 3.87f32;
    let full = tower_shadow(p, &m.tower, [x, y, top - 0.01], [10.0, 0.0, 0.0]);
    let half = tower_shadow(p, &m.tower, [x, y, top + 0.5 * d_top], [10.0, 0.0, 0.0]);
    let none = tower_shadow(p, &m.tower, [x, y, top + 1.01 * d_top], [10.0, 0.0, 0.0]);
    assert!(full[0] < 9.9, "a real deficit below the top: {}", full[0]);
    assert!(((10.0 - half[0]) - 0.5 * (10.0 - full[0])).abs() < 1e-3 * (10.0 - full[0]));
    assert_eq!(none, [10.0, 0.0, 0.0]);
}

/// Downwind of the tower (downwind rotors): Powles's deficit, whose centre-line value is
/// cd/√x̄ and which vanishes at the edge |ȳ| = √x̄ (x̄, ȳ in tower radii).
#[test]
fn wake_deficit_has_the_powles_shape() {
    let (radius, cd) = (2.0f32, 1.0f32);
    for xb in [1.0f32, 4.0, 9.0, 25.0] {
        let x = xb * radius;
        let centre = wake_deficit([10.0, 0.0, 0.0], x, 0.0, radius, cd);
        assert!((1.0 - centre[0] / 10.0 - cd / xb.sqrt()).abs() < 1e-6);
        let edge = wake_deficit([10.0, 0.0, 0.0], x, 0.999 * xb.sqrt() * radius, radius, cd);
        assert!(10.0 - edge[0] < 1e-4 * 10.0);
        let out = wake_deficit([10.0, 0.0, 0.0], x, 1.01 * xb.sqrt() * radius, radius, cd);
        assert_eq!(out[0], 10.0);
    }
}

/// In a 0.2 power-law shear the out-of-plane root moment of blade 1 varies once per
/// revolution, highest with the blade up. Expected values: the quasi-steady hand calculation
/// of the same blade — at each azimuth, each element in the wind of its own height,
/// V (z/z_hub)^0.2 with z = z_hub + r cos ψ − o sin ψ (o the in-plane offset of its
/// aerodynamic centre from the pitch axis, `Element::ac_y` at zero pitch, along the direction
/// of motion t = −sin ψ e_z − cos ψ e_y), solved by the element BEM in isolation and summed
/// as (r − r_hub) f_n dr — with the rotor held at its 8 m/s speed and no tilt, cone, tower or
/// unsteady correction, so that the kernel must reproduce it to f32 rounding over the whole
/// revolution.
#[test]
fn shear_gives_the_quasi_steady_once_per_revolution_root_moment() {
    let mut m = model(
        AeroSettings {
            flags: 0,
            shear: Shear::Power(0.2),
            flow_h: 0.0,
            flow_v: 0.0,
        },
        1000,
    );
    hold(&mut m);
    m.params.tilt = 0.0;
    m.params.precone = 0.0;
    let v = 8.0f32;
    let case = CaseInput {
        wind_speed: v,
        ..CaseInput::default()
    };
    let mut s = initial_state(&m, v, &InitialOverride::default());
    let omega = s.omega;
    let steps = (2.0 * std::f32::consts::PI / (omega * DT as f32)).ceil() as u32;
    let out = advance(&m, &case, &mut [], &mut s, 0, steps);
    let myc = channel(&out, "RootMyc1");
    let p = &m.params;
    let mut hand = Vec::new();
    for k in 0..steps as usize {
        let psi = omega * DT as f32 * k as f32;
        let mut moment = 0.0f64;
        for el in &m.elements {
            let ot = el.ac_x * s.pitch.sin() + el.ac_y * s.pitch.cos();
            let z = p.hub_height as f64 + el.r as f64 * (psi as f64).cos()
                - ot as f64 * (psi as f64).sin();
            let vz = v as f64 * (z / p.hub_height as f64).powf(0.2);
            let sol = solve_element(
                el,
                &m.polars,
                &BemRotor::of(p),
                &ElementInflow {
                    vx: vz as f32,
                    vy: omega * el.r,
                    theta: el.twist + s.pitch,
                    hint: f32::NAN,
                },
            );
            moment += sol.f_n as f64 * (el.r - p.r_hub) as f64 * el.dr as f64;
        }
        hand.push(moment * 1e-3);
    }
    let amp = |x: &[f64]| {
        let (lo, hi) = x
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
        0.5 * (hi - lo)
    };
    let kern: Vec<f64> = myc.iter().map(|v| *v as f64).collect();
    let (a_k, a_h) = (amp(&kern), amp(&hand));
    let mean = hand.iter().sum::<f64>() / hand.len() as f64;
    eprintln!(
        "1P RootMyc1 at 8 m/s, alpha 0.2: kernel amplitude {a_k:.2} kN-m, hand {a_h:.2} kN-m, mean {mean:.1} kN-m"
    );
    // A real cyclic load: several per cent of the mean.
    assert!(a_h > 0.03 * mean && a_h < 0.2 * mean);
    assert!((a_k - a_h).abs() < 1e-3 * a_h, "amplitude {a_k} vs {a_h}");
    for (k, (a, b)) in kern.iter().zip(&hand).enumerate() {
        assert!(
            (a - b).abs() < 1e-4 * mean,
            "sample {k}: kernel {a} vs hand {b}"
        );
    }
    // Largest with the blade up (ψ = 0), smallest with it down (ψ = π).
    let kmax = kern
        .iter()
        .enumerate()
        .fold(
            (0, f64::MIN),
            |m, (i, v)| if *v > m.1 { (i, *v) } else { m },
        )
        .0;
    let psi_max = (omega * DT as f32 * kmax as f32).to_degrees();
    assert!(
        !(3.0..=357.0).contains(&psi_max),
        "maximum at {psi_max} deg"
    );
}

/// Analytic step response of the two dynamic-wake filters: the fraction of a step in the
/// quasi-steady induced velocity that W has not yet followed after `t` (s),
/// [(1 − k) τ1 e^(−t/τ1) − (τ2 − k τ1) e^(−t/τ2)] / (τ1 − τ2) (partial fractions of
/// (1 + k τ1 s) / ((1 + τ1 s)(1 + τ2 s)) / s).
fn remaining(t: f64, tau1: f64, tau2: f64, k: f64) -> f64 {
    ((1.0 - k) * tau1 * (-t / tau1).exp() - (tau2 - k * tau1) * (-t / tau2).exp()) / (tau1 - tau2)
}

/// A fast pitch step with the dynamic wake on: the induced velocity of every element follows
/// the closed-form response of Øye's filters with its own τ1, τ2 (after the step the
/// quasi-steady induction is constant, so the filters are linear with constant coefficients
/// and the closed form is exact), and the thrust drops past its new steady value at once
/// (frozen wake) and relaxes to it within the filters' time constants.
#[test]
fn dynamic_wake_follows_the_filters_after_a_pitch_step() {
    let flags = AERO_DYNAMIC_WAKE;
    let mut m = model(
        AeroSettings {
            flags,
            shear: Shear::None,
            flow_h: 0.0,
            flow_v: 0.0,
        },
        1,
    );
    hold(&mut m);
    m.params.tilt = 0.0;
    let v = 8.0f32;
    let case = CaseInput {
        wind_speed: v,
        ..CaseInput::default()
    };
    let mut s = initial_state(&m, v, &InitialOverride::default());
    let mut aero = initial_aero(&m, v, &s);
    let before = channel(&advance(&m, &case, &mut aero, &mut s, 0, 40), "RtAeroFxh");
    let t_old = before[0] as f64;
    assert!(
        before
            .iter()
            .all(|t| (*t as f64 - t_old).abs() < 1e-5 * t_old),
        "not at equilibrium before the step"
    );
    let p = m.params;
    let n_el = p.n_elements as usize;
    let w_old: Vec<f32> = (0..n_el).map(|e| aero[state_index(&p, 0, e, 2)]).collect();
    // The step: +2° of pitch, instantly.
    s.pitch += 2f32.to_radians();
    let w_new_state = initial_aero(&m, v, &s);
    let w_new: Vec<f32> = (0..n_el)
        .map(|e| w_new_state[state_index(&p, 0, e, 2)])
        .collect();
    // τ1, τ2 of each element at its new quasi-steady induction.
    let cb = p.precone.cos();
    let taus: Vec<[f32; 2]> = m
        .elements
        .iter()
        .map(|el| {
            let sol = solve_element(
                el,
                &m.polars,
                &BemRotor::of(&p),
                &ElementInflow {
                    vx: v * cb,
                    vy: s.omega * el.r * cb,
                    theta: el.twist + s.pitch,
                    hint: f32::NAN,
                },
            );
            wake_time_constants(&p, sol.ind.a, el.r / p.r_tip, v)
        })
        .collect();
    // Thrust at the new pitch in equilibrium (quasi-steady).
    let qs = Params {
        aero_flags: 0,
        aero_stride: 0,
        ..p
    };
    let t_new = rotor_loads(
        &gale::kernel::aero::Buffers {
            p: &qs,
            ..m.buffers()
        },
        &[],
        &mut [],
        &RotorInput {
            wind_speed: v,
            omega: s.omega,
            azimuth: s.azimuth,
            pitch: s.pitch,
            stage: STAGE_READ,
            dt: DT as f32,
            ..RotorInput::default()
        },
    )
    .thrust as f64;
    let tau1_max = taus.iter().map(|t| t[0]).fold(0.0f32, f32::max) as f64;
    let total = (6.0 * tau1_max / DT).ceil() as u32;
    let mut thrust = Vec::new();
    let mut step = 40u32;
    let k = p.dw_k as f64;
    for t_check in [1.0f64, 3.0, 8.0, 20.0, 6.0 * tau1_max] {
        let n = ((t_check / DT).round() as u32).min(total) - (step - 40);
        if n == 0 {
            continue;
        }
        thrust.extend(channel(
            &advance(&m, &case, &mut aero, &mut s, step, n),
            "RtAeroFxh",
        ));
        step += n;
        let t = (step - 40) as f64 * DT;
        for e in 0..n_el {
            let dw = (w_old[e] - w_new[e]) as f64;
            if dw.abs() < 1e-3 {
                continue;
            }
            let tau = taus[e];
            let want = w_new[e] as f64 + dw * remaining(t, tau[0] as f64, tau[1] as f64, k);
            let got = aero[state_index(&p, 0, e, 2)] as f64;
            assert!(
                (got - want).abs() < 2e-3 * dw.abs() + 1e-5,
                "element {e} at t = {t} s: W {got} vs filter response {want} (step {dw})"
            );
        }
    }
    let t0 = thrust[0] as f64;
    let t_end = *thrust.last().unwrap() as f64;
    eprintln!(
        "pitch step 0 -> 2 deg at 8 m/s: thrust {t_old:.0} N before, {t0:.0} N just after, {t_new:.0} N quasi-steady, {t_end:.0} N after {:.0} s (tau1 up to {tau1_max:.1} s)",
        6.0 * tau1_max
    );
    // Frozen wake: the step overshoots the new steady thrust, then relaxes to it.
    assert!(
        t0 < t_new && t_new < t_old,
        "thrust {t_old} -> {t0} -> {t_new}"
    );
    assert!((t_new - t0) > 0.1 * (t_old - t_new), "a visible overshoot");
    assert!(
        (t_end - t_new).abs() < 0.02 * (t_new - t0),
        "relaxed: {t_end} vs {t_new}"
    );
    // Between the fastest and slowest element's response at every sample.
    for (i, th) in thrust.iter().enumerate() {
        let t = (i + 1) as f64 * DT;
        let frac = (*th as f64 - t_new) / (t0 - t_new);
        let g: Vec<f64> = taus
            .iter()
            .map(|tau| remaining(t, tau[0] as f64, tau[1] as f64, k))
            .collect();
        let (lo, hi) = g
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(*v), b.max(*v)));
        assert!(
            frac > lo - 0.03 && frac < hi + 0.03,
            "t = {t} s: thrust fraction {frac} outside the element responses {lo}..{hi}"
        );
    }
}

/// One blade section in a sinusoidal pitching motion, with Øye's separation-function lag
/// integrated by RK4 from the kernel's derivative and lift: through stall at reduced frequency
/// k = ωc/(2W) = 0.1 the lift traces a hysteresis loop and overshoots the static maximum on the
/// upstroke (the classic dynamic-stall signature: Hansen, Gaunaa and Madsen 2004, fig. 3);
/// at k = 0.0005 it stays on the static polar.
#[test]
fn dynamic_stall_loop_and_slow_limit() {
    let m = model(AeroSettings::default(), 1);
    let p = m.params;
    let turbine = Turbine::nrel5mw();
    let mut start = 0u32;
    let mut len = 0u32;
    for af in &turbine.airfoils {
        if af.name == "DU25_A17" {
            len = af.alpha.len() as u32;
            break;
        }
        start += af.alpha.len() as u32;
    }
    assert!(len > 0);
    let (chord, w) = (3.0f32, 40.0f32);
    let (mean, amp) = (12f32.to_radians(), 8f32.to_radians());
    let run = |k_red: f32| {
        let omega = 2.0 * k_red * w / chord;
        let period = 2.0 * std::f32::consts::PI / omega;
        let dt = (period / 2000.0).min(0.01);
        let alpha = |t: f32| mean + amp * (omega * t).sin();
        let fst = |t: f32| polar_row(&m.polars, start, len, alpha(t)).f_st;
        let deriv = |t: f32, f: f32| stall_derivative(&p, f, fst(t), chord, w);
        let mut f = fst(0.0);
        let mut t = 0.0f32;
        let mut samples = Vec::new();
        while t < 3.0 * period {
            let k1 = deriv(t, f);
            let k2 = deriv(t + 0.5 * dt, f + 0.5 * dt * k1);
            let k3 = deriv(t + 0.5 * dt, f + 0.5 * dt * k2);
            let k4 = deriv(t + dt, f + dt * k3);
            f += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            t += dt;
            if t > 2.0 * period {
                let row = polar_row(&m.polars, start, len, alpha(t));
                samples.push((alpha(t), dynamic_lift(&row, f), row.cl));
            }
        }
        samples
    };
    let area = |s: &[(f32, f32, f32)]| {
        s.windows(2)
            .map(|w| 0.5 * (w[0].1 + w[1].1) as f64 * (w[1].0 - w[0].0) as f64)
            .sum::<f64>()
    };
    let fast = run(0.1);
    let static_max = fast.iter().map(|s| s.2).fold(f32::MIN, f32::max);
    let dyn_max = fast.iter().map(|s| s.1).fold(f32::MIN, f32::max);
    let dev_fast = fast
        .iter()
        .map(|s| (s.1 - s.2).abs())
        .fold(0.0f32, f32::max);
    let a_fast = area(&fast);
    let slow = run(0.0005);
    let dev_slow = slow
        .iter()
        .map(|s| (s.1 - s.2).abs())
        .fold(0.0f32, f32::max);
    let a_slow = area(&slow);
    eprintln!(
        "DU25 at 12 ± 8 deg: k = 0.1 loop area {a_fast:.4}, max Cl {dyn_max:.3} vs static {static_max:.3}, largest |Cl - Cl_st| {dev_fast:.3}; k = 0.0005 loop area {a_slow:.2e}, largest |Cl - Cl_st| {dev_slow:.2e}"
    );
    assert!(a_fast.abs() > 0.01, "no hysteresis loop: area {a_fast}");
    assert!(
        dyn_max > static_max + 0.05,
        "no lift overshoot: {dyn_max} vs {static_max}"
    );
    assert!(
        dev_slow < 0.01,
        "slow motion leaves the static polar by {dev_slow}"
    );
    assert!(a_slow.abs() < 0.02 * a_fast.abs());
}

/// Pitt-Peters: on the downwind side of a yawed disk the axial induction grows by
/// K (r/R) tan(χ/2), on the upwind side it shrinks by as much, and at 90° from the skew plane it
/// is unchanged; χ = (1 + 0.6 a) γ. Expected values in f64 from those formulas.
#[test]
fn skewed_wake_factor() {
    let m = model(AeroSettings::default(), 1);
    let p = &m.params;
    let gamma = 20f64.to_radians();
    let w = [
        (10.0 * gamma.cos()) as f32,
        (10.0 * gamma.sin()) as f32,
        0.0,
    ];
    let (a, rr) = (0.3f32, 0.7f32);
    let chi = (1.0 + 0.6 * a as f64) * gamma;
    let want = 15.0 * std::f64::consts::PI / 32.0 * rr as f64 * (chi / 2.0).tan();
    let ex = [1.0f32, 0.0, 0.0];
    let down = skew_factor(p, a, w, ex, [0.0, 1.0, 0.0], rr) as f64;
    let up = skew_factor(p, a, w, ex, [0.0, -1.0, 0.0], rr) as f64;
    let side = skew_factor(p, a, w, ex, [0.0, 0.0, 1.0], rr) as f64;
    assert!((down - 1.0 - want).abs() < 1e-6, "{down} vs {}", 1.0 + want);
    assert!((up - 1.0 + want).abs() < 1e-6);
    assert!((side - 1.0).abs() < 1e-6);
    // No skew, no correction.
    assert_eq!(
        skew_factor(p, a, [10.0, 0.0, 0.0], ex, [0.0, 1.0, 0.0], rr),
        1.0
    );
}

/// Tower drag in steady sheared wind against the hand sum over AeroDyn's table:
/// F = Σ ½ ρ C_d D V(z)² w and M = Σ ½ ρ C_d D V(z)² z w with trapezoidal weights w, V(z) the
/// 0.2 power law (heights held at 0.01 m or more, as the kernel's profile is).
#[test]
fn tower_drag_by_hand() {
    let m = model(AeroSettings::default(), 1);
    let v = 10.0f64;
    let d = tower_drag(
        &m.buffers(),
        &[],
        0.0,
        v as f32,
        &[0.0; gale::kernel::types::MAX_TOWER_MODES],
        &mut [0.0; gale::kernel::types::MAX_TOWER_MODES],
    );
    let got = [d[0], d[3]];
    let (mut f, mut mo) = (0.0f64, 0.0f64);
    for (i, t) in TOWER.iter().enumerate() {
        let lo = if i > 0 { TOWER[i - 1].0 } else { t.0 };
        let hi = if i + 1 < TOWER.len() {
            TOWER[i + 1].0
        } else {
            t.0
        };
        let vz = v * (t.0.max(0.01) / 90.0).powf(0.2);
        let df = 0.5 * 1.225 * t.2 * t.1 * vz * vz * 0.5 * (hi - lo);
        f += df;
        mo += df * t.0;
    }
    eprintln!("tower drag at 10 m/s: {:.1} N, {:.0} N-m", got[0], got[1]);
    assert!((got[0] as f64 - f).abs() < 1e-5 * f, "{} vs {f}", got[0]);
    assert!((got[1] as f64 - mo).abs() < 1e-5 * mo, "{} vs {mo}", got[1]);
    // And the tower shadow is on by default for this turbine.
    assert_ne!(m.params.aero_flags & AERO_TOWER_SHADOW, 0);
    // A moving tower: each strip sees the wind relative to its own velocity (AeroDyn's tower
    // loads), here the first tower mode's rate times its shape at the node, along x and y.
    let mut qd = [0.0f32; gale::kernel::types::MAX_TOWER_MODES];
    let flexible = build(
        &Turbine::nrel5mw(),
        &StepSettings {
            dt: DT,
            controller_dt: DT,
            decimation: 1,
            chunk_samples: 1,
            wind: None,
            aero: AeroSettings::default(),
            structure: gale::model::StructureSettings::default(),
        },
    )
    .expect("model");
    let m = &flexible;
    // Each of the first two modes (fore-aft and side-side) moving the top at 2 m/s.
    for (q, md) in qd.iter_mut().zip(&m.params.tower_modes).take(2) {
        *q = 2.0 / md.ux.abs().max(md.uy.abs());
    }
    let b = m.buffers();
    let moving = tower_drag(&b, &[], 0.0, v as f32, &qd, &mut [0.0; 6]);
    let (mut fx, mut fy) = (0.0f64, 0.0f64);
    for node in b.tower.iter().take(m.params.n_tower as usize) {
        let vz = v * (node.z as f64).max(0.01).powf(0.2) / 90f64.powf(0.2);
        let (vx, vy) = (0..2).fold((0.0, 0.0), |(x, y), k| {
            (
                x + (qd[k] * node.phi_x[k]) as f64,
                y + (qd[k] * node.phi_y[k]) as f64,
            )
        });
        let (ux, uy) = (vz - vx, -vy);
        let c = 0.5 * 1.225 * (node.cd * node.d * node.dz) as f64 * (ux * ux + uy * uy).sqrt();
        fx += c * ux;
        fy += c * uy;
    }
    eprintln!(
        "moving tower: {:.1} N, {:.1} N (at rest {:.1} N)",
        moving[0], moving[1], got[0]
    );
    assert!(
        (moving[0] as f64 - fx).abs() < 1e-4 * f,
        "{} vs {fx}",
        moving[0]
    );
    assert!(
        (moving[1] as f64 - fy).abs() < 1e-4 * f,
        "{} vs {fy}",
        moving[1]
    );
    assert!(moving[0] < got[0], "a tower moving downwind sees less drag");
}
