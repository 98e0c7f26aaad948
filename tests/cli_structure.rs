//! `gale modes` and `gale convergence` end to end: the documented CSV columns, the modal-data
//! file, the convergence files with the FEM row, and clear refusals of bad arguments.

use std::process::Command;

fn gale(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gale"))
        .args(args)
        .env_remove("RUST_BACKTRACE")
        .output()
        .expect("gale runs")
}

/// The rows of a successful `gale modes --format csv`, after checking its header.
fn mode_rows(out: std::process::Output) -> Vec<Vec<String>> {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("component,mode,frequency_hz,kind"));
    lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

#[test]
fn modes_writes_csv_and_modal_data() {
    let file = std::env::temp_dir().join(format!("gale-modes-{}.json", std::process::id()));
    let out = gale(&[
        "modes",
        "--format",
        "csv",
        "--modes",
        "4",
        "--rpm",
        "12.1",
        "--write",
        file.to_str().unwrap(),
    ]);
    let rows = mode_rows(out);
    let rows: Vec<Vec<&str>> = rows
        .iter()
        .map(|r| r.iter().map(String::as_str).collect())
        .collect();
    assert_eq!(rows.len(), 12, "4 tower, 4 blade, 4 rotating blade modes");
    let components: Vec<&str> = rows.iter().map(|r| r[0]).collect();
    assert!(
        components.contains(&"tower")
            && components.contains(&"blade")
            && components.contains(&"blade@12.1rpm")
    );
    let flap = |c: &str| -> f64 {
        rows.iter().find(|r| r[0] == c && r[3] == "flap 1").unwrap()[2]
            .parse()
            .unwrap()
    };
    assert!(flap("blade@12.1rpm") > flap("blade"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    for c in ["tower", "blade"] {
        for key in [
            "phi",
            "mass",
            "stiffness",
            "damping",
            "centrifugal_stiffness",
            "frequencies_hz",
            "kinds",
        ] {
            assert!(json[c].get(key).is_some(), "{c}.{key}");
        }
        assert_eq!(json[c]["mass"].as_array().unwrap().len(), 4);
    }
}

/// `gale modes --coupled` lists the parked coupled turbine's modes in the same CSV columns;
/// without the tower's torsion its drivetrain mode is NREL/TP-500-38060 Table 9-1's 0.620 Hz
/// within 3 % (the same model as `tests/coupled_model.rs`), and its first flap modes lie
/// within 3 % of Table 9-1's 0.666–0.699 Hz.
#[test]
fn modes_lists_the_coupled_turbine() {
    let out = gale(&[
        "modes",
        "--coupled",
        "--no-tower-torsion",
        "--format",
        "csv",
    ]);
    let rows: Vec<(f64, String)> = mode_rows(out)
        .into_iter()
        .map(|f| {
            assert_eq!(f[0], "coupled");
            (f[2].parse().unwrap(), f[3].clone())
        })
        .collect();
    // 5 tower modes, the rotor on the shaft spring, 3 modes on each of 3 blades.
    assert_eq!(rows.len(), 15, "{rows:?}");
    let drivetrain: Vec<f64> = rows
        .iter()
        .filter(|r| r.1 == "drivetrain")
        .map(|r| r.0)
        .collect();
    assert_eq!(drivetrain.len(), 1);
    assert!((drivetrain[0] / 0.620 - 1.0).abs() < 0.03, "{drivetrain:?}");
    let flap: Vec<f64> = rows
        .iter()
        .filter(|r| r.1 == "flap 1")
        .map(|r| r.0)
        .collect();
    assert_eq!(flap.len(), 3);
    assert!(
        flap.iter().all(|f| *f > 0.666 * 0.97 && *f < 0.699 * 1.03),
        "{flap:?}"
    );
}

#[test]
fn convergence_writes_its_tables() {
    let dir = std::env::temp_dir().join(format!("gale-conv-{}", std::process::id()));
    let out = gale(&[
        "convergence",
        "--out",
        dir.to_str().unwrap(),
        "--max-modes",
        "6",
        "--duration",
        "0.5",
        "--elements",
        "10",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in ["convergence.csv", "convergence_dynamic.csv"] {
        let text = std::fs::read_to_string(dir.join(f)).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0], "modes,x_deflection_m,x_error_pct,y_deflection_m,y_error_pct",
            "{f}"
        );
        assert_eq!(lines.len(), 1 + 6 + 1, "{f}: 6 modal rows and the FEM row");
        assert!(lines[7].starts_with("FEM,"), "{f}");
    }
    let timing = std::fs::read_to_string(dir.join("timing.csv")).unwrap();
    assert!(timing.starts_with("model,dof,stable_dt_s,dt_s,steps,duration_s,cpu_s,x_mean_m"));
    assert_eq!(timing.lines().count(), 3);
}

#[test]
fn bad_arguments_are_refused_clearly() {
    let out = gale(&["modes", "--rpm=-3"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--rpm"));
    let out = gale(&["modes", "--modes", "100000"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("modes asked for"));
    let out = gale(&["modes", "--turbine", "/nonexistent/turbine.toml"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/turbine.toml"));
}
