//! gale's built-in ROSCO (`[controller] kind = "rosco"`) against ROSCO itself: the `rosco`
//! 2.10.6 wheel's `libdiscon.so` with the same DISCON.IN (`tests/data/rosco/`).
//!
//! - Open loop: the measurements of a 600 s turbulent run (gale with the library in the loop)
//!   go into a fresh copy of the library and into the built-in controller, call by call; the
//!   demands must agree.
//! - Closed loop: the same turbulent case flown by the library and by the built-in controller
//!   gives the same DELs.
//! - The steady operating points hold DISCON.IN's targets, as the library's do
//!   (`tests/controller_library.rs`).

mod common;

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use gale::ensemble::rosco::RoscoController;
use gale::ensemble::{CpuStepper, RunOptions, prepare, run_observed};
use gale::kernel::rosco::{Demand, Measured, RoscoParams, RoscoState, rosco_update};
use gale::kernel::types::InstanceState;

fn data(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The built-in NREL 5-MW in a temporary folder with `[controller]` replaced by `controller`.
fn nrel5mw_with(controller: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    common::copy_dir(&data("ensembles/turbines/nrel5mw"), dir.path());
    let toml = dir.path().join("turbine.toml");
    let text = std::fs::read_to_string(&toml).unwrap();
    let (i, j) = (
        text.find("[controller]").unwrap(),
        text.find("\n[tower]").unwrap(),
    );
    let text = format!("{}[controller]\n{controller}\n{}", &text[..i], &text[j..]);
    std::fs::write(&toml, text).unwrap();
    (dir, toml)
}

fn discon_5mw() -> PathBuf {
    data("tests/data/rosco/nrel5mw/DISCON.IN")
}

/// `[controller]` keys for the library `lib` with `discon`.
fn library_controller(lib: &Path, discon: &Path) -> String {
    format!(
        "kind = \"dll\"\nlibrary = {:?}\ninput = {:?}",
        lib.display().to_string(),
        discon.display().to_string()
    )
}

fn builtin_controller() -> String {
    format!(
        "kind = \"rosco\"\ninput = {:?}",
        discon_5mw().display().to_string()
    )
}

/// A turbulent case (class B, 9 × 9 grid) at `wind` m/s on `toml`, `duration` s analysed.
fn turbulent_spec(toml: &Path, wind: f64, duration: f64, decimation: u32) -> gale::ensemble::Spec {
    common::spec(&format!(
        "name = \"rosco\"\nturbine = {:?}\nwind_speeds = [{wind:.1}]\nseeds = 1\nsweep_seed = 7\nduration_s = {duration}\ntransient_s = 30.0\ndt_s = 0.0125\ncontroller_dt_s = 0.0125\ndecimation = {decimation}\nwind_class = \"I\"\nturbulence_class = \"B\"\n[turbulence]\ngrid = 9\nsize_m = 145.0\ndt_s = 0.1\n",
        toml.display().to_string()
    ))
}

/// The instance's state at every controller step of a turbulent run of `toml` at `wind` m/s,
/// `duration` s analysed, with a controller library in the loop (the measurements both
/// controllers are fed).
fn library_histories(
    toml: &Path,
    wind: f64,
    duration: f64,
) -> (gale::ensemble::Prepared, Vec<InstanceState>) {
    states_of(prepare(&turbulent_spec(toml, wind, duration, 1), "<test>").unwrap())
}

/// The first case's state at every step of a CPU run of `prep`.
fn states_of(prep: gale::ensemble::Prepared) -> (gale::ensemble::Prepared, Vec<InstanceState>) {
    let mut stepper = CpuStepper::for_prepared(&prep).unwrap();
    let mut hist = Vec::new();
    run_observed(
        &prep,
        &mut stepper,
        RunOptions {
            states_every: 1,
            ..RunOptions::default()
        },
        &mut |_| {},
        &mut |_, s| hist.push(s[0]),
    )
    .unwrap();
    (prep, hist)
}

/// How far the built-in controller's demands are from the library's, fed the same
/// measurements call by call.
#[derive(Debug)]
struct OpenLoop {
    calls: usize,
    /// Largest torque difference over VS_RtTq (-).
    worst_tq: f64,
    /// Largest pitch difference (deg).
    worst_pitch: f64,
    /// Difference of the mean torques over the library's (-).
    mean_tq: f64,
    /// Difference of the mean pitches (deg).
    mean_pitch: f64,
}

/// The measurements of the states `hist` of `prep`'s first case, one per controller call.
fn measurements(prep: &gale::ensemble::Prepared, hist: &[InstanceState]) -> Vec<Measured> {
    let p = &prep.model.params;
    let wind = prep.inputs[0].wind_speed;
    hist.iter()
        .enumerate()
        .map(|(k, s)| RoscoController::measured(p, s, k as f64 * p.ctrl_dt as f64, wind))
        .collect()
}

/// The demands of a fresh copy of the library `lib` with `discon`, fed the states `hist`.
fn library_demands(
    prep: &gale::ensemble::Prepared,
    hist: &[InstanceState],
    lib: &Path,
    discon: &Path,
) -> Vec<Demand> {
    let p = &prep.model.params;
    let wind = prep.inputs[0].wind_speed;
    let spec = gale::turbine::DllSpec {
        library: lib.to_path_buf(),
        input: discon.to_path_buf(),
        isolation: gale::turbine::Isolation::InProcess,
        timeout_s: 10.0,
    };
    let mut library = gale::ensemble::dll::DllController::load(&spec, 0).unwrap();
    hist.iter()
        .enumerate()
        .map(|(k, s)| {
            let mut a = *s;
            library
                .step(p, &mut a, k as f64 * p.ctrl_dt as f64, wind)
                .unwrap();
            Demand {
                gen_torque: a.gen_tq,
                pitch: a.pitch,
            }
        })
        .collect()
}

/// The demands of the built-in controller's CPU twin with `params`, fed `measured`.
fn cpu_demands(params: &RoscoParams, measured: &[Measured], dt: f32) -> Vec<Demand> {
    let mut st = RoscoState::default();
    measured
        .iter()
        .map(|m| rosco_update(params, &mut st, m, dt))
        .collect()
}

/// How far demands `b` are from demands `a` (`what` names the pair in the message).
fn compare_demands(a: &[Demand], b: &[Demand], rt_tq: f64, what: &str) -> OpenLoop {
    let (mut worst_tq, mut worst_pitch) = (0.0f64, 0.0f64);
    let (mut sum_a, mut sum_b) = ([0.0f64; 2], [0.0f64; 2]);
    for (a, b) in a.iter().zip(b) {
        worst_tq = worst_tq.max((a.gen_torque as f64 - b.gen_torque as f64).abs() / rt_tq);
        worst_pitch = worst_pitch.max((a.pitch as f64 - b.pitch as f64).abs().to_degrees());
        sum_a[0] += a.gen_torque as f64;
        sum_a[1] += a.pitch as f64;
        sum_b[0] += b.gen_torque as f64;
        sum_b[1] += b.pitch as f64;
    }
    let n = a.len() as f64;
    let r = OpenLoop {
        calls: a.len(),
        worst_tq,
        worst_pitch,
        mean_tq: (sum_b[0] / sum_a[0] - 1.0).abs(),
        mean_pitch: (sum_b[1] - sum_a[1]).abs().to_degrees() / n,
    };
    eprintln!(
        "{what}: {} calls: worst torque {:.3e} of VS_RtTq, worst pitch {:.3e} deg; mean torque {:.3e}, mean pitch {:.3e} deg (first's mean pitch {:.3} deg)",
        r.calls,
        r.worst_tq,
        r.worst_pitch,
        r.mean_tq,
        r.mean_pitch,
        (sum_a[1] / n).to_degrees()
    );
    r
}

/// The largest change of `a`'s demands from one call to the next: torque over `rt_tq` (-),
/// pitch (deg).
fn largest_step(a: &[Demand], rt_tq: f64) -> (f64, f64) {
    a.windows(2).fold((0.0f64, 0.0f64), |(t, p), w| {
        (
            t.max((w[1].gen_torque as f64 - w[0].gen_torque as f64).abs() / rt_tq),
            p.max((w[1].pitch as f64 - w[0].pitch as f64).abs().to_degrees()),
        )
    })
}

/// Feeds the states `hist` to a fresh copy of the library `lib` and to the built-in
/// controller, both with `discon`.
fn open_loop(
    prep: &gale::ensemble::Prepared,
    hist: &[InstanceState],
    lib: &Path,
    discon: &Path,
) -> OpenLoop {
    let params = gale::turbine::discon::read_discon(discon, true).unwrap();
    let library = library_demands(prep, hist, lib, discon);
    let builtin = cpu_demands(
        &params,
        &measurements(prep, hist),
        prep.model.params.ctrl_dt,
    );
    let what = format!("{}, library against built-in", discon.display());
    compare_demands(&library, &builtin, params.vs_rt_tq as f64, &what)
}

/// Open loop, NREL 5-MW, ROSCO's own DISCON.IN (VS_ControlMode 2 with the extended Kalman
/// estimator, setpoint smoothing, peak shaving), 630 s turbulent at 13 m/s: the same 50,401
/// measurements into the library and into the built-in controller. Their demands agree
/// call by call: torque within 0.02 % of VS_RtTq, pitch within 0.005°; the means within
/// 0.002 % and 0.001°. The library computes in f64 (its `avrSWAP` is f32), the built-in
/// controller in f32, its filters written as increments (see `kernel::rosco::Biquad`).
/// Measured when written: 0.0047 %, 0.0009°, 0.00003 %, 0.00007°; with the filters in
/// ROSCO's own form, in f32, it was 0.044 % and 0.024°.
#[test]
fn open_loop_demands_match_the_library() {
    let Some(lib) = common::rosco_lib() else {
        return;
    };
    let (_dir, toml) = nrel5mw_with(&library_controller(&lib, &discon_5mw()));
    let (prep, hist) = library_histories(&toml, 13.0, 600.0);
    let r = open_loop(&prep, &hist, &lib, &discon_5mw());
    assert!(r.calls >= 50_000);
    assert!(r.worst_tq < 2e-4, "{r:?}");
    assert!(r.worst_pitch < 0.005, "{r:?}");
    assert!(r.mean_tq < 2e-5, "{r:?}");
    assert!(r.mean_pitch < 0.001, "{r:?}");
}

/// The built-in NREL 2.8-127 (`ensembles/turbines/nrel2p8`) with `controller` appended.
fn nrel2p8_with(controller: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    common::copy_dir(&data("ensembles/turbines/nrel2p8"), dir.path());
    let toml = dir.path().join("turbine.toml");
    let mut text = std::fs::read_to_string(&toml).unwrap();
    // Its own [controller] (the built-in ROSCO) is the last section: replaced.
    text.truncate(text.find("\n[controller]").unwrap());
    text.push_str(&format!("\n[controller]\n{controller}\n"));
    std::fs::write(&toml, text).unwrap();
    (dir, toml)
}

fn discon_2p8() -> PathBuf {
    data("tests/data/rosco/nrel2p8/NREL-2p8-127_DISCON.IN")
}

/// Open loop, NREL 2.8-127 with its own DISCON.IN (VS_ControlMode 3, power-based TSR
/// tracking; setpoint smoothing; peak shaving; IPC_ControlMode 1 left out with
/// `ignore_ipc`: gale hands the library no blade-root moments, so its IPC adds nothing
/// either), 330 s turbulent at 9 m/s, below and through rated. Same bounds as the 5-MW.
#[test]
fn open_loop_nrel2p8_matches_the_library() {
    let Some(lib) = common::rosco_lib() else {
        return;
    };
    let (_dir, toml) = nrel2p8_with(&library_controller(&lib, &discon_2p8()));
    let (prep, hist) = library_histories(&toml, 9.0, 300.0);
    let r = open_loop(&prep, &hist, &lib, &discon_2p8());
    assert!(r.calls >= 26_000);
    assert!(r.worst_tq < 2e-4, "{r:?}");
    assert!(r.worst_pitch < 0.005, "{r:?}");
    assert!(r.mean_tq < 2e-5, "{r:?}");
    assert!(r.mean_pitch < 0.001, "{r:?}");
}

/// Closed loop, the same turbulent case (13 m/s, class B, 600 s) flown by the library and by
/// the built-in controller: every channel's DEL within 0.1 % (the issue asks for 1 %; 0.003 %
/// when written, TTDspSS the largest), and the means of rotor speed and power within 0.02 %,
/// of pitch within 0.005°. The azimuth channel, whose "DEL" counts revolutions, is left out.
#[test]
fn closed_loop_dels_match_the_library() {
    let Some(lib) = common::rosco_lib() else {
        return;
    };
    let run = |controller: String| {
        let (_dir, toml) = nrel5mw_with(&controller);
        let prep = prepare(&turbulent_spec(&toml, 13.0, 600.0, 4), "<test>").unwrap();
        common::run_cpu(&prep, false).results.remove(0)
    };
    let a = run(library_controller(&lib, &discon_5mw()));
    let b = run(builtin_controller());
    assert_eq!(a.status.as_str(), "ok");
    assert_eq!(b.status.as_str(), "ok");
    let mut worst = (0.0f64, "");
    for (k, ch) in gale::model::channels::CHANNELS.iter().enumerate() {
        let (da, db) = (a.channels[k].del, b.channels[k].del);
        if ch.name == "Azimuth" || da == 0.0 {
            continue;
        }
        let rel = (db / da - 1.0).abs();
        eprintln!(
            "{:>10}: DEL library {da:.5e}, built-in {db:.5e} ({:+.3} %)",
            ch.name,
            (db / da - 1.0) * 100.0
        );
        if rel > worst.0 {
            worst = (rel, ch.name);
        }
    }
    eprintln!(
        "worst DEL difference {:.3} % ({})",
        worst.0 * 100.0,
        worst.1
    );
    assert!(
        worst.0 < 1e-3,
        "{} DEL differs by {:.3} %",
        worst.1,
        worst.0 * 100.0
    );
    let mean = |r: &gale::ensemble::CaseResult, name: &str| {
        r.channels[gale::model::channels::index_of(name).unwrap()]
            .stats
            .mean()
    };
    for name in ["RotSpeed", "GenPwr"] {
        let (ma, mb) = (mean(&a, name), mean(&b, name));
        assert!((mb / ma - 1.0).abs() < 2e-4, "{name}: {ma} vs {mb}");
    }
    let (pa, pb) = (mean(&a, "BldPitch1"), mean(&b, "BldPitch1"));
    assert!((pa - pb).abs() < 0.005, "pitch {pa} vs {pb} deg");
}

/// Steady wind (no shear, no turbulence), the built-in controller holds the targets the
/// DISCON.IN was tuned to, as the library does (`tests/controller_library.rs`): at 7 m/s the
/// tip-speed ratio within 2 % of VS_TSRopt = 7.5, at 16 m/s the rotor speed within 0.1 % of
/// PC_RefSpd / 97 and the generator torque within 0.5 % of VS_RtTq = 43,093.5 N·m.
#[test]
fn builtin_holds_its_targets() {
    let (_dir, toml) = nrel5mw_with(&builtin_controller());
    let spec = common::spec(&format!(
        "name = \"rosco\"\nturbine = {:?}\nwind_speeds = [7.0, 16.0]\nduration_s = 20.0\ntransient_s = 90.0\ndt_s = 0.0125\ndecimation = 4\n[aero]\nshear = \"none\"\n",
        toml.display().to_string()
    ));
    let prep = prepare(&spec, "<test>").unwrap();
    common::assert_rosco_targets(&common::run_cpu(&prep, false));
}

/// A DISCON.IN with `key` set to `value` (the rest of ROSCO's 5-MW file), in a folder with
/// its performance file.
fn edited_discon(key: &str, value: &str) -> (tempfile::TempDir, PathBuf) {
    edited_discon_keys(&[(key, value)])
}

/// ROSCO's 5-MW DISCON.IN with each `(key, value)` set, in a folder with its performance file.
fn edited_discon_keys(edits: &[(&str, &str)]) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    for f in ["DISCON.IN", "Cp_Ct_Cq.NREL5MW.txt"] {
        std::fs::copy(data("tests/data/rosco/nrel5mw").join(f), dir.path().join(f)).unwrap();
    }
    let path = dir.path().join("DISCON.IN");
    let text = std::fs::read_to_string(&path).unwrap();
    let text: String = text
        .lines()
        .map(|l| {
            let key = l
                .split_once('!')
                .and_then(|(_, c)| c.split_whitespace().next());
            match (
                l.split_once('!'),
                edits.iter().find(|(k, _)| Some(*k) == key),
            ) {
                (Some((_, c)), Some((_, value))) => format!("{value} !{c}\n"),
                _ => format!("{l}\n"),
            }
        })
        .collect();
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

/// Bad input names the file and the key: an unimplemented mode (WE_Mode 1, the
/// immersion-and-invariance estimator; IPC without `ignore_ipc`), a value that is not a
/// number, a missing key, a missing performance file; a missing DISCON.IN named in the
/// turbine's error.
#[test]
fn bad_input_names_the_file_and_key() {
    let read = |key: &str, value: &str| {
        let (_d, path) = edited_discon(key, value);
        gale::turbine::discon::read_discon(&path, false)
            .unwrap_err()
            .to_string()
    };
    let e = read("WE_Mode", "1");
    assert!(e.contains("DISCON.IN") && e.contains("WE_Mode = 1"), "{e}");
    let e = read("IPC_ControlMode", "1");
    assert!(
        e.contains("IPC_ControlMode = 1") && e.contains("ignore_ipc"),
        "{e}"
    );
    let e = read("PC_RefSpd", "fast");
    assert!(e.contains("PC_RefSpd") && e.contains("`fast`"), "{e}");
    let e = read("VS_TSRopt", "");
    assert!(e.contains("VS_TSRopt"), "{e}");
    let e = read("PerfFileName", "\"nowhere.txt\"");
    assert!(e.contains("nowhere.txt"), "{e}");
    // A performance file cut short names itself, the line and the row it lacks.
    let (_d, path) = edited_discon("WE_Mode", "2");
    let cp = path.with_file_name("Cp_Ct_Cq.NREL5MW.txt");
    let text = std::fs::read_to_string(&cp).unwrap();
    let cut: Vec<&str> = text.lines().take(20).collect();
    std::fs::write(&cp, cut.join("\n")).unwrap();
    let e = gale::turbine::discon::read_discon(&path, false)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("Cp_Ct_Cq.NREL5MW.txt") && e.contains("ends before row 9 of the Cp table"),
        "{e}"
    );
    let e = read("PC_GS_angles", &"0.1 ".repeat(30));
    assert!(e.contains("PC_GS_angles") && e.contains("increase"), "{e}");

    let (_dir, toml) = nrel5mw_with("kind = \"rosco\"\ninput = \"missing/DISCON.IN\"");
    let e = gale::turbine::Turbine::load(&toml.display().to_string())
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing/DISCON.IN"), "{e}");
}

/// NREL 2.8-127, steady wind at 6, 12, 16 and 20 m/s: the built-in controller with the deck's
/// DISCON.IN flies the same operating points as the library (rotor speed within 0.1 %, pitch
/// within 0.02°, power within 0.1 %), and above rated it follows the deck's pitch–speed
/// schedule `NREL-2.8-127_pitch-speed.csv` as the library does in
/// `tests/controller_library.rs` (pitch within 0.3°, rotor speed within 1 %).
#[test]
fn nrel2p8_steady_matches_the_library_and_its_schedule() {
    let Some(lib) = common::rosco_lib() else {
        return;
    };
    let steady = |controller: String| {
        let (_dir, toml) = nrel2p8_with(&controller);
        let spec = common::spec(&format!(
            "name = \"rosco\"\nturbine = {:?}\nwind_speeds = [6.0, 12.0, 16.0, 20.0]\nduration_s = 20.0\ntransient_s = 90.0\ndt_s = 0.0125\ndecimation = 4\n[aero]\nshear = \"none\"\n",
            toml.display().to_string()
        ));
        let prep = prepare(&spec, "<test>").unwrap();
        common::run_cpu(&prep, false)
    };
    let input = discon_2p8().display().to_string();
    let a = steady(library_controller(&lib, &discon_2p8()));
    let b = steady(format!(
        "kind = \"rosco\"\ninput = {input:?}\nignore_ipc = true"
    ));
    let at = common::nrel2p8_schedule();
    let mean = |r: &gale::ensemble::CaseResult, name: &str| {
        r.channels[gale::model::channels::index_of(name).unwrap()]
            .stats
            .mean()
    };
    for (ra, rb) in a.results.iter().zip(&b.results) {
        let w = rb.case.wind_speed;
        assert_eq!(rb.status.as_str(), "ok");
        let (rpm, pitch, pwr) = (
            mean(rb, "RotSpeed"),
            mean(rb, "BldPitch1"),
            mean(rb, "GenPwr"),
        );
        let (rpm_a, pitch_a, pwr_a) = (
            mean(ra, "RotSpeed"),
            mean(ra, "BldPitch1"),
            mean(ra, "GenPwr"),
        );
        eprintln!(
            "{w} m/s: built-in {rpm:.4} rpm, {pitch:.3} deg, {pwr:.1} kW; library {rpm_a:.4} rpm, {pitch_a:.3} deg, {pwr_a:.1} kW; schedule {:.3} rpm, {:.2} deg",
            at(w, 2),
            at(w, 1)
        );
        assert!(
            (rpm / rpm_a - 1.0).abs() < 1e-3,
            "{w} m/s: {rpm} vs {rpm_a} rpm"
        );
        assert!(
            (pitch - pitch_a).abs() < 0.02,
            "{w} m/s: {pitch} vs {pitch_a} deg"
        );
        assert!(
            (pwr / pwr_a - 1.0).abs() < 1e-3,
            "{w} m/s: {pwr} vs {pwr_a} kW"
        );
        if w > 11.0 {
            assert!((pitch - at(w, 1)).abs() < 0.3, "{w} m/s: pitch {pitch}");
            assert!((rpm / at(w, 2) - 1.0).abs() < 0.01, "{w} m/s: {rpm} rpm");
        }
    }
}

/// `gale import --rosco --controller-input DISCON.IN` writes `[controller] kind = "rosco"`:
/// the r-test 5-MW deck with ROSCO's DISCON.IN imports into a turbine that flies the built-in
/// ROSCO with that file's parameters (VS_ControlMode 2, VS_TSRopt 7.5, the 36 × 26 Cp table).
#[test]
fn an_import_can_fly_the_builtin_rosco() {
    let fst = data("tests/data/openfast/r-test-5mw/5MW_Land_DLL_WTurb/5MW_Land_DLL_WTurb.fst");
    let opts = gale::turbine::openfast::ImportOptions {
        controller_input: Some(discon_5mw()),
        builtin_rosco: true,
        ..Default::default()
    };
    let imp = gale::turbine::openfast::import(&fst, &opts).unwrap();
    let toml = &imp
        .files
        .iter()
        .find(|(n, _)| n == "turbine.toml")
        .unwrap()
        .1;
    assert!(toml.contains("kind = \"rosco\""), "{toml}");
    assert!(!toml.contains("ignore_ipc"), "{toml}");
    let t = imp.turbine(&fst).unwrap();
    match &t.host_controller {
        Some(gale::turbine::HostControllerSpec::Rosco(r)) => {
            assert_eq!(r.params.vs_control_mode, 2);
            assert!((r.params.vs_tsr_opt - 7.5).abs() < 1e-6);
            assert_eq!(r.params.cp.len(), 36 * 26);
        }
        other => panic!("expected the built-in ROSCO, found {other:?}"),
    }
}

/// Open loop with ROSCO's shutdown (SD_Mode 1), the 5-MW DISCON.IN edited to shut down by time
/// at 100 s in two stages (SD_Method 1: 20 s at 0.01 rad/s and 2,000 N·m/s, then 0.05 rad/s
/// and 8,000 N·m/s): 160 s at 13 m/s with the library in the loop, the rotor slowing and
/// the estimator leaving its table on the way. The built-in's demands follow the library's
/// call by call within the bounds of the production case.
#[test]
fn open_loop_shutdown_matches_the_library() {
    let Some(lib) = common::rosco_lib() else {
        return;
    };
    let (_d, discon) = edited_discon_keys(&[
        ("SD_Mode", "1"),
        ("SD_EnableTime", "1"),
        ("SD_Time", "100.0"),
        ("SD_Stage_N", "2"),
        ("SD_StageTime", "20.0 1000.0"),
        ("SD_MaxTorqueRate", "2000.0 8000.0"),
        ("SD_MaxPitchRate", "0.01 0.05"),
    ]);
    let params = gale::turbine::discon::read_discon(&discon, false).unwrap();
    assert!(params.sd.is_some());
    let (_dir, toml) = nrel5mw_with(&library_controller(&lib, &discon));
    let (prep, hist) = library_histories(&toml, 13.0, 130.0);
    let last = hist.last().unwrap();
    eprintln!(
        "after the shutdown: rotor speed {:.3} rad/s, pitch {:.2} deg, torque {:.0} N·m",
        last.omega,
        last.pitch.to_degrees(),
        last.gen_tq
    );
    // The shutdown happened: the pitch went well up (0.2 s at 0.01 rad/s, then 0.05 rad/s).
    assert!(
        last.pitch.to_degrees() > 40.0,
        "{}",
        last.pitch.to_degrees()
    );
    let r = open_loop(&prep, &hist, &lib, &discon);
    assert!(r.worst_tq < 2e-4, "{r:?}");
    assert!(r.worst_pitch < 0.005, "{r:?}");
}

/// The GPU twin (`shaders/shared/rosco.wgsl`, the update the step stage calls) open loop:
/// the measurements of 120 s turbulent runs with the library in the loop go into the GPU
/// twin, the CPU twin and a fresh library copy, for five DISCON.IN files: the 5-MW's
/// (VS_ControlMode 2, the extended Kalman estimator, setpoint smoothing, peak shaving), the
/// 2.8-127's (VS_ControlMode 3), the 5-MW's edited to switch on every other mode the twins
/// implement (second-order speed filter, a generator-speed notch, the second-order pitch
/// actuator, VS_ConstPower 0, and the shutdown, by time at 60 s, staged by pitch), and the
/// 5-MW's with VS_ControlMode 1 (the PI transitions' state machine, at 11 m/s) and 4
/// (torque-based TSR tracking, at 9 m/s), and with ROSCO's start-up (`startup_discon`,
/// 160 s from idling feathered: `startup_histories`).
///
/// GPU against CPU: both compute the same f32 operations in the same order, except the cube
/// root (VS_ControlMode 3: `pow(x, 1/3)` on the GPU, `cbrt` on the CPU) and the multiply-adds
/// the GPU compiler may fuse; bounds 1e-5 of VS_RtTq in torque and 0.001° in pitch. Measured
/// on lavapipe (llvmpipe, Mesa 22.3.6) when written: 1.8e-7 of VS_RtTq and 7.7e-6° (the
/// 5-MW), 4.8e-6 and 2.4e-5° (the 2.8-127: the cube root), 4.5e-7 and 4.6e-4° (every mode:
/// the second-order filters' f32 rounding, fused differently, on a 1,170 rad/s signal),
/// 5.4e-7 and 6.0e-6° (VS_ControlMode 1), 0 and 0 (VS_ControlMode 4).
///
/// GPU against the library: the bounds of the CPU twin's open-loop tests (0.02 % of VS_RtTq,
/// 0.005°), but 0.01° in pitch with every mode. That case's difference is the CPU twin's own
/// (library against CPU: 0.0151 % and 0.0051°, the same as against the GPU): f32 against the
/// library's f64 in the second-order speed filter, the notch and the actuator, whose poles
/// lie within ωΔt ≈ 0.01–0.04 of z = 1, so that they pile up the rounding of a 1,170 rad/s
/// speed. Measured by editing DISCON.IN (CPU against the library): any two of the three on,
/// 0.0042–0.0072°; all three and the shutdown off, 0.0006°. From the shutdown on (60 s) the
/// bounds grow by the library's largest change of demand from one call to the next: the
/// shutdown's stages switch on the controller's own pitch demand crossing SD_StagePitch, and
/// demands 0.005° apart cross 0.5 rad one call apart (seen when the 5-MW's blade line grew
/// 0.03 %: torque 75 N·m apart, the two stages' rates over one call, 1.74e-3 of VS_RtTq, and
/// pitch 0.096° on the last ramp to 90°, one call's 0.104°). Before 60 s the plain bounds.
#[test]
fn open_loop_gpu_twin_matches_the_cpu_twin_and_the_library() {
    let Some(lib) = common::rosco_lib() else {
        return;
    };
    let Some(ctx) = common::gpu_context() else {
        return;
    };
    let (_d, edited) = edited_discon_keys(&[
        ("F_LPFType", "2"),
        ("F_LPFDamping", "0.7"),
        ("F_NumNotchFilts", "1"),
        ("F_NotchFreqs", "3.35"),
        ("F_NotchBetaNum", "0.0"),
        ("F_NotchBetaDen", "0.25"),
        ("F_GenSpdNotch_N", "1"),
        ("F_GenSpdNotch_Ind", "1"),
        ("PA_Mode", "2"),
        ("VS_ConstPower", "0"),
        ("SD_Mode", "1"),
        ("SD_EnableTime", "1"),
        ("SD_Time", "60.0"),
        ("SD_Method", "2"),
        ("SD_Stage_N", "2"),
        ("SD_StagePitch", "0.5 1.5"),
        ("SD_MaxTorqueRate", "2000.0 8000.0"),
        ("SD_MaxPitchRate", "0.02 0.05"),
    ]);
    let (_d1, mode1) = edited_discon_keys(&[("VS_ControlMode", "1")]);
    let (_d4, mode4) = edited_discon_keys(&[("VS_ControlMode", "4")]);
    let (_ds, startup) = startup_discon();
    // (name, DISCON.IN, wind (m/s) or 0 for `startup_histories`, the 2.8-127, pitch bound
    // against the library (deg), the shutdown's SD_Time (s) or 0).
    let cases: [(&str, PathBuf, f64, bool, f64, f64); 6] = [
        ("5-MW", discon_5mw(), 13.0, false, 0.005, 0.0),
        ("2.8-127", discon_2p8(), 9.0, true, 0.005, 0.0),
        ("5-MW, every mode", edited, 13.0, false, 0.01, 60.0),
        ("5-MW, VS_ControlMode 1", mode1, 11.0, false, 0.005, 0.0),
        ("5-MW, VS_ControlMode 4", mode4, 9.0, false, 0.005, 0.0),
        ("5-MW, start-up", startup, 0.0, false, 0.005, 0.0),
    ];
    for (name, discon, wind, is_2p8, pitch_bound, shutdown_s) in cases {
        let controller = library_controller(&lib, &discon);
        let (_dir, toml) = if is_2p8 {
            nrel2p8_with(&controller)
        } else {
            nrel5mw_with(&controller)
        };
        let (prep, hist) = if wind > 0.0 {
            library_histories(&toml, wind, 90.0)
        } else {
            startup_histories(&toml)
        };
        let params = gale::turbine::discon::read_discon(&discon, true).unwrap();
        let dt = prep.model.params.ctrl_dt;
        let measured = measurements(&prep, &hist);
        let gpu = gale::gpu::rosco::open_loop(&ctx, &params, std::slice::from_ref(&measured), dt)
            .unwrap()
            .remove(0);
        let cpu = cpu_demands(&params, &measured, dt);
        let library = library_demands(&prep, &hist, &lib, &discon);
        let rt = params.vs_rt_tq as f64;
        let twin = compare_demands(&cpu, &gpu, rt, &format!("{name}: CPU twin against GPU"));
        let _ = compare_demands(&library, &cpu, rt, &format!("{name}: library against CPU"));
        assert!(twin.calls >= 9_600, "{twin:?}");
        assert!(twin.worst_tq < 1e-5, "{name}: {twin:?}");
        assert!(twin.worst_pitch < 1e-3, "{name}: {twin:?}");
        let k = if shutdown_s > 0.0 {
            (shutdown_s / dt as f64).round() as usize
        } else {
            library.len()
        };
        let oracle = compare_demands(
            &library[..k],
            &gpu[..k],
            rt,
            &format!("{name}: library against GPU"),
        );
        assert!(oracle.worst_tq < 2e-4, "{name}: {oracle:?}");
        assert!(oracle.worst_pitch < pitch_bound, "{name}: {oracle:?}");
        if k < library.len() {
            let after = compare_demands(
                &library[k..],
                &gpu[k..],
                rt,
                &format!("{name}: library against GPU from the shutdown"),
            );
            let (step_tq, step_pitch) = largest_step(&library[k..], rt);
            eprintln!(
                "{name}: the library's largest step {step_tq:.3e} of VS_RtTq, {step_pitch:.4} deg"
            );
            assert!(after.worst_tq < 2e-4 + step_tq, "{name}: {after:?}");
            assert!(
                after.worst_pitch < pitch_bound + step_pitch,
                "{name}: {after:?}"
            );
        }
    }
    // The step stage runs ROSCO with one invocation per instance; one workgroup per instance
    // is refused, before any pipeline is built.
    let (_dir, toml) = nrel5mw_with(&builtin_controller());
    let prep = prepare(&turbulent_spec(&toml, 13.0, 10.0, 4), "<test>").unwrap();
    let opts = gale::gpu::GpuOptions {
        mapping: gale::gpu::Mapping::PerWorkgroup,
        ..Default::default()
    };
    let e = gale::gpu::GpuStepper::for_prepared(ctx, &prep, opts)
        .err()
        .expect("one workgroup per instance is refused")
        .to_string();
    assert!(e.contains("ROSCO") && e.contains("workgroup"), "{e}");
}

/// Every sample of the first case of a steady 13 m/s shutdown (DLC 4.1) at 20 s, 70 s long,
/// flown by `controller` on the built-in 5-MW (its `[supervisory]` kept): the traces of
/// pitch (deg) and generator torque (kN·m), one per step.
fn shutdown_traces(controller: &str) -> (Vec<f64>, Vec<f64>) {
    let (_dir, toml) = nrel5mw_with(controller);
    // `nrel5mw_with` replaced `[supervisory]` with the controller: put it back.
    let original =
        std::fs::read_to_string(data("ensembles/turbines/nrel5mw/turbine.toml")).unwrap();
    let i = original.find("[supervisory]").unwrap();
    let j = i + original[i..].find("\n[").unwrap();
    let mut text = std::fs::read_to_string(&toml).unwrap();
    text.push_str(&format!("\n{}\n", &original[i..j]));
    std::fs::write(&toml, text).unwrap();
    let text = format!(
        "name = \"rosco-shutdown\"\nmode = \"shutdown\"\nturbine = {:?}\nwind_speeds = [13.0]\nduration_s = 70.0\ntransient_s = 0.0\nevent_time_s = 20.0\ndt_s = 0.0125\ncontroller_dt_s = 0.0125\ndecimation = 1\n[aero]\nshear = \"none\"\n",
        toml.display().to_string()
    );
    let prep = common::prepared(&text);
    let out = common::run_cpu(&prep, true);
    assert_eq!(out.results[0].status.as_str(), "ok");
    let n = gale::model::channels::CHANNELS.len();
    let (pitch, tq) = (
        gale::model::channels::index_of("BldPitch1").unwrap(),
        gale::model::channels::index_of("GenTq").unwrap(),
    );
    let ts = &out.timeseries.unwrap()[0];
    let col = |c: usize| ts.chunks(n).map(|s| s[c] as f64).collect::<Vec<_>>();
    (col(pitch), col(tq))
}

/// A shutdown (DLC 4.1) with the built-in ROSCO flies ROSCO's own shutdown, triggered by time
/// at the first controller call after the event (20 s: step 1,601; its rates act from the
/// next call, as ROSCO's stage starts). With the 5-MW's DISCON.IN (SD_Mode 0) the one stage
/// takes the `[supervisory]` rates: the pitch follows 2°/s from its value at the trigger,
/// within the f32 sum's rounding (0.02°, as `tests/events.rs`), to PC_MaxPit (1.57 rad), and the
/// torque never falls faster than 15 kN·m/s and ends at 0. With DISCON.IN's own shutdown
/// (SD_Mode 1, two timed stages: 0.01 rad/s for 5 s, then 0.05 rad/s) the pitch follows
/// those rates instead. A turbine with neither (the 2.8-127: SD_Mode 0, no `[supervisory]`)
/// and a start-up with a DISCON.IN whose SU_Mode is 0 are refused by name, as is a grid loss
/// (DLC 2.4) with the built-in ROSCO.
#[test]
fn a_shutdown_dlc_flies_roscos_shutdown() {
    let dt = 0.0125;
    let trigger = 1601;
    let (pitch, tq) = shutdown_traces(&builtin_controller());
    let rate = 2.0 * dt;
    let params = gale::turbine::discon::read_discon(&discon_5mw(), false).unwrap();
    let feather = (params.pc_max_pit as f64).to_degrees();
    let end = pitch
        .iter()
        .position(|&p| p >= feather - 1e-3)
        .expect("feathered");
    assert!(end > trigger + 1000, "{end}");
    for (k, &p) in pitch.iter().enumerate().take(end).skip(trigger) {
        let expect = pitch[trigger] + rate * (k - trigger) as f64;
        assert!((p - expect).abs() < 0.02, "{k}: {p} against {expect}");
    }
    assert!(pitch[end..].iter().all(|&p| (p - feather).abs() < 1e-3));
    for k in trigger..tq.len() {
        assert!(tq[k - 1] - tq[k] <= 15.0 * dt * (1.0 + 1e-4) + 1e-3, "{k}");
    }
    assert!(
        tq[trigger] > 30.0 && *tq.last().unwrap() == 0.0,
        "{}",
        tq[trigger]
    );
    eprintln!(
        "shutdown with the [supervisory] rates: pitch {:.3} deg at the trigger, feathered at {:.2} s; torque {:.1} kN·m at the trigger",
        pitch[trigger],
        end as f64 * dt,
        tq[trigger]
    );

    let (_d, discon) = edited_discon_keys(&[
        ("SD_Mode", "1"),
        ("SD_Stage_N", "2"),
        ("SD_StageTime", "5.0 1000.0"),
        ("SD_MaxTorqueRate", "2000.0 8000.0"),
        ("SD_MaxPitchRate", "0.01 0.05"),
    ]);
    let controller = format!(
        "kind = \"rosco\"\ninput = {:?}",
        discon.display().to_string()
    );
    let (pitch, _) = shutdown_traces(&controller);
    let slope = |a: usize, b: usize| (pitch[b] - pitch[a]).to_radians() / ((b - a) as f64 * dt);
    let (first, second) = (
        slope(trigger + 1, trigger + 351),
        slope(trigger + 450, trigger + 650),
    );
    eprintln!("shutdown by DISCON.IN's stages: {first:.5} then {second:.5} rad/s");
    assert!((first - 0.01).abs() < 1e-4, "{first}");
    assert!((second - 0.05).abs() < 5e-4, "{second}");

    let refused = |turbine: &str, mode: &str| {
        let text = format!(
            "name = \"refused\"\nmode = \"{mode}\"\nturbine = {turbine:?}\nwind_speeds = [13.0]\nduration_s = 10.0\ntransient_s = 0.0\ndt_s = 0.0125\n"
        );
        match prepare(&common::spec(&text), "<test>") {
            Ok(_) => panic!("mode `{mode}` on {turbine} was not refused"),
            Err(e) => e.to_string(),
        }
    };
    let e = refused("nrel2p8", "shutdown");
    assert!(e.contains("SD_Mode") && e.contains("[supervisory]"), "{e}");
    let (_dir, toml) = nrel5mw_with(&builtin_controller());
    let e = refused(&toml.display().to_string(), "startup");
    assert!(e.contains("SU_Mode"), "{e}");
    // A grid loss needs the baseline controller's sequence.
    let e = refused(&toml.display().to_string(), "grid_loss");
    assert!(e.contains("grid_loss") && e.contains("baseline"), "{e}");
}

/// ROSCO's 5-MW DISCON.IN with its start-up on (SU_Mode 1), shortened to fit a test: free-
/// wheeling from 10 s, at least 5 s above 0.95 × 0.5 rad/s, then two load stages (0.2 of
/// rated torque ramped over 20 s and held 10 s, then 1.0 over 20 s, held 10 s).
fn startup_discon() -> (tempfile::TempDir, PathBuf) {
    edited_discon_keys(&STARTUP_EDITS)
}

/// `startup_discon`'s edits of ROSCO's 5-MW DISCON.IN.
const STARTUP_EDITS: [(&str, &str); 8] = [
    ("SU_Mode", "1"),
    ("SU_StartTime", "10.0"),
    ("SU_FW_MinDuration", "5.0"),
    ("SU_RotorSpeedThresh", "0.5"),
    ("SU_LoadStages_N", "2"),
    ("SU_LoadStages", "0.2 1.0"),
    ("SU_LoadRampDuration", "20.0 20.0"),
    ("SU_LoadHoldDuration", "10.0 10.0"),
];

/// Open loop with ROSCO's start-up (SU_Mode 1, `startup_discon`): 160 s in turbulence at
/// 12 m/s (class B), from idling feathered at 90° and 3 rpm with the library in the loop:
/// held to 10 s, free-wheeling, both load stages, then production. The built-in's demands
/// follow the library's call by call within the bounds of the production case. Measured when
/// written: 2.5e-5 of VS_RtTq and 6.2e-4°; with ROSCO 2.10.3's free-wheeling set point (the
/// rotor-speed threshold not multiplied by the gearbox ratio) the pitch was 23° apart.
#[test]
fn open_loop_startup_matches_the_library() {
    let Some(lib) = common::rosco_lib() else {
        return;
    };
    let (_d, discon) = startup_discon();
    let params = gale::turbine::discon::read_discon(&discon, false).unwrap();
    let su = params.su.clone().expect("SU_Mode 1 read");
    assert_eq!(su.load_stages, [0.2, 1.0]);
    let (_dir, toml) = nrel5mw_with(&library_controller(&lib, &discon));
    let (prep, hist) = startup_histories(&toml);
    let at = |t: f64| hist[(t / 0.0125).round() as usize];
    for t in [
        5.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0, 105.0, 120.0, 135.0, 159.0,
    ] {
        let s = at(t);
        eprintln!(
            "library at {t:5.1} s: rotor {:.3} rad/s, pitch {:.2} deg, torque {:.0} N·m",
            s.omega,
            s.pitch.to_degrees(),
            s.gen_tq
        );
    }
    // Held feathered to 10 s; no torque while free-wheeling (to 30 s at least); in production
    // at the end.
    assert!((at(9.9).pitch - params.pc_max_pit).abs() < 1e-6);
    assert!(hist[..2400].iter().all(|s| s.gen_tq == 0.0));
    assert!(at(159.0).gen_tq > 0.9 * params.vs_rt_tq);
    let r = open_loop(&prep, &hist, &lib, &discon);
    assert!(r.calls >= 12_800);
    assert!(r.worst_tq < 2e-4, "{r:?}");
    assert!(r.worst_pitch < 0.005, "{r:?}");
}

/// The instance's state at every controller step of 160 s of a start-up on `toml` (whose
/// controller library has ROSCO's start-up on): turbulence at 12 m/s (class B), from idling
/// feathered at 90° and 3 rpm.
fn startup_histories(toml: &Path) -> (gale::ensemble::Prepared, Vec<InstanceState>) {
    let text = format!(
        "name = \"rosco-startup\"\nturbine = {:?}\nwind_speeds = [12.0]\nseeds = 1\nsweep_seed = 7\nduration_s = 160.0\ntransient_s = 0.0\ndt_s = 0.0125\ncontroller_dt_s = 0.0125\ndecimation = 1\nwind_class = \"I\"\nturbulence_class = \"B\"\n[turbulence]\ngrid = 9\nsize_m = 145.0\ndt_s = 0.1\n[initial]\npitch_deg = 90.0\nrotor_speed_rpm = 3.0\n",
        toml.display().to_string()
    );
    states_of(prepare(&common::spec(&text), "<test>").unwrap())
}

/// ROSCO's smooth step (`sigma` in ROSCO's Functions.f90) from `y0` at `x0` to `y1` at `x1`,
/// written out again here: 3s² − 2s³ in s = (x − x0)/(x1 − x0).
fn smooth_step(x: f64, x0: f64, x1: f64, y0: f64, y1: f64) -> f64 {
    let s = ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
    y0 + (y1 - y0) * s * s * (3.0 - 2.0 * s)
}

/// A start-up (DLC 3.1) with the built-in ROSCO flies ROSCO's own start-up (`startup_discon`,
/// with VS_ConstPower 0 so that the torque limit is VS_RtTq times the torque rating), begun
/// at the spec's `event_time_s` (25 s, replacing DISCON.IN's SU_StartTime of 10 s), in steady
/// 12 m/s wind without shear. The case starts idling feathered at PC_MaxPit (the turbine has
/// no `[supervisory]`), generator off. The traces follow the sequence's parameters:
/// - the pitch is held at PC_MaxPit to the event; the torque is 0 until free-wheeling has
///   lasted SU_FW_MinDuration (5 s) above 0.95 SU_RotorSpeedThresh;
/// - from the first torque, for the first load stage's ramp and hold (30 s), the torque stays
///   under VS_RtTq · sigma(t; 0 → 0.2 over 20 s) (within 1e-4 of VS_RtTq: the one call by
///   which the stage's start is not seen in the output), and for the second stage's ramp
///   under VS_RtTq · sigma(0.2 → 1);
/// - the pitch never moves faster than PC_MaxRat, the torque never faster than VS_MaxRat;
/// - at the end the turbine is producing: rotor speed within 1 % of PC_RefSpd / WE_GearboxRatio,
///   torque above 0.9 VS_RtTq (setpoint smoothing keeps it under VS_RtTq near rated).
///
/// With a DISCON.IN without SU_Mode 1 the start-up is refused naming SU_Mode.
#[test]
fn a_startup_dlc_flies_roscos_startup() {
    let mut edits = STARTUP_EDITS.to_vec();
    edits.push(("VS_ConstPower", "0"));
    let (_d, discon) = edited_discon_keys(&edits);
    let params = gale::turbine::discon::read_discon(&discon, false).unwrap();
    let controller = format!(
        "kind = \"rosco\"\ninput = {:?}",
        discon.display().to_string()
    );
    let (_dir, toml) = nrel5mw_with(&controller);
    let dt = 0.0125;
    let event = 25.0;
    let text = format!(
        "name = \"rosco-startup\"\nmode = \"startup\"\nturbine = {:?}\nwind_speeds = [12.0]\nduration_s = 180.0\ntransient_s = 0.0\nevent_time_s = {event}\ndt_s = {dt}\ncontroller_dt_s = {dt}\ndecimation = 1\n[aero]\nshear = \"none\"\n",
        toml.display().to_string()
    );
    let prep = common::prepared(&text);
    let out = common::run_cpu(&prep, true);
    assert_eq!(out.results[0].status.as_str(), "ok");
    let n = gale::model::channels::CHANNELS.len();
    let col = |name: &str| {
        let c = gale::model::channels::index_of(name).unwrap();
        out.timeseries.as_ref().unwrap()[0]
            .chunks(n)
            .map(|s| s[c] as f64)
            .collect::<Vec<_>>()
    };
    let (pitch, tq, rpm) = (col("BldPitch1"), col("GenTq"), col("RotSpeed"));
    let feather = (params.pc_max_pit as f64).to_degrees();
    let rt = params.vs_rt_tq as f64 / 1000.0;
    let k_event = (event / dt) as usize;
    assert!(
        pitch[..=k_event]
            .iter()
            .all(|&p| (p - feather).abs() < 1e-4)
    );
    assert!(
        pitch[k_event + 160] < feather - 1.0,
        "{}",
        pitch[k_event + 160]
    );
    let k2 = tq
        .iter()
        .position(|&q| q > 0.0)
        .expect("the generator engaged");
    let t2 = (k2 - 1) as f64 * dt;
    assert!(t2 >= event + 5.0, "{t2}");
    eprintln!(
        "start-up: event {event} s, first torque at {:.4} s ({:.2} rpm), end {:.3} rpm, {:.2} kN·m, {:.2} deg",
        k2 as f64 * dt,
        rpm[k2],
        rpm.last().unwrap(),
        tq.last().unwrap(),
        pitch.last().unwrap()
    );
    let mut worst = f64::MIN;
    for (k, &q) in tq.iter().enumerate().skip(k2) {
        let t = k as f64 * dt;
        let limit = if t < t2 + 30.0 {
            smooth_step(t, t2, t2 + 20.0, 0.0, 0.2)
        } else if t < t2 + 50.0 {
            smooth_step(t, t2 + 30.0, t2 + 50.0, 0.2, 1.0)
        } else {
            break;
        };
        worst = worst.max(q / rt - limit);
    }
    eprintln!("torque over VS_RtTq · its rating: largest excess {worst:.2e}");
    assert!(worst < 1e-4, "{worst}");
    // The torque did follow the first stage's rating (not merely stay under it).
    let k_hold = k2 + (25.0 / dt) as usize;
    assert!((tq[k_hold] / rt - 0.2).abs() < 1e-3, "{}", tq[k_hold] / rt);
    let pmax = (params.pc_max_rat as f64).to_degrees() * dt;
    let qmax = params.vs_max_rat as f64 / 1000.0 * dt;
    for k in 1..tq.len() {
        assert!(
            (pitch[k] - pitch[k - 1]).abs() <= pmax * (1.0 + 1e-4) + 1e-6,
            "{k}"
        );
        assert!(
            (tq[k] - tq[k - 1]).abs() <= qmax * (1.0 + 1e-4) + 1e-6,
            "{k}"
        );
    }
    let rated_rpm = params.pc_ref_spd as f64 / params.we_gearbox_ratio as f64 * 30.0 / PI;
    assert!((rpm.last().unwrap() / rated_rpm - 1.0).abs() < 0.01);
    assert!(*tq.last().unwrap() > 0.9 * rt);

    let (_dir, toml) = nrel5mw_with(&builtin_controller());
    let text = format!(
        "name = \"refused\"\nmode = \"startup\"\nturbine = {:?}\nwind_speeds = [13.0]\nduration_s = 10.0\ntransient_s = 0.0\ndt_s = 0.0125\n",
        toml.display().to_string()
    );
    let e = prepare(&common::spec(&text), "<test>")
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("SU_Mode"), "{e}");
}
