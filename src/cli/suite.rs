//! `gale bench --suite`: one command that measures a GPU. In one process it checks the GPU
//! against the CPU on a small turbulent ensemble, times the pipeline builds, measures
//! instance-steps/s at several ensemble sizes with each mapping and layout (with the wait/host
//! split), counts the kernel's work to give the fraction of the device's peak, and projects
//! the time of DLC 1.2 and of ten thousand ten-minute cases. It writes `suite.json` and
//! `suite.md` (a table in the README's form) into `--out`.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result, anyhow, bail};
use serde_json::json;

use gale::ensemble::{CpuStepper, Prepared, RunOptions, RunOutput, Spec, prepare, run};
use gale::gpu::adapter::DevicePick;
use gale::gpu::{GpuContext, GpuOptions, GpuStepper, Layout, Mapping, Pipelines};
use gale::model::channels::CHANNELS;

use super::bench::Args;

/// RK4 step of every suite ensemble (s), as `gale bench`.
const DT: f64 = 0.0125;
/// Largest difference between the GPU and the CPU allowed in the parity check, relative to
/// each channel's scale (its largest magnitude in the case): the whole-run bound of
/// `tests/gpu_cpu_parity.rs`, where its derivation is written.
const PARITY_TOL: f64 = 2.5e-5;
/// Instance counts of the throughput runs on a hardware adapter.
const HARDWARE_SIZES: [usize; 3] = [1_000, 10_000, 100_000];
/// Instance counts of the throughput runs on a software adapter (lavapipe steps about 1,500
/// instance-steps/s on 2 cores; 100k instances would take minutes per step).
const SOFTWARE_SIZES: [usize; 2] = [64, 512];
/// The shipped DLC 1.2 spec, whose time the suite projects.
const DLC12: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/ensembles/dlc12.toml"));
/// Cases, and analysed seconds per case, of the aim: 10,000 ten-minute cases.
const AIM_CASES: f64 = 10_000.0;
/// Seconds per case of the aim (s).
const AIM_CASE_S: f64 = 600.0;

/// The ensemble of a suite run: `n` wind speeds over 5–24 m/s, `steps` steps, steady or in
/// class-B turbulence (a 9 × 9 grid, as the parity tests).
fn suite_spec(n: usize, steps: u64, turbulent: bool) -> Result<Spec> {
    Ok(Spec::parse(
        &suite_text(n, steps, turbulent),
        "<gale bench --suite>",
    )?)
}

/// The text of [`suite_spec`].
fn suite_text(n: usize, steps: u64, turbulent: bool) -> String {
    let speeds = super::bench::spread_speeds(n);
    let mut text = format!(
        "name = \"suite\"\nwind_speeds = [{}]\nduration_s = {}\ntransient_s = 0.0\ndt_s = {DT}\ndecimation = 4\n",
        speeds.join(", "),
        steps as f64 * DT
    );
    if turbulent {
        text += "turbulence_class = \"B\"\n[turbulence]\ngrid = 9\nsize_m = 140.0\ndt_s = 0.1\n";
    }
    text
}

/// `prep` run on the CPU, every sample captured (the parity checks' reference).
fn cpu_run(prep: &Prepared) -> Result<RunOutput> {
    let mut cpu = CpuStepper::for_prepared(prep)?;
    let opts = RunOptions {
        capture: true,
        ..RunOptions::default()
    };
    Ok(run(prep, &mut cpu, opts, &mut |_| {})?)
}

/// The largest GPU–CPU difference over every sample of every channel of every case,
/// relative to the channel's scale in the case, and where it was.
fn worst_difference(cpu: &RunOutput, gpu: &RunOutput) -> Result<(f64, String)> {
    let (Some(c), Some(g)) = (&cpu.timeseries, &gpu.timeseries) else {
        bail!("the parity runs captured no samples");
    };
    let nc = CHANNELS.len();
    let mut worst = (0.0f64, String::from("none"));
    for (case, (cs, gs)) in c.iter().zip(g).enumerate() {
        if cs.len() != gs.len() {
            bail!(
                "case {case}: {} CPU samples, {} GPU samples",
                cs.len(),
                gs.len()
            );
        }
        for (ch, channel) in CHANNELS.iter().enumerate() {
            let scale = cs
                .iter()
                .skip(ch)
                .step_by(nc)
                .fold(0.0f64, |m, &x| m.max((x as f64).abs()))
                .max(1e-6);
            for (k, (a, b)) in cs.iter().zip(gs).enumerate().skip(ch).step_by(nc) {
                let d = if a.is_finite() && b.is_finite() {
                    (*a as f64 - *b as f64).abs() / scale
                } else if a.is_nan() && b.is_nan() {
                    0.0
                } else {
                    f64::INFINITY
                };
                if d > worst.0 {
                    worst = (
                        d,
                        format!("{} in case {case}, sample {}", channel.name, k / nc),
                    );
                }
            }
        }
    }
    Ok(worst)
}

/// What one throughput run measured.
struct Timed {
    what: String,
    instances: usize,
    steps: u64,
    mapping: Mapping,
    layout: Layout,
    turbulent: bool,
    out: RunOutput,
}

impl Timed {
    fn rate(&self) -> f64 {
        self.steps as f64 * self.instances as f64 / self.out.wall_s
    }

    fn json(&self) -> serde_json::Value {
        json!({
            "run": self.what,
            "instances": self.instances,
            "steps": self.steps,
            "mapping": format!("{:?}", self.mapping),
            "layout": format!("{:?}", self.layout),
            "turbulent": self.turbulent,
            "wall_s": self.out.wall_s,
            "wait_s": self.out.wait_s,
            "host_s": self.out.host_s(),
            "instance_steps_per_s": self.rate(),
            "sim_s_per_wall_s": self.out.sim_s / self.out.wall_s,
        })
    }
}

/// The suite's context: one device for every run, and the pipelines of each (mapping,
/// layout) once built, so that each is compiled once (lavapipe compiles at the first
/// dispatch of a pipeline, inside the timed stepping).
struct Suite {
    ctx: GpuContext,
    software: bool,
    pipelines: std::cell::RefCell<Vec<((Mapping, Layout), Pipelines)>>,
}

impl Suite {
    fn stepper(&self, prep: &Prepared, mapping: Mapping, layout: Layout) -> Result<GpuStepper> {
        let pipelines = self
            .pipelines
            .borrow()
            .iter()
            .find(|(k, _)| *k == (mapping, layout))
            .map(|(_, p)| p.clone());
        let kept = pipelines.is_some();
        let opts = GpuOptions {
            mapping,
            layout,
            pipelines,
            ..GpuOptions::default()
        };
        let s = GpuStepper::for_prepared(self.ctx.clone(), prep, opts)
            .with_context(|| format!("{mapping:?} mapping, {layout:?} layout"))?;
        if !kept {
            self.pipelines
                .borrow_mut()
                .push(((mapping, layout), s.pipelines()));
        }
        Ok(s)
    }

    fn run(
        &self,
        prep: &Prepared,
        mapping: Mapping,
        layout: Layout,
        capture: bool,
    ) -> Result<RunOutput> {
        let mut s = self.stepper(prep, mapping, layout)?;
        let opts = RunOptions {
            capture,
            ..RunOptions::default()
        };
        Ok(run(prep, &mut s, opts, &mut |_| {})?)
    }

    /// Builds the stepper of `mapping` and `layout` on a small ensemble and steps it once, so
    /// that every compile (some drivers compile at the first dispatch) is in the time (s).
    fn compile(&self, mapping: Mapping, layout: Layout) -> Result<f64> {
        let prep = prepare(&suite_spec(8, 8, false)?, "<gale bench --suite>")?;
        let t = Instant::now();
        self.run(&prep, mapping, layout, false)?;
        Ok(t.elapsed().as_secs_f64())
    }

    /// A throughput run of `n` instances sized to take about `seconds` of wall time, from a
    /// probe of a few steps.
    fn timed(
        &self,
        n: usize,
        mapping: Mapping,
        layout: Layout,
        turbulent: bool,
        seconds: f64,
    ) -> Result<Timed> {
        let probe_steps = 8;
        let probe = prepare(
            &suite_spec(n, probe_steps, turbulent)?,
            "<gale bench --suite>",
        )?;
        let p = self.run(&probe, mapping, layout, false)?;
        let rate = probe_steps as f64 * n as f64 / p.wall_s.max(1e-6);
        let steps = ((seconds * rate / n as f64) as u64 / 4 * 4).clamp(8, 4_000);
        let prep = prepare(&suite_spec(n, steps, turbulent)?, "<gale bench --suite>")?;
        let out = self.run(&prep, mapping, layout, false)?;
        let what = format!(
            "{n} instances, {}",
            if turbulent { "turbulent" } else { "steady" }
        );
        eprintln!(
            "gale: {what}, {mapping:?}, {layout:?}: {:.0} instance-steps/s",
            steps as f64 * n as f64 / out.wall_s
        );
        Ok(Timed {
            what,
            instances: n,
            steps,
            mapping,
            layout,
            turbulent,
            out,
        })
    }
}

/// Runs `gale bench --suite`.
pub fn run_suite(args: &Args) -> Result<()> {
    let started = Instant::now();
    if args.backend.backend == gale::backend::BackendChoice::Cpu {
        bail!("gale bench --suite measures a GPU adapter; leave out --backend cpu");
    }
    let pick = args.backend.device.as_deref().map(DevicePick::parse);
    let opened = GpuContext::open(pick.as_ref(), true)?;
    let ctx = opened
        .context
        .ok_or_else(|| anyhow!("gale bench --suite needs a GPU adapter: {}", opened.report))?;
    let info = ctx.info.clone();
    let software = info.device_type == wgpu::DeviceType::Cpu;
    let suite = Suite {
        ctx,
        software,
        pipelines: Default::default(),
    };
    eprintln!("gale: suite on {}", opened.report);
    let sizes: Vec<usize> = if args.sizes.is_empty() {
        if suite.software {
            SOFTWARE_SIZES.to_vec()
        } else {
            HARDWARE_SIZES.to_vec()
        }
    } else {
        args.sizes.clone()
    };
    if sizes.iter().any(|&n| n == 0 || n > 1_000_000) {
        bail!("--sizes must be 1..=1000000 instances each");
    }
    let mappings: Vec<Mapping> = if !args.mappings.is_empty() {
        args.mappings.clone()
    } else if suite.software {
        // A CPU gains nothing from spreading the elements over a workgroup (gpu::mapping).
        vec![Mapping::PerInstance]
    } else {
        vec![Mapping::PerInstance, Mapping::PerWorkgroup]
    };
    if mappings
        .iter()
        .any(|m| matches!(m, Mapping::Auto | Mapping::Measure))
    {
        bail!("--mappings takes per-instance and per-workgroup (the suite measures each)");
    }
    let layouts: Vec<Layout> = if args.layouts.is_empty() {
        vec![Layout::Interleaved, Layout::InstanceMajor]
    } else {
        args.layouts.clone()
    };
    let variants: Vec<(Mapping, Layout)> = mappings
        .iter()
        .flat_map(|&m| layouts.iter().map(move |&l| (m, l)))
        .collect();

    // Pipeline builds, first dispatch included.
    let mut compile = Vec::new();
    for &(m, l) in &variants {
        let s = suite.compile(m, l)?;
        eprintln!("gale: pipeline of {m:?}, {l:?}: {s:.2} s to build and first step");
        compile.push(json!({"mapping": format!("{m:?}"), "layout": format!("{l:?}"), "build_and_first_step_s": s}));
    }

    // Parity on a small turbulent ensemble, every variant against the CPU.
    let parity_prep = prepare(&suite_spec(4, 400, true)?, "<gale bench --suite>")?;
    let cpu_out = cpu_run(&parity_prep)?;
    let mut parity = Vec::new();
    let mut parity_ok = true;
    for &(m, l) in &variants {
        let g = suite.run(&parity_prep, m, l, true)?;
        let (worst, at) = worst_difference(&cpu_out, &g)?;
        let ok = worst <= PARITY_TOL;
        parity_ok &= ok;
        eprintln!(
            "gale: parity {m:?}, {l:?}: {worst:.3e} of scale ({at}) {}",
            if ok { "ok" } else { "FAILED" }
        );
        parity.push(json!({"mapping": format!("{m:?}"), "layout": format!("{l:?}"), "worst_relative": worst, "at": at, "bound": PARITY_TOL, "ok": ok}));
    }

    // The built-in ROSCO in the step stage built with it (the NREL 2.8-127 flying its own
    // DISCON.IN, one invocation per instance), against its CPU twin.
    if !args.skip_rosco {
        let rosco_text = format!(
            "turbine = \"nrel2p8\"\ncontroller_dt_s = {DT}\n{}",
            suite_text(4, 400, true)
        );
        let rosco_prep = prepare(
            &Spec::parse(&rosco_text, "<gale bench --suite>")?,
            "<gale bench --suite>",
        )?;
        let cpu_out = cpu_run(&rosco_prep)?;
        let rosco_start = Instant::now();
        let g = suite.run(&rosco_prep, Mapping::PerInstance, Layout::Interleaved, true)?;
        let rosco_s = rosco_start.elapsed().as_secs_f64();
        let (worst, at) = worst_difference(&cpu_out, &g)?;
        let ok = worst <= PARITY_TOL;
        parity_ok &= ok;
        eprintln!(
            "gale: parity with the built-in ROSCO (nrel2p8), PerInstance, Interleaved: {worst:.3e} of scale ({at}) {}; its pipeline built and run in {rosco_s:.2} s",
            if ok { "ok" } else { "FAILED" }
        );
        parity.push(json!({"mapping": "PerInstance, built-in ROSCO (nrel2p8)", "layout": "Interleaved", "worst_relative": worst, "at": at, "bound": PARITY_TOL, "ok": ok, "build_and_run_s": rosco_s}));
    }

    // Throughput: every size with every variant (steady), then the DLC 1.2 size and one
    // turbulent run with the first variant.
    let dlc12 = Spec::parse(DLC12, "ensembles/dlc12.toml")?;
    let dlc_cases = prepare(&dlc12, "ensembles/dlc12.toml")?.cases.len();
    let dlc_steps = ((dlc12.duration_s + dlc12.transient_s) / dlc12.dt_s).round();
    let mut timed = Vec::new();
    for &n in &sizes {
        for &(m, l) in &variants {
            timed.push(suite.timed(n, m, l, false, args.run_seconds)?);
        }
    }
    let (m0, l0) = variants[0];
    for &(m, l) in &variants {
        timed.push(suite.timed(dlc_cases, m, l, false, args.run_seconds)?);
    }
    timed.push(suite.timed(sizes[0], m0, l0, true, args.run_seconds)?);

    // Kernel work, counted (one invocation per instance, the default layout).
    let count_prep = prepare(&suite_spec(64, 80, false)?, "<gale bench --suite>")?;
    let counted = gale::gpu::count::measure(suite.ctx.clone(), &count_prep)?;
    let peak = gale::gpu::count::device_peak(&info.name);
    let best_at = |n: usize| {
        timed
            .iter()
            .filter(|t| t.instances == n && !t.turbulent)
            .max_by(|a, b| a.rate().total_cmp(&b.rate()))
    };
    let largest = *sizes.iter().max().expect("sizes");
    let best = best_at(largest).expect("a run at the largest size");
    let of_peak = peak.map(|(f, b)| {
        (
            counted.flops * best.rate() / f,
            (counted.bytes_read_instance + counted.bytes_written) * best.rate() / b,
        )
    });
    let dlc_best = best_at(dlc_cases).expect("a run at DLC 1.2's size");
    let dlc_projected = dlc_cases as f64 * dlc_steps / dlc_best.rate();
    let aim_n = sizes
        .iter()
        .copied()
        .min_by_key(|&n| (n as i64 - AIM_CASES as i64).abs())
        .expect("sizes");
    let aim_best = best_at(aim_n).expect("a run at the size nearest 10,000");
    let aim_projected = AIM_CASES * (AIM_CASE_S / DT) / aim_best.rate();

    let v = json!({
        "gale": env!("CARGO_PKG_VERSION"),
        "device": {
            "name": info.name,
            "type": format!("{:?}", info.device_type),
            "backend": format!("{:?}", info.backend),
            "driver": info.driver,
            "driver_info": info.driver_info,
            "report": opened.report,
        },
        "host_threads": std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1),
        "pipelines": compile,
        "parity": {"ensemble": "4 wind speeds (5-24 m/s), class-B turbulence on a 9 x 9 grid, 400 steps of 0.0125 s", "variants": parity, "ok": parity_ok},
        "throughput": timed.iter().map(Timed::json).collect::<Vec<_>>(),
        "counted": {
            "method": format!("instrumented WGSL step kernel (gale::gpu::count), {} instances x {} steps, steady, one invocation per instance, interleaved", counted.instances, counted.steps),
            "flops_per_instance_step": counted.flops,
            "bytes_read_shared_per_instance_step": counted.bytes_read_shared,
            "bytes_read_own_per_instance_step": counted.bytes_read_instance,
            "bytes_written_per_instance_step": counted.bytes_written,
        },
        "device_peak": peak.map(|(f, b)| json!({"flops": f, "bytes_per_s": b})),
        "fraction_of_peak": of_peak.map(|(f, b)| json!({"flops": f, "own_bandwidth": b, "at_instances": largest})),
        "projection": {
            "dlc12": {"cases": dlc_cases, "steps_per_case": dlc_steps, "instance_steps_per_s": dlc_best.rate(), "seconds": dlc_projected, "basis": "ensembles/dlc12.toml's cases x (transient + analysed) steps at the best steady rate measured at that ensemble size; turbulence generation on the host not included"},
            "ten_thousand_ten_minute_cases": {"instance_steps": AIM_CASES * AIM_CASE_S / DT, "at_instances": aim_n, "instance_steps_per_s": aim_best.rate(), "seconds": aim_projected, "basis": "the best steady rate at the measured size nearest 10,000; no transient, turbulence generation not included"},
        },
        "suite_wall_s": started.elapsed().as_secs_f64(),
    });
    let md = table(&v, &timed, &info.name);
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    write(
        &args.out.join("suite.json"),
        &serde_json::to_string_pretty(&v)?,
    )?;
    write(&args.out.join("suite.md"), &md)?;
    println!("{md}");
    println!(
        "written: {} and suite.md",
        args.out.join("suite.json").display()
    );
    if !parity_ok {
        bail!(
            "the GPU and the CPU differ beyond {PARITY_TOL:e} of a channel's scale (suite.json's parity)"
        );
    }
    Ok(())
}

fn write(path: &Path, text: &str) -> Result<()> {
    gale::io::atomic::write_atomic(path, text.as_bytes())
        .with_context(|| format!("writing {}", path.display()))
}

/// The suite as Markdown: the card, the parity, the throughput table in the README's form,
/// the fraction of peak and the projections.
fn table(v: &serde_json::Value, timed: &[Timed], device: &str) -> String {
    let f = |p: &str| v.pointer(p).and_then(|x| x.as_f64()).unwrap_or(f64::NAN);
    let mut s = format!(
        "# gale bench --suite\n\ndevice: {device} ({}, {}, driver {} {}); host threads: {}; suite wall time {:.1} s\n\n",
        v["device"]["type"].as_str().unwrap_or(""),
        v["device"]["backend"].as_str().unwrap_or(""),
        v["device"]["driver"].as_str().unwrap_or(""),
        v["device"]["driver_info"].as_str().unwrap_or(""),
        v["host_threads"],
        f("/suite_wall_s"),
    );
    s += "| pipeline (mapping, layout) | build and first step (s) |\n|---|---|\n";
    for p in v["pipelines"].as_array().into_iter().flatten() {
        s += &format!(
            "| {}, {} | {:.2} |\n",
            p["mapping"].as_str().unwrap_or(""),
            p["layout"].as_str().unwrap_or(""),
            p["build_and_first_step_s"].as_f64().unwrap_or(f64::NAN)
        );
    }
    s += "\n| parity (mapping, layout) | largest GPU-CPU difference / channel scale | where | bound |\n|---|---|---|---|\n";
    for p in v["parity"]["variants"].as_array().into_iter().flatten() {
        s += &format!(
            "| {}, {} | {:.3e} | {} | {:.1e} |\n",
            p["mapping"].as_str().unwrap_or(""),
            p["layout"].as_str().unwrap_or(""),
            p["worst_relative"].as_f64().unwrap_or(f64::NAN),
            p["at"].as_str().unwrap_or(""),
            PARITY_TOL
        );
    }
    s += "\n| run | mapping | layout | steps | wall s (waiting / host) | instance-steps/s | sim-s/s |\n|---|---|---|---|---|---|---|\n";
    for t in timed {
        s += &format!(
            "| {} | {:?} | {:?} | {} | {:.2} ({:.2} / {:.2}) | {:.0} | {:.1} |\n",
            t.what,
            t.mapping,
            t.layout,
            t.steps,
            t.out.wall_s,
            t.out.wait_s,
            t.out.host_s(),
            t.rate(),
            t.out.sim_s / t.out.wall_s
        );
    }
    s += &format!(
        "\nkernel work (counted): {:.0} flops, {:.0} bytes of own data read, {:.0} written per instance-step\n",
        f("/counted/flops_per_instance_step"),
        f("/counted/bytes_read_own_per_instance_step"),
        f("/counted/bytes_written_per_instance_step"),
    );
    s += &match v["fraction_of_peak"].is_null() {
        true => "fraction of peak: unknown for this device (gpu::count::device_peak)\n".to_string(),
        false => format!(
            "fraction of peak at {} instances: {:.2} % of FP32 flops, {:.2} % of memory bandwidth (own data)\n",
            v["fraction_of_peak"]["at_instances"],
            100.0 * f("/fraction_of_peak/flops"),
            100.0 * f("/fraction_of_peak/own_bandwidth"),
        ),
    };
    s += &format!(
        "projected DLC 1.2 (ensembles/dlc12.toml, {} cases of {} steps): {:.1} s of stepping\nprojected 10,000 ten-minute cases (rate at {} instances): {:.1} s of stepping\n",
        v["projection"]["dlc12"]["cases"],
        f("/projection/dlc12/steps_per_case"),
        f("/projection/dlc12/seconds"),
        v["projection"]["ten_thousand_ten_minute_cases"]["at_instances"],
        f("/projection/ten_thousand_ten_minute_cases/seconds"),
    );
    s
}
