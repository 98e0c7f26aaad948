//! The Campbell diagram (`gale::model::campbell`, `gale modes --campbell`) against
//! independent references:
//! - at 0 rpm it is the parked coupled turbine's eigen-analysis (`gale modes --coupled`: the
//!   symmetric mass and stiffness matrices of `model::linear`, a different computation from
//!   the linearised, multi-blade-transformed state derivative);
//! - spinning, a cyclic blade pair on a stiff support splits by 2Ω (forward whirl at ω + Ω,
//!   backward at ω − Ω in the fixed frame; Bir 2008, AIAA 2008-1300): the edge pair, which
//!   the tower hardly couples, is checked;
//! - the collective flap mode stiffens as the FEM blade with geometric stiffness does
//!   (`gale modes --rpm`, `structure::report::modes`): Southwell's ω² = ω₀² + K Ω² makes the
//!   rise of ω² the blade's own property.

use gale::model::campbell::{CampbellMode, campbell, operating_range_rpm};
use gale::model::linear::{parked_model, parked_modes};
use gale::turbine::Turbine;

fn nrel() -> Turbine {
    Turbine::load("nrel5mw").unwrap()
}

fn find<'a>(modes: &'a [CampbellMode], kind: &str) -> &'a CampbellMode {
    modes
        .iter()
        .find(|m| m.kind == kind)
        .unwrap_or_else(|| panic!("no `{kind}` among {modes:#?}"))
}

#[test]
fn at_rest_it_is_the_parked_eigen_analysis() {
    let t = nrel();
    let m = parked_model(&t, true).unwrap();
    let c = campbell(&m, 0.0).unwrap();
    let parked = parked_modes(&t, true).unwrap();
    assert_eq!(c.len(), parked.len());
    for (a, b) in c.iter().zip(&parked) {
        // Central differences of the f32 kernel: 1e-3 (measured: 1.4e-4 at most).
        let rel = (a.frequency_hz / b.frequency_hz - 1.0).abs();
        assert!(
            rel < 1e-3,
            "{} Hz ({}) vs {} Hz ({}): {rel:e}",
            a.frequency_hz,
            a.kind,
            b.frequency_hz,
            b.label
        );
        // Structural damping only: small and positive.
        assert!(a.damping_ratio > 0.0 && a.damping_ratio < 0.05, "{a:?}");
        // The tower, drivetrain and collective-edge modes carry the parked analysis's names
        // (its blade modes carry no collective/whirl split).
        if !b.label.starts_with("flap") && !b.label.starts_with("edge") {
            assert_eq!(a.kind, b.label, "at {} Hz", b.frequency_hz);
        }
    }
}

#[test]
fn spinning_splits_the_edge_whirl_pair_by_twice_the_rotor_speed() {
    let m = parked_model(&nrel(), true).unwrap();
    for rpm in [6.0, 12.1] {
        let c = campbell(&m, rpm).unwrap();
        let fw = find(&c, "edge 1 FW").frequency_hz;
        let bw = find(&c, "edge 1 BW").frequency_hz;
        let two_omega = 2.0 * rpm / 60.0;
        let split = fw - bw;
        // Stiff-support theory gives exactly 2Ω; the tower's and drivetrain's coupling moves
        // it by a few per cent here (measured 2 % at 12.1 rpm).
        assert!(
            (split / two_omega - 1.0).abs() < 0.05,
            "{rpm} rpm: FW {fw} − BW {bw} = {split} Hz against 2Ω = {two_omega} Hz"
        );
        let ffw = find(&c, "flap 1 FW").frequency_hz;
        let fbw = find(&c, "flap 1 BW").frequency_hz;
        assert!(ffw > fbw, "{rpm} rpm: flap 1 FW {ffw} above BW {fbw}");
    }
}

#[test]
fn the_collective_flap_mode_stiffens_as_the_fem_blade() {
    let t = nrel();
    let m = parked_model(&t, true).unwrap();
    let rpm = 12.1;
    let f0 = find(&campbell(&m, 0.0).unwrap(), "flap 1 collective").frequency_hz;
    let f1 = find(&campbell(&m, rpm).unwrap(), "flap 1 collective").frequency_hz;
    let (rows, _) = gale::structure::report::modes(&t, 2, Some(rpm)).unwrap();
    let fem = |c: &str| {
        rows.iter()
            .find(|r| r.component == c && r.kind == "flap 1")
            .unwrap()
            .frequency_hz
    };
    let (b0, b1) = (fem("blade"), fem(&format!("blade@{rpm}rpm")));
    let ours = f1 * f1 - f0 * f0;
    let theirs = b1 * b1 - b0 * b0;
    // The collective mode also moves the drivetrain and tower a little: 5 % (measured 3 %).
    assert!(
        (ours / theirs - 1.0).abs() < 0.05,
        "rise of f² {ours} Hz² against the FEM blade's {theirs} Hz²"
    );
}

#[test]
fn the_operating_range_is_the_controllers() {
    let m = parked_model(&nrel(), true).unwrap();
    let (lo, hi) = operating_range_rpm(&m.params);
    // NREL 5-MW baseline controller (Jonkman et al. 2009, §7): cut-in generator speed
    // 670 rpm, rated 1173.7 rpm, gearbox 97.
    assert!((lo - 670.0 / 97.0).abs() < 1e-3, "{lo}");
    assert!((hi - 1173.7 / 97.0).abs() < 1e-3, "{hi}");
}

#[test]
fn the_command_writes_its_csv_and_plot() {
    let dir = std::env::temp_dir().join(format!("gale-campbell-{}", std::process::id()));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gale"))
        .args([
            "modes",
            "--campbell",
            "--rpm",
            "0:12:6",
            "--format",
            "csv",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    let file = std::fs::read_to_string(dir.join("campbell.csv")).unwrap();
    assert_eq!(stdout, file, "stdout and campbell.csv hold the same table");
    let mut lines = file.lines();
    assert_eq!(
        lines.next(),
        Some("rpm,mode,frequency_hz,damping_ratio,kind")
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 3 * 15, "15 modes at each of 0, 6 and 12 rpm");
    let png = std::fs::read(dir.join("campbell.png")).unwrap();
    assert_eq!(&png[..4], b"\x89PNG");
    let svg = std::fs::read_to_string(dir.join("campbell.svg")).unwrap();
    assert!(svg.contains("Campbell diagram") && svg.contains("3P"));
}
