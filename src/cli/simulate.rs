//! `gale simulate`: one case's time series, every channel, and `gale steady`: the operating
//! curve of the turbine in steady uniform wind (channel means per wind speed). Both build an
//! ensemble spec from their arguments and run it like `gale run`.

use std::path::PathBuf;

use anyhow::{Context, Result, bail};

use gale::backend::{BackendArgs, make_stepper_on};
use gale::ensemble::spec::TimeseriesFormat;
use gale::ensemble::{RunOptions, RunOutput, Spec, prepare, run_observed};
use gale::io::write_atomic;
use gale::model::channels::CHANNELS;

/// Arguments of `gale simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// Mean hub-height wind speed (m/s).
    #[arg(long)]
    pub wind: f64,
    /// Run in an IEC turbulent field with this seed (class `--class`); steady wind without.
    #[arg(long)]
    pub turbulence: Option<u64>,
    /// IEC turbulence class of `--turbulence`: A+, A, B or C.
    #[arg(long, default_value = "B")]
    pub class: String,
    /// Run in this TurbSim `.bts` field instead.
    #[arg(long, conflicts_with = "turbulence")]
    pub bts: Option<PathBuf>,
    /// Simulated time written (s).
    #[arg(long, default_value_t = 60.0)]
    pub time: f64,
    /// Simulated first and not written (s).
    #[arg(long, default_value_t = 0.0)]
    pub transient: f64,
    /// Turbine: `nrel5mw`, the path of a turbine.toml, or an OpenFAST `.fst` (imported as
    /// `gale import` reads it).
    #[arg(long, default_value = "nrel5mw")]
    pub turbine: String,
    /// RK4 step (s).
    #[arg(long, default_value_t = 0.0125)]
    pub dt: f64,
    /// Controller step (s), a whole multiple of `--dt`; `--dt` if absent.
    #[arg(long)]
    pub controller_dt: Option<f64>,
    /// Integrator steps between written samples (-).
    #[arg(long, default_value_t = 4)]
    pub decimation: u32,
    /// Tower model: `modal`, `rigid` or `fem` (the full FEM beam, CPU only, with a small
    /// `--dt`).
    #[arg(long, default_value = "modal")]
    pub tower: String,
    /// Modes of the modal tower (-), 1..6.
    #[arg(long, default_value_t = 5)]
    pub tower_modes: usize,
    #[command(flatten)]
    pub backend: BackendArgs,
    /// Output: CSV (`Time` then every channel), OpenFAST text output if it ends in `.out`,
    /// OpenFAST binary output (file format 4) if it ends in `.outb`.
    #[arg(long, default_value = "simulate.csv")]
    pub out: PathBuf,
    /// Run even beyond the pre-flight's sanity bounds or the free disk (docs/run.md).
    #[arg(long)]
    pub force: bool,
    /// Also write the deflected tower and blades over the written time as VTK PolyData
    /// (`gale.<n>.vtp`) with a time index `gale.pvd` in this directory, for ParaView.
    #[arg(long)]
    pub vtk: Option<PathBuf>,
    /// Frames per simulated second of `--vtk` (Hz); rounded to whole output samples.
    #[arg(long, default_value_t = 10.0)]
    pub vtk_fps: f64,
}

/// Arguments of `gale steady`.
#[derive(Debug, clap::Args)]
pub struct SteadyArgs {
    /// Wind speeds, start:stop:step (stop included) or a single speed (m/s).
    #[arg(long, default_value = "4:25:1")]
    pub wind: String,
    /// Simulated time to settle before averaging (s).
    #[arg(long, default_value_t = 90.0)]
    pub settle: f64,
    /// Averaging window (s).
    #[arg(long, default_value_t = 20.0)]
    pub average: f64,
    /// Turbine: `nrel5mw`, the path of a turbine.toml, or an OpenFAST `.fst` (imported as
    /// `gale import` reads it).
    #[arg(long, default_value = "nrel5mw")]
    pub turbine: String,
    #[command(flatten)]
    pub backend: BackendArgs,
    /// Output CSV: `wind_speed` then the mean of every channel; standard output if absent.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

fn toml_str(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

/// Where and how often `gale simulate --vtk` writes frames.
struct VtkOptions<'a> {
    dir: &'a std::path::Path,
    fps: f64,
}

fn execute(
    spec: &Spec,
    backend: &BackendArgs,
    capture: bool,
    vtk: Option<VtkOptions>,
) -> Result<RunOutput> {
    let prep = prepare(spec, "<command line>")?;
    let mut note = |m: &str| eprintln!("gale: {m}");
    let mut stepper = make_stepper_on(
        backend,
        &prep,
        &mut note,
        gale::gpu::Mapping::Auto,
        gale::gpu::Layout::default(),
    )?;
    let total = prep.cases.len();
    let mut last = std::time::Instant::now();
    let dec = spec.decimation as u64;
    let every = vtk.as_ref().map_or(0, |v| {
        let samples = (1.0 / (v.fps * spec.dt_s * dec as f64)).round().max(1.0) as u64;
        samples * dec
    });
    let mut writer = match &vtk {
        Some(v) => Some(
            gale::io::vtk::VtkWriter::new(v.dir, "gale")
                .with_context(|| format!("--vtk {}", v.dir.display()))?,
        ),
        None => None,
    };
    let mut vtk_error: Option<std::io::Error> = None;
    let transient = spec.transient_steps();
    let model = &prep.model;
    let mut observe = |step: u64, states: &[gale::kernel::types::InstanceState]| {
        if let (Some(w), Some(s)) = (writer.as_mut(), states.first())
            && step >= transient
            && vtk_error.is_none()
            && let Err(e) = w.write(step as f64 * spec.dt_s, &gale::io::vtk::frame(model, s))
        {
            vtk_error = Some(e);
        }
    };
    let out = run_observed(
        &prep,
        stepper.as_mut(),
        RunOptions {
            capture,
            states_every: every,
            ..RunOptions::default()
        },
        &mut |p| {
            if last.elapsed().as_secs_f64() > 2.0 {
                last = std::time::Instant::now();
                eprintln!(
                    "gale: {:.0} % ({} cases)",
                    100.0 * p.steps_done as f64 / p.steps_total.max(1) as f64,
                    total
                );
            }
        },
        &mut observe,
    )?;
    if let Some(e) = vtk_error {
        bail!("--vtk: writing a frame: {e}");
    }
    if let (Some(w), Some(v)) = (writer, &vtk) {
        let (pvd, n) = w
            .finish()
            .with_context(|| format!("--vtk {}", v.dir.display()))?;
        eprintln!(
            "gale: wrote {n} VTK frames ({:.3} s apart) and their index {} (open it in ParaView)",
            every as f64 * spec.dt_s,
            pvd.display()
        );
    }
    for r in &out.results {
        if r.status.as_str() != "ok" {
            eprintln!("gale: case {} {}", r.case.id, r.status.as_str());
        }
    }
    Ok(out)
}

/// Runs `gale simulate`.
pub fn simulate(args: &SimulateArgs) -> Result<()> {
    if !(args.time > 0.0 && args.transient >= 0.0) {
        bail!("--time must be positive and --transient 0 or more");
    }
    let mut text = format!(
        "name = \"simulate\"\nturbine = {}\nwind_speeds = [{}]\nduration_s = {}\ntransient_s = {}\ndt_s = {}\ndecimation = {}\n",
        toml_str(&args.turbine),
        args.wind,
        args.time,
        args.transient,
        args.dt,
        args.decimation
    );
    if let Some(c) = args.controller_dt {
        text += &format!("controller_dt_s = {c}\n");
    }
    if let Some(seed) = args.turbulence {
        text += &format!(
            "sweep_seed = {seed}\nturbulence_class = {}\n",
            toml_str(&args.class)
        );
    }
    text += &format!(
        "[model]\ntower = {}\ntower_modes = {}\n",
        toml_str(&args.tower),
        args.tower_modes
    );
    if let Some(bts) = &args.bts {
        let path = std::fs::canonicalize(bts)
            .with_context(|| format!("--bts {}: cannot read the file", bts.display()))?;
        text += &format!(
            "[turbulence]\nbts = {}\n",
            toml_str(&path.display().to_string())
        );
    }
    let spec = Spec::parse(&text, "<gale simulate>")?;
    let format = match args.out.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("out") => TimeseriesFormat::Out,
        Some(e) if e.eq_ignore_ascii_case("outb") => TimeseriesFormat::Outb,
        _ => TimeseriesFormat::Csv,
    };
    {
        let cases = gale::ensemble::preflight::shard_cases(&spec, "<gale simulate>", 1, 1)
            .map_err(|e| anyhow::anyhow!(e))?;
        let mut written = spec.clone();
        written.timeseries = cases.iter().map(|c| c.id.clone()).collect();
        written.timeseries_format = vec![format];
        let dir = args
            .out
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(std::path::Path::new("."));
        super::run::check_resources(&written, &cases, 0, 1, dir, args.force, true)?;
    }
    let vtk = args.vtk.as_deref().map(|dir| VtkOptions {
        dir,
        fps: args.vtk_fps,
    });
    if vtk.is_some() {
        anyhow::ensure!(
            args.vtk_fps.is_finite() && args.vtk_fps > 0.0,
            "--vtk-fps: expected frames per second > 0, found {}",
            args.vtk_fps
        );
    }
    let out = execute(&spec, &args.backend, true, vtk)?;
    let samples = &out.timeseries.as_ref().context("no time series captured")?[0];
    let n = CHANNELS.len();
    let (time, rows) = gale::ensemble::sweep::sample_table(&spec, samples);
    let desc = format!("gale simulate, {} m/s", args.wind);
    let bytes = gale::ensemble::sweep::timeseries_bytes(format, &desc, &time, &rows)
        .with_context(|| format!("writing {}", args.out.display()))?;
    write_atomic(&args.out, &bytes).with_context(|| format!("writing {}", args.out.display()))?;
    eprintln!(
        "gale: wrote {} ({} samples of {} channels, {:.1} simulated s per wall-clock s on {})",
        args.out.display(),
        rows.len(),
        n,
        out.sim_s / out.wall_s.max(1e-9),
        out.device
    );
    Ok(())
}

/// Runs `gale steady`.
pub fn steady(args: &SteadyArgs) -> Result<()> {
    if !(args.settle >= 0.0 && args.average > 0.0) {
        bail!("--settle must be 0 or more and --average positive");
    }
    let winds = if args.wind.contains(':') {
        format!("\"{}\"", args.wind)
    } else {
        let v: f64 = args.wind.parse().with_context(|| {
            format!(
                "--wind: expected a:b:step or a speed, found `{}`",
                args.wind
            )
        })?;
        format!("[{v}]")
    };
    let text = format!(
        "name = \"steady\"\nturbine = {}\nwind_speeds = {winds}\nduration_s = {}\ntransient_s = {}\ndt_s = 0.0125\ndecimation = 4\n[aero]\nshear = \"none\"\n",
        toml_str(&args.turbine),
        args.average,
        args.settle
    );
    let spec = Spec::parse(&text, "<gale steady>")?;
    let out = execute(&spec, &args.backend, false, None)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["wind_speed".to_string()];
    header.extend(CHANNELS.iter().map(|c| c.name.to_string()));
    w.write_record(&header)?;
    let mut units = vec!["(m/s)".to_string()];
    units.extend(CHANNELS.iter().map(|c| format!("({})", c.units)));
    w.write_record(&units)?;
    for r in &out.results {
        let mut row = vec![format!("{}", r.case.wind_speed)];
        row.extend(r.channels.iter().map(|c| format!("{:.6}", c.stats.mean())));
        w.write_record(&row)?;
    }
    let bytes = w.into_inner()?;
    match &args.out {
        Some(p) => {
            write_atomic(p, &bytes).with_context(|| format!("writing {}", p.display()))?;
            eprintln!(
                "gale: wrote {} ({} wind speeds)",
                p.display(),
                out.results.len()
            );
        }
        None => {
            use std::io::Write;
            std::io::stdout().write_all(&bytes)?;
        }
    }
    Ok(())
}
