//! The tower's free decay against OpenFAST: the parked NREL 5-MW without aerodynamics, started
//! from a 0.3 m side-side or fore-aft tower-top displacement, as ElastoDyn's `TTDspSS` and
//! `TTDspFA` initial conditions start it. The reference is OpenFAST v5.0.0 (ElastoDyn alone,
//! `tests/data/openfast/scripts/make_decay.sh`, provenance in `tests/data/openfast/README.md`).
//!
//! ElastoDyn's TwrSSDmp and TwrFADmp (1 % for this turbine) are the damping ratios of the tower's
//! modes without the tower-top mass; the damping coefficient they give stays when the mass is
//! added, so the coupled mode decays at 0.35 % of critical (OpenFAST's decay below). gale's
//! `[tower] damping_basis = "tower_alone"` gives the damping that meaning; with the ratio taken
//! as the coupled mode's, gale decayed three times faster than OpenFAST.

mod common;

use common::{csv_table, decay, model, step_alone};
use gale::kernel::types::{AERO_NONE, CTRL_FIXED, InstanceState, N_CHANNELS};
use gale::model::StructureSettings;

/// gale's parked free decay: generator locked, no aerodynamics, no controller, gravity on (as
/// in the OpenFAST run), 150 s from `displacement` (m) of the tower top along `axis` (0 x
/// downwind, 1 y lateral) in the first tower mode that moves the top mostly that way.
fn gale_decay(axis: usize, channel: &str, displacement: f64) -> (Vec<f64>, Vec<f64>) {
    let dt = 0.0125;
    let steps = (150.0 / dt) as u32;
    let settings = StructureSettings {
        gen_locked: true,
        ..StructureSettings::default()
    };
    let mut m = model(dt, settings, AERO_NONE, steps);
    m.params.ctrl_mode = CTRL_FIXED;
    let mut s = InstanceState::default();
    let p = &m.params;
    let mode = (0..p.n_tower_modes as usize)
        .find(|&i| {
            let md = p.tower_modes[i];
            let (along, across) = if axis == 0 {
                (md.ux, md.uy)
            } else {
                (md.uy, md.ux)
            };
            along.abs() > across.abs()
        })
        .expect("a bending mode");
    let md = p.tower_modes[mode];
    s.q[mode] = (displacement / if axis == 0 { md.ux } else { md.uy } as f64) as f32;
    let out = step_alone(&m, &mut s, steps);
    let c = gale::model::channels::index_of(channel).unwrap();
    let t = (0..steps).map(|i| (i + 1) as f64 * dt).collect();
    let x = out
        .iter()
        .skip(c)
        .step_by(N_CHANNELS)
        .map(|v| *v as f64)
        .collect();
    (t, x)
}

/// Damping ratio and frequency of both decays against OpenFAST's. OpenFAST v5.0.0:
/// side-side 0.353 % at 0.3141 Hz, fore-aft 0.353 % at 0.3244 Hz (this test's fit of the
/// reference table; gale gave 0.356 % at 0.3167 Hz and 0.350 % at 0.3196 Hz when it was
/// written, and 0.97 % and 0.98 % with `damping_basis = "coupled_mode"`). Bounds: 10 % on the damping ratio (ElastoDyn's tower has its own
/// polynomial mode shapes, gale's are the FEM's with the nacelle's inertia), 1.5 % on the
/// frequency (the parked frequencies of `coupled_model.rs` are within 1 % of the published
/// ones).
#[test]
fn parked_tower_decays_as_in_openfast() {
    let (header, rows) = csv_table(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/openfast/openfast_5mw_tower_decay.csv"
    ));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let t: Vec<f64> = rows.iter().map(|r| r[col("Time")]).collect();
    let mut failures = Vec::new();
    for (axis, channel) in [(1, "TTDspSS"), (0, "TTDspFA")] {
        let x: Vec<f64> = rows.iter().map(|r| r[col(channel)]).collect();
        let (zeta_of, f_of) = decay(&t, &x);
        let (tg, xg) = gale_decay(axis, channel, 0.3);
        let (zeta_g, f_g) = decay(&tg, &xg);
        eprintln!(
            "{channel}: damping ratio OpenFAST {:.4} %, gale {:.4} %; frequency OpenFAST {f_of:.4} Hz, gale {f_g:.4} Hz",
            100.0 * zeta_of,
            100.0 * zeta_g
        );
        if (zeta_g / zeta_of - 1.0).abs() > 0.10 {
            failures.push(format!(
                "{channel}: damping ratio {zeta_g} vs OpenFAST {zeta_of}"
            ));
        }
        if (f_g / f_of - 1.0).abs() > 0.015 {
            failures.push(format!(
                "{channel}: frequency {f_g} Hz vs OpenFAST {f_of} Hz"
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
