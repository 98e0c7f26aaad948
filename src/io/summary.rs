//! `summary.json`: what ran, where, and how fast.

use serde::Serialize;

use crate::ensemble::{CaseStatus, RunOutput};
use crate::model::channels::CHANNELS;

/// Units of each channel, for readers of `cases.csv`.
#[derive(Serialize)]
pub struct ChannelInfo {
    /// OpenFAST name.
    pub name: &'static str,
    /// Units.
    pub units: &'static str,
    /// Wöhler exponent of its DEL (-).
    pub wohler_m: f64,
}

/// The summary of a run.
#[derive(Serialize)]
pub struct Summary {
    /// gale version.
    pub gale_version: &'static str,
    /// Name of the spec.
    pub spec: String,
    /// `cpu` or `gpu`.
    pub backend: &'static str,
    /// Device name.
    pub device: String,
    /// Cases run (-).
    pub cases: usize,
    /// Cases that did not end `ok`, by id.
    pub failed_cases: Vec<String>,
    /// Integrator steps per case (-).
    pub steps: u64,
    /// RK4 time step (s).
    pub dt_s: f64,
    /// Wall time of the stepping (s).
    pub wall_s: f64,
    /// Simulated seconds of all cases, transient included (s).
    pub sim_s: f64,
    /// Simulated seconds per wall-clock second, all cases together (-).
    pub sim_s_per_wall_s: f64,
    /// Equivalent cycles of the DELs: the analysed duration (-).
    pub del_n_eq: f64,
    /// Channels of `cases.csv`.
    pub channels: Vec<ChannelInfo>,
}

impl Summary {
    /// Builds the summary of a run.
    pub fn new(spec: &str, dt_s: f64, n_eq: f64, out: &RunOutput) -> Summary {
        Summary {
            gale_version: env!("CARGO_PKG_VERSION"),
            spec: spec.to_string(),
            backend: out.backend,
            device: out.device.clone(),
            cases: out.results.len(),
            failed_cases: out
                .results
                .iter()
                .filter(|r| r.status != CaseStatus::Ok)
                .map(|r| r.case.id.clone())
                .collect(),
            steps: out.steps,
            dt_s,
            wall_s: out.wall_s,
            sim_s: out.sim_s,
            sim_s_per_wall_s: out.sim_s / out.wall_s.max(1e-9),
            del_n_eq: n_eq,
            channels: CHANNELS
                .iter()
                .map(|c| ChannelInfo {
                    name: c.name,
                    units: c.units,
                    wohler_m: c.wohler_exponent(),
                })
                .collect(),
        }
    }
}
