//! `summary.json`: what ran, where, how fast, what failed, and the lifetime settings.

use serde::{Deserialize, Serialize};

use crate::model::channels::CHANNELS;

/// Units of each channel, for readers of `cases.csv`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ChannelInfo {
    /// OpenFAST name.
    pub name: String,
    /// Units.
    pub units: String,
    /// Wöhler exponent of its DEL (-).
    pub wohler_m: f64,
}

/// A case that did not end `ok`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FailedCase {
    /// Case id.
    pub id: String,
    /// Its status (`non_finite`, `overspeed`, `controller_crashed` …).
    pub status: String,
    /// Why it stopped, where known (the controller library's message, its signal).
    pub message: Option<String>,
}

/// The summary of a sweep directory.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// gale version.
    pub gale_version: String,
    /// Name of the spec.
    pub spec: String,
    /// Hash of the spec (see `Spec::hash`).
    pub spec_hash: String,
    /// `K/N` for a shard, `1/1` for a whole sweep or a merge.
    pub shard: String,
    /// `cpu`, `gpu`, or `merged`.
    pub backend: String,
    /// Device name (or the shards' devices for a merge).
    pub device: String,
    /// Cases in this directory (-).
    pub cases: usize,
    /// Cases run by this invocation (-).
    pub cases_run: usize,
    /// Cases found finished from an earlier, interrupted invocation (-).
    pub cases_resumed: usize,
    /// Cases that did not end `ok`, by id; left out of bins.csv and lifetime.csv.
    pub failed_cases: Vec<String>,
    /// Each failed case's status and, where known, why it stopped.
    #[serde(default)]
    pub failures: Vec<FailedCase>,
    /// Integrator steps per case (-).
    pub steps: u64,
    /// RK4 time step (s).
    pub dt_s: f64,
    /// Wall time of this invocation's stepping (s).
    pub wall_s: f64,
    /// Simulated seconds of the cases this invocation ran, transient included (s).
    pub sim_s: f64,
    /// Simulated seconds per wall-clock second of this invocation (-).
    pub sim_s_per_wall_s: f64,
    /// Equivalent cycles of the per-case DELs: the analysed duration (-).
    pub del_n_eq: f64,
    /// Wind distribution of the lifetime sums, in words.
    pub wind_distribution: String,
    /// Probability of the simulated bins together (-).
    pub covered_probability: f64,
    /// Design lifetime (years).
    pub lifetime_years: f64,
    /// IEC turbulence class of the spec, and whether it was simulated.
    pub turbulence: String,
    /// Warnings about what the lifetime sums leave out.
    pub warnings: Vec<String>,
    /// Channels of `cases.csv`.
    pub channels: Vec<ChannelInfo>,
}

/// Channel table with the spec's Wöhler exponents.
pub fn channel_info(wohler: &[f64]) -> Vec<ChannelInfo> {
    CHANNELS
        .iter()
        .zip(wohler)
        .map(|(c, m)| ChannelInfo {
            name: c.name.to_string(),
            units: c.units.to_string(),
            wohler_m: *m,
        })
        .collect()
}
