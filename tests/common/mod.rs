//! Helpers shared by the integration tests.
#![allow(dead_code)]

use gale::ensemble::{CpuStepper, Prepared, RunOptions, RunOutput, Spec, prepare, run};
use gale::gpu::{GpuContext, GpuOptions, GpuStepper, Pipelines, gpu_required};

/// Parses an inline spec.
pub fn spec(text: &str) -> Spec {
    Spec::parse(text, "<test spec>").expect("test spec is valid")
}

/// Runs a prepared ensemble on the CPU.
pub fn run_cpu(prep: &Prepared, capture: bool) -> RunOutput {
    let mut s = CpuStepper::for_prepared(prep).expect("CPU stepper");
    run(
        prep,
        &mut s,
        RunOptions {
            capture,
            ..RunOptions::default()
        },
        &mut |_| {},
    )
    .expect("CPU run")
}

/// One GPU run at a time within a test binary: two lavapipe devices on two cores, each with its
/// own thread pool, beside rayon, slowed the parity tests from 15 s to 115 s.
static GPU_LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Runs a prepared ensemble on the GPU; `None` (with a loud message) where there is no
/// adapter, unless GALE_REQUIRE_GPU is set, in which case a missing adapter fails the test.
pub fn run_gpu(prep: &Prepared, capture: bool) -> Option<RunOutput> {
    run_gpu_chunked(prep, capture, None)
}

/// [`run_gpu`] with at most `most` instances per chunk of GPU buffers.
pub fn run_gpu_chunked(prep: &Prepared, capture: bool, most: Option<u32>) -> Option<RunOutput> {
    let opts = GpuOptions {
        most_per_chunk: most,
        ..GpuOptions::default()
    };
    run_gpu_with(prep, capture, opts)
}

/// [`run_gpu`] with the stepper laid out by `opts`.
pub fn run_gpu_with(prep: &Prepared, capture: bool, opts: GpuOptions) -> Option<RunOutput> {
    let most = opts.most_per_chunk;
    let (out, s) = run_gpu_stepper(prep, capture, opts)?;
    if let Some(m) = most {
        assert_eq!(s.chunks(), prep.cases.len().div_ceil(m as usize));
    }
    Some(out)
}

/// Runs a prepared ensemble on the GPU laid out by `opts`, capturing every sample; the
/// output and the instance-to-invocation mapping the stepper used. `None` as [`run_gpu`].
pub fn run_gpu_mapped(
    prep: &Prepared,
    opts: GpuOptions,
) -> Option<(RunOutput, gale::gpu::Mapping)> {
    let (out, s) = run_gpu_stepper(prep, true, opts)?;
    Some((out, s.chosen_mapping().0))
}

/// The GPU context; `None` (with a loud message) where there is no adapter, unless
/// GALE_REQUIRE_GPU is set, in which case a missing adapter fails the test.
pub fn gpu_context() -> Option<GpuContext> {
    match GpuContext::new() {
        Ok(c) => Some(c),
        Err(e) if gpu_required() => {
            panic!("GALE_REQUIRE_GPU is set but no GPU adapter is available: {e}")
        }
        Err(e) => {
            eprintln!(
                "\n*** SKIPPING GPU TEST: {e} (set GALE_REQUIRE_GPU=1 to make this a failure) ***\n"
            );
            None
        }
    }
}

/// One device for every GPU run of a test binary, and the pipelines its steppers built (one
/// per layout with and without the built-in ROSCO, the latest with the workgroup stage where
/// one had it): lavapipe compiles a
/// pipeline at its first dispatch, seconds from Mesa's disk cache and minutes without, so
/// the tests of a binary share them.
static SHARED: std::sync::OnceLock<Option<GpuContext>> = std::sync::OnceLock::new();
static PIPELINES: std::sync::Mutex<Vec<Pipelines>> = std::sync::Mutex::new(Vec::new());

/// Runs a prepared ensemble on a GPU stepper laid out by `opts` (one GPU run at a time, on the
/// binary's shared device, with its kept pipelines where `opts` names none); the output and
/// the stepper after the run. `None` as [`run_gpu`].
pub fn run_gpu_stepper(
    prep: &Prepared,
    capture: bool,
    mut opts: GpuOptions,
) -> Option<(RunOutput, GpuStepper)> {
    let _one_at_a_time = GPU_LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let ctx = SHARED.get_or_init(gpu_context).clone()?;
    let counted = opts.counted.is_some();
    let rosco = matches!(
        prep.host_controller,
        Some(gale::turbine::HostControllerSpec::Rosco(_))
    );
    let mut kept = PIPELINES.lock().unwrap_or_else(|e| e.into_inner());
    if opts.pipelines.is_none() && !counted {
        opts.pipelines = kept
            .iter()
            .find(|p| p.layout() == opts.layout && p.has_rosco() == rosco)
            .cloned();
    }
    let mut s = GpuStepper::for_prepared(ctx, prep, opts).expect("GPU set-up");
    if !counted {
        let built = s.pipelines();
        match kept
            .iter_mut()
            .find(|p| p.layout() == built.layout() && p.has_rosco() == built.has_rosco())
        {
            Some(p) if built.has_workgroup_stage() || !p.has_workgroup_stage() => *p = built,
            Some(_) => {}
            None => kept.push(built),
        }
    }
    drop(kept);
    let opts = RunOptions {
        capture,
        ..RunOptions::default()
    };
    let out = run(prep, &mut s, opts, &mut |_| {}).expect("GPU run");
    Some((out, s))
}

/// Prepares an inline spec.
pub fn prepared(text: &str) -> Prepared {
    prepare(&spec(text), "<test spec>").expect("prepare")
}

/// Kernel data of the built-in NREL 5-MW at a 0.0125 s step (for tests of the physics that do
/// not step in time).
pub fn nrel5mw_model() -> gale::model::ModelData {
    gale::model::build(
        &gale::turbine::Turbine::nrel5mw(),
        &gale::model::StepSettings::default(),
    )
    .expect("model")
}

/// Settings at step `dt` (s) with the controller at the same step, a sample per step,
/// `samples` per chunk, steady uniform wind and aerodynamic flags `flags`.
pub fn still_air(
    dt: f64,
    structure: gale::model::StructureSettings,
    flags: u32,
    samples: u32,
) -> gale::model::StepSettings {
    gale::model::StepSettings {
        dt,
        controller_dt: dt,
        decimation: 1,
        chunk_samples: samples,
        wind: None,
        aero: gale::model::AeroSettings {
            flags,
            shear: gale::model::Shear::None,
            flow_h: 0.0,
            flow_v: 0.0,
        },
        structure,
    }
}

/// The built-in NREL 5-MW with the settings of [`still_air`].
pub fn model(
    dt: f64,
    structure: gale::model::StructureSettings,
    flags: u32,
    samples: u32,
) -> gale::model::ModelData {
    gale::model::build(
        &gale::turbine::Turbine::nrel5mw(),
        &still_air(dt, structure, flags, samples),
    )
    .expect("model")
}

/// Still air, no controller, generator torque zero, no weight (the model has no gravity
/// softening, so weight would only shift the equilibrium that the free decay is about).
pub fn structural(m: &mut gale::model::ModelData) {
    m.params.ctrl_mode = gale::kernel::types::CTRL_FIXED;
    m.params.gravity = 0.0;
    for md in m.params.tower_modes.iter_mut() {
        md.gravity = 0.0;
    }
}

/// Frequency (Hz) of a decaying oscillation sampled every `dt` (s) from its zero crossings
/// about the mean (linear interpolation); at least `least` crossings are asked for.
pub fn crossing_frequency(x: &[f64], dt: f64, least: usize) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let t: Vec<f64> = x
        .windows(2)
        .enumerate()
        .filter(|(_, w)| (w[0] - mean) * (w[1] - mean) < 0.0)
        .map(|(i, w)| (i as f64 + (w[0] - mean) / (w[0] - w[1])) * dt)
        .collect();
    assert!(
        t.len() >= least,
        "{} crossings, fewer than {least}",
        t.len()
    );
    (t.len() - 1) as f64 / (2.0 * (t[t.len() - 1] - t[0]))
}

/// `steps` steps of one instance `s` in still air on the CPU twin from step 0, every step
/// recorded: `[sample][channel]`.
pub fn step_alone(
    m: &gale::model::ModelData,
    s: &mut gale::kernel::types::InstanceState,
    steps: u32,
) -> Vec<f32> {
    use gale::kernel::types::{CaseInput, Dispatch, N_CHANNELS};
    let mut out = vec![0.0f32; steps as usize * N_CHANNELS];
    let d = Dispatch {
        n_steps: steps,
        record: 1,
        n_instances: 1,
        ..Dispatch::default()
    };
    gale::kernel::step::step_instance(
        &m.buffers(),
        &CaseInput::default(),
        &[],
        &mut [],
        s,
        &d,
        &mut out,
    );
    out
}

/// A CSV of reference data: its header's names and its numeric rows (lines starting with `#`
/// are comments).
pub fn csv_table(path: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// Copies the folder `from` into `to` (created), sub-folders included.
pub fn copy_dir(from: &std::path::Path, to: &std::path::Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let dest = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_dir(&path, &dest);
        } else {
            std::fs::copy(&path, dest).unwrap();
        }
    }
}

/// `libdiscon.so` of the `rosco` wheel: `GALE_ROSCO_LIB`, or where Python finds the package.
/// `None` (the test is skipped, loudly) unless `GALE_REQUIRE_TOOLS=1`, which makes a missing
/// library a failure, as in CI.
pub fn rosco_lib() -> Option<std::path::PathBuf> {
    let found = std::env::var_os("GALE_ROSCO_LIB").map(std::path::PathBuf::from).or_else(|| {
        let o = std::process::Command::new("python3")
            .args([
                "-c",
                "import importlib.util, os; print(os.path.dirname(importlib.util.find_spec('rosco').origin))",
            ])
            .output()
            .ok()?;
        o.status.success().then(|| {
            std::path::PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()).join("lib/libdiscon.so")
        })
    });
    match found.filter(|p| p.is_file()) {
        Some(p) => Some(p),
        None if std::env::var("GALE_REQUIRE_TOOLS").as_deref() == Ok("1") => {
            panic!(
                "ROSCO's libdiscon.so not found (pip install --no-deps rosco==2.10.6, or set GALE_ROSCO_LIB)"
            )
        }
        None => {
            eprintln!(
                "SKIPPED: ROSCO's libdiscon.so not found (pip install --no-deps rosco==2.10.6)"
            );
            None
        }
    }
}

/// The NREL 2.8-127's steady schedule (`tests/data/rosco/nrel2p8/NREL-2.8-127_pitch-speed.csv`,
/// ROSCO toolbox): at wind speed `w` (m/s), column `k` (1 pitch in deg, 2 rotor speed in rpm),
/// linear between its rows.
pub fn nrel2p8_schedule() -> impl Fn(f64, usize) -> f64 {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/rosco/nrel2p8/NREL-2.8-127_pitch-speed.csv");
    let text = std::fs::read_to_string(path).unwrap();
    let rows: Vec<[f64; 3]> = text
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    move |w: f64, k: usize| {
        let i = rows.partition_point(|r| r[0] <= w).clamp(1, rows.len() - 1);
        let (lo, hi) = (rows[i - 1], rows[i]);
        lo[k] + (w - lo[0]) / (hi[0] - lo[0]) * (hi[k] - lo[k])
    }
}

/// The NREL 5-MW flown by ROSCO with its DISCON.IN (`tests/data/rosco/nrel5mw/`), steady wind
/// at 7 and 16 m/s (`out`'s two cases): holds the targets DISCON.IN was tuned to, below rated
/// the tip-speed ratio within 2 % of VS_TSRopt = 7.5 (ROSCO tracks its own wind-speed
/// estimate, so not exactly), above rated the rotor speed within 0.1 % of PC_RefSpd / 97 and
/// the generator torque within 0.5 % of VS_RtTq = 43,093.5 N·m.
pub fn assert_rosco_targets(out: &RunOutput) {
    let mean = |r: &gale::ensemble::CaseResult, name: &str| {
        r.channels[gale::model::channels::index_of(name).unwrap()]
            .stats
            .mean()
    };
    let (low, high) = (&out.results[0], &out.results[1]);
    assert_eq!(low.status.as_str(), "ok");
    assert_eq!(high.status.as_str(), "ok");
    let tsr = mean(low, "RotSpeed") * std::f64::consts::PI / 30.0 * 63.0 / 7.0;
    eprintln!(
        "7 m/s: TSR {tsr:.4}; 16 m/s: {:.4} rpm, {:.3} kN·m",
        mean(high, "RotSpeed"),
        mean(high, "GenTq")
    );
    assert!((tsr / 7.5 - 1.0).abs() < 0.02, "TSR {tsr}");
    let rated_rpm = 122.90967 / 97.0 * 30.0 / std::f64::consts::PI;
    assert!((mean(high, "RotSpeed") / rated_rpm - 1.0).abs() < 1e-3);
    assert!((mean(high, "GenTq") / 43.0935 - 1.0).abs() < 5e-3);
}

/// Damping ratio (-) and frequency (Hz) of a free decay sampled at times `t` (s): each maximum
/// less the mean of the minima either side (so a static offset drops out), a least-squares
/// line through the logarithm of those amplitudes, the decay rate over the damped angular
/// frequency from the mean period between the first and last maxima.
pub fn decay(t: &[f64], x: &[f64]) -> (f64, f64) {
    let peak =
        |i: usize, sign: f64| sign * x[i] > sign * x[i - 1] && sign * x[i] >= sign * x[i + 1];
    let maxima: Vec<usize> = (1..x.len() - 1).filter(|&i| peak(i, 1.0)).collect();
    let minima: Vec<usize> = (1..x.len() - 1).filter(|&i| peak(i, -1.0)).collect();
    let mut pts = Vec::new();
    for &i in &maxima {
        let before = minima.iter().rev().find(|&&j| j < i);
        let after = minima.iter().find(|&&j| j > i);
        if let (Some(&a), Some(&b)) = (before, after) {
            pts.push((t[i], (x[i] - 0.5 * (x[a] + x[b])).ln()));
        }
    }
    assert!(pts.len() > 20, "only {} cycles", pts.len());
    let n = pts.len() as f64;
    let (st, sy) = pts.iter().fold((0.0, 0.0), |(a, b), p| (a + p.0, b + p.1));
    let (mt, my) = (st / n, sy / n);
    let num: f64 = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum();
    let den: f64 = pts.iter().map(|p| (p.0 - mt).powi(2)).sum();
    let rate = -num / den;
    let period = (pts[pts.len() - 1].0 - pts[0].0) / (n - 1.0);
    (rate * period / (2.0 * std::f64::consts::PI), 1.0 / period)
}
