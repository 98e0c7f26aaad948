//! Resource pre-flight: before a sweep runs, what it will cost (disk for its outputs and its
//! spilled turbulence, peak memory, time), checked against the free space and against stated
//! sanity bounds, so that a typo such as `duration_s = 1e9` is refused with its figures instead
//! of filling a disk.
//!
//! The sizes come from gale's own writers: a case record, a `cases.csv` row and a time-series
//! row of every format are written once here and scaled by the counts, so the estimate follows
//! the formats. The time is the CPU figure of `docs/performance.md` (see
//! [`CPU_INSTANCE_STEPS_PER_THREAD_S`]), a rough guide, not a promise.

use std::path::Path;

use super::cases::{Case, expand};
use super::record::{CaseRecord, ChannelRecord};
use super::spec::Spec;
use super::sweep::timeseries_bytes;
use crate::model::channels::CHANNELS;

/// Longest simulated time per case, transient included, that runs without `--force` (s):
/// three hours, eighteen times IEC 61400-1's ten-minute fatigue case.
pub const MAX_CASE_S: f64 = 10_800.0;
/// Most cases in one sweep (or shard) without `--force` (-).
pub const MAX_CASES: usize = 100_000;
/// Most turbulence grid points per generated field without `--force` (-): the 101 × 101
/// grid that the spec allows, spelled out so that the bound is stated in one place.
pub const MAX_GRID_POINTS: usize = 101 * 101;
/// Instance-steps per second per CPU thread that the time estimate assumes (-): the 2-core
/// Xeon of `docs/performance.md` ran 16,000–25,000 instance-steps/s on two threads
/// (`gale bench --backend cpu`), so 8,000 per thread errs on the slow side.
pub const CPU_INSTANCE_STEPS_PER_THREAD_S: f64 = 8_000.0;
/// How much faster the CPU steps with `[aero] once_per_step` (-): `ensembles/iec-fatigue.toml`
/// took 621.2 s with the aerodynamics at every RK4 stage and 271.7 s once per step
/// (docs/performance.md), rounded down.
pub const ONCE_PER_STEP_SPEEDUP: f64 = 2.2;
/// Bytes of spectra the turbulence generator holds at once (`wind::field::BLOCK_BYTES`).
const GENERATOR_BYTES: u64 = crate::wind::field::BLOCK_BYTES as u64;

/// What a sweep will cost, before it runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// Cases of the shard (-).
    pub cases: usize,
    /// Cases already finished in the output directory (-).
    pub cases_done: usize,
    /// Integrator steps per case (-).
    pub steps_per_case: u64,
    /// Simulated time per case, transient included (s).
    pub case_s: f64,
    /// Bytes written into the output directory: case records, time series, tables (B).
    pub out_bytes: u64,
    /// Of those, the time series (B).
    pub timeseries_bytes: u64,
    /// Peak bytes of spilled turbulence in the temporary directory, one batch's fields (B).
    pub spill_bytes: u64,
    /// Peak memory of the run (B): one batch's states, output chunks, captured time series
    /// and the generator's block.
    pub memory_bytes: u64,
    /// Wall time on the CPU backend at [`CPU_INSTANCE_STEPS_PER_THREAD_S`] (s).
    pub cpu_time_s: f64,
    /// Grid points of a generated turbulence field, 0 without (-).
    pub grid_points: usize,
    /// Integrator steps of all the cases together (-); below `cases × steps_per_case` where
    /// the cases differ in length (a DLC table's sweeps), `steps_per_case` and `case_s` being
    /// the longest case's.
    pub total_steps: u64,
}

/// Free space where a run writes (B); `None` where it cannot be read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeSpace {
    /// In the output directory (or its nearest existing parent).
    pub out: Option<u64>,
    /// In the temporary directory that spilled turbulence goes to.
    pub temp: Option<u64>,
}

/// Bytes per case record (`cases/<id>.json`), as the record writer writes it (B).
fn record_bytes() -> u64 {
    let ch = ChannelRecord {
        name: String::new(),
        mean: -1.234_567_890_123_4e5,
        std: 1.234_567_890_123_4e5,
        min: -1.234_567_890_123_4e5,
        max: 1.234_567_890_123_4e5,
        m: 10.0,
        del: 1.234_567_890_123_4e5,
        damage_sum: 1.234_567_890_123_4e55,
    };
    let rec = CaseRecord {
        id: "ws11.00_s0".into(),
        wind_speed: 11.0,
        seed: u64::MAX,
        seed_index: 0,
        status: "ok".into(),
        message: None,
        analysed_s: 600.0,
        channels: CHANNELS
            .iter()
            .map(|c| ChannelRecord {
                name: c.name.into(),
                ..ch.clone()
            })
            .collect(),
    };
    serde_json::to_vec_pretty(&rec).map_or(0, |v| v.len() as u64)
}

/// Bytes per analysed sample of one case's time series in the spec's formats (B), from the
/// writers themselves: 64 rows of 8-digit values, less 32, over 32.
fn timeseries_row_bytes(spec: &Spec) -> u64 {
    let rows = |n: usize| -> Vec<Vec<f64>> {
        (0..n)
            .map(|k| {
                (0..CHANNELS.len())
                    .map(|c| -1.234_567e3 * (1.0 + (k * c) as f64 * 1e-3))
                    .collect()
            })
            .collect()
    };
    let size = |n: usize| -> u64 {
        let time: Vec<f64> = (0..n).map(|k| 6000.0 + k as f64 * 0.0125).collect();
        spec.timeseries_format
            .iter()
            .map(|&f| timeseries_bytes(f, "estimate", &time, &rows(n)).map_or(0, |b| b.len()))
            .sum::<usize>() as u64
    };
    (size(64).saturating_sub(size(32))).div_ceil(32)
}

/// The cases of `spec`'s shard `k` of `n` (1-based).
pub fn shard_cases(spec: &Spec, origin: &str, k: u32, n: u32) -> Result<Vec<Case>, String> {
    let winds = spec.wind_speed_list(origin).map_err(|e| e.to_string())?;
    let all = expand(&winds, spec.seeds, spec.sweep_seed);
    Ok(all
        .into_iter()
        .enumerate()
        .filter(|(i, _)| i % n as usize == (k - 1) as usize)
        .map(|(_, c)| c)
        .collect())
}

/// Whether each of `cases` is finished in the sweep directory `dir` (its record
/// `cases/<id>.json` is there), as a run would resume it.
pub fn finished(dir: &Path, cases: &[Case]) -> Vec<bool> {
    cases
        .iter()
        .map(|c| dir.join("cases").join(format!("{}.json", c.id)).is_file())
        .collect()
}

/// The estimate of running `cases` (of which `cases_done` are finished) of `spec` in batches
/// of `batch` on `threads` CPU threads.
pub fn estimate(
    spec: &Spec,
    cases: &[Case],
    cases_done: usize,
    batch: usize,
    threads: usize,
) -> Estimate {
    let steps = spec.transient_steps() + spec.analysed_steps();
    let case_s = spec.transient_s + spec.duration_s;
    let samples = spec.analysed_steps() / spec.decimation.max(1) as u64;
    let captured = cases
        .iter()
        .filter(|c| spec.timeseries.contains(&c.id))
        .count() as u64;
    let ts_bytes = captured.saturating_mul(samples.saturating_mul(timeseries_row_bytes(spec)));
    let n = cases.len() as u64;
    // cases.csv carries each record's numbers once more; bins.csv and lifetime.csv are
    // smaller than it, summary.json and run.json a few kB.
    let records = n.saturating_mul(record_bytes());
    let out_bytes = records
        .saturating_mul(2)
        .saturating_add(ts_bytes)
        .saturating_add(64 << 10);
    let batch = batch.clamp(1, cases.len().max(1)) as u64;
    let t = spec.turbulence_settings();
    let (grid_points, field_bytes) = if spec.turbulence_class.is_some() {
        let nt = (case_s / t.dt_s).ceil() + 2.0;
        let points = t.grid.saturating_mul(t.grid);
        (
            points,
            (3.0 * points as f64 * nt * 4.0).min(u64::MAX as f64) as u64,
        )
    } else {
        (0, 0)
    };
    let spill_bytes = batch.saturating_mul(field_bytes);
    // Per instance: states, element states and a chunk of samples, well under 1 MB; the
    // captured series of a batch are held until the batch ends.
    let captured_in_batch = captured.min(batch);
    let memory_bytes = batch
        .saturating_mul(1 << 20)
        .saturating_add(captured_in_batch.saturating_mul(
            samples.saturating_mul((CHANNELS.len() * 4) as u64 + timeseries_row_bytes(spec)),
        ))
        .saturating_add(if field_bytes > 0 { GENERATOR_BYTES } else { 0 })
        .saturating_add(64 << 20);
    let todo = cases.len().saturating_sub(cases_done) as f64;
    // The rotor once per step does about a quarter of the aerodynamic work: the whole IEC set
    // ran 2.29 times faster (docs/performance.md).
    let speed = if spec.aero.once_per_step {
        ONCE_PER_STEP_SPEEDUP
    } else {
        1.0
    };
    Estimate {
        cases: cases.len(),
        cases_done,
        steps_per_case: steps,
        case_s,
        out_bytes,
        timeseries_bytes: ts_bytes,
        spill_bytes,
        memory_bytes,
        cpu_time_s: todo * steps as f64
            / (speed * CPU_INSTANCE_STEPS_PER_THREAD_S * threads.max(1) as f64),
        grid_points,
        total_steps: n.saturating_mul(steps),
    }
}

/// A byte count for people: `12.3 MB`, decimal units.
pub fn human_bytes(b: u64) -> String {
    let b = b as f64;
    match b {
        x if x >= 1e12 => format!("{:.1} TB", x / 1e12),
        x if x >= 1e9 => format!("{:.1} GB", x / 1e9),
        x if x >= 1e6 => format!("{:.1} MB", x / 1e6),
        x if x >= 1e3 => format!("{:.1} kB", x / 1e3),
        x => format!("{x:.0} B"),
    }
}

/// A duration for people: `42 s`, `3.5 min`, `7.2 h`, `12 days`.
pub fn human_seconds(s: f64) -> String {
    match s {
        x if !x.is_finite() => "unbounded".into(),
        x if x >= 2.0 * 86_400.0 => format!("{:.0} days", x / 86_400.0),
        x if x >= 2.0 * 3600.0 => format!("{:.1} h", x / 3600.0),
        x if x >= 120.0 => format!("{:.1} min", x / 60.0),
        x => format!("{x:.0} s"),
    }
}

impl Estimate {
    /// The estimate of running several sweeps one after another (a DLC table): the counts,
    /// disk and time add up; the spill, memory and the per-case sizes are the largest.
    pub fn sequence(parts: &[Estimate]) -> Estimate {
        let mut e = Estimate {
            cases: 0,
            cases_done: 0,
            steps_per_case: 0,
            case_s: 0.0,
            out_bytes: 0,
            timeseries_bytes: 0,
            spill_bytes: 0,
            memory_bytes: 0,
            cpu_time_s: 0.0,
            grid_points: 0,
            total_steps: 0,
        };
        for p in parts {
            e.cases += p.cases;
            e.cases_done += p.cases_done;
            e.steps_per_case = e.steps_per_case.max(p.steps_per_case);
            e.case_s = e.case_s.max(p.case_s);
            e.out_bytes = e.out_bytes.saturating_add(p.out_bytes);
            e.timeseries_bytes = e.timeseries_bytes.saturating_add(p.timeseries_bytes);
            e.spill_bytes = e.spill_bytes.max(p.spill_bytes);
            e.memory_bytes = e.memory_bytes.max(p.memory_bytes);
            e.cpu_time_s += p.cpu_time_s;
            e.grid_points = e.grid_points.max(p.grid_points);
            e.total_steps = e.total_steps.saturating_add(p.total_steps);
        }
        e
    }

    /// The figures, one line each, as `gale run` prints them.
    pub fn lines(&self, free: &FreeSpace) -> Vec<String> {
        let free_of = |f: Option<u64>| f.map_or("unknown".into(), |b| human_bytes(b) + " free");
        let mixed = self.total_steps != (self.cases as u64).saturating_mul(self.steps_per_case);
        let cases = if mixed {
            format!(
                "{} cases ({} done), {} steps in all, the longest {} steps of {} s simulated",
                self.cases, self.cases_done, self.total_steps, self.steps_per_case, self.case_s
            )
        } else {
            format!(
                "{} cases ({} done), {} steps of {} s simulated each",
                self.cases, self.cases_done, self.steps_per_case, self.case_s
            )
        };
        let mut v = vec![
            cases,
            format!(
                "disk: {} in the output directory ({} of time series; {})",
                human_bytes(self.out_bytes),
                human_bytes(self.timeseries_bytes),
                free_of(free.out)
            ),
        ];
        if self.spill_bytes > 0 {
            v.push(format!(
                "disk: {} of turbulence at once in the temporary directory ({}), {} grid points per field",
                human_bytes(self.spill_bytes),
                free_of(free.temp),
                self.grid_points
            ));
        }
        v.push(format!("memory: about {}", human_bytes(self.memory_bytes)));
        v.push(format!(
            "time: about {} on the CPU at {CPU_INSTANCE_STEPS_PER_THREAD_S:.0} instance-steps/s per thread (docs/performance.md)",
            human_seconds(self.cpu_time_s)
        ));
        v
    }

    /// The reasons to refuse the run without `--force`: a bound exceeded, or more disk than
    /// is free. Empty where it may run.
    pub fn refusals(&self, free: &FreeSpace) -> Vec<String> {
        let mut v = Vec::new();
        if self.case_s > MAX_CASE_S {
            v.push(format!(
                "each case simulates {} s (transient_s + duration_s), beyond the bound of {MAX_CASE_S} s",
                self.case_s
            ));
        }
        if self.cases > MAX_CASES {
            v.push(format!(
                "{} cases, beyond the bound of {MAX_CASES}",
                self.cases
            ));
        }
        if self.grid_points > MAX_GRID_POINTS {
            v.push(format!(
                "{} turbulence grid points per field, beyond the bound of {MAX_GRID_POINTS}",
                self.grid_points
            ));
        }
        if let Some(f) = free.out
            && self.out_bytes > f
        {
            v.push(format!(
                "the outputs need {}, and the output directory's file system has {} free",
                human_bytes(self.out_bytes),
                human_bytes(f)
            ));
        }
        if let Some(f) = free.temp
            && self.spill_bytes > f
        {
            v.push(format!(
                "the spilled turbulence needs {}, and the temporary directory ({}) has {} free; set TMPDIR to a larger disk or lower --batch",
                human_bytes(self.spill_bytes),
                std::env::temp_dir().display(),
                human_bytes(f)
            ));
        }
        if let Some(m) = total_memory()
            && self.memory_bytes > m
        {
            v.push(format!(
                "the run needs about {} of memory, and this machine has {}",
                human_bytes(self.memory_bytes),
                human_bytes(m)
            ));
        }
        v
    }
}

/// Bytes free to an unprivileged user on the file system holding `path`, or its nearest
/// existing parent (B).
pub fn free_bytes(path: &Path) -> Option<u64> {
    let here = Path::new(".");
    let existing = path
        .ancestors()
        .find(|a| !a.as_os_str().is_empty() && a.exists())
        .unwrap_or(here);
    statvfs_free(existing)
}

#[cfg(unix)]
fn statvfs_free(p: &Path) -> Option<u64> {
    use std::os::unix::ffi::OsStrExt;
    let c = std::ffi::CString::new(p.as_os_str().as_bytes()).ok()?;
    let mut s = std::mem::MaybeUninit::<libc::statvfs>::uninit();
    // SAFETY: `c` is NUL-terminated and `s` is a valid place for the result.
    let rc = unsafe { libc::statvfs(c.as_ptr(), s.as_mut_ptr()) };
    if rc != 0 {
        return None;
    }
    // SAFETY: statvfs succeeded, so it filled `s`.
    let s = unsafe { s.assume_init() };
    // The field types differ between platforms (u32 on some, u64 on Linux).
    #[allow(clippy::unnecessary_cast)]
    Some((s.f_bavail as u64).saturating_mul(s.f_frsize as u64))
}

#[cfg(not(unix))]
fn statvfs_free(_: &Path) -> Option<u64> {
    None
}

/// The machine's memory (B), from `/proc/meminfo` where there is one.
pub fn total_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// The free space where a run into `out` writes.
pub fn free_space(out: &Path) -> FreeSpace {
    FreeSpace {
        out: free_bytes(out),
        temp: free_bytes(&std::env::temp_dir()),
    }
}
