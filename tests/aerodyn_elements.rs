//! gale's rotor against OpenFAST's AeroDyn, element by element and then as a whole.
//!
//! Reference: the outputs of OpenFAST v5.0.0's AeroDyn driver for the NREL 5-MW rigid rotor
//! in steady uniform wind, kept with their inputs and provenance in `tests/data/openfast/`
//! (README there): six operating points (wind, rotor speed, pitch), blade 1's node outputs
//! and the rotor channels, each the mean over the last 10 s of a 60 s run; once with the
//! r-test deck's unsteady aerodynamics (UA_Mod 3, Beddoes–Leishman after Minnema/Pierce)
//! and once with quasi-steady polars (UA_Mod 0).
//!
//! What is compared, and why the tolerances are what they are:
//!
//! 1. Lift and drag at AeroDyn's own angle of attack and relative speed, node by node: the
//!    static polar (UA_Mod 0) and the Beddoes–Leishman equilibrium (UA_Mod 3,
//!    `kernel::unsteady::ua_equilibrium`). The polars are the same tables linearly
//!    interpolated. AeroDyn's values are means over several revolutions, and with the 5°
//!    shaft tilt the angle of attack swings over each one, so where the polar is curved the
//!    mean of C_l lies off C_l at the mean angle; that is the largest difference with UA_Mod 0
//!    (0.0036 in C_l on nodes 8–18, 0.0085 on the DU 35 nodes 6–7 and 0.014 on the DU 40
//!    node 5, whose angle of attack is 9–15°, near stall). With UA_Mod 3 the differences are
//!    0.0027 in C_l and 0.0005 in C_d on nodes 8–18; on the DU 35 nodes 6–7 up to 0.012 in
//!    C_l and 0.0028 in C_d (AeroDyn's drag there lies above the equilibrium formula, whose
//!    drag is Cd0 where the chordwise separation function saturates: not yet explained); on
//!    node 5 up to 0.042 in C_l, where AeroDyn's lagged normal force passes the airfoil's
//!    `Cn1` (1.35) at the higher-pitch points and adds the vortex lift that gale does not
//!    model. The bounds below are per group of nodes, each above the largest found.
//! 2. The element's BEM solution from AeroDyn's undisturbed inflow at the node (`Vx`, `Vy`):
//!    inflow angle and axial and tangential induction. AeroDyn averages over the revolution
//!    with shaft tilt and its skew correction on, gale solves the mean inflow once. Nodes
//!    6–18 agree within 0.062° in φ, 0.0056 in a and 0.0016 in a'; node 5 within 0.11°,
//!    0.011 and 0.017 (gale's a' there is 0.071 against AeroDyn's 0.086–0.091 at the five
//!    faster points: not yet explained).
//! 3. The rotor: power and aerodynamic thrust of `aero::rotor_coefficients` at the same
//!    tip-speed ratio and pitch, within 1 % of AeroDyn in power and 1.5 % in thrust below
//!    rated and 2.5 % above (at 16 m/s and 11.9° the thrust is a small difference of large
//!    opposite element loads), for both UA settings.

mod common;

use gale::aero::rotor_coefficients;
use gale::kernel::bem::{ElementInflow, polar_row, solve_element};
use gale::kernel::types::{AERO_UA_EQUILIBRIUM, NO_HINT};
use gale::kernel::unsteady::ua_equilibrium;
use gale::model::{ModelData, StepSettings, build};
use gale::turbine::Turbine;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/openfast/");

/// A CSV of the reference folder.
fn table(name: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    common::csv_table(&format!("{DATA}{name}"))
}

/// Column `name` of row `r`.
fn col(header: &[String], r: &[f64], name: &str) -> f64 {
    r[header.iter().position(|h| h == name).unwrap()]
}

/// The built-in NREL 5-MW with or without the Beddoes–Leishman equilibrium on the loads.
fn model(ua: bool) -> ModelData {
    let mut s = StepSettings::default();
    if !ua {
        s.aero.flags &= !AERO_UA_EQUILIBRIUM;
    }
    build(&Turbine::nrel5mw(), &s).unwrap()
}

/// gale's element at AeroDyn's blade node `node` (1-based): gale drops the root and tip nodes
/// of the 19-node blade file, whose integration weights carry no load.
fn element(m: &ModelData, node: usize) -> gale::kernel::types::Element {
    assert_eq!(m.elements.len(), 17);
    m.elements[node - 2]
}

/// Pitch (deg) of operating point `case` (1-based) from the rotor table.
fn pitch_of(case: f64) -> f64 {
    let (h, rows) = table("aerodyn_5mw_rotor.csv");
    let r = rows.iter().find(|r| col(&h, r, "case") == case).unwrap();
    col(&h, r, "pitch_deg")
}

fn check_lift_and_drag(file: &str, ua: bool) -> Vec<String> {
    let m = model(true);
    let (h, rows) = table(file);
    let mut failures = Vec::new();
    for r in &rows {
        let node = col(&h, r, "node") as usize;
        if !(5..=18).contains(&node) {
            continue; // cylinders (no lift) and the tip node (zero load)
        }
        let el = element(&m, node);
        let alpha = col(&h, r, "Alpha").to_radians() as f32;
        let row = polar_row(&m.polars, el.polar_start, el.polar_len, alpha);
        let [cl, cd] = if ua {
            ua_equilibrium(&m.params, &el, &row, col(&h, r, "Vrel") as f32)
        } else {
            [row.cl, row.cd]
        };
        let (ref_cl, ref_cd) = (col(&h, r, "Cl"), col(&h, r, "Cd"));
        let (tol_cl, tol_cd) = match (ua, node) {
            (false, 5) => (0.02, 0.008),
            (false, 6..=7) => (0.012, 0.002),
            (false, _) => (0.005, 1e-4),
            (true, 5) => (0.05, 0.012),
            (true, 6..=7) => (0.015, 0.004),
            (true, _) => (0.005, 6e-4),
        };
        let (dcl, dcd) = (cl as f64 - ref_cl, cd as f64 - ref_cd);
        eprintln!(
            "{file} case {} node {node:2}: alpha {:7.3} Cl {cl:.4} vs {ref_cl:.4} ({dcl:+.4}), Cd {cd:.5} vs {ref_cd:.5} ({dcd:+.5})",
            col(&h, r, "case"),
            col(&h, r, "Alpha"),
        );
        if dcl.abs() > tol_cl || dcd.abs() > tol_cd {
            failures.push(format!(
                "case {} node {node}: Cl {cl} vs {ref_cl}, Cd {cd} vs {ref_cd}",
                col(&h, r, "case")
            ));
        }
    }
    failures
}

#[test]
fn static_lift_and_drag_match_aerodyn_without_ua() {
    let f = check_lift_and_drag("aerodyn_5mw_blade1_nodes_ua0.csv", false);
    assert!(f.is_empty(), "{}", f.join("\n"));
}

#[test]
fn equilibrium_lift_and_drag_match_aerodyn_ua_mod_3() {
    let f = check_lift_and_drag("aerodyn_5mw_blade1_nodes.csv", true);
    assert!(f.is_empty(), "{}", f.join("\n"));
}

/// The BEM solution of each element from AeroDyn's undisturbed inflow at the node.
#[test]
fn element_inflow_and_induction_match_aerodyn() {
    let m = model(false);
    let p = &m.params;
    let (h, rows) = table("aerodyn_5mw_blade1_nodes_ua0.csv");
    let mut failures = Vec::new();
    for r in &rows {
        let node = col(&h, r, "node") as usize;
        if !(5..=18).contains(&node) {
            continue;
        }
        let el = element(&m, node);
        let theta = el.twist + pitch_of(col(&h, r, "case")).to_radians() as f32;
        let inflow = ElementInflow {
            vx: col(&h, r, "Vx") as f32,
            vy: col(&h, r, "Vy") as f32,
            theta,
            hint: NO_HINT,
        };
        let sol = solve_element(
            &el,
            &m.polars,
            0.5 * p.n_blades as f32,
            p.r_tip,
            p.r_hub,
            p.rho,
            &inflow,
        );
        let phi = (sol.phi as f64).to_degrees();
        let (ref_phi, ref_a, ref_ap) =
            (col(&h, r, "Phi"), col(&h, r, "AxInd"), col(&h, r, "TnInd"));
        let (a, ap) = (sol.ind.a as f64, sol.ind.ap as f64);
        eprintln!(
            "case {} node {node:2}: phi {phi:7.3} vs {ref_phi:7.3} ({:+.3}), a {a:.4} vs {ref_a:.4} ({:+.4}), a' {ap:.4} vs {ref_ap:.4} ({:+.4})",
            col(&h, r, "case"),
            phi - ref_phi,
            a - ref_a,
            ap - ref_ap
        );
        let (tol_phi, tol_a, tol_ap) = if node == 5 {
            (0.15, 0.015, 0.02)
        } else {
            (0.1, 0.008, 0.003)
        };
        if (phi - ref_phi).abs() > tol_phi
            || (a - ref_a).abs() > tol_a
            || (ap - ref_ap).abs() > tol_ap
        {
            failures.push(format!(
                "case {} node {node}: phi {phi} vs {ref_phi}, a {a} vs {ref_a}, a' {ap} vs {ref_ap}",
                col(&h, r, "case")
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

fn check_rotor(ua: bool) -> Vec<String> {
    let m = model(ua);
    let (h, rows) = table("aerodyn_5mw_rotor.csv");
    let (h0, rows0) = table("aerodyn_5mw_rotor_ua0.csv");
    let r_tip = m.params.r_tip as f64;
    let rho = m.params.rho as f64;
    let mut failures = Vec::new();
    for (r, r0) in rows.iter().zip(&rows0) {
        let wind = col(&h, r, "wind_speed");
        let omega = col(&h, r, "rot_speed_rpm") * std::f64::consts::PI / 30.0;
        let pitch = col(&h, r, "pitch_deg");
        let c = rotor_coefficients(&m, omega * r_tip / wind, pitch.to_radians(), wind);
        let q = 0.5 * rho * std::f64::consts::PI * r_tip * r_tip * wind * wind;
        let (power, thrust) = (c.cp * q * wind / 1e3, c.ct * q / 1e3);
        let (ref_p, ref_t) = if ua {
            (col(&h, r, "RtAeroPwr") / 1e3, col(&h, r, "RtAeroFxh") / 1e3)
        } else {
            (
                col(&h0, r0, "RtAeroPwr") / 1e3,
                col(&h0, r0, "RtAeroFxh") / 1e3,
            )
        };
        let (dp, dt) = (power / ref_p - 1.0, thrust / ref_t - 1.0);
        eprintln!(
            "UA {ua}: {wind} m/s, {:.3} rpm, {pitch} deg: power {power:.1} vs {ref_p:.1} kW ({:+.2} %), thrust {thrust:.1} vs {ref_t:.1} kN ({:+.2} %)",
            col(&h, r, "rot_speed_rpm"),
            100.0 * dp,
            100.0 * dt
        );
        let tol_t = if pitch > 5.0 { 0.025 } else { 0.015 };
        if dp.abs() > 0.01 || dt.abs() > tol_t {
            failures.push(format!(
                "{wind} m/s: power {power} vs {ref_p} kW, thrust {thrust} vs {ref_t} kN"
            ));
        }
    }
    failures
}

#[test]
fn rotor_matches_aerodyn_with_ua_mod_3() {
    let f = check_rotor(true);
    assert!(f.is_empty(), "{}", f.join("\n"));
}

#[test]
fn rotor_matches_aerodyn_without_ua() {
    let f = check_rotor(false);
    assert!(f.is_empty(), "{}", f.join("\n"));
}
