//! Turbine files from disk: the project's own NREL 5-MW files load to the same turbine as the
//! embedded copy, and a broken file is refused with its path, line and what was expected.

use gale::turbine::Turbine;
use std::path::{Path, PathBuf};

fn copy_nrel5mw(tag: &str) -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("ensembles/turbines/nrel5mw");
    let dst = std::env::temp_dir().join(format!("gale-turbine-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(dst.join("airfoils")).expect("dir");
    for f in [
        "turbine.toml",
        "blade.csv",
        "tower.csv",
        "blade_structure.csv",
    ] {
        std::fs::copy(src.join(f), dst.join(f)).expect("copy");
    }
    for e in std::fs::read_dir(src.join("airfoils")).expect("airfoils") {
        let e = e.expect("entry");
        std::fs::copy(e.path(), dst.join("airfoils").join(e.file_name())).expect("copy");
    }
    dst
}

#[test]
fn files_on_disk_equal_the_built_in_turbine() {
    let dir = copy_nrel5mw("same");
    let t = Turbine::load(dir.join("turbine.toml").to_str().unwrap()).expect("loads");
    assert_eq!(t, Turbine::nrel5mw());
    // 19 AeroDyn nodes, the root's and the tip's included (AeroDyn's end-node loads): their
    // trapezoidal weights cover the 61.5 m blade along the line through the aerodynamic
    // centres (BlCrvAC up to 0.116 m, BlSwpAC up to 0.570 m: 61.517 m, the sum of the distances
    // between the centres); without the end nodes (CCBlade's zero end loads) the other 17 keep
    // theirs.
    assert_eq!(t.elements.len(), 19);
    let length: f64 = t.elements.iter().map(|e| e.dspan).sum();
    assert_eq!(t.aero_elements().len(), 19);
    let mut zero = t.clone();
    zero.rotor.end_node_loads = gale::turbine::EndNodeLoads::Zero;
    let inner = zero.aero_elements();
    assert_eq!(inner.len(), 17);
    assert_eq!(inner[0], t.elements[1]);
    assert_eq!(inner[16], t.elements[17]);
    let e = &t.elements;
    let line: f64 = e
        .windows(2)
        .map(|w| {
            let d = [
                w[1].span - w[0].span,
                w[1].curve_ac - w[0].curve_ac,
                w[1].sweep_ac - w[0].sweep_ac,
            ];
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
        })
        .sum::<f64>()
        + e[0].span
        + (61.5 - e[18].span);
    assert!((length - line).abs() < 1e-9, "{length} vs {line}");
    assert!(line > 61.5 && line < 61.52, "{line}");
}

#[test]
fn a_bad_blade_row_names_file_and_line() {
    let dir = copy_nrel5mw("bad-row");
    let blade = dir.join("blade.csv");
    let text = std::fs::read_to_string(&blade).expect("read");
    // The load's error with `from` replaced by `to` in the blade table.
    let error_with = |from: &str, to: &str| {
        std::fs::write(&blade, text.replace(from, to)).expect("write");
        Turbine::load(dir.join("turbine.toml").to_str().unwrap())
            .expect_err("must fail")
            .to_string()
    };
    let err = error_with("10.2500,13.308,4.557", "10.2500,13.308,x4.557");
    assert!(
        err.contains("blade.csv") && err.contains("line 14") && err.contains("chord_m"),
        "{err}"
    );
    // An aerodynamic centre further than a tenth of the blade (6.15 m) off the pitch axis.
    let err = error_with("-0.10909141,-0.46120149", "-0.10909141,-7.5");
    assert!(
        err.contains("blade.csv") && err.contains("line 14") && err.contains("sweep_ac_m"),
        "{err}"
    );
}

#[test]
fn an_unknown_key_is_named() {
    let dir = copy_nrel5mw("bad-key");
    let path = dir.join("turbine.toml");
    let text = std::fs::read_to_string(&path).expect("read");
    std::fs::write(
        &path,
        text.replace("blades = 3", "blades = 3\nblade_count = 3"),
    )
    .expect("write");
    let err = Turbine::load(path.to_str().unwrap())
        .expect_err("must fail")
        .to_string();
    assert!(
        err.contains("turbine.toml") && err.contains("blade_count"),
        "{err}"
    );
}

fn load_err(dir: &Path) -> String {
    match Turbine::load(dir.join("turbine.toml").to_str().unwrap()) {
        Ok(_) => panic!("{} must be refused", dir.display()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_structure_tables_and_keys_are_named() {
    // A negative stiffness in the tower table: file, line and column.
    let dir = copy_nrel5mw("bad-tower");
    let p = dir.join("tower.csv");
    let text = std::fs::read_to_string(&p).unwrap();
    std::fs::write(
        &p,
        text.replace(
            "8.76,5.23243e+03,5.34821e+11",
            "8.76,5.23243e+03,-5.34821e+11",
        ),
    )
    .unwrap();
    let err = load_err(&dir);
    assert!(
        err.contains("tower.csv") && err.contains("line 13") && err.contains("fa_ei_nm2"),
        "{err}"
    );
    // A tower height that does not match the table.
    let dir = copy_nrel5mw("bad-height");
    let p = dir.join("turbine.toml");
    let text = std::fs::read_to_string(&p).unwrap();
    std::fs::write(&p, text.replace("height_m = 87.6", "height_m = 90.0")).unwrap();
    let err = load_err(&dir);
    assert!(
        err.contains("tower.csv") && err.contains("tower.height_m"),
        "{err}"
    );
    // A CSV table without a damping ratio.
    let dir = copy_nrel5mw("no-damping");
    let p = dir.join("turbine.toml");
    let text = std::fs::read_to_string(&p).unwrap();
    std::fs::write(&p, text.replace("damping_ratio = 0.01 ", "# none ")).unwrap();
    let err = load_err(&dir);
    assert!(
        err.contains("turbine.toml") && err.contains("tower.damping_ratio"),
        "{err}"
    );
    // An unknown format.
    let dir = copy_nrel5mw("bad-format");
    let p = dir.join("turbine.toml");
    let text = std::fs::read_to_string(&p).unwrap();
    std::fs::write(
        &p,
        text.replacen("format = \"csv\"", "format = \"bmodes\"", 1),
    )
    .unwrap();
    let err = load_err(&dir);
    assert!(
        err.contains("turbine.toml") && err.contains("bmodes") && err.contains("elastodyn"),
        "{err}"
    );
}

#[test]
fn bad_tower_aero_tables_and_angles_are_named() {
    let cases = [
        (
            "diameter_m = [6.0, 5.787,",
            "diameter_m = [5.787,",
            "tower_aero.diameter_m",
        ),
        (
            "elevation_m = [0.0, 8.5261,",
            "elevation_m = [0.0, 0.0,",
            "tower_aero.elevation_m",
        ),
        (
            "drag_coefficient = [1.0,",
            "drag_coefficient = [-1.0,",
            "tower_aero.drag_coefficient",
        ),
        (
            "shaft_tilt_deg = 5.0",
            "shaft_tilt_deg = 50.0",
            "rotor.shaft_tilt_deg",
        ),
        (
            "DU25_A17 = { alpha0_deg = -3.2, cn_alpha_per_rad = 6.4462",
            "DU25_A17 = { alpha0_deg = -3.2, cn_alpha_per_rad = -6.4462",
            "airfoil_ua.DU25_A17.cn_alpha_per_rad",
        ),
        ("NACA64_A17 = {", "NACA65 = {", "airfoil_ua.NACA65"),
        (
            "speed_of_sound_m_s = 335.0",
            "speed_of_sound_m_s = 0.0",
            "environment.speed_of_sound_m_s",
        ),
    ];
    for (i, (from, to, key)) in cases.iter().enumerate() {
        let dir = copy_nrel5mw(&format!("bad-tower-aero-{i}"));
        let p = dir.join("turbine.toml");
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(text.contains(from), "fixture lacks `{from}`");
        std::fs::write(&p, text.replace(from, to)).unwrap();
        let err = load_err(&dir);
        assert!(
            err.contains("turbine.toml") && err.contains(key),
            "{key}: {err}"
        );
    }
}
