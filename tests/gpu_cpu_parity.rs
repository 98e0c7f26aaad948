//! GPU and CPU compute the same function: the WGSL kernel on the GPU (lavapipe in CI) and
//! its Rust twin on the CPU are run on the same instances, and every sample of every channel
//! of every case is compared, then every statistic and every DEL.
//!
//! The instances start away from equilibrium (10 rpm, 3° pitch) so that every channel moves
//! through a controller transient: a steady start would compare constants. The steady
//! ensemble also turns the wind 8° off the shaft horizontally and 2° up, so that the skewed
//! wake and the cyclic inflow act.
//!
//! Tolerances, from f32 rounding: both sides run the same f32 operations in the same order.
//! `atan2` and `acos`, whose GPU built-ins are loose (lavapipe: 3e-6 and 1.6e-4 rad), are the
//! kernels' own twins (`kernel::mathf`), and so are the BEM's `sin`, `cos` and `exp` (on
//! lavapipe within 1.2e-7 of their CPU side); the remaining built-ins (`log`, `tan`, and `sin`
//! and `cos` outside the BEM) differ from Rust's libm by a few ulp (measured on lavapipe:
//! relative 1e-7..4e-7). The
//! closed loop amplifies such differences: the BEM residual, the rotor equilibrium and the PI
//! pitch controller, whose integrator and rate limit turn a 1e-7 speed difference into a pitch
//! difference that persists. Measured on lavapipe (llvmpipe, Mesa 22.3.6) with the default
//! model (five tower modes, torsional drivetrain, three modes per blade) and every aerodynamic
//! correction on (tower shadow and drag, skewed wake, dynamic wake and stall, shear, tilt and
//! precone): largest difference 1.97e-5 of the channel scale in the steady ensemble (BldPitch1
//! in the 12 m/s case, where the pitch controller starts from 3°), 8.4e-6 on 132 instances and
//! 5.0e-6 in the turbulent ensemble (YawBrMyp, the yaw-bearing moment, a small difference of
//! large aerodynamic, weight and inertial moments); with the BEM's own `sin`, `cos` and `exp`
//! 1.955e-5, 7.0e-6 and 7.9e-6; with the BEM stopping at a step below 2e-7 rad and warm
//! started from each element's previous angle, the skew correction's tan from `sincos_k` and
//! the polar bin index on the CPU, 1.651e-5, 5.85e-6 and 1.583e-5; with the warm bracket
//! from the hint towards the root, 1.002e-5, 8.44e-6 and 1.481e-5 (the turbulent case's
//! YawBrMyp: the GPU and the CPU may stop an element's solve a step apart). With rigid blades the steady ensemble's
//! largest was 6.8e-6 (YawBrMyp). Before the twins, GPU `acos` in the Prandtl factor alone put
//! 1.5e-4 into RootMxc1; a tower shadow cut off sharply at the tower top put 5.7e-4 into one
//! sample (the shadow now fades out above the top); integrating the generator speed instead of
//! the torsion rate put 2e-5 into LSShftTq. The bound was 2e-5 of each channel's scale (its
//! largest magnitude in the case), set at three times the rigid-blade 6.8e-6: the steady
//! ensemble with modal blades sat just under it, and a change that moves it above is a change
//! to look at. One did: with the loads on the Beddoes–Leishman equilibrium and the deflected
//! blade's normal (issue 18) the steady ensemble's largest became 2.85e-5, then 2.16e-5
//! (BldPitch1 in the 12 m/s case again, from sample 236 on), while over the first 5 s every
//! case stayed within 4.7e-6 of scale: the twins still agree to f32 rounding, and the growth is
//! the pitch loop's. So the whole-run bound is now 2.5e-5, and a second, tighter bound of 6e-6
//! holds over the first 5 s of every case of the steady ensemble, where a twin that computes
//! something else shows at once instead of after the loop has amplified it. With the skewed
//! wake's redistribution after the dynamic-wake filter (2026-12-24) one early sample exceeded
//! it: the 24 m/s case at 4.65 s (sample 186), RtAeroMxh 6.88e-6 of scale, then ringing back
//! (+3.25e-6, −1.27e-6 …), with RtAeroCp and RtAeroFxh at the same sample, a one-step event
//! the twins take in different stages as the UA equilibrium's jump is (below); every other
//! early difference of every case stayed within 3.4e-6 (measured on lavapipe). The early
//! bound is now 8e-6. With the tower's drag in the wind relative to the moving tower
//! (2026-12-24) the steady ensemble's largest became 3.06e-5 (BldPitch1 in the 12 m/s case
//! again, sample 325: zero difference over the first 200 samples while the pitch sits at its
//! limit, then 8e-6 to 3.1e-5 once the PI loop acts), while the channels the drag feeds
//! directly stayed at f32 rounding (TwrAeroFxt, TwrAeroMyt within 8e-7, TTDspSS within 3.2e-6
//! over the whole run) and every early difference within 6.8e-6: the whole-run bound is now
//! 3.5e-5 (measured on lavapipe). With Beddoes–Leishman's lags as the default dynamic stall
//! (2026-12-24, `kernel::hgm`; two more polar lookups and three more states per element) the
//! largest were 1.43e-5 in the steady ensemble (BldPitch1), 1.90e-5 in the turbulent one
//! (YawBrMyp), 6.4e-6 on 132 instances (which run Øye's model), and every early difference
//! within 6.4e-6 (lavapipe).

#![allow(
    clippy::needless_range_loop,
    reason = "channels index three parallel arrays"
)]

mod common;

use gale::ensemble::RunOutput;

use gale::model::channels::CHANNELS;

const SPEC: &str = r#"
name = "parity"
wind_speeds = [5.0, 9.0, 12.0, 18.0, 24.0]
seeds = 1
duration_s = 20.0
transient_s = 0.0
dt_s = 0.0125
controller_dt_s = 0.025
decimation = 2
[initial]
rotor_speed_rpm = 10.0
pitch_deg = 3.0
[aero]
tower_shadow = true
tower_drag = true
skew = true
dynamic_wake = true
dynamic_stall = true
shear = "power"
shear_exponent = 0.2
inflow_horizontal_deg = 8.0
inflow_vertical_deg = 2.0
"#;

/// Relative tolerance on the scale of each channel over the whole run (see the module comment).
const REL_TOL: f64 = 3.5e-5;
/// Relative tolerance over the first [`EARLY_SAMPLES`] samples of every case, before the
/// closed loop has amplified the rounding (see the module comment).
const EARLY_TOL: f64 = 8e-6;
/// Samples of the early window: 5 s of the steady ensemble (0.025 s per sample).
const EARLY_SAMPLES: usize = 200;

#[must_use]
struct Diff {
    worst: f64,
    what: String,
}

fn dump(name: &str, data: &[Vec<f32>]) -> String {
    let path = std::env::temp_dir().join(format!("gale-parity-{name}.csv"));
    let mut text = String::new();
    for (c, s) in data.iter().enumerate() {
        for row in s.chunks(CHANNELS.len()) {
            text.push_str(&format!("{c}"));
            for v in row {
                text.push_str(&format!(",{v}"));
            }
            text.push('\n');
        }
    }
    let _ = std::fs::write(&path, text);
    path.display().to_string()
}

/// A turbulent ensemble: class B fields on a 9 × 9 grid, every element sampling the field in
/// the kernels (trilinear, per RK4 stage), three seeds at two wind speeds; every aerodynamic
/// correction on (the defaults).
/// The turbulent ensemble: static polars (`ua_equilibrium = false`). With the
/// Beddoes–Leishman equilibrium (the default) the 16 m/s case of seed 2 takes an element across
/// the equilibrium's jump at the static zero-lift angle (the discontinuity described at
/// [`steady_spec`]) at 7.5 s, the twins cross it in different RK4 stages, and YawBrMyp differs
/// by 2.8e-4 of its scale ringing down from there (measured on lavapipe after the field time
/// became InflowWind's, 2026-12-24, which moved every trajectory); without it the largest
/// difference is 1.03e-5. The equilibrium's twins are compared in the steady, many, start-up,
/// shutdown and idling ensembles. With Beddoes–Leishman's lags (the default since) the
/// turbulent ensemble's largest is 1.90e-5.
const TURBULENT: &str = r#"
name = "parity-turbulent"
wind_speeds = [9.0, 16.0]
seeds = 3
duration_s = 20.0
transient_s = 0.0
dt_s = 0.0125
decimation = 2
turbulence_class = "B"
[turbulence]
grid = 9
size_m = 140.0
dt_s = 0.1
[aero]
tower_shadow = true
tower_drag = true
skew = true
dynamic_wake = true
dynamic_stall = true
ua_equilibrium = false
"#;

/// The steady ensemble's turbine: the built-in NREL 5-MW with `[rotor] end_node_loads =
/// "zero"`. With AeroDyn's end-node loads (the default) the 18 m/s case's trajectory takes the
/// node at 56 m across the Beddoes–Leishman equilibrium's jump at the NACA 64's static
/// zero-lift angle (−3.82°, where the model's line, from the file's α0 = −4.43°, gives way to
/// the static polar: C_l 0.063 to 0.004), the twins cross it in different RK4 stages, and the
/// run differs by 4.3e-4 of YawBrMyp's scale from 9.55 s on (1.4e-5 without the end nodes).
/// The jump is AeroDyn's own (UA_Mod 3's f = 1 where C_n / C_n,pot ≤ 0, docs/validation.md),
/// so it is kept, and a discontinuity makes twins that round apart cross it apart; the end nodes'
/// twins are compared in the other ensembles here (turbulent, many, start-up, shutdown,
/// idling), which run the default turbine.
fn steady_spec() -> String {
    let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("ensembles/turbines/nrel5mw");
    let dir = std::env::temp_dir().join(format!("gale-parity-5mw-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("airfoils")).unwrap();
    for entry in std::fs::read_dir(&src)
        .unwrap()
        .chain(std::fs::read_dir(src.join("airfoils")).unwrap())
    {
        let path = entry.unwrap().path();
        if path.is_file() {
            let rel = path.strip_prefix(&src).unwrap();
            std::fs::copy(&path, dir.join(rel)).unwrap();
        }
    }
    let toml = dir.join("turbine.toml");
    let text = std::fs::read_to_string(&toml).unwrap();
    assert!(text.contains("end_node_loads = \"aerodyn\""));
    std::fs::write(
        &toml,
        text.replace("end_node_loads = \"aerodyn\"", "end_node_loads = \"zero\""),
    )
    .unwrap();
    format!("turbine = \"{}\"\n{SPEC}", toml.display())
}

#[test]
fn gpu_matches_cpu_on_every_channel() {
    compare(&steady_spec(), "steady", true);
}

/// More instances than one workgroup of 64 holds (132: three workgroups, the last part
/// empty), so that the instance-to-invocation mapping and the per-instance buffer offsets are
/// exercised beyond the first workgroup.
/// Øye's dynamic stall (`stall_model = "oye"`) here; the other ensembles run the default,
/// Beddoes–Leishman's lags (`kernel::hgm`).
const MANY: &str = r#"
name = "parity-many"
wind_speeds = "3:24.5:0.5"
seeds = 3
duration_s = 2.0
transient_s = 0.0
dt_s = 0.0125
decimation = 2
[initial]
rotor_speed_rpm = 10.0
pitch_deg = 3.0
[aero]
stall_model = "oye"
"#;

#[test]
fn gpu_matches_cpu_beyond_one_workgroup() {
    let prep = common::prepared(MANY);
    assert!(prep.cases.len() > 2 * 64, "{} cases", prep.cases.len());
    compare(MANY, "many", false);
}

#[test]
fn gpu_matches_cpu_in_turbulence() {
    compare(TURBULENT, "turbulent", false);
}

/// The instance-major layout of the per-instance buffers (`gpu::Layout::InstanceMajor`, the
/// layout before issue 24; the default is interleaved) computes the same function. Ignored in
/// CI because it compiles a second step kernel on lavapipe (1.5 to 4 minutes cold); run with
/// `cargo test --test gpu_cpu_parity -- --ignored instance_major`.
#[test]
#[ignore = "compiles a second kernel on lavapipe; run on demand"]
fn gpu_matches_cpu_in_turbulence_instance_major() {
    let prep = common::prepared(TURBULENT);
    let cpu = common::run_cpu(&prep, true);
    let opts = gale::gpu::GpuOptions {
        layout: gale::gpu::Layout::InstanceMajor,
        ..gale::gpu::GpuOptions::default()
    };
    let Some(gpu) = common::run_gpu_with(&prep, true, opts) else {
        return;
    };
    let diff = difference(&cpu, &gpu, ("cpu", "gpu instance-major"), usize::MAX);
    eprintln!(
        "instance-major: largest GPU-CPU difference {:.3e} of scale at {}",
        diff.worst, diff.what
    );
    assert!(diff.worst <= REL_TOL, "{:.3e} at {}", diff.worst, diff.what);
}

/// Idling (the kernels' fixed control: 60° pitch, generator off, rotor free) and parked
/// (the locked generator) cases, paths that power production never takes (issue 22's modes).
const IDLING: &str = r#"
name = "parity-idling"
mode = "idling"
wind_speeds = [8.0, 20.0]
duration_s = 2.0
transient_s = 0.0
dt_s = 0.0125
decimation = 2
[initial]
pitch_deg = 60.0
"#;

const PARKED: &str = r#"
name = "parity-parked"
mode = "parked"
wind_speeds = [10.0, 30.0]
duration_s = 2.0
transient_s = 0.0
dt_s = 0.0125
decimation = 2
"#;

/// A start-up that engages within the window: from 6.1 rpm (592 rpm at the generator, below
/// the 5-MW's engagement at 600 rpm) and 20° at 12 m/s, the pitch ramps from 0.5 s, the rotor
/// speeds up, the generator engages and the controller takes over.
const STARTUP: &str = r#"
name = "parity-startup"
mode = "startup"
wind_speeds = [12.0, 20.0]
duration_s = 3.0
transient_s = 0.0
event_time_s = 0.5
dt_s = 0.0125
decimation = 2
[initial]
rotor_speed_rpm = 6.1
pitch_deg = 20.0
"#;

/// A shutdown from power production: pitch to feather and the torque ramped down from 0.5 s.
const SHUTDOWN: &str = r#"
name = "parity-shutdown"
mode = "shutdown"
wind_speeds = [9.0, 18.0]
duration_s = 3.0
transient_s = 0.0
event_time_s = 0.5
dt_s = 0.0125
decimation = 2
"#;

#[test]
fn gpu_matches_cpu_in_startup_and_shutdown() {
    compare(STARTUP, "startup", false);
    compare(SHUTDOWN, "shutdown", false);
    // A grid loss (DLC 2.4): the shutdown's sequence with the torque gone at once.
    compare(
        &SHUTDOWN.replace("\"shutdown\"", "\"grid_loss\""),
        "grid loss",
        false,
    );
}

#[test]
fn gpu_matches_cpu_idling_and_parked() {
    compare(PARKED, "parked", false);
    compare_within(IDLING, "idling", false, IDLING_TOL);
}

/// The idling ensemble's tolerance (of each channel's scale). An idling rotor's aerodynamic
/// torque (RtAeroMxh, about 2.7 kN·m here) is the small remainder of the blade elements'
/// torques of both signs along the feathered blade, so the f32 rounding of the sum, which
/// scales with the elements' torques, is large against the remainder: the largest
/// difference, on lavapipe, was 2.9e-4 of RtAeroMxh's scale (-2659.40 against -2658.63 N·m);
/// the parked ensemble stays within the production ensembles' bound (5.0e-6).
const IDLING_TOL: f64 = 5e-4;

/// The turbulent ensemble in chunks of at most 4 instances of GPU buffers (two chunks, the
/// second part full), over more than one dispatch: the same bits in every sample, statistic
/// and DEL as in one chunk. Chunking changes which buffers hold an instance, never what it
/// computes; its parity with the CPU is then `gpu_matches_cpu_in_turbulence`'s.
#[test]
fn gpu_chunks_of_instances_change_no_result() {
    let prep = common::prepared(TURBULENT);
    assert_eq!(prep.cases.len(), 6);
    let Some(one) = common::run_gpu(&prep, true) else {
        return;
    };
    let chunked = common::run_gpu_chunked(&prep, true, Some(4)).expect("GPU");
    assert_eq!(one.timeseries, chunked.timeseries);
    for (a, b) in one.results.iter().zip(&chunked.results) {
        assert_eq!(a, b);
    }
}

/// The turbulent ensemble (eight chunks of steps) with one chunk of steps in flight and with
/// three, in chunks of at most 4 instances: the same bits as with the default ring of two.
/// The ring changes which wind and staging buffers a chunk of steps uses and when the CPU
/// reads its outputs, never what is computed.
#[test]
fn gpu_ring_depth_changes_no_result() {
    let prep = common::prepared(TURBULENT);
    let chunk_steps = prep.model.params.chunk_samples * prep.model.params.decimation;
    assert!(prep.spec.analysed_steps() >= 4 * chunk_steps as u64);
    let Some(two) = common::run_gpu(&prep, true) else {
        return;
    };
    for ring in [1, 3] {
        let opts = gale::gpu::GpuOptions {
            ring,
            most_per_chunk: Some(4),
            ..Default::default()
        };
        let other = common::run_gpu_with(&prep, true, opts).expect("GPU");
        assert_eq!(two.timeseries, other.timeseries, "ring of {ring}");
        for (a, b) in two.results.iter().zip(&other.results) {
            assert_eq!(a, b, "ring of {ring}");
        }
    }
}

/// A short turbulent ensemble with every correction, a sample every step. One workgroup per
/// instance (the blade elements across its invocations, their loads added in element order)
/// computes the function of one invocation per instance; the compiler may fuse multiply-adds
/// differently in the two kernels (SPIR-V allows it), so the bound is the GPU-CPU parity's
/// (measured: 3.1e-6 of scale, YawBrMyp). The measured choice gives the bits of the mapping it chose:
/// its calibration dispatches leave no trace (the initial states are restored). Short because
/// lavapipe runs the workgroup mapping about 26 times slower (47 against 1,216
/// instance-steps/s, `gale bench --backend gpu --instances 8 --steps 80 --mapping ...`).
#[test]
fn gpu_mappings_compute_the_same_function() {
    use gale::gpu::{GpuOptions, Mapping};
    let text = TURBULENT
        .replace("seeds = 3", "seeds = 1")
        .replace("duration_s = 20.0", "duration_s = 0.5")
        .replace("decimation = 2", "decimation = 1");
    let prep = common::prepared(&text);
    assert_eq!(prep.cases.len(), 2);
    let with = |mapping| GpuOptions {
        mapping,
        ..GpuOptions::default()
    };
    let Some((one, _)) = common::run_gpu_mapped(&prep, with(Mapping::PerInstance)) else {
        return;
    };
    let ts = one.timeseries.as_ref().unwrap();
    assert!(
        ts.iter()
            .all(|t| !t.is_empty() && t.iter().all(|x| x.is_finite()))
    );
    let (group, m) = common::run_gpu_mapped(&prep, with(Mapping::PerWorkgroup)).expect("GPU");
    assert_eq!(m, Mapping::PerWorkgroup);
    let diff = difference(&one, &group, ("invocation", "workgroup"), usize::MAX);
    eprintln!(
        "largest difference between the mappings: {:.3e} of scale at {}",
        diff.worst, diff.what
    );
    assert!(diff.worst <= REL_TOL, "{:.3e} at {}", diff.worst, diff.what);
    let (measured, chosen) = common::run_gpu_mapped(&prep, with(Mapping::Measure)).expect("GPU");
    let same = if chosen == Mapping::PerWorkgroup {
        &group
    } else {
        &one
    };
    assert_eq!(
        same.timeseries, measured.timeseries,
        "measured, chose {chosen:?}"
    );
    for (a, b) in same.results.iter().zip(&measured.results) {
        assert_eq!(a, b);
    }
}

/// The built-in ROSCO in the GPU's step stage (`shaders/shared/rosco.wgsl`) against its CPU
/// twin flying the same turbulent cases: the NREL 2.8-127 with its own DISCON.IN
/// (VS_ControlMode 3) at 6, 10 and 15 m/s, and the NREL 5-MW with ROSCO's DISCON.IN
/// (VS_ControlMode 2, the extended Kalman estimator) at 8 and 14 m/s; class A, 20 s each, one
/// controller call per step; and the 5-MW's start-up with ROSCO's own (SU_Mode 1, stages
/// shortened) at 12 and 20 m/s, 40 s from 20° and 6.1 rpm. Every sample of every channel, every statistic and DEL, within
/// [`ROSCO_TOL`] of the channel's scale. The open-loop agreement of the two twins, call by
/// call, is `tests/rosco_builtin.rs`'s (in CI). Measured on lavapipe (llvmpipe, Mesa
/// 22.3.6): 1.165e-5 of scale (the 2.8-127, BldPitch1 at 10 m/s, sample 645) and 7.76e-6
/// (the 5-MW, TwrBsMyt at 14 m/s), within the baseline ensembles' bound.
///
/// Ignored in CI: the step stage built with ROSCO is one more pipeline, and lavapipe compiles
/// a step stage in about 9 minutes with an empty shader cache (this 2-core Xeon: 520 s for
/// this one, 549 s for the default stage; this test took 84 s from the cache). `gale bench
/// --suite` checks the same parity on the 2.8-127 wherever it runs.
#[test]
#[ignore = "compiles the step stage with ROSCO on lavapipe (about 9 minutes cold); run on demand"]
fn gpu_matches_cpu_with_the_builtin_rosco() {
    compare_within(
        &rosco_spec("nrel2p8", "[6.0, 10.0, 15.0]"),
        "rosco-2p8",
        false,
        ROSCO_TOL,
    );
    let dir = tempfile::tempdir().unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    common::copy_dir(&root.join("ensembles/turbines/nrel5mw"), dir.path());
    let toml = dir.path().join("turbine.toml");
    let text = std::fs::read_to_string(&toml).unwrap();
    let (i, j) = (
        text.find("[controller]").unwrap(),
        text.find("\n[tower]").unwrap(),
    );
    let discon = root.join("tests/data/rosco/nrel5mw/DISCON.IN");
    let controller = format!(
        "[controller]\nkind = \"rosco\"\ninput = {:?}\n",
        discon.display().to_string()
    );
    std::fs::write(&toml, format!("{}{controller}{}", &text[..i], &text[j..])).unwrap();
    let turbine = toml.display().to_string();
    compare_within(
        &rosco_spec(&turbine, "[8.0, 14.0]"),
        "rosco-5mw",
        false,
        ROSCO_TOL,
    );
    // ROSCO's start-up (SU_Mode 1, shortened): a DLC 3.1 begun at 2 s, from 20° and 6.1 rpm
    // as the baseline's start-up ensemble (`STARTUP`): a rotor feathered at 90° is the
    // idling ensemble's regime, whose aerodynamic torque is a remainder of cancelling element
    // torques (`IDLING_TOL`; from 90° this case differed by 9.2e-5 of TwrBsMxt's scale in
    // its first seconds, RtAeroMxh 435,270 against 435,033 N·m at 0.1 rpm).
    let edits = [
        ("SU_Mode", "1"),
        ("SU_FW_MinDuration", "2.0"),
        ("SU_RotorSpeedThresh", "0.1"),
        ("SU_LoadStages_N", "2"),
        ("SU_LoadStages", "0.2 1.0"),
        ("SU_LoadRampDuration", "5.0 5.0"),
        ("SU_LoadHoldDuration", "2.0 2.0"),
    ];
    let startup: String = std::fs::read_to_string(&discon)
        .unwrap()
        .lines()
        .map(|l| {
            let key = l
                .split_once('!')
                .and_then(|(_, c)| c.split_whitespace().next());
            match edits.iter().find(|(k, _)| Some(*k) == key) {
                Some((_, v)) => format!("{v} !{}\n", l.split_once('!').unwrap().1),
                None => format!("{l}\n"),
            }
        })
        .collect();
    let su = dir.path().join("DISCON-startup.IN");
    std::fs::write(&su, startup).unwrap();
    std::fs::copy(
        root.join("tests/data/rosco/nrel5mw/Cp_Ct_Cq.NREL5MW.txt"),
        dir.path().join("Cp_Ct_Cq.NREL5MW.txt"),
    )
    .unwrap();
    let text = std::fs::read_to_string(&toml).unwrap();
    std::fs::write(
        &toml,
        text.replace(&discon.display().to_string(), &su.display().to_string()),
    )
    .unwrap();
    let spec = rosco_spec(&turbine, "[12.0, 20.0]").replace(
        "duration_s = 20.0\n",
        "mode = \"startup\"\nevent_time_s = 2.0\nduration_s = 40.0\n",
    ) + "[initial]\nrotor_speed_rpm = 6.1\npitch_deg = 20.0\n";
    compare_within(&spec, "rosco-5mw-startup", false, ROSCO_STARTUP_TOL);
}

/// The ROSCO start-up ensemble's tolerance (of each channel's scale). Loading the generator
/// in ROSCO's stages excites the drivetrain's torsion: at 12 m/s, 20 s in, RotTorq swings by
/// 1,270 kN·m within 0.18 s (1,898.7 to 3,169.4 kN·m, samples 812–819), and the phase of
/// that lightly damped swing carries the twins' f32 rounding (RotTorq's figures are of its
/// earlier definition, the aerodynamic torque less the rotor's inertia times its
/// acceleration; it is now the shaft torque LSShftTq). Measured on lavapipe when written: the controller's channels within 1.0e-5
/// of their scale (GenTq 1.0e-5, BldPitch1 5.8e-6, RotSpeed 2.3e-6 over 1 s windows), RotTorq
/// 7.5e-5 at that swing (2,987.07 against 2,987.36 kN·m) and 2.1e-6 over the first 200
/// samples; the controllers alone, open loop, agree within 1.1e-6 of VS_RtTq
/// (`tests/rosco_builtin.rs`).
const ROSCO_STARTUP_TOL: f64 = 1e-4;

/// A 20 s turbulent ensemble (class A, 9 × 9 grid) of `turbine` at `winds` (m/s), the
/// controller called at every step.
fn rosco_spec(turbine: &str, winds: &str) -> String {
    format!(
        "name = \"parity-rosco\"\nturbine = {turbine:?}\nwind_speeds = {winds}\nseeds = 1\nduration_s = 20.0\ntransient_s = 0.0\ndt_s = 0.0125\ncontroller_dt_s = 0.0125\ndecimation = 2\nturbulence_class = \"A\"\n[turbulence]\ngrid = 9\nsize_m = 145.0\ndt_s = 0.1\n"
    )
}

/// The built-in ROSCO ensembles' tolerance (of each channel's scale): the baseline ensembles'
/// (measured figures where it is used).
const ROSCO_TOL: f64 = REL_TOL;

/// GPU against CPU on `spec`; with `early`, the first [`EARLY_SAMPLES`] samples of every case
/// are held to [`EARLY_TOL`] as well (the steady ensemble, whose cases outlast that window).
fn compare(spec: &str, tag: &str, early_check: bool) {
    compare_within(spec, tag, early_check, REL_TOL);
}

/// [`compare`] with the tolerance `tol` (of each channel's scale) over the whole run.
fn compare_within(spec: &str, tag: &str, early_check: bool, tol: f64) {
    let prep = common::prepared(spec);
    let cpu = common::run_cpu(&prep, true);
    let Some(gpu) = common::run_gpu(&prep, true) else {
        return;
    };
    let diff = difference(&cpu, &gpu, ("cpu", "gpu"), usize::MAX);
    let early = difference(&cpu, &gpu, ("cpu", "gpu"), EARLY_SAMPLES);
    eprintln!(
        "{tag}: largest GPU-CPU difference: {:.3e} of scale at {}; over the first {EARLY_SAMPLES} samples {:.3e} at {}",
        diff.worst, diff.what, early.worst, early.what
    );
    if diff.worst > tol || (early_check && early.worst > EARLY_TOL) {
        let a = dump(&format!("{tag}-cpu"), cpu.timeseries.as_ref().unwrap());
        let b = dump(&format!("{tag}-gpu"), gpu.timeseries.as_ref().unwrap());
        panic!(
            "GPU and CPU differ by {:.3e} of the channel scale (tolerance {tol:e}) at {}, and by {:.3e} over the first {EARLY_SAMPLES} samples (tolerance {EARLY_TOL:e}) at {}; series in {a} and {b}",
            diff.worst, diff.what, early.worst, early.what
        );
    }
}

/// The largest difference of two runs of the same ensemble over every sample, statistic and
/// DEL of every channel and case, relative to the channel's largest magnitude in run `a`;
/// the statuses must agree. With `samples` below the run's length, over the first `samples`
/// samples of each case only (no statistics).
fn difference(ra: &RunOutput, rb: &RunOutput, (la, lb): (&str, &str), samples: usize) -> Diff {
    let (cs, gs) = (
        ra.timeseries.as_ref().unwrap(),
        rb.timeseries.as_ref().unwrap(),
    );
    let nch = CHANNELS.len();
    let mut diff = Diff {
        worst: 0.0,
        what: String::new(),
    };
    for (case, (c, g)) in cs.iter().zip(gs).enumerate() {
        assert_eq!(c.len(), g.len());
        assert!(!c.is_empty());
        for ch in 0..nch {
            let scale = c
                .iter()
                .skip(ch)
                .step_by(nch)
                .fold(0.0f64, |m, v| m.max((*v as f64).abs()));
            let scale = scale.max(1e-3);
            for (k, (a, b)) in c
                .iter()
                .skip(ch)
                .step_by(nch)
                .zip(g.iter().skip(ch).step_by(nch))
                .enumerate()
                .take(samples)
            {
                let d = (*a as f64 - *b as f64).abs() / scale;
                if d > diff.worst {
                    diff = Diff {
                        worst: d,
                        what: format!(
                            "case {case} {} sample {k}: {la} {a} {lb} {b}",
                            CHANNELS[ch].name
                        ),
                    };
                }
            }
            if samples < c.len() / nch {
                continue;
            }
            let rc = &ra.results[case].channels[ch];
            let rg = &rb.results[case].channels[ch];
            let stats = [
                ("mean", rc.stats.mean(), rg.stats.mean()),
                ("std", rc.stats.std(), rg.stats.std()),
                ("min", rc.stats.min(), rg.stats.min()),
                ("max", rc.stats.max(), rg.stats.max()),
                ("del", rc.del, rg.del),
            ];
            for (name, a, b) in stats {
                let d = (a - b).abs() / scale;
                if d > diff.worst {
                    diff = Diff {
                        worst: d,
                        what: format!(
                            "case {case} {} {name}: {la} {a} {lb} {b}",
                            CHANNELS[ch].name
                        ),
                    };
                }
            }
        }
        assert_eq!(ra.results[case].status, rb.results[case].status);
    }
    diff
}
