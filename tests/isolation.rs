//! Controller isolation (`[controller] isolation = "process"`): a controller library that
//! fails, segfaults, aborts, exits (as a Fortran `STOP` does) or hangs on its third call
//! fails only the case it serves, with a status that names the cause, and the sweep through
//! `gale run` completes. The library is `tests/controller-misbehave` (a small Rust cdylib with
//! the `DISCON` interface), built here; it misbehaves only in cases whose wind speed is above the
//! threshold in its input file, so the other cases of the sweep are the control group: their
//! results must be the in-process library's, bit for bit.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

/// Builds the test library (`tests/controller-misbehave`, a Rust cdylib of its own) once
/// per test binary, into this test's temporary target folder.
fn library() -> PathBuf {
    static LIB: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    LIB.get_or_init(|| {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/controller-misbehave");
        let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("controller-misbehave");
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let st = Command::new(cargo)
            .args(["build", "--release", "--quiet", "--manifest-path"])
            .arg(root.join("Cargo.toml"))
            .arg("--target-dir")
            .arg(&target)
            .status()
            .expect("cargo builds the test controller library");
        assert!(st.success(), "cargo build of {} failed", root.display());
        let name = format!(
            "{}controller_misbehave{}",
            std::env::consts::DLL_PREFIX,
            std::env::consts::DLL_SUFFIX
        );
        target.join("release").join(name)
    })
    .clone()
}

/// A spec and a turbine (the built-in NREL 5-MW with the test library as its controller)
/// in `dir`; the library misbehaves as `mode` above 7.8 m/s.
fn setup(dir: &Path, mode: &str, isolation: &str, timeout_s: f64) -> PathBuf {
    common::copy_dir(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("ensembles/turbines/nrel5mw"),
        &dir.join("turbine"),
    );
    let toml = dir.join("turbine/turbine.toml");
    let text = std::fs::read_to_string(&toml).unwrap();
    let (i, j) = (
        text.find("[controller]").unwrap(),
        text.find("\n[tower]").unwrap(),
    );
    std::fs::write(dir.join("mode.in"), format!("{mode} 7.8\n")).unwrap();
    let text = format!(
        "{}[controller]\nkind = \"dll\"\nlibrary = {:?}\ninput = {:?}\nisolation = {isolation:?}\ntimeout_s = {timeout_s}\n{}",
        &text[..i],
        library().display().to_string(),
        dir.join("mode.in").display().to_string(),
        &text[j..]
    );
    std::fs::write(&toml, text).unwrap();
    let spec = dir.join("spec.toml");
    std::fs::write(
        &spec,
        "name = \"isolation\"\nturbine = \"turbine/turbine.toml\"\nwind_speeds = [6.0, 7.0, 8.0]\nduration_s = 4.0\ntransient_s = 1.0\ndt_s = 0.0125\n[initial]\nrotor_speed_rpm = 8.0\npitch_deg = 0.0\n",
    )
    .unwrap();
    spec
}

/// `gale run` of `spec` into `out`: its exit status and stderr.
fn gale_run(spec: &Path, out: &Path, batch: usize) -> (bool, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_gale"))
        .args(["run", "--backend", "cpu", "--quiet", "--batch"])
        .arg(batch.to_string())
        .arg(spec)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// `(case, status, all columns)` of each row of `cases.csv`.
fn cases(out: &Path) -> Vec<(String, String, Vec<String>)> {
    let mut r = csv::Reader::from_path(out.join("cases.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let status = h.iter().position(|c| c == "status").unwrap();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            (
                rec[0].to_string(),
                rec[status].to_string(),
                rec.iter().map(str::to_string).collect(),
            )
        })
        .collect()
}

fn message(out: &Path, id: &str) -> String {
    let v: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("cases").join(format!("{id}.json"))).unwrap(),
    )
    .unwrap();
    v["message"].as_str().unwrap_or("").to_string()
}

#[test]
fn a_misbehaving_library_fails_only_its_case() {
    // The control group: the same library, well-behaved everywhere, in gale's process.
    let base = tempfile::tempdir().unwrap();
    let spec = setup(base.path(), "none", "in_process", 10.0);
    let (ok, err) = gale_run(&spec, &base.path().join("out"), 3);
    assert!(ok, "in-process control run failed: {err}");
    let control = cases(&base.path().join("out"));
    assert!(control.iter().all(|c| c.1 == "ok"), "{control:?}");

    for (mode, status, words, batch) in [
        ("none", "ok", "", 1),
        ("error", "controller_failed", "failing on purpose", 3),
        ("segv", "controller_crashed", "SIGSEGV", 1),
        ("abort", "controller_crashed", "SIGABRT", 3),
        ("exit", "controller_crashed", "exited with code 3", 3),
        ("hang", "controller_timeout", "did not answer within 2 s", 3),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let spec = setup(dir.path(), mode, "process", 2.0);
        let out = dir.path().join("out");
        let (ok, err) = gale_run(&spec, &out, batch);
        assert!(ok, "{mode}: the sweep did not complete: {err}");
        let got = cases(&out);
        assert_eq!(got.len(), 3, "{mode}");
        for (g, c) in got.iter().zip(&control) {
            if g.0 == "ws08.00_s0" {
                assert_eq!(g.1, status, "{mode}: case {}", g.0);
                let m = message(&out, &g.0);
                assert!(m.contains(words), "{mode}: message `{m}` lacks `{words}`");
            } else {
                // Parallel or isolated execution changes who computes, never what.
                assert_eq!(g, c, "{mode}: case {} differs from in-process", g.0);
            }
        }
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        let failed = summary["failed_cases"].as_array().unwrap();
        assert_eq!(failed.len(), usize::from(status != "ok"), "{mode}");
    }
}
