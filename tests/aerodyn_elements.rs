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
//!    with shaft tilt and its skew correction on, gale solves the mean inflow once. The r-test
//!    deck has no drag in the induction (`AIDrag`, `TIDrag` False), and neither has the
//!    built-in turbine (`[rotor] axial_induction_drag`, `tangential_induction_drag`); with the
//!    drag in, gale's a' was 6–10 % low on every node (node 5: 0.071 against 0.086–0.091).
//!    Nodes 6–18 agree within 0.066° in φ, 0.0056 in a and 0.0002 in a'; node 5 within 0.12°,
//!    0.0026 and 0.0005.
//! 3. The end nodes (1 on the hub radius, 19 on the tip), where AeroDyn's loss factor is zero:
//!    AeroDyn gives them a = 1, a' = 0 and φ = 0 and the loads of α = −θ at the in-plane speed
//!    (its node output: `AxInd` 1, `TnInd` 0, `Phi` 0, with `Fn`, `Ft` nonzero), and so does gale
//!    (`EndNodeLoads::Aerodyn`); the out-of-plane force Fn cos θ − Ft sin θ is compared.
//! 4. The rotor: power and aerodynamic thrust of `aero::rotor_coefficients` at the same
//!    tip-speed ratio and pitch, for both UA settings. AeroDyn integrates its node loads by the
//!    trapezoidal rule, the tip node's load included: at 16 m/s and 11.9° that node's lift is
//!    negative (α = −12°) and takes 2.6 % off the thrust; at 0° pitch it adds about 1 %. Without
//!    the end nodes gale's thrust was −1.3 … +2.6 % from AeroDyn's; with them it was within
//!    0.24 %, and the power within 0.62 % (gale lower at every point). With the elements at
//!    their swept aerodynamic centres (the deck's `BlSwpAC`, which the driver's nodes carry too,
//!    test 5) the power is within 0.23 % and the thrust within 0.36 %. Bounds: 1 % in power,
//!    0.5 % in thrust.
//! 5. The sweep's kinematics on the rigid rotor of OpenFAST itself (ElastoDyn and AeroDyn at a
//!    fixed speed): each node's own velocity along its normal, AeroDyn's `STVx`.

mod common;

use gale::aero::rotor_coefficients;
use gale::kernel::bem::{BemRotor, ElementInflow, polar_row, solve_element};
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

/// gale's element at AeroDyn's blade node `node` (1-based): one element per node of the
/// 19-node blade file, the root and tip nodes included (`EndNodeLoads::Aerodyn`).
fn element(m: &ModelData, node: usize) -> gale::kernel::types::Element {
    assert_eq!(m.elements.len(), 19);
    m.elements[node - 1]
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
        if !(5..=19).contains(&node) && node != 1 {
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
        let sol = solve_element(&el, &m.polars, &BemRotor::of(p), &inflow);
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
        if node == 1 || node == 19 {
            // AeroDyn's out-of-plane force from its chord-normal and chord-tangential ones.
            let th = (col(&h, r, "Phi") - col(&h, r, "Alpha")).to_radians();
            let ref_fx = col(&h, r, "Fn") * th.cos() - col(&h, r, "Ft") * th.sin();
            let fx = sol.f_n as f64;
            eprintln!(
                "case {} end node {node:2}: a {a} a' {ap} phi {phi}, Fx {fx:.2} vs {ref_fx:.2} N/m",
                col(&h, r, "case")
            );
            if (ref_a, ref_ap, ref_phi) != (1.0, 0.0, 0.0)
                || (a, ap, phi) != (1.0, 0.0, 0.0)
                || (fx - ref_fx).abs() > 0.002 * ref_fx.abs().max(100.0)
            {
                failures.push(format!(
                    "case {} end node {node}: a {a} vs {ref_a}, a' {ap} vs {ref_ap}, phi {phi} vs {ref_phi}, Fx {fx} vs {ref_fx}",
                    col(&h, r, "case")
                ));
            }
            continue;
        }
        let (tol_phi, tol_a, tol_ap) = if node == 5 {
            (0.15, 0.005, 0.002)
        } else {
            (0.1, 0.008, 0.001)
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
        if dp.abs() > 0.01 || dt.abs() > 0.005 {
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

/// The deck's aerodynamic-centre sweep (`BlSwpAC`, 0.18–0.57 m towards the leading edge, the
/// built-in's `sweep_ac_m`) as AeroDyn's nodes see it on the rigid rotor. Reference: OpenFAST
/// v5.0.0 at 10 m/s and a fixed 11.204956 rpm, blade DOFs off, blade 1's node output `STVx`,
/// the node's own velocity along its normal (`openfast_5mw_flex_nodes_10mps.csv`, case
/// `rigid`). A node ahead of the pitch axis by o moves radially inward at Ω o, and the normal
/// of the blade coned upwind by β sees −Ω o sin β of that: the kinematics of gale's elements
/// at their offset centres (`kernel::aero`), with gale's element offsets `ac_x`, `ac_y`.
/// They agree to the printed 1e-5 m/s on every node (the values reach 0.029 m/s); bound 2e-5.
#[test]
fn sweep_moves_the_rigid_nodes_as_aerodyn_does() {
    let text = std::fs::read_to_string(format!("{DATA}openfast_5mw_flex_nodes_10mps.csv")).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let c = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let m = model(true);
    let omega = 11.204956f64 * std::f64::consts::PI / 30.0;
    let sb = (m.params.precone as f64).sin();
    let mut checked = 0;
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        let node: usize = f[c("node")].parse().unwrap();
        if f[c("case")] != "rigid" || node < 3 {
            continue;
        }
        let stvx: f64 = f[c("STVx")].parse().unwrap();
        let el = element(&m, node);
        // At zero pitch the in-plane offset is ac_y, along the motion.
        let expected = -omega * el.ac_y as f64 * sb;
        eprintln!("node {node:2}: AeroDyn STVx {stvx:+.5} m/s, gale {expected:+.5} m/s");
        assert!(
            (stvx - expected).abs() < 2e-5,
            "node {node}: {stvx} vs {expected}"
        );
        checked += 1;
    }
    assert_eq!(checked, 17);
}
