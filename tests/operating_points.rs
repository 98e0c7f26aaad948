//! Steady operating points of the controlled rigid rotor against OpenFAST.
//!
//! Reference: OpenFAST steady states of the land-based NREL 5-MW with a rigid structure and
//! the baseline (DISCON) controller, `NREL5MW_Oper_Onshore_Rigid_Discon.csv` (ebranlard/welib,
//! data/NREL5MW, commit 6c8f155c1b7f4fb3fb7da6273f3b9509f177995e). Values copied below:
//! wind speed, RotSpeed (rpm), BldPitch (deg), GenPower (kW), RtAeroFxh (kN, aerodynamic
//! thrust; the file's RotThrust adds the rotor weight along the tilted shaft, 93.5 kN).
//!
//! Why they differ, and the tolerances: gale now has OpenFAST's tilt (5°), precone (2.5°) and
//! tower shadow, and runs in uniform wind as the r-test steady inflow files do (PLExp = 0); it
//! has no aerodynamic-centre offsets and its BEM differs in detail (its Cp is up to 0.013
//! above ROSCO's at pitch 0, `tests/bem_cp_table.rs`). Below rated the torque law turns a Cp
//! excess into speed (Ω ∝ Cp^(1/3) on the K·ω² law) and power; at 6 m/s the rotor is in region
//! 1½, whose steep torque line amplifies it further. Tolerances below rated: rotor speed 2.5 %,
//! power 10 %, thrust 8 %. Above rated, speed and power are regulated (0.5 %) and pitch
//! absorbs the Cp excess: within 1°. Measured (this test's output): speed +0.24..+1.59 %,
//! power +3.2..+5.9 %, thrust +1.1..+4.5 %, pitch +0.29..+0.36° (before tilt, precone and the
//! tower entered: speed +0.4..+2.2 %, power +4.9..+7.8 %, thrust +0.7..+5.9 %, pitch
//! +0.42..+0.49°).

mod common;

/// (wind m/s, RotSpeed rpm, BldPitch deg, GenPower kW, RtAeroFxh kN) from the file above.
const OPENFAST: [(f64, f64, f64, f64, f64); 5] = [
    (6.0, 7.8777, 0.0, 686.505, 221.0298),
    (8.0, 8.9983, 0.0, 1681.2708, 361.2011),
    (11.0, 11.8609, 0.0, 4413.6597, 669.6163),
    (15.0, 12.1, 9.9572, 5000.0019, 416.2098),
    (20.0, 12.1, 17.0944, 5000.0142, 310.4598),
];

/// RotThrust − RtAeroFxh in the same file (kN): 93.498 on average over its 93 wind speeds
/// (2–25 m/s, standard deviation 0.014), the rotor's weight along the shaft tilted 5°: a rotor
/// of 109,390 kg, which is ElastoDyn's 56,780 kg hub (HubMass) and three blades of 17,536.6 kg
/// (the r-test blade table's mass density sampled at the midpoints of ElastoDyn's 17 blade
/// nodes, times AdjBlMs 1.04536; computed from `../shared/nrel5mw/5MW_Baseline/
/// NRELOffshrBsline5MW_Blade.dat`). gale integrates its blade table (the same densities
/// times AdjBlMs) by the trapezoid rule to 17,608.8 kg per blade (`Params::blade_mass`), a
/// rotor of 109,606.5 kg: +0.20 %. Tolerance 0.5 %.
const OPENFAST_WEIGHT_ALONG_SHAFT: f64 = 93.498;

#[test]
fn steady_states_match_openfast_rigid() {
    let prep = common::prepared(
        r#"
name = "operating points"
wind_speeds = [6.0, 8.0, 11.0, 15.0, 20.0]
duration_s = 10.0
transient_s = 60.0
dt_s = 0.0125
decimation = 4
[aero]
shear = "none"
[model]
tower = "rigid"
drivetrain = "rigid"
blades = "rigid"
"#,
    );
    let out = common::run_cpu(&prep, false);
    let ch = |name: &str| gale::model::channels::index_of(name).expect("channel");
    let mut failures = Vec::new();
    for (r, &(ws, rpm, pitch, power, thrust)) in out.results.iter().zip(OPENFAST.iter()) {
        assert_eq!(r.case.wind_speed, ws);
        let mean = |name: &str| r.channels[ch(name)].stats.mean();
        let above = ws > 11.4;
        let checks = [
            (
                "RotSpeed",
                mean("RotSpeed"),
                rpm,
                if above { 0.005 } else { 0.025 },
            ),
            (
                "GenPwr",
                mean("GenPwr"),
                power,
                if above { 0.005 } else { 0.10 },
            ),
            ("RtAeroFxh", mean("RtAeroFxh") * 1e-3, thrust, 0.08),
        ];
        for (name, got, want, tol) in checks {
            let rel = (got - want) / want;
            eprintln!(
                "{ws:5.1} m/s {name:10} gale {got:10.3}  OpenFAST {want:10.3}  {:+.2} %",
                100.0 * rel
            );
            if rel.abs() > tol {
                failures.push(format!(
                    "{ws} m/s {name}: {got} vs {want} ({:+.2} %, tolerance {} %)",
                    100.0 * rel,
                    100.0 * tol
                ));
            }
        }
        let got = mean("BldPitch1");
        eprintln!(
            "{ws:5.1} m/s BldPitch1  gale {got:10.3}  OpenFAST {pitch:10.3}  {:+.2} deg",
            got - pitch
        );
        if (got - pitch).abs() > 1.0 {
            failures.push(format!("{ws} m/s BldPitch1: {got} vs {pitch} deg"));
        }
        // RotThrust carries the rotor's weight along the tilted shaft, as ElastoDyn's does.
        let weight = mean("RotThrust") - mean("RtAeroFxh") * 1e-3;
        let rel = (weight - OPENFAST_WEIGHT_ALONG_SHAFT) / OPENFAST_WEIGHT_ALONG_SHAFT;
        eprintln!(
            "{ws:5.1} m/s RotThrust-RtAeroFxh gale {weight:8.3}  OpenFAST {OPENFAST_WEIGHT_ALONG_SHAFT:8.3}  {:+.2} %",
            100.0 * rel
        );
        if rel.abs() > 0.005 {
            failures.push(format!(
                "{ws} m/s RotThrust - RtAeroFxh: {weight} vs {OPENFAST_WEIGHT_ALONG_SHAFT} kN"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The flexible turbine (modal tower, torsional drivetrain, modal blades) in steady
/// uniform wind, through `gale steady`'s spec. Reference: the flexible NREL 5-MW steady states
/// quoted in issue 7 from OpenFAST steady-state tables: about 8.97 rpm, 0° and 1.66 MW at
/// 8 m/s; 12.1 rpm, 23.0° and 5 MW at 25 m/s. Tolerances as for the rigid comparison above
/// (speed 2.5 % below rated and 0.5 % above, power 10 % below rated and 0.5 % above, pitch 1°):
/// the same BEM and controller carry the same differences.
#[test]
fn flexible_operating_curve_matches_published_steady_states() {
    let prep = common::prepared(
        r#"
name = "steady"
wind_speeds = [8.0, 25.0]
duration_s = 20.0
transient_s = 90.0
dt_s = 0.0125
decimation = 4
[aero]
shear = "none"
"#,
    );
    let out = common::run_cpu(&prep, false);
    let ch = |name: &str| gale::model::channels::index_of(name).expect("channel");
    let reference = [(8.0, 8.97, 0.0, 1660.0), (25.0, 12.1, 23.0, 5000.0)];
    for (r, &(ws, rpm, pitch, power)) in out.results.iter().zip(reference.iter()) {
        let mean = |name: &str| r.channels[ch(name)].stats.mean();
        let (tol_speed, tol_power) = if ws > 11.4 {
            (0.005, 0.005)
        } else {
            (0.025, 0.10)
        };
        let (s, p, k) = (mean("RotSpeed"), mean("GenPwr"), mean("BldPitch1"));
        eprintln!(
            "{ws} m/s: {s:.3} rpm ({:+.2} %), {p:.1} kW ({:+.2} %), pitch {k:.2} deg ({:+.2}), TTDspFA {:.3} m, OoPDefl1 {:.3} m, IPDefl1 {:.3} m",
            100.0 * (s / rpm - 1.0),
            100.0 * (p / power - 1.0),
            k - pitch,
            mean("TTDspFA"),
            mean("OoPDefl1"),
            mean("IPDefl1")
        );
        assert!((s / rpm - 1.0).abs() < tol_speed, "{ws} m/s speed {s}");
        assert!((p / power - 1.0).abs() < tol_power, "{ws} m/s power {p}");
        assert!((k - pitch).abs() < 1.0, "{ws} m/s pitch {k}");
    }
}
