//! A whole sweep into an output directory: shards, batches, per-case result files written as
//! cases finish (so an interrupted run resumes where it stopped), failure isolation, and the
//! sweep-level outputs (`cases.csv`, `bins.csv`, `lifetime.csv`, `summary.json`). `merge`
//! combines shard directories into the outputs of a single run.
//!
//! Directory layout: `run.json` (spec, its hash, the shard), `cases/<id>.json` (one
//! [`CaseRecord`] per finished case), `timeseries/<id>.csv|.out` for the cases the spec asks
//! for, and the outputs. Every file is written to a temporary name and renamed.

use std::path::{Path, PathBuf};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::aggregate::{Aggregate, aggregate};
use super::record::CaseRecord;
use super::runner::{Prepared, Progress, RunError, RunOptions, Stepper, prepare, run};
use super::spec::{Spec, TimeseriesFormat};
use crate::io::summary::{Summary, channel_info};
use crate::io::{cases_csv, openfast, results, timeseries, write_atomic};
use crate::model::channels::CHANNELS;

/// Errors of a sweep.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The run itself failed.
    #[error(transparent)]
    Run(#[from] RunError),
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// The directory belongs to another spec or shard, or shards do not fit together.
    #[error("{0}")]
    Mismatch(String),
}

fn file_err(path: &Path, e: impl std::fmt::Display) -> SweepError {
    SweepError::File {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// A write that failed, with what to do where the cause is the disk: full, over a quota or
/// a size limit, read-only, or not ours to write.
fn write_err(path: &Path, e: std::io::Error) -> SweepError {
    let hint = match e.raw_os_error() {
        Some(libc::ENOSPC) | Some(libc::EDQUOT) => {
            " (the disk is full: free space, or choose another --out, and run the same command again; every case finished so far is kept and is not run again)"
        }
        Some(libc::EFBIG) => {
            " (a file size limit was reached: raise it (ulimit -f), and run the same command again; every case finished so far is kept)"
        }
        Some(libc::EROFS) | Some(libc::EACCES) | Some(libc::EPERM) => {
            " (the output directory cannot be written: choose another --out; a directory holding finished cases can be copied there and resumed)"
        }
        _ => "",
    };
    file_err(path, format!("{e}{hint}"))
}

/// `run.json`: which spec and shard a directory holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// gale version that started the directory.
    pub gale_version: String,
    /// The spec.
    pub spec: Spec,
    /// Its hash.
    pub spec_hash: String,
    /// Shard number, 1-based.
    pub shard_k: u32,
    /// Number of shards.
    pub shard_n: u32,
    /// Case ids of this shard, in sweep order.
    pub cases: Vec<String>,
}

/// A shard `K/N` (1 ≤ K ≤ N): the cases whose index i in the sweep has i mod N = K − 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1-based shard number.
    pub k: u32,
    /// Number of shards.
    pub n: u32,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { k: 1, n: 1 };

    /// Parses `K/N`.
    pub fn parse(s: &str) -> Result<Shard, String> {
        let bad = || format!("--shard: expected K/N with 1 <= K <= N, found `{s}`");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (u32, u32) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }

    /// Whether the case at sweep index `i` belongs to this shard.
    pub fn holds(&self, i: usize) -> bool {
        i % self.n as usize == (self.k - 1) as usize
    }
}

/// Builds the stepper of one batch.
pub type MakeStepper<'a> = dyn FnMut(&Prepared) -> Result<Box<dyn Stepper>, RunError> + 'a;

/// How to run a sweep.
pub struct SweepOptions<'a> {
    /// Output directory.
    pub out: PathBuf,
    /// Which shard.
    pub shard: Shard,
    /// Cases advanced together per lockstep batch (results are written after each batch).
    pub batch: usize,
    /// Builds a stepper for a batch.
    pub make_stepper: &'a mut MakeStepper<'a>,
    /// Progress and notes.
    pub progress: &'a mut dyn FnMut(SweepProgress),
    /// Notes for the user (resumption, warnings).
    pub note: &'a mut dyn FnMut(&str),
}

/// Progress of a sweep.
#[derive(Clone, Copy, Debug)]
pub struct SweepProgress {
    /// Cases finished (including resumed ones).
    pub cases_done: usize,
    /// Cases of this shard.
    pub cases_total: usize,
    /// Steps done in the current batch, and its total.
    pub batch_steps: (u64, u64),
    /// Wall time of this invocation (s).
    pub elapsed_s: f64,
    /// Simulated seconds per wall-clock second so far (-).
    pub sim_s_per_wall_s: f64,
    /// Estimated time left (s).
    pub eta_s: f64,
}

/// What a finished sweep gives back.
#[derive(Debug)]
pub struct SweepOutcome {
    /// The summary written.
    pub summary: Summary,
    /// The aggregate written.
    pub aggregate: Aggregate,
}

fn read_json<T: for<'de> Deserialize<'de>>(path: &Path) -> Result<T, SweepError> {
    let text = std::fs::read_to_string(path).map_err(|e| file_err(path, e))?;
    serde_json::from_str(&text).map_err(|e| file_err(path, e))
}

fn write_json<T: Serialize>(path: &Path, v: &T) -> Result<(), SweepError> {
    let mut bytes = serde_json::to_vec_pretty(v).map_err(|e| file_err(path, e))?;
    bytes.push(b'\n');
    write_atomic(path, &bytes).map_err(|e| write_err(path, e))
}

/// `dir/cases/<id>.json`; an id that is not a plain file name is refused (it cannot come
/// from a spec today, as ids are made by `cases::expand`, but the check keeps it so).
fn case_path(dir: &Path, id: &str) -> Result<PathBuf, SweepError> {
    crate::io::names::confined(&dir.join("cases"), id, "json")
        .map_err(|e| SweepError::Mismatch(format!("case id {e}")))
}

/// Checks or creates `run.json` in `dir`.
fn claim(dir: &Path, manifest: &Manifest) -> Result<(), SweepError> {
    let path = dir.join("run.json");
    if path.exists() {
        let old: Manifest = read_json(&path)?;
        if old.spec_hash != manifest.spec_hash {
            return Err(SweepError::Mismatch(format!(
                "{} holds results of another spec (`{}`, hash {}; this spec `{}` hashes to {}): choose another --out or delete the directory",
                dir.display(),
                old.spec.name,
                old.spec_hash,
                manifest.spec.name,
                manifest.spec_hash
            )));
        }
        if (old.shard_k, old.shard_n) != (manifest.shard_k, manifest.shard_n) {
            return Err(SweepError::Mismatch(format!(
                "{} holds shard {}/{}, not {}/{}",
                dir.display(),
                old.shard_k,
                old.shard_n,
                manifest.shard_k,
                manifest.shard_n
            )));
        }
        return Ok(());
    }
    std::fs::create_dir_all(dir.join("cases")).map_err(|e| write_err(dir, e))?;
    write_json(&path, manifest)
}

/// Runs the spec's cases of `options.shard` that `options.out` does not hold yet, then writes
/// the outputs of every case of the shard.
pub fn run_sweep(
    spec: &Spec,
    origin: &str,
    options: SweepOptions<'_>,
) -> Result<SweepOutcome, SweepError> {
    let prep = prepare(spec, origin)?;
    let winds = spec.wind_speed_list(origin).map_err(RunError::Spec)?;
    let mine: Vec<usize> = (0..prep.cases.len())
        .filter(|&i| options.shard.holds(i))
        .collect();
    let manifest = Manifest {
        gale_version: env!("CARGO_PKG_VERSION").into(),
        spec: spec.clone(),
        spec_hash: spec.hash(),
        shard_k: options.shard.k,
        shard_n: options.shard.n,
        cases: mine.iter().map(|&i| prep.cases[i].id.clone()).collect(),
    };
    let dir = &options.out;
    std::fs::create_dir_all(dir).map_err(|e| write_err(dir, e))?;
    claim(dir, &manifest)?;
    std::fs::create_dir_all(dir.join("cases")).map_err(|e| write_err(dir, e))?;
    remove_stale_temporaries(&dir.join("cases"));
    let mut todo = Vec::new();
    let mut resumed = 0;
    for &i in &mine {
        let p = case_path(dir, &prep.cases[i].id)?;
        if p.exists() && read_json::<CaseRecord>(&p).is_ok_and(|r| r.id == prep.cases[i].id) {
            resumed += 1;
        } else {
            todo.push(i);
        }
    }
    if resumed > 0 {
        (options.note)(&format!(
            "resuming in {}: {resumed} of {} cases already done",
            dir.display(),
            mine.len()
        ));
    }
    let total_steps = spec.transient_steps() + spec.analysed_steps();
    let start = Instant::now();
    let mut sim_s = 0.0;
    let mut backend = String::from("cpu");
    let mut device = String::new();
    let mut done = resumed;
    for batch in todo.chunks(options.batch.max(1)) {
        let sub = prep.subset(batch);
        let mut stepper = (options.make_stepper)(&sub)?;
        backend = stepper.backend().to_string();
        device = stepper.device();
        let capture: Vec<usize> = sub
            .cases
            .iter()
            .enumerate()
            .filter(|(_, c)| spec.timeseries.contains(&c.id))
            .map(|(k, _)| k)
            .collect();
        let ran_before = sim_s;
        let progress = &mut *options.progress;
        let out = run(
            &sub,
            stepper.as_mut(),
            RunOptions {
                capture: false,
                capture_cases: capture.clone(),
                ..RunOptions::default()
            },
            &mut |p: Progress| {
                let elapsed = start.elapsed().as_secs_f64();
                let frac = p.steps_done as f64 / p.steps_total.max(1) as f64;
                let sim =
                    ran_before + frac * sub.cases.len() as f64 * total_steps as f64 * spec.dt_s;
                let rate = sim / elapsed.max(1e-9);
                let left = (mine.len() - done) as f64 - frac * sub.cases.len() as f64;
                progress(SweepProgress {
                    cases_done: done,
                    cases_total: mine.len(),
                    batch_steps: (p.steps_done, p.steps_total),
                    elapsed_s: elapsed,
                    sim_s_per_wall_s: rate,
                    eta_s: left * total_steps as f64 * spec.dt_s / rate.max(1e-9),
                });
            },
        )?;
        sim_s += out.sim_s;
        for (k, r) in out.results.iter().enumerate() {
            let rec = CaseRecord::new(r, spec.duration_s);
            if !rec.ok() {
                (options.note)(&format!(
                    "warning: case {} ended `{}`{}; it is flagged in cases.csv and left out of the lifetime sums",
                    rec.id,
                    rec.status,
                    rec.message
                        .as_ref()
                        .map_or(String::new(), |m| format!(" ({m})"))
                ));
            }
            // The time series first: the record marks the case finished, so a run stopped
            // between the two (a full disk) runs the case again on resumption.
            if let Some(ts) = out.timeseries.as_ref().filter(|_| capture.contains(&k)) {
                write_timeseries(dir, spec, &rec.id, &ts[k])?;
            }
            write_json(&case_path(dir, &rec.id)?, &rec)?;
        }
        done += batch.len();
    }
    let wall_s = start.elapsed().as_secs_f64();
    let records = manifest
        .cases
        .iter()
        .map(|id| read_json::<CaseRecord>(&case_path(dir, id)?))
        .collect::<Result<Vec<_>, _>>()?;
    let agg = aggregate(spec, &winds, &records);
    let summary = summarize(
        spec,
        &records,
        &agg,
        Invocation {
            spec_hash: manifest.spec_hash.clone(),
            shard: format!("{}/{}", options.shard.k, options.shard.n),
            backend,
            device,
            cases_run: todo.len(),
            cases_resumed: resumed,
            wall_s,
            sim_s,
        },
    );
    write_outputs(dir, &records, &agg, &summary)?;
    Ok(SweepOutcome {
        summary,
        aggregate: agg,
    })
}

/// Deletes the temporary files an interrupted atomic write leaves (`.<name>.tmp.<pid>`).
fn remove_stale_temporaries(dir: &Path) {
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') && name.contains(".tmp.") {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
}

/// What one invocation (a run or a merge) adds to the summary of its directory.
struct Invocation {
    spec_hash: String,
    shard: String,
    backend: String,
    device: String,
    cases_run: usize,
    cases_resumed: usize,
    wall_s: f64,
    sim_s: f64,
}

/// The summary of a directory holding `records`, aggregated as `agg`.
fn summarize(spec: &Spec, records: &[CaseRecord], agg: &Aggregate, inv: Invocation) -> Summary {
    Summary {
        gale_version: env!("CARGO_PKG_VERSION").into(),
        spec: spec.name.clone(),
        spec_hash: inv.spec_hash,
        shard: inv.shard,
        backend: inv.backend,
        device: inv.device,
        cases: records.len(),
        cases_run: inv.cases_run,
        cases_resumed: inv.cases_resumed,
        failed_cases: records
            .iter()
            .filter(|r| !r.ok())
            .map(|r| r.id.clone())
            .collect(),
        failures: records
            .iter()
            .filter(|r| !r.ok())
            .map(|r| crate::io::summary::FailedCase {
                id: r.id.clone(),
                status: r.status.clone(),
                message: r.message.clone(),
            })
            .collect(),
        steps: spec.transient_steps() + spec.analysed_steps(),
        dt_s: spec.dt_s,
        wall_s: inv.wall_s,
        sim_s: inv.sim_s,
        sim_s_per_wall_s: if inv.wall_s > 0.0 {
            inv.sim_s / inv.wall_s
        } else {
            0.0
        },
        del_n_eq: spec.duration_s,
        wind_distribution: describe(spec),
        covered_probability: agg.covered_probability,
        lifetime_years: spec.lifetime_years,
        turbulence: turbulence_note(spec),
        warnings: agg.warnings.clone(),
        channels: channel_info(&spec.wohler_exponents()),
    }
}

fn describe(spec: &Spec) -> String {
    match &spec.weibull {
        Some(w) => format!("Weibull, mean {} m/s, k = {}", w.mean_speed_m_s, w.k),
        None => {
            let (c, _) = spec.wind_distribution().parameters();
            format!("IEC class {}: Rayleigh, scale {c:.4} m/s", spec.wind_class)
        }
    }
}

fn turbulence_note(spec: &Spec) -> String {
    let t = spec.turbulence_settings();
    match (&spec.turbulence_class, &t.bts) {
        (Some(c), _) => format!(
            "IEC Kaimal NTM class {c}: one field per case seed, {} x {} points over {} m, dt {} s, shear exponent {}",
            t.grid, t.grid, t.size_m, t.dt_s, t.shear_exponent
        ),
        (None, Some(f)) => format!("every case in the TurbSim file {f}"),
        (None, None) => "steady wind".into(),
    }
}

/// A case's captured samples (`[sample][channel]`, flat) as time stamps (s) and rows of every
/// channel, the form the time-series writers take. Sample k holds the state at the start of
/// step transient + k · decimation, so it is stamped with that step's time, as OpenFAST
/// stamps its outputs (the first at the end of the transient).
pub fn sample_table(spec: &Spec, samples: &[f32]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let dt = spec.dt_s * spec.decimation as f64;
    let t0 = spec.transient_steps() as f64 * spec.dt_s;
    let rows: Vec<Vec<f64>> = samples
        .chunks(CHANNELS.len())
        .map(|r| r.iter().map(|v| *v as f64).collect())
        .collect();
    let time = (0..rows.len()).map(|k| t0 + k as f64 * dt).collect();
    (time, rows)
}

fn write_timeseries(dir: &Path, spec: &Spec, id: &str, samples: &[f32]) -> Result<(), SweepError> {
    let (time, rows) = sample_table(spec, samples);
    let ts_dir = dir.join("timeseries");
    std::fs::create_dir_all(&ts_dir).map_err(|e| write_err(&ts_dir, e))?;
    let desc = format!("gale sweep `{}`, case {id}", spec.name);
    for &format in &spec.timeseries_format {
        let path = crate::io::names::confined(&ts_dir, id, format.extension())
            .map_err(|e| file_err(&ts_dir, format!("time series of case {e}")))?;
        let bytes =
            timeseries_bytes(format, &desc, &time, &rows).map_err(|e| file_err(&path, e))?;
        write_atomic(&path, &bytes).map_err(|e| write_err(&path, e))?;
    }
    Ok(())
}

/// Every channel's samples at `time` in `format`, described by `description`.
pub fn timeseries_bytes(
    format: TimeseriesFormat,
    description: &str,
    time: &[f64],
    rows: &[Vec<f64>],
) -> Result<Vec<u8>, std::io::Error> {
    let names: Vec<&str> = CHANNELS.iter().map(|c| c.name).collect();
    let units: Vec<&str> = CHANNELS.iter().map(|c| c.units).collect();
    Ok(match format {
        TimeseriesFormat::Csv => timeseries::to_csv(&names, time, rows)?,
        TimeseriesFormat::Out => openfast::to_out(description, &names, &units, time, rows),
        TimeseriesFormat::Outb => openfast::to_outb(description, &names, &units, time, rows)
            .map_err(std::io::Error::other)?,
    })
}

fn write_outputs(
    dir: &Path,
    records: &[CaseRecord],
    agg: &Aggregate,
    summary: &Summary,
) -> Result<(), SweepError> {
    let p = dir.join("cases.csv");
    write_atomic(
        &p,
        &cases_csv::to_bytes(records).map_err(|e| file_err(&p, e))?,
    )
    .map_err(|e| write_err(&p, e))?;
    let p = dir.join("bins.csv");
    write_atomic(&p, &results::bins_csv(agg).map_err(|e| file_err(&p, e))?)
        .map_err(|e| write_err(&p, e))?;
    let p = dir.join("lifetime.csv");
    write_atomic(
        &p,
        &results::lifetime_csv(agg).map_err(|e| file_err(&p, e))?,
    )
    .map_err(|e| write_err(&p, e))?;
    write_json(&dir.join("summary.json"), summary)
}

/// Combines shard directories (all shards of one spec, each complete) into `out`: the same
/// `cases/`, `cases.csv`, `bins.csv` and `lifetime.csv` as a single run of the whole sweep.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Summary, SweepError> {
    let mut manifests = Vec::new();
    for d in dirs {
        manifests.push((d, read_json::<Manifest>(&d.join("run.json"))?));
    }
    let Some((_, first)) = manifests.first() else {
        return Err(SweepError::Mismatch("merge: no directories given".into()));
    };
    let (hash, n) = (first.spec_hash.clone(), first.shard_n);
    for (d, m) in &manifests {
        if m.spec_hash != hash {
            return Err(SweepError::Mismatch(format!(
                "{} holds spec `{}` (hash {}), {} holds hash {hash}: shards of different specs cannot be merged",
                d.display(),
                m.spec.name,
                m.spec_hash,
                manifests[0].0.display()
            )));
        }
        if m.shard_n != n {
            return Err(SweepError::Mismatch(format!(
                "{} is shard {}/{}, the others are of {n}",
                d.display(),
                m.shard_k,
                m.shard_n
            )));
        }
    }
    let mut ks: Vec<u32> = manifests.iter().map(|(_, m)| m.shard_k).collect();
    ks.sort();
    let expected: Vec<u32> = (1..=n).collect();
    if ks != expected {
        let missing: Vec<String> = expected
            .iter()
            .filter(|k| !ks.contains(k))
            .map(|k| format!("{k}/{n}"))
            .collect();
        return Err(SweepError::Mismatch(format!(
            "merge needs each of the {n} shards exactly once; given {:?}{}",
            ks,
            if missing.is_empty() {
                String::new()
            } else {
                format!(", missing {}", missing.join(", "))
            }
        )));
    }
    let spec = first.spec.clone();
    let origin = "<merged spec>";
    let winds = spec.wind_speed_list(origin).map_err(RunError::Spec)?;
    let all = super::cases::expand(&winds, spec.seeds, spec.sweep_seed);
    let mut records = Vec::with_capacity(all.len());
    for (i, c) in all.iter().enumerate() {
        let (d, m) = manifests
            .iter()
            .find(|(_, m)| Shard { k: m.shard_k, n }.holds(i))
            .ok_or_else(|| SweepError::Mismatch(format!("no shard holds case {}", c.id)))?;
        let p = case_path(d, &c.id)?;
        if !p.exists() {
            return Err(SweepError::Mismatch(format!(
                "shard {}/{} in {} has not finished case {}: run it to the end first",
                m.shard_k,
                n,
                d.display(),
                c.id
            )));
        }
        records.push(read_json::<CaseRecord>(&p)?);
    }
    let manifest = Manifest {
        gale_version: env!("CARGO_PKG_VERSION").into(),
        spec: spec.clone(),
        spec_hash: hash.clone(),
        shard_k: 1,
        shard_n: 1,
        cases: all.iter().map(|c| c.id.clone()).collect(),
    };
    claim(out, &manifest)?;
    for r in &records {
        write_json(&case_path(out, &r.id)?, r)?;
    }
    let agg = aggregate(&spec, &winds, &records);
    let shard_summaries: Vec<Summary> = manifests
        .iter()
        .filter_map(|(d, _)| read_json::<Summary>(&d.join("summary.json")).ok())
        .collect();
    let mut devices: Vec<String> = shard_summaries
        .iter()
        .map(|s| format!("{} ({})", s.device, s.backend))
        .collect();
    devices.dedup();
    let wall_s: f64 = shard_summaries.iter().map(|s| s.wall_s).sum();
    let sim_s: f64 = shard_summaries.iter().map(|s| s.sim_s).sum();
    let summary = summarize(
        &spec,
        &records,
        &agg,
        Invocation {
            spec_hash: hash,
            shard: "1/1".into(),
            backend: "merged".into(),
            device: devices.join("; "),
            cases_run: 0,
            cases_resumed: 0,
            wall_s,
            sim_s,
        },
    );
    write_outputs(out, &records, &agg, &summary)?;
    Ok(summary)
}
