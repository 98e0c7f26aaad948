//! The built-in NREL 2.8-127 (`turbine = "nrel2p8"`, gale's import of the model in
//! `../shared/nrel2p8/`; `ensembles/turbines/nrel2p8/README.md`) against two independent
//! references:
//!
//! - its rotor-performance table `NREL-2p8-127_Cp_Ct_Cq.txt` (ROSCO 2.10.6 release, written by
//!   the ROSCO toolbox with CCBlade in July 2021; points copied below as tip-speed ratio, pitch
//!   in deg, Cp, Ct), and CCBlade run here on the model's files as the toolbox sets it up
//!   (`tests/data/nrel2p8/ccblade_2p8_cp.csv`);
//! - the pyBModes modal code (PyPI `pybmodes` 1.19.1, `Tower.from_elastodyn` and
//!   `RotatingBlade.from_elastodyn` on the model's ElastoDyn files with RotSpeed 0), whose
//!   frequencies are copied below.

mod common;

use gale::aero::{rotor_coefficients, rotor_coefficients_sheared};
use gale::structure::report::modes;
use gale::turbine::{TowerTopSpec, Turbine};

/// The built-in with its blade straightened (`Turbine::straighten_blade`), as the ROSCO
/// toolbox hands the blade to CCBlade and as `gale import --ignore-prebend` makes it.
fn straight_nrel2p8() -> Turbine {
    let mut t = Turbine::nrel2p8();
    let bent: f64 = t.elements.iter().map(|e| e.dspan).sum();
    t.straighten_blade();
    // The straight blade's weights cover its length; the bent one's the longer curved line.
    let length = t.rotor.tip_radius_m - t.rotor.hub_radius_m;
    let straight: f64 = t.elements.iter().map(|e| e.dspan).sum();
    assert!(
        (straight - length).abs() < 1e-9 && bent > length + 0.01,
        "{straight} {bent}"
    );
    t
}

/// Model settings with the static polars (no Beddoes–Leishman equilibrium), as CCBlade and
/// AeroDyn with UA_Mod 0 compute.
fn static_polars() -> gale::model::StepSettings {
    let mut s = gale::model::StepSettings::default();
    s.aero.flags &= !gale::kernel::types::AERO_UA_EQUILIBRIUM;
    s
}

const CCBLADE: [(f64, f64, f64, f64); 12] = [
    (4.414, 5.862, 0.209785, 0.280948),
    (5.103, 2.241, 0.250893, 0.364797),
    (6.138, -1.379, 0.309857, 0.515668),
    (6.483, 4.655, 0.386195, 0.512271),
    (7.517, 3.448, 0.439783, 0.624772),
    (8.207, -1.379, 0.446887, 0.873286),
    (8.552, 5.862, 0.384974, 0.529975),
    (9.241, 2.241, 0.472160, 0.785703),
    (9.931, -0.1724, 0.416653, 0.956073),
    (10.28, 8.276, 0.221274, 0.327617),
    (10.97, 5.862, 0.361007, 0.553361),
    (6.828, 10.69, 0.212716, 0.265249),
];

/// Cp and Ct against CCBlade's, with static polars (as CCBlade computes) and the blade
/// straightened (the model's prebend, up to 2.5 m, which the ROSCO toolbox does not hand to
/// CCBlade, dropped). Over the whole table at TSR 4–11 and pitch
/// −2° to 15° (`python3 tests/data/nrel2p8/compare_cp_table.py TABLE S/turbine.toml 0.3`, S a `gale import --ignore-prebend` of the model): the 129 points with Cp > 0.3
/// have Cp within 1.6 % and Ct within 1.1 %; the 65 more with 0.2 < Cp ≤ 0.3 (high pitch or
/// high TSR) have Cp within 3.8 %, so the 3 % holds only where Cp > 0.3. Bounds: 3 % on
/// Cp and Ct where the reference Cp > 0.3, 4 % below (set from that survey, not tighter than
/// it). At these points the largest were 1.3 % (Cp > 0.3) and 3.0 % (Cp at TSR 10.28, pitch
/// 8.3°, Cp 0.22) when this test was written. The table's own CCBlade, run here on the shipped
/// files, misses it by as much (`cp_ct_match_ccblade_run_like_the_rosco_toolbox`), and gale
/// is within 1.7 % of that run.
#[test]
fn cp_ct_match_the_ccblade_table() {
    let s = static_polars();
    let mut t = straight_nrel2p8();
    t.rotor.end_node_loads = gale::turbine::EndNodeLoads::Zero;
    let m = gale::model::build(&t, &s).unwrap();
    let mut worst = (0.0f64, 0.0f64);
    for (tsr, pitch, cp, ct) in CCBLADE {
        let c = rotor_coefficients(&m, tsr, pitch.to_radians(), 10.68);
        let (dcp, dct) = (c.cp / cp - 1.0, c.ct / ct - 1.0);
        eprintln!(
            "TSR {tsr:6.3} pitch {pitch:7.3}: Cp {:.4} vs {cp:.4} ({:+.2} %), Ct {:.4} vs {ct:.4} ({:+.2} %)",
            c.cp,
            100.0 * dcp,
            c.ct,
            100.0 * dct
        );
        let bound = if cp > 0.3 { 0.03 } else { 0.04 };
        assert!(
            dcp.abs() <= bound && dct.abs() <= bound,
            "TSR {tsr} pitch {pitch}: ΔCp {dcp:+.4}, ΔCt {dct:+.4} beyond {bound}"
        );
        worst = (worst.0.max(dcp.abs()), worst.1.max(dct.abs()));
    }
    eprintln!("largest |ΔCp| {:.4}, |ΔCt| {:.4}", worst.0, worst.1);
}

/// Cp and Ct against CCBlade run on the model's own files, set up as the ROSCO toolbox sets it
/// up for its tables (`tests/data/nrel2p8/ccblade_2p8_cp.csv`, made by `make_ccblade_cp.py`
/// there with wisdem 4.2.9's CCBlade: the blade straightened in both, static polars, 8 sectors, the tilt
/// and precone, 10.68 m/s), in the toolbox's power-law shear 0.2 and in uniform wind. Every point
/// of the table's grid with TSR 4–11, pitch −2° to 15° and CCBlade Cp > 0.2: Cp and Ct within
/// issue 20's 3 %, and the mean |ΔCp| within 1 %. When written: 192 points sheared and 195
/// uniform; Cp within −1.58 % and −1.68 % (TSR 10.97, pitch −0.17°), mean 0.44 % and 0.49 %;
/// Ct within 0.81 % and 0.86 %. The shipped table is not this run: CCBlade reproduces it within
/// 2.8 % in uniform wind and 5.9 % in the shear (TSR 6.83, pitch −1.38°: table 0.4177, CCBlade
/// 0.3930 sheared, 0.4204 uniform), so the table was made from other inputs than the ones
/// shipped with it; see `cp_ct_match_the_ccblade_table` for gale against the table itself.
#[test]
fn cp_ct_match_ccblade_run_like_the_rosco_toolbox() {
    let (h, rows) = common::csv_table(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/nrel2p8/ccblade_2p8_cp.csv"
    ));
    let c = |name: &str| h.iter().position(|x| x == name).unwrap();
    let s = static_polars();
    let mut t = straight_nrel2p8();
    t.rotor.end_node_loads = gale::turbine::EndNodeLoads::Zero;
    let m = gale::model::build(&t, &s).unwrap();
    for shear in [0.2, 0.0] {
        let (mut n, mut sum, mut worst_cp, mut worst_ct) = (0usize, 0.0f64, 0.0f64, 0.0f64);
        for r in rows
            .iter()
            .filter(|r| r[c("shear")] == shear && r[c("cp")] > 0.2)
        {
            let (tsr, pitch, cp, ct) = (r[c("tsr")], r[c("pitch_deg")], r[c("cp")], r[c("ct")]);
            let g = rotor_coefficients_sheared(&m, tsr, pitch.to_radians(), 10.68, shear);
            let (dcp, dct) = (g.cp / cp - 1.0, g.ct / ct - 1.0);
            assert!(
                dcp.abs() <= 0.03 && dct.abs() <= 0.03,
                "shear {shear}, TSR {tsr} pitch {pitch}: Cp {:.4} vs CCBlade {cp:.4}, Ct {:.4} vs {ct:.4}",
                g.cp,
                g.ct
            );
            n += 1;
            sum += dcp.abs();
            worst_cp = worst_cp.max(dcp.abs());
            worst_ct = worst_ct.max(dct.abs());
        }
        eprintln!(
            "shear {shear}: {n} points, |ΔCp| mean {:.2} % largest {:.2} %, |ΔCt| largest {:.2} %",
            100.0 * sum / n as f64,
            100.0 * worst_cp,
            100.0 * worst_ct
        );
        assert!(n > 150, "shear {shear}: only {n} points");
        assert!(
            sum / (n as f64) < 0.01,
            "shear {shear}: mean |ΔCp| {}",
            sum / n as f64
        );
    }
}

/// AeroDyn's power and thrust coefficients of a `aerodyn_2p8_cp.csv` row referred to π R_tip²,
/// gale's area: AeroDyn refers them to its RtArea, π times the square of the largest node
/// distance from the shaft (`rt_area_m2`), which the precone and the prebend shrink.
fn aerodyn_coefficients(cp: f64, ct: f64, rt_area: f64, r_tip: f64) -> (f64, f64) {
    let k = rt_area / (std::f64::consts::PI * r_tip * r_tip);
    (cp * k, ct * k)
}

/// The rotor against AeroDyn's own BEM (its driver, OpenFAST v5.0.0; static polars, no skew
/// model, no tower; `tests/data/nrel2p8/aerodyn_2p8_cp.csv`, made by `make_aerodyn_cp.sh` there),
/// the shaft level, power and thrust referred to the same area (`aerodyn_coefficients`).
/// With the blade straightened: Cp within 1 % and Ct within 0.5 % where Cp > 0.3,
/// 2.5 % in Cp at Cp 0.22; when written −0.13, −0.30, −0.19 % in Cp and +0.06, +0.05, −0.02 %
/// in Ct at TSR 8, 9, 6, and −1.08 % at TSR 10.62, pitch 8.276°. With the model's prebend
/// (the built-in, BlCrvAC and BlCrvAng as imported) the same bounds; when written −0.32, −0.58, −0.37 % in Cp (Ct +0.08, +0.16,
/// −0.04 %), −1.50 % at Cp 0.22. So the prebend lowers the power by 1.27 % (TSR 8) in gale and
/// by 1.10 % in AeroDyn (its own RtAeroCp, on its RtArea, by only 0.69 %). Not compared: the
/// 5° tilt, which leaves AeroDyn's RtAeroCp within 0.01 % at TSR 8 because it refers to the
/// wind along the shaft, V cos 5° (gale's Cp, on the horizontal wind, falls 1.20 %, of which
/// cos³ 5° is 1.14 %), and Cp below 0.2 (−7.1 % and −8.9 % at TSR 11, pitch 10°, Cp 0.03).
#[test]
fn cp_ct_match_aerodyn_straight_and_with_the_prebend() {
    let (h, rows) = common::csv_table(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/nrel2p8/aerodyn_2p8_cp.csv"
    ));
    let c = |name: &str| h.iter().position(|x| x == name).unwrap();
    let s = static_polars();
    let bent = Turbine::nrel2p8();
    assert!(
        bent.elements
            .iter()
            .any(|e| e.curve_angle.to_degrees() < -8.0)
    );
    for (blade, mut t) in [(0.0, straight_nrel2p8()), (1.0, bent)] {
        t.rotor.shaft_tilt_deg = 0.0;
        let r_tip = t.rotor.tip_radius_m;
        let m = gale::model::build(&t, &s).unwrap();
        let mut checked = 0;
        for r in rows
            .iter()
            .filter(|r| r[c("blade")] == blade && r[c("tilt_deg")] == 0.0)
        {
            let (tsr, pitch) = (r[c("tsr")], r[c("pitch_deg")]);
            let (cp, ct) = aerodyn_coefficients(r[c("cp")], r[c("ct")], r[c("rt_area_m2")], r_tip);
            let g = rotor_coefficients(&m, tsr, pitch.to_radians(), 8.0);
            let (dcp, dct) = (g.cp / cp - 1.0, g.ct / ct - 1.0);
            eprintln!(
                "blade {blade} TSR {tsr:5.2} pitch {pitch:6.3}: Cp {:.4} vs AeroDyn {cp:.4} ({:+.2} %), Ct {:.4} vs {ct:.4} ({:+.2} %)",
                g.cp,
                100.0 * dcp,
                g.ct,
                100.0 * dct
            );
            if cp > 0.3 {
                assert!(
                    dcp.abs() < 0.01 && dct.abs() < 0.005,
                    "blade {blade} TSR {tsr} pitch {pitch}"
                );
                checked += 1;
            } else if cp > 0.2 {
                assert!(
                    dcp.abs() < 0.025,
                    "blade {blade} TSR {tsr} pitch {pitch}: ΔCp {dcp}"
                );
            }
        }
        assert_eq!(checked, 3);
    }
}

/// The blade's first five modes (clamped, not rotating) within 1.5 % of pyBModes': 0.8082,
/// 1.3171, 2.5029, 3.9043, 5.3738 Hz (flap 1, edge 1, flap 2, edge 2, flap 3); gale gave
/// 0.8109, 1.3104, 2.5279, 3.8921, 5.4486 Hz (+0.3, −0.5, +1.0, −0.3, +1.4 %) when this test
/// was written. Both read the same ElastoDyn blade table; pyBModes's beam element and mesh are
/// its own.
#[test]
fn blade_modes_match_pybmodes() {
    let (rows, _) = modes(&Turbine::nrel2p8(), 6, None).unwrap();
    let blade: Vec<f64> = rows
        .iter()
        .filter(|r| r.component == "blade")
        .map(|r| r.frequency_hz)
        .collect();
    let kinds: Vec<&str> = rows
        .iter()
        .filter(|r| r.component == "blade")
        .map(|r| r.kind.as_str())
        .collect();
    assert_eq!(
        kinds[..5],
        ["flap 1", "edge 1", "flap 2", "edge 2", "flap 3"]
    );
    for (k, reference) in [0.8082, 1.3171, 2.5029, 3.9043, 5.3738]
        .into_iter()
        .enumerate()
    {
        let d = blade[k] / reference - 1.0;
        assert!(
            d.abs() <= 0.015,
            "blade mode {}: {} Hz vs pyBModes {reference} Hz",
            k + 1,
            blade[k]
        );
    }
}

/// The tower's first two pairs of bending modes within 2 % of pyBModes' (0.2544, 0.2548, 2.0637,
/// 2.1538 Hz, fore-aft and side-side in pairs), with pyBModes' tower-top body given to gale:
/// pyBModes lumps the rotor and nacelle into 159,780.3 kg with its centre of mass 1.0415 m
/// above the tower top and inertias about the tower top of 5.667e5, 1.789e6 and 1.946e6 kg·m²
/// (the blades as a point mass at the rotor apex, the nacelle's transverse inertia half its
/// NacYIner; `pybmodes.io._elastodyn.adapter._tower_top_assembly_mass`), so gale's body takes
/// that mass at that height and those inertias less m z² about x and y. gale gave 0.2506,
/// 0.2509, 2.0385, 2.1132 Hz (−1.5, −1.5, −1.2, −1.9 %) when this test was written. With gale's
/// own body (the blades' rotational inertia included) its first pair is at 0.2434 and 0.2457 Hz.
#[test]
fn tower_modes_match_pybmodes_with_its_top_body() {
    let (m, z) = (159_780.298_105_590_98, 1.041_472_573_020_776_8);
    let mut t = Turbine::nrel2p8();
    t.tower_top = Some(TowerTopSpec {
        mass_kg: m,
        cm_offset_m: [0.0, 0.0, z],
        inertia_kg_m2: [
            566_725.055 - m * z * z,
            1_788_518.276 - m * z * z,
            1_945_819.935,
        ],
    });
    let (rows, _) = modes(&t, 6, None).unwrap();
    let tower: Vec<f64> = rows
        .iter()
        .filter(|r| r.component == "tower")
        .map(|r| r.frequency_hz)
        .collect();
    for (k, reference) in [0.2544, 0.2548, 2.0637, 2.1538].into_iter().enumerate() {
        let d = tower[k] / reference - 1.0;
        assert!(
            d.abs() <= 0.02,
            "tower mode {}: {} Hz vs pyBModes {reference} Hz",
            k + 1,
            tower[k]
        );
    }
}

/// The built-in flies its own controller: ROSCO with the deck's DISCON.IN, in gale's built-in
/// ROSCO (`[controller] kind = "rosco"`, its DISCON.IN and Cp table embedded), so a run is
/// prepared with nothing else named.
#[test]
fn the_builtin_runs_with_its_own_rosco() {
    let spec = gale::ensemble::Spec::parse(
        "name = \"x\"\nturbine = \"nrel2p8\"\nwind_speeds = [8.0]\nduration_s = 1.0\ntransient_s = 0.0\ndt_s = 0.0125\n",
        "<test>",
    )
    .unwrap();
    let prep = gale::ensemble::prepare(&spec, "<test>").unwrap();
    match &prep.host_controller {
        Some(gale::turbine::HostControllerSpec::Rosco(r)) => {
            // NREL-2p8-127_DISCON.IN: VS_ControlMode 3, PC_RefSpd 122.90967 rad/s, a 30 × 30
            // Cp table.
            assert_eq!(r.params.vs_control_mode, 3);
            assert!((r.params.pc_ref_spd - 122.909_67).abs() < 1e-3);
            assert_eq!(r.params.cp.len(), 30 * 30);
        }
        other => panic!("expected the built-in ROSCO, found {other:?}"),
    }
}
