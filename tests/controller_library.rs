//! A Bladed-style controller library (`[controller] kind = "dll"`) in the loop: ROSCO 2.10.6's
//! `libdiscon.so` with its own DISCON.IN for the NREL 5-MW (`tests/data/rosco/`), on the CPU
//! backend. Expected values come from that DISCON.IN, the targets ROSCO was tuned to: below
//! rated the tip-speed ratio VS_TSRopt = 7.5, above rated the generator speed PC_RefSpd =
//! 122.90967 rad/s and the rated torque VS_RtTq = 43,093.5 N·m.

mod common;

use std::path::{Path, PathBuf};

fn rosco_lib() -> Option<PathBuf> {
    common::rosco_lib()
}

/// The built-in NREL 5-MW in a temporary folder with `[controller]` replaced by the library.
fn turbine_with(lib: &Path, input: &Path) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    common::copy_dir(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("ensembles/turbines/nrel5mw"),
        dir.path(),
    );
    let toml = dir.path().join("turbine.toml");
    let text = std::fs::read_to_string(&toml).unwrap();
    let (i, j) = (
        text.find("[controller]").unwrap(),
        text.find("\n[tower]").unwrap(),
    );
    let text = format!(
        "{}[controller]\nkind = \"dll\"\nlibrary = {:?}\ninput = {:?}\n{}",
        &text[..i],
        lib.display().to_string(),
        input.display().to_string(),
        &text[j..]
    );
    std::fs::write(&toml, text).unwrap();
    (dir, toml)
}

/// The folders of controller-library copies in the temporary directory (-).
fn library_copies() -> usize {
    std::fs::read_dir(std::env::temp_dir())
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with("gale-controller-")
        })
        .count()
}

fn discon_in() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/rosco/nrel5mw/DISCON.IN")
}

fn steady(toml: &Path, winds: &str) -> gale::ensemble::RunOutput {
    let spec = common::spec(&format!(
        "name = \"dll\"\nturbine = {:?}\nwind_speeds = {winds}\nduration_s = 20.0\ntransient_s = 90.0\ndt_s = 0.0125\ndecimation = 4\n[aero]\nshear = \"none\"\n",
        toml.display().to_string()
    ));
    let prep = gale::ensemble::prepare(&spec, "<test>").unwrap();
    common::run_cpu(&prep, false)
}

/// ROSCO closes the loop in gale at 7 m/s (below rated) and 16 m/s (above): the tip-speed
/// ratio within 2 % of VS_TSRopt (ROSCO tracks its own wind-speed estimate, so not exactly;
/// 7.42 when written), and above rated the rotor speed within 0.1 % of PC_RefSpd / 97 and the
/// generator torque within 0.5 % of VS_RtTq. Every case gets its own copy of the library,
/// removed afterwards.
#[test]
fn rosco_library_holds_its_targets() {
    let Some(lib) = rosco_lib() else { return };
    let (_dir, toml) = turbine_with(&lib, &discon_in());
    let before = library_copies();
    let out = steady(&toml, "[7.0, 16.0]");
    common::assert_rosco_targets(&out);
    let after = library_copies();
    assert!(
        after <= before,
        "copies of the library left behind: {before} before, {after} after"
    );
}

/// A DISCON.IN ROSCO rejects fails its case with ROSCO's message, the input file named; the
/// run goes on. A missing library is an error naming it; the GPU backend refuses a library.
#[test]
fn failures_name_the_file() {
    let Some(lib) = rosco_lib() else { return };
    let bad_dir = tempfile::tempdir().unwrap();
    let bad = bad_dir.path().join("DISCON.IN");
    std::fs::write(&bad, "garbage\n").unwrap();
    let (_d, toml) = turbine_with(&lib, &bad);
    let out = steady(&toml, "[10.0]");
    assert_eq!(out.results[0].status.as_str(), "controller_failed");

    let missing = bad_dir.path().join("libmissing.so");
    let (_d2, toml) = turbine_with(&missing, &discon_in());
    let spec = common::spec(&format!(
        "name = \"dll\"\nturbine = {:?}\nwind_speeds = [10.0]\nduration_s = 1.0\ntransient_s = 0.0\ndt_s = 0.0125\n",
        toml.display().to_string()
    ));
    let prep = gale::ensemble::prepare(&spec, "<test>").unwrap();
    let mut note = |_: &str| {};
    let e = match gale::backend::make_stepper(gale::backend::BackendChoice::Cpu, &prep, &mut note) {
        Ok(_) => panic!("a missing library loaded"),
        Err(e) => e.to_string(),
    };
    assert!(e.contains("libmissing.so"), "{e}");
    let e = match gale::backend::make_stepper(gale::backend::BackendChoice::Gpu, &prep, &mut note) {
        Ok(_) => panic!("the GPU backend took a controller library"),
        Err(e) => e.to_string(),
    };
    assert!(e.contains("CPU backend only"), "{e}");
}

/// The built-in NREL 2.8-127 in a temporary folder with its `[controller]` (the built-in
/// ROSCO, the last section) replaced by the library `lib` and the deck's DISCON.IN
/// (`tests/data/rosco/nrel2p8/`).
fn nrel2p8_with_library(lib: &Path) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    common::copy_dir(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("ensembles/turbines/nrel2p8"),
        dir.path(),
    );
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/rosco/nrel2p8");
    let toml = dir.path().join("turbine.toml");
    let mut text = std::fs::read_to_string(&toml).unwrap();
    text.truncate(text.find("\n[controller]").unwrap());
    text.push_str(&format!(
        "\n[controller]\nkind = \"dll\"\nlibrary = {:?}\ninput = {:?}\n",
        lib.display().to_string(),
        data.join("NREL-2p8-127_DISCON.IN").display().to_string()
    ));
    std::fs::write(&toml, text).unwrap();
    (dir, toml)
}

/// The NREL 2.8-127 (built in) with its own ROSCO DISCON.IN (`tests/data/rosco/nrel2p8/`, the
/// ROSCO 2.10.6 release's, IPC enabled: gale pitches the blades together to the mean of the
/// three demands) and its 95.5 % gearbox, against the steady schedule that DISCON.IN was tuned
/// to (`NREL-2.8-127_pitch-speed.csv`, ROSCO toolbox, from CCBlade). Above rated (12, 16,
/// 20 m/s) the pitch within 0.3° and the rotor speed within 1 % of the schedule; below rated
/// (6 m/s) the rotor speed within 3 % (ROSCO tracks its estimate of the wind, made with the
/// CCBlade table, on gale's rotor). With the prebend (since the built-in keeps it): pitch
/// +0.11°, 0.00°, −0.11°; rotor speed +0.65 %, +0.76 %, +0.87 % (the schedule's 12.039 rpm;
/// PC_RefSpd is 12.1 rpm) and +2.3 % at 6 m/s (straight: +0.10°, +0.07°, +0.02°; +0.65,
/// +0.76, +0.91 %, +2.2 %). Not asserted: the schedule's peak shaving at 8–9 m/s (0.6° and
/// 4.1°), which this DISCON.IN does not do (OpenFAST with the same library holds 0° up to
/// 9.5 m/s: `nrel2p8_with_its_rosco_matches_openfast`), and 4 m/s, where the straight rotor
/// was 3.1 % slow.
#[test]
fn nrel2p8_with_its_rosco_follows_its_schedule() {
    let Some(lib) = rosco_lib() else { return };
    let (_dir, toml) = nrel2p8_with_library(&lib);
    let at = common::nrel2p8_schedule();
    let out = steady(&toml, "[6.0, 12.0, 16.0, 20.0]");
    for r in &out.results {
        let w = r.case.wind_speed;
        let mean = |name: &str| {
            r.channels[gale::model::channels::index_of(name).unwrap()]
                .stats
                .mean()
        };
        let (rpm, pitch) = (mean("RotSpeed"), mean("BldPitch1"));
        eprintln!(
            "{w} m/s: {rpm:.3} rpm (schedule {:.3}), pitch {pitch:.2}° ({:.2}°)",
            at(w, 2),
            at(w, 1)
        );
        assert_eq!(r.status.as_str(), "ok");
        if w > 11.0 {
            assert!(
                (pitch - at(w, 1)).abs() < 0.3,
                "{w} m/s: pitch {pitch} vs {}",
                at(w, 1)
            );
            assert!(
                (rpm / at(w, 2) - 1.0).abs() < 0.01,
                "{w} m/s: {rpm} rpm vs {}",
                at(w, 2)
            );
        } else {
            assert!(
                (rpm / at(w, 2) - 1.0).abs() < 0.03,
                "{w} m/s: {rpm} rpm vs {}",
                at(w, 2)
            );
        }
    }
}

/// The NREL 2.8-127 (built in, with its prebend) with ROSCO 2.10.6 and its own DISCON.IN
/// against OpenFAST flying the same library on the model as shipped (prebend, flexible blades,
/// UA_Mod 3, tower DOFs off, TwrPotent 0, TwrAero False; gale with the same: `[model] tower =
/// "rigid"`, no tower shadow or drag; `tests/data/nrel2p8/openfast_2p8_rosco_steady.csv`, made
/// by `make_openfast_steady.py` there), steady uniform wind. Below rated neither pitches: this
/// DISCON.IN's peak shaving (PS_BldPitchMin) starts at 9.37 m/s of estimated wind, and the
/// pitch-speed schedule's 0.6° and 4.1° at 8 and 9 m/s belong to another tuning. Bounds, as
/// issue 18's for the 5-MW: rotor speed and power within 1 % below rated (7–9.5 m/s), pitch
/// within 0.3° everywhere; above rated rotor speed and power within 0.5 % (the 90 s settling
/// leaves 12.123 rpm at 10 m/s, 12.103 after 150 s); RtAeroCp, RtAeroCt and RtTSR within 1 %.
/// When written: rotor speed −0.03, −0.02, +0.02, +0.49 % and power −0.08, −0.05, +0.07,
/// +0.49 % at 7, 8, 9, 9.5 m/s; pitch +0.020° and −0.009° at 10 and 12 m/s; RtAeroCp within
/// +0.43 %, RtAeroCt +0.62 %, RtTSR +0.54 % (9.5 m/s). With gale's default tower (flexible,
/// potential flow and drag on) the power was −0.25..−0.11 % and RtAeroCp +0.7 % (the tower's
/// potential flow slows the disk-averaged inflow by 0.22 %); with the blade straight (the
/// built-in before the prebend was modelled) the rotor was 0.37–1.53 % slow and the power
/// 1.1–1.8 % low.
#[test]
fn nrel2p8_with_its_rosco_matches_openfast() {
    let Some(lib) = rosco_lib() else { return };
    let (_dir, toml) = nrel2p8_with_library(&lib);
    let (h, rows) = common::csv_table(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/nrel2p8/openfast_2p8_rosco_steady.csv"
    ));
    let c = |name: &str| h.iter().position(|x| x == name).unwrap();
    // The deck's switches, as `gale import` writes them into its spec.toml: ElastoDyn's tower
    // DOFs off, AeroDyn's TwrPotent 0 and TwrAero False.
    let winds = [7.0, 8.0, 9.0, 9.5, 10.0, 12.0];
    let spec = common::spec(&format!(
        "name = \"dll\"\nturbine = {:?}\nwind_speeds = {winds:?}\nduration_s = 20.0\ntransient_s = 90.0\ndt_s = 0.0125\ndecimation = 4\n[model]\ntower = \"rigid\"\n[aero]\nshear = \"none\"\ntower_shadow = false\ntower_drag = false\n",
        toml.display().to_string()
    ));
    let prep = gale::ensemble::prepare(&spec, "<test>").unwrap();
    let out = common::run_cpu(&prep, false);
    for r in &out.results {
        let w = r.case.wind_speed;
        let of = rows
            .iter()
            .find(|x| (x[c("wind_speed")] - w).abs() < 1e-9)
            .unwrap();
        let mean = |name: &str| {
            r.channels[gale::model::channels::index_of(name).unwrap()]
                .stats
                .mean()
        };
        let (rpm, pitch, power) = (mean("RotSpeed"), mean("BldPitch1"), mean("GenPwr"));
        let (cp, ct, tsr) = (
            mean("RtAeroCp") / of[c("RtAeroCp")] - 1.0,
            mean("RtAeroCt") / of[c("RtAeroCt")] - 1.0,
            mean("RtTSR") / of[c("RtTSR")] - 1.0,
        );
        eprintln!(
            "{w} m/s: RtAeroCp {:+.2} %, RtAeroCt {:+.2} %, RtTSR {:+.2} %",
            100.0 * cp,
            100.0 * ct,
            100.0 * tsr
        );
        assert!(
            cp.abs() < 0.01 && ct.abs() < 0.01 && tsr.abs() < 0.01,
            "{w} m/s: RtAeroCp {cp:+.4}, RtAeroCt {ct:+.4}, RtTSR {tsr:+.4}"
        );
        let (drpm, dpitch, dpower) = (
            rpm / of[c("RotSpeed")] - 1.0,
            pitch - of[c("BldPitch1")],
            power / of[c("GenPwr")] - 1.0,
        );
        eprintln!(
            "{w} m/s: {rpm:.4} rpm ({:+.2} %), pitch {pitch:.3}° ({dpitch:+.3}°), {power:.1} kW ({:+.2} %)",
            100.0 * drpm,
            100.0 * dpower
        );
        assert_eq!(r.status.as_str(), "ok");
        assert!(
            dpitch.abs() < 0.3,
            "{w} m/s: pitch {pitch} vs {}",
            of[c("BldPitch1")]
        );
        let bound = if w < 9.75 { 0.01 } else { 0.005 };
        let (rpm_bound, power_bound) = (bound, bound);
        assert!(
            drpm.abs() < rpm_bound,
            "{w} m/s: {rpm} rpm vs {}",
            of[c("RotSpeed")]
        );
        assert!(
            dpower.abs() < power_bound,
            "{w} m/s: {power} kW vs {}",
            of[c("GenPwr")]
        );
    }
}

/// `gale import --controller-library LIB --controller-input DISCON.IN` writes
/// `[controller] kind = "dll"`, and the imported turbine runs with it: the r-test 5-MW deck
/// with ROSCO at 16 m/s holds PC_RefSpd (within 0.1 %) as in `rosco_library_holds_its_targets`.
#[test]
fn an_import_names_its_controller_library() {
    let Some(lib) = rosco_lib() else { return };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t");
    let fst = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/openfast/r-test-5mw/5MW_Land_DLL_WTurb/5MW_Land_DLL_WTurb.fst");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_gale"))
        .args([
            "import",
            fst.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .arg("--controller-library")
        .arg(&lib)
        .arg("--controller-input")
        .arg(discon_in())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let toml = out.join("turbine.toml");
    assert!(
        std::fs::read_to_string(&toml)
            .unwrap()
            .contains("kind = \"dll\"")
    );
    let r = &steady(&toml, "[16.0]").results[0];
    assert_eq!(r.status.as_str(), "ok");
    let rpm = r.channels[gale::model::channels::index_of("RotSpeed").unwrap()]
        .stats
        .mean();
    let rated_rpm = 122.90967 / 97.0 * 30.0 / std::f64::consts::PI;
    assert!((rpm / rated_rpm - 1.0).abs() < 1e-3, "{rpm} rpm");
}
