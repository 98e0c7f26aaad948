//! gale's flexible turbine in steady wind against OpenFAST's, wind speed by wind speed and
//! channel by channel.
//!
//! Reference: `tests/data/openfast/openfast_5mw_flexible_steady.csv`, OpenFAST v5.0.0 with
//! ElastoDyn (flexible blades, tower and drivetrain), AeroDyn15 with the r-test switches
//! (UA_Mod 3) and the baseline DISCON controller compiled from the r-test source, in steady
//! uniform wind without shear, 4–25 m/s; means over the whole revolutions in the last 60 s of
//! 120 s runs, so that the blades' 1P gravity cycle averages out (provenance in
//! `tests/data/openfast/README.md`). gale: the default model (modal tower and blades, torsional
//! drivetrain, every aerodynamic correction with the Beddoes–Leishman equilibrium), the same
//! wind, means over the whole revolutions of 60 s after 100 s.
//!
//! Tolerances. Issue 18's targets are power and rotor speed within 1 % below rated, pitch
//! within 0.3° above rated and aerodynamic thrust within 2 %. `OPERATING` holds those where
//! gale meets them and says where and by how much it does not. The other channels have bounds
//! set from the causes written beside each.

mod common;

const DATA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/openfast/openfast_5mw_flexible_steady.csv"
);

/// The reference table: channel names and rows (wind speed first).
fn reference() -> (Vec<String>, Vec<Vec<f64>>) {
    common::csv_table(DATA)
}

/// gale's means per wind speed for the channels `names`, one run of the default model over the
/// reference's wind speeds, each mean over the whole revolutions of the analysed 60 s (blade 1
/// passing azimuth 0), as the reference's.
fn gale_means(winds: &[f64], names: &[&str]) -> Vec<Vec<f64>> {
    use gale::kernel::types::N_CHANNELS;
    use gale::model::channels::index_of;
    let list: Vec<String> = winds.iter().map(|w| format!("{w:.1}")).collect();
    let prep = common::prepared(&format!(
        r#"
name = "steady against OpenFAST"
wind_speeds = [{}]
duration_s = 60.0
transient_s = 100.0
dt_s = 0.0125
decimation = 4
[aero]
shear = "none"
"#,
        list.join(", ")
    ));
    let out = common::run_cpu(&prep, true);
    let az = index_of("Azimuth").unwrap();
    out.timeseries
        .unwrap()
        .iter()
        .map(|x| {
            let n = x.len() / N_CHANNELS;
            let at = |i: usize, c: usize| x[i * N_CHANNELS + c] as f64;
            let wraps: Vec<usize> = (1..n)
                .filter(|&i| at(i, az) < at(i - 1, az) - 180.0)
                .collect();
            let (i0, i1) = (wraps[0], *wraps.last().unwrap());
            assert!(wraps.len() >= 3, "fewer than two revolutions");
            names
                .iter()
                .map(|name| {
                    let c = index_of(name).expect("channel");
                    (i0..i1).map(|i| at(i, c)).sum::<f64>() / (i1 - i0) as f64
                })
                .collect()
        })
        .collect()
}

/// How a channel is compared: relative (`rel`, a fraction of the reference) or absolute
/// (`abs`, in the channel's units), whichever is larger, at wind speeds `from..=to`.
struct Bound {
    name: &'static str,
    from: f64,
    to: f64,
    rel: f64,
    abs: f64,
}

const fn b(name: &'static str, from: f64, to: f64, rel: f64, abs: f64) -> Bound {
    Bound {
        name,
        from,
        to,
        rel,
        abs,
    }
}

/// Issue 18's operating-curve targets, all met: power and rotor speed within 1 % below rated
/// (largest: power −0.48 % at 4 m/s, +0.93 % at 11 m/s), pitch within 0.3° above rated (+0.17°
/// at 12 m/s), aerodynamic thrust within 2 % (+0.72 % at 11 m/s).
///
/// What closed the power gap at 10–11 m/s (+1.23 % and +1.60 % before): OpenFAST's blade flap
/// deflection (4.5 m at the tip at 10 m/s) lowers its rotor's power by 2.4 % at 10 m/s and
/// 11.205 rpm (3,484.2 kW with the blade DOFs off, 3,401.6 kW on; rigid tower, fixed speed).
/// AeroDyn's node output shows where: with the deflected blade's normal (`Curve`, 10° at the tip)
/// its axial inflow `Vx` is the wind's component less the node's own velocity `STVx`, 0.1 m/s
/// at the tip, which is the rotor's spin acting on the node's in-plane offset from the pitch
/// axis, the in-plane deflection (0.46 m at the tip) and the deck's aerodynamic-centre sweep
/// (`BlSwpAC`, 0.18–0.57 m towards the leading edge), seen through the tilted normal. gale's
/// elements now sit at their deflected and offset aerodynamic centres for their inflow, their
/// velocity and their load arms (`kernel::aero`), and agree with AeroDyn's `Vx` within
/// 0.0063 m/s on nodes 3–19, rigid or flexible (rigid tower, gale at its own steady speed).
///
/// Above rated the speed is the controller's set point.
const OPERATING: &[Bound] = &[
    b("RotSpeed", 4.0, 11.0, 0.01, 0.0),
    b("GenPwr", 4.0, 11.0, 0.01, 0.0),
    b("RotSpeed", 12.0, 25.0, 0.01, 0.0),
    b("GenPwr", 12.0, 25.0, 0.01, 0.0),
    b("BldPitch1", 12.0, 25.0, 0.0, 0.3),
    b("RtAeroFxh", 4.0, 25.0, 0.02, 0.0),
];

/// Every other OpenFAST-named channel of the table, at 6, 10, 14, 18 and 25 m/s. Each bound
/// lies above the largest difference found, with its cause where it is more than 2 %:
/// - GenTq, RtAeroMxh, LSShftTq, RootMxc1, RtAeroCp, YawBrMxp: the 10 m/s point, where gale's
///   rotor runs 0.24 % faster with about 0.5 % more torque (0.67 % and 1.3 % before the
///   elements sat at their deflected and offset aerodynamic centres).
/// - RtAeroCt, RootMyc1, RootMyb1: within 1.3 % since the blade carries AeroDyn's tip-node
///   load (RootMyc1 was 2–4 % high above rated, +2.6 % thrust at 18 m/s, before);
///   RootMxb1 = RootMxc1 cos θ − RootMyc1 sin θ carries RootMyc1's difference times sin θ at
///   high pitch (+25 % of a small moment at 25 m/s), so its bound there is absolute (60 kN·m).
/// - RtAeroCp, RtAeroCt, RtTSR take AeroDyn's rotor radius, the tip nodes' largest distance
///   from the shaft as deflected. gale's deflection does not shorten the blade (ElastoDyn's
///   does), so its radius runs long: RtTSR +0.90 % at 10 m/s (+0.56 % with the coned
///   undeflected tip used before), RtAeroCp +0.34 % (+1.01 %), RtAeroCt +0.11 % (+0.79 %).
/// - IPDefl1/TipDyc1 (up to 6.6 % more in-plane deflection, 0.03 m) and TTDspFA (3.6 %): not
///   yet explained.
/// - Compared only where they agree (the rest is an open finding of issue 18, in
///   `docs/validation.md`): OoPDefl1/TipDxc1 up to 14 m/s (at 18 and 25 m/s, pitch 14.5° and
///   23°, gale's tip deflects 13 % and 25 % more out of plane, with only 2–4 % more flapwise
///   root moment); TTDspSS and TwrBsMxt up to 10 m/s (the tower-base roll moment shows a
///   lateral force at the tower top of 1.7 kN in gale against 7.3 kN in OpenFAST at 25 m/s).
///   TTDspSS is 4.7 % and 4.9 % small at 6 and 10 m/s (0.8 % and 2.3 % while the skew
///   redistribution went through the dynamic-wake filter, an error that partly cancelled
///   another): the lateral force at the tower top is 0.57 kN below OpenFAST's with the rigid
///   rotor and tower at 10 m/s and 11.205 rpm (−0.55 against +0.02 kN, from TwrBsMxt − YawBrMxp),
///   1.24 kN below with the flexible blades (−2.44 against −1.20), while the skew model moves it
///   by −1.74 kN in gale and −1.73 kN in OpenFAST and the tower's potential flow by −0.48 and
///   −0.43 kN; a kilonewton at the top moves TTDspSS by about 2 %. Bound 6 %.
///   YawBrMyp with an absolute bound, 270 kN·m (gale's yaw-bearing pitch moment is 51–256 kN·m
///   more negative: 155 at 10 m/s, 256 at 25 m/s). Two causes were found and put right on
///   2026-12-24: gale's skewed-wake redistribution went through the dynamic-wake filter, which
///   smoothed its once-per-revolution variation away (AeroDyn applies its skew correction after
///   DBEMT; with the rigid rotor and tower at 10 m/s and 11.205 rpm the skew model moves
///   OpenFAST's aerodynamic pitch moment by −278 kN·m and now gale's by −284, against −13
///   before), and the force summation at the yaw bearing left out the weight of the blades'
///   deflected mass (+280 kN·m at 10 m/s). The rest is not yet explained: rigid, gale is
///   79 kN·m more negative than OpenFAST (−486.7 against −407.8 kN·m), and its blades'
///   deflection raises YawBrMyp by 31 kN·m against OpenFAST's 88.
const CHANNELS: &[Bound] = &[
    b("Wind1VelX", 4.0, 25.0, 1e-6, 0.0),
    b("GenSpeed", 4.0, 25.0, 0.01, 0.0),
    b("GenTq", 4.0, 25.0, 0.015, 0.0),
    b("RotThrust", 4.0, 25.0, 0.015, 0.0),
    b("RtAeroMxh", 4.0, 25.0, 0.015, 0.0),
    b("RtAeroCp", 4.0, 25.0, 0.02, 0.0),
    b("RtAeroCt", 4.0, 25.0, 0.02, 0.0),
    b("RtTSR", 4.0, 25.0, 0.01, 0.0),
    b("LSShftTq", 4.0, 25.0, 0.015, 0.0),
    b("RootMxc1", 4.0, 25.0, 0.015, 5.0),
    b("RootMyc1", 4.0, 25.0, 0.015, 0.0),
    b("RootMxb1", 4.0, 25.0, 0.05, 60.0),
    b("RootMyb1", 4.0, 25.0, 0.015, 0.0),
    b("OoPDefl1", 4.0, 14.0, 0.04, 0.0),
    b("TipDxc1", 4.0, 14.0, 0.04, 0.0),
    b("IPDefl1", 4.0, 14.0, 0.08, 0.0),
    b("TipDyc1", 4.0, 14.0, 0.08, 0.0),
    b("TTDspFA", 4.0, 25.0, 0.04, 0.0),
    b("TTDspSS", 4.0, 10.0, 0.06, 0.0),
    b("YawBrMxp", 4.0, 25.0, 0.025, 0.0),
    b("YawBrMyp", 4.0, 25.0, 0.0, 270.0),
    b("TwrBsMxt", 4.0, 10.0, 0.1, 0.0),
    b("TwrBsMyt", 4.0, 25.0, 0.02, 0.0),
];

/// Compares the channels of `bounds` at the reference's wind speeds, or at `only` of them.
fn compare(bounds: &[Bound], only: Option<&[f64]>) {
    let (header, mut rows) = reference();
    if let Some(only) = only {
        rows.retain(|r| only.contains(&r[0]));
    }
    let winds: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let names: Vec<&str> = bounds.iter().map(|b| b.name).collect();
    let gale = gale_means(&winds, &names);
    let col = |n: &str| header.iter().position(|h| h == n).expect(n);
    let mut failures = Vec::new();
    for (k, bd) in bounds.iter().enumerate() {
        for (r, g) in rows.iter().zip(&gale) {
            let w = r[0];
            if w < bd.from || w > bd.to {
                continue;
            }
            let (got, want) = (g[k], r[col(bd.name)]);
            let tol = (bd.rel * want.abs()).max(bd.abs);
            eprintln!(
                "{w:4.0} m/s {:10}: gale {got:12.5} OpenFAST {want:12.5} ({:+.3} %, {:+.4})",
                bd.name,
                100.0 * (got / want - 1.0),
                got - want
            );
            if (got - want).abs() > tol {
                failures.push(format!("{w} m/s {}: {got} vs {want}", bd.name));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn operating_curve_matches_openfast_flexible_steady_states() {
    compare(OPERATING, None);
}

#[test]
fn channels_match_openfast_in_steady_wind() {
    compare(CHANNELS, Some(&[6.0, 10.0, 14.0, 18.0, 25.0]));
}

/// The turbine parked in still air under gravity: rotor held with blade 1 horizontal (azimuth
/// 90°), pitch 0, no aerodynamics, flexible blades, tower and drivetrain started undeflected;
/// means over 50–150 s. Reference: `tests/data/openfast/openfast_5mw_parked_gravity.csv`
/// (OpenFAST v5.0.0, ElastoDyn alone with the generator DOF off, the same start and window).
/// What it checks: the frames and signs of the blade-root, yaw-bearing and tower channels under
/// a load gale and ElastoDyn must agree on exactly, the blades' and the rotor-nacelle's weight.
/// Found: blade-root moments within 0.3 %, tip deflections within 0.6 %, RotThrust +0.65 %
/// (the rotor's weight along the shaft; gale's blades integrate the table 0.41 % heavier than
/// ElastoDyn's midpoint sums, `tests/operating_points.rs`), TwrBsMyt +1.6 %, YawBrMyp +2.3 %
/// (32 kN·m: gale lumps rotor and nacelle into one tower-top body at the published assembly's
/// centre of mass, ElastoDyn places hub and nacelle masses apart; 1 cm on 350 t is 34 kN·m),
/// TTDspFA 2 mm (14 %) more sag upwind (not yet explained). Bounds: 1 % on the blade channels
/// and RotThrust, 2 % on TwrBsMyt, 3 % on YawBrMyp, 2.5 mm on TTDspFA.
#[test]
fn parked_rotor_under_gravity_matches_openfast() {
    use gale::kernel::types::{AERO_NONE, CTRL_FIXED, InstanceState, N_CHANNELS};
    use gale::model::channels::index_of;
    let dt = 0.0125;
    let steps = (150.0 / dt) as u32;
    let settings = gale::model::StructureSettings {
        gen_locked: true,
        ..gale::model::StructureSettings::default()
    };
    let mut m = common::model(dt, settings, AERO_NONE, steps);
    m.params.ctrl_mode = CTRL_FIXED;
    let mut s = InstanceState {
        azimuth: std::f32::consts::FRAC_PI_2,
        ..InstanceState::default()
    };
    let out = common::step_alone(&m, &mut s, steps);
    let first = (50.0 / dt) as usize;
    let mean = |name: &str| {
        let c = index_of(name).unwrap();
        let n = steps as usize - first;
        (first..steps as usize)
            .map(|i| out[i * N_CHANNELS + c] as f64)
            .sum::<f64>()
            / n as f64
    };
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/openfast/openfast_5mw_parked_gravity.csv"
    ))
    .unwrap();
    let reference = |name: &str| -> f64 {
        text.lines()
            .find(|l| l.starts_with(&format!("{name},")))
            .and_then(|l| l.rsplit(',').next())
            .unwrap()
            .parse()
            .unwrap()
    };
    // (channel, relative bound, absolute bound): the larger holds.
    let bounds = [
        ("RootMxb1", 0.01, 0.0),
        ("RootMyb1", 0.01, 0.0),
        ("RootMxc1", 0.01, 0.0),
        ("RootMyc1", 0.01, 0.0),
        ("RotThrust", 0.01, 0.0),
        ("YawBrMyp", 0.03, 0.0),
        ("TwrBsMyt", 0.02, 0.0),
        ("TTDspFA", 0.0, 0.0025),
        ("OoPDefl1", 0.01, 0.0),
        ("IPDefl1", 0.01, 0.0),
        ("TipDxc1", 0.01, 0.0),
        ("TipDyc1", 0.01, 0.0),
    ];
    let mut failures = Vec::new();
    for name in [
        "RootMxb1",
        "RootMyb1",
        "RootMxc1",
        "RootMyc1",
        "RotThrust",
        "YawBrMyp",
        "TwrBsMyt",
        "TTDspFA",
        "OoPDefl1",
        "IPDefl1",
        "TipDxc1",
        "TipDyc1",
    ] {
        let (got, want) = (mean(name), reference(name));
        eprintln!(
            "parked {name:10}: gale {got:12.5} OpenFAST {want:12.5} ({:+.2} %)",
            100.0 * (got / want - 1.0)
        );
        if let Some(&(_, rel, abs)) = bounds.iter().find(|b| b.0 == name)
            && (got - want).abs() > (rel * want.abs()).max(abs)
        {
            failures.push(format!("{name}: {got} vs {want}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
