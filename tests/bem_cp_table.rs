//! Rotor power and thrust coefficients of the BEM against an independent reference.
//!
//! Reference: ROSCO's rotor-performance table for the NREL 5-MW, `Cp_Ct_Cq.NREL5MW.txt`
//! (NREL/ROSCO, Examples/Test_Cases/NREL-5MW, written by the ROSCO toolbox with CCBlade from
//! the same blade and polars, with the turbine's precone and shaft tilt). Values copied below
//! as (tip-speed ratio, pitch deg, Cp, Ct).
//!
//! Differences and tolerances: gale's map now has the reference's geometry (precone 2.5°
//! upwind, shaft tilt 5°, loads averaged over azimuth). Over the whole table within TSR 4–12
//! and pitch 0–25° where Cp > 0.2 (147 points, `gale aeromap --compare
//! Cp_Ct_Cq.NREL5MW.txt --tsr 4:12:0.5 --pitch 0:25:1`): mean |ΔCp| 0.0042, largest +0.0128
//! (TSR 7.5, pitch 0, at the peak); mean |ΔCt| 0.0067, largest −0.0287 (TSR 12, pitch 0, deep
//! in the high-induction region where the empirical Buhl correction carries the thrust). Before
//! precone and tilt entered the map the same comparison gave 0.0059 / 0.0183 on Cp and
//! 0.0049 / 0.0229 on Ct: the geometry brings Cp closer and takes Ct 0.006 further down at
//! high TSR. Tolerances, set before and kept: |ΔCp| ≤ 0.025 and |ΔCt| ≤ 0.03 at the points
//! below, where the largest are now 0.0128 and 0.0287. CCBlade's loads take the static polars,
//! so the comparison does too (`gale aeromap --static-polars`): gale's default loads take the
//! Beddoes–Leishman equilibrium of AeroDyn's UA_Mod 3 (`tests/aerodyn_elements.rs`).

mod common;

use gale::aero::rotor_coefficients;

const ROSCO: [(f64, f64, f64, f64); 10] = [
    (4.0, 0.0, 0.212709, 0.36252),
    (6.0, 0.0, 0.434596, 0.649128),
    (7.5, 0.0, 0.465861, 0.778188),
    (9.0, 0.0, 0.452807, 0.866582),
    (12.0, 0.0, 0.368316, 1.001379),
    (7.5, 5.0, 0.367325, 0.484132),
    (10.0, 5.0, 0.315806, 0.452996),
    (6.0, 10.0, 0.1937, 0.231775),
    (5.0, 15.0, 0.071726, 0.090382),
    (4.0, 20.0, 0.025448, 0.038061),
];

/// The model with static polars on the loads, as CCBlade computes them.
fn static_model() -> gale::model::ModelData {
    let mut s = gale::model::StepSettings::default();
    s.aero.flags &= !gale::kernel::types::AERO_UA_EQUILIBRIUM;
    gale::model::build(&gale::turbine::Turbine::nrel5mw(), &s).unwrap()
}

#[test]
fn cp_ct_match_rosco_table() {
    let m = static_model();
    let mut failures = Vec::new();
    for (tsr, pitch, cp, ct) in ROSCO {
        // The table is for 11.4 m/s; the coefficients of a rigid rotor without Reynolds
        // effects do not depend on the wind speed.
        let c = rotor_coefficients(&m, tsr, pitch.to_radians(), 11.4);
        eprintln!(
            "TSR {tsr:4.1} pitch {pitch:4.1}: Cp {:.4} vs {cp:.4} ({:+.4}), Ct {:.4} vs {ct:.4} ({:+.4})",
            c.cp,
            c.cp - cp,
            c.ct,
            c.ct - ct
        );
        if (c.cp - cp).abs() > 0.025 || (c.ct - ct).abs() > 0.03 {
            failures.push(format!(
                "TSR {tsr} pitch {pitch}: Cp {} vs {cp}, Ct {} vs {ct}",
                c.cp, c.ct
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// With static polars the coefficients must not depend on wind speed (a check that speeds
/// and forces are scaled consistently). The Beddoes–Leishman equilibrium's Prandtl–Glauert
/// factor makes them depend on the Mach number, as AeroDyn's do.
#[test]
fn coefficients_do_not_depend_on_wind_speed() {
    let m = static_model();
    let a = rotor_coefficients(&m, 7.5, 0.0, 6.0);
    let b = rotor_coefficients(&m, 7.5, 0.0, 18.0);
    assert!(
        (a.cp - b.cp).abs() < 1e-4 && (a.ct - b.ct).abs() < 1e-4,
        "{a:?} {b:?}"
    );
}

/// `gale aeromap` writes the map in the documented columns, with the values of
/// `rotor_coefficients` (to the 6 decimals written), pitch-major.
#[test]
fn aeromap_command() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gale"))
        .args(["aeromap", "--tsr", "4:12:4", "--pitch", "0:10:5"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("tsr,pitch_deg,cp,ct,cq"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 9);
    let m = common::nrel5mw_model();
    for r in &rows {
        let c = rotor_coefficients(&m, r[0], r[1].to_radians(), 11.4);
        assert!(
            (r[2] - c.cp).abs() < 1e-6 && (r[3] - c.ct).abs() < 1e-6 && (r[4] - c.cq).abs() < 1e-6,
            "{r:?}"
        );
    }
    assert_eq!((rows[0][0], rows[0][1], rows[3][1]), (4.0, 0.0, 5.0));
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_gale"))
        .args(["aeromap", "--tsr", "12:4:1"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--tsr"));
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_gale"))
        .args(["aeromap", "--tsr", "4:12:4", "--shear", "1.5"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--shear"));
    // `--shear A` is `rotor_coefficients_sheared` with A; 0.2 changes the map.
    let sheared = std::process::Command::new(env!("CARGO_BIN_EXE_gale"))
        .args([
            "aeromap", "--tsr", "8:8:1", "--pitch", "0:0:1", "--shear", "0.2",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8(sheared.stdout).unwrap();
    let r: Vec<f64> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    let c = gale::aero::rotor_coefficients_sheared(&m, 8.0, 0.0, 11.4, 0.2);
    assert!(
        (r[2] - c.cp).abs() < 1e-6 && (r[3] - c.ct).abs() < 1e-6,
        "{r:?} {c:?}"
    );
    assert!((c.cp - rotor_coefficients(&m, 8.0, 0.0, 11.4).cp).abs() > 1e-3);
}
