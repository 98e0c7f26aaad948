//! `gale run`: an ensemble spec into an output directory (see `gale::ensemble::sweep`), and
//! `gale merge`: shard directories into one.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;

use gale::backend::{BackendArgs, make_stepper_on};
use gale::ensemble::Spec;
use gale::ensemble::preflight;
use gale::ensemble::sweep::{Shard, SweepOptions, SweepProgress, merge, run_sweep};
use gale::io::summary::Summary;

/// Arguments of `gale run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Ensemble spec (TOML); default: the built-in ensembles/quick.toml.
    pub spec: Option<PathBuf>,
    #[command(flatten)]
    pub backend: BackendArgs,
    /// Output directory; a directory holding an unfinished run of the same spec is resumed.
    #[arg(long, default_value = "gale-out")]
    pub out: PathBuf,
    /// Run only shard K of N (1-based): the cases whose index i has i mod N = K - 1.
    #[arg(long, value_parser = Shard::parse)]
    pub shard: Option<Shard>,
    /// Cases advanced together in one lockstep batch; results are written after each batch,
    /// so this is also how much an interruption can lose. Raise it on a real GPU.
    #[arg(long, default_value_t = 64)]
    pub batch: usize,
    /// No progress on stderr (the final one-line JSON on stdout stays).
    #[arg(long)]
    pub quiet: bool,
    /// Print the case table and the run's estimated disk, memory and time, and run nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// Run even where the pre-flight refuses: beyond its sanity bounds (docs/run.md), or
    /// with less free disk than the estimate.
    #[arg(long)]
    pub force: bool,
}

/// Arguments of `gale merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Shard directories, one per shard of the same spec.
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
}

/// The stepper of each batch, saying once (unless `quiet`) which backend and device run it.
fn announcing_stepper(
    backend: BackendArgs,
    quiet: bool,
) -> impl FnMut(
    &gale::ensemble::Prepared,
) -> Result<Box<dyn gale::ensemble::Stepper>, gale::ensemble::RunError> {
    let mut announced = false;
    move |prep: &gale::ensemble::Prepared| {
        // A stepper is made for every batch; the adapter choice is said once.
        let mut notes = Vec::new();
        let s = make_stepper_on(
            &backend,
            prep,
            &mut |m| notes.push(m.to_string()),
            gale::gpu::Mapping::Auto,
            gale::gpu::Layout::default(),
        )?;
        if !announced {
            for m in &notes {
                eprintln!("gale: {m}");
            }
        }
        if !announced && !quiet {
            eprintln!(
                "gale: `{}` on {} ({}), {} steps of {} s per case",
                prep.spec.name,
                s.backend(),
                s.device(),
                prep.spec.transient_steps() + prep.spec.analysed_steps(),
                prep.spec.dt_s
            );
        }
        announced = true;
        Ok(s)
    }
}

/// Progress on stderr about once a second, nothing where `quiet`.
fn progress_printer(quiet: bool) -> impl FnMut(SweepProgress) {
    let mut last = Instant::now() - std::time::Duration::from_secs(10);
    move |p: SweepProgress| {
        if quiet || last.elapsed().as_secs_f64() < 1.0 {
            return;
        }
        last = Instant::now();
        eprintln!(
            "gale: {}/{} cases done, batch at {:.0} %, {:.1} s elapsed, ~{:.0} s left, {:.1} simulated s per wall-clock s",
            p.cases_done,
            p.cases_total,
            100.0 * p.batch_steps.0 as f64 / p.batch_steps.1.max(1) as f64,
            p.elapsed_s,
            p.eta_s,
            p.sim_s_per_wall_s
        );
    }
}

/// `gale run` of a spec with a `[[dlc]]` table: every DLC's sweep into `--out/dlc/<id>/`,
/// then the lifetime over them.
fn run_dlc_table(args: &Args, spec: &Spec, origin: &str) -> Result<()> {
    let shard = args.shard.unwrap_or(Shard::ALL);
    let mut parts = Vec::new();
    if args.dry_run {
        println!("dlc,case,wind_speed,seed_index,seed,done");
    }
    for (d, sub) in spec.dlc_sweeps() {
        let cases = preflight::shard_cases(&sub, origin, shard.k, shard.n)
            .map_err(|e| anyhow::anyhow!(e))?;
        let done = preflight::finished(&gale::ensemble::dlc::dlc_dir(&args.out, &d.id), &cases);
        if args.dry_run {
            for (c, f) in cases.iter().zip(&done) {
                println!(
                    "{},{},{},{},{},{}",
                    d.id, c.id, c.wind_speed, c.seed_index, c.seed, f
                );
            }
        }
        let n_done = done.iter().filter(|f| **f).count();
        parts.push(preflight::estimate(
            &sub,
            &cases,
            n_done,
            args.batch,
            rayon::current_num_threads(),
        ));
    }
    let est = preflight::Estimate::sequence(&parts);
    report_estimate(
        spec,
        &est,
        &args.out,
        args.force,
        args.quiet && !args.dry_run,
    )?;
    if args.dry_run {
        return Ok(());
    }
    let quiet = args.quiet;
    let mut make = announcing_stepper(args.backend.clone(), quiet);
    let mut progress = progress_printer(quiet);
    let mut note = |m: &str| {
        if !quiet || m.starts_with("warning") {
            eprintln!("gale: {m}")
        }
    };
    let s = gale::ensemble::dlc::run_table(
        spec,
        origin,
        SweepOptions {
            out: args.out.clone(),
            shard,
            batch: args.batch,
            make_stepper: &mut make,
            progress: &mut progress,
            note: &mut note,
        },
    )?;
    for w in &s.warnings {
        eprintln!("gale: warning: {w}");
    }
    if !quiet {
        eprintln!(
            "gale: wrote dlc_damage.csv, lifetime.csv and summary.json in {} over {} DLCs",
            args.out.display(),
            s.dlcs.len()
        );
        report_pointer(&args.out);
    }
    let failed: Vec<String> = s
        .dlcs
        .iter()
        .flat_map(|d| d.failures.iter().map(move |f| format!("{}/{}", d.id, f.id)))
        .collect();
    let v = serde_json::json!({
        "spec": s.spec,
        "out": args.out.display().to_string(),
        "shard": s.shard,
        "dlcs": s.dlcs.iter().map(|d| d.id.clone()).collect::<Vec<_>>(),
        "cases": s.dlcs.iter().map(|d| d.cases).sum::<usize>(),
        "failed_cases": failed,
        "sim_s_per_wall_s": s.sim_s_per_wall_s,
    });
    println!("{v}");
    Ok(())
}

/// Prints an estimate (unless `quiet`) and refuses, with it, a run beyond the bounds or the
/// free disk, unless `force`.
fn report_estimate(
    spec: &Spec,
    est: &preflight::Estimate,
    out: &std::path::Path,
    force: bool,
    quiet: bool,
) -> Result<()> {
    let free = preflight::free_space(out);
    let refusals = est.refusals(&free);
    if !quiet || !refusals.is_empty() {
        for l in est.lines(&free) {
            eprintln!("gale: estimate: {l}");
        }
    }
    if refusals.is_empty() {
        return Ok(());
    }
    if force {
        for r in &refusals {
            eprintln!("gale: warning: running anyway (--force): {r}");
        }
        return Ok(());
    }
    anyhow::bail!(
        "`{}` was not started: {}. Check the spec, or give --force to run it anyway",
        spec.name,
        refusals.join("; ")
    )
}

/// The pre-flight of running `cases` (of which `done` are finished) into `out`: prints the
/// estimates (unless `quiet`) and refuses, with them, a run beyond the bounds or the free
/// disk, unless `force`.
pub fn check_resources(
    spec: &Spec,
    cases: &[gale::ensemble::Case],
    done: usize,
    batch: usize,
    out: &std::path::Path,
    force: bool,
    quiet: bool,
) -> Result<()> {
    let est = preflight::estimate(spec, cases, done, batch, rayon::current_num_threads());
    report_estimate(spec, &est, out, force, quiet)
}

fn final_line(summary: &Summary, out: &std::path::Path) {
    let v = serde_json::json!({
        "spec": summary.spec,
        "out": out.display().to_string(),
        "shard": summary.shard,
        "cases": summary.cases,
        "cases_run": summary.cases_run,
        "cases_resumed": summary.cases_resumed,
        "failed_cases": summary.failed_cases,
        "backend": summary.backend,
        "wall_s": summary.wall_s,
        "sim_s_per_wall_s": summary.sim_s_per_wall_s,
    });
    println!("{v}");
}

/// Runs the command.
pub fn run(args: &Args) -> Result<()> {
    let (spec, origin) = match &args.spec {
        Some(p) => (Spec::read(p)?, p.display().to_string()),
        None => (Spec::quick(), "<built-in ensembles/quick.toml>".to_string()),
    };
    anyhow::ensure!(args.batch >= 1, "--batch: expected at least 1 case");
    if !spec.dlc.is_empty() {
        return run_dlc_table(args, &spec, &origin);
    }
    let shard = args.shard.unwrap_or(Shard::ALL);
    let cases =
        preflight::shard_cases(&spec, &origin, shard.k, shard.n).map_err(|e| anyhow::anyhow!(e))?;
    let finished = preflight::finished(&args.out, &cases);
    let done = finished.iter().filter(|f| **f).count();
    if args.dry_run {
        println!("case,wind_speed,seed_index,seed,done");
        for (c, d) in cases.iter().zip(&finished) {
            println!(
                "{},{},{},{},{}",
                c.id, c.wind_speed, c.seed_index, c.seed, d
            );
        }
    }
    check_resources(
        &spec,
        &cases,
        done,
        args.batch,
        &args.out,
        args.force,
        args.quiet && !args.dry_run,
    )?;
    if args.dry_run {
        return Ok(());
    }
    let quiet = args.quiet;
    let mut make = announcing_stepper(args.backend.clone(), quiet);
    let mut progress = progress_printer(quiet);
    let mut note = |m: &str| eprintln!("gale: {m}");
    let outcome = run_sweep(
        &spec,
        &origin,
        SweepOptions {
            out: args.out.clone(),
            shard: args.shard.unwrap_or(Shard::ALL),
            batch: args.batch,
            make_stepper: &mut make,
            progress: &mut progress,
            note: &mut note,
        },
    )?;
    let s = &outcome.summary;
    for w in &s.warnings {
        eprintln!("gale: warning: {w}");
    }
    if !quiet {
        eprintln!(
            "gale: wrote cases.csv, bins.csv, lifetime.csv and summary.json in {}: {} cases ({} run now, {} resumed), {:.0} simulated s in {:.2} s wall = {:.1} simulated s per wall-clock s",
            args.out.display(),
            s.cases,
            s.cases_run,
            s.cases_resumed,
            s.sim_s,
            s.wall_s,
            s.sim_s_per_wall_s
        );
        report_pointer(&args.out);
    }
    final_line(s, &args.out);
    Ok(())
}

/// The last line on standard error after a run: how to look at it.
fn report_pointer(out: &std::path::Path) {
    eprintln!(
        "gale: plots of these results: gale report {} (writes {})",
        out.display(),
        out.join("report.html").display()
    );
}

/// Runs `gale merge`.
pub fn merge_cmd(args: &MergeArgs) -> Result<()> {
    if gale::ensemble::dlc::is_table_dir(&args.dirs[0]) {
        let spec = gale::ensemble::dlc::table_spec(&args.dirs[0])?;
        let s = gale::ensemble::dlc::merge_table(&spec, &args.dirs, &args.out)?;
        eprintln!(
            "gale: merged {} shards of DLC table `{}` into {}: {} DLCs",
            args.dirs.len(),
            s.spec,
            args.out.display(),
            s.dlcs.len()
        );
        return Ok(());
    }
    let s = merge(&args.dirs, &args.out)?;
    for w in &s.warnings {
        eprintln!("gale: warning: {w}");
    }
    eprintln!(
        "gale: merged {} shards into {}: {} cases",
        args.dirs.len(),
        args.out.display(),
        s.cases
    );
    final_line(&s, &args.out);
    Ok(())
}
