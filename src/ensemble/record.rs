//! The per-case result record: what a finished case leaves on disk (`cases/<id>.json`), and
//! everything the sweep outputs are built from. f64 values survive the JSON round trip
//! exactly, so outputs built from records read back are the outputs of the run itself.

use serde::{Deserialize, Serialize};

use super::runner::{CaseResult, CaseStatus};
use crate::model::channels::CHANNELS;

/// JSON has no NaN or infinity: serde_json writes them as `null` (a case that failed before
/// its analysed window has no statistics), and this reads `null` back as NaN.
fn number_or_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// One channel of a finished case. Statistics that do not exist (a case that stopped before
/// its analysed window) are written as `null` and read back as NaN.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ChannelRecord {
    /// Channel name.
    pub name: String,
    /// Mean over the analysed window (channel units).
    #[serde(deserialize_with = "number_or_nan")]
    pub mean: f64,
    /// Population standard deviation (channel units).
    #[serde(deserialize_with = "number_or_nan")]
    pub std: f64,
    /// Minimum (channel units).
    #[serde(deserialize_with = "number_or_nan")]
    pub min: f64,
    /// Maximum (channel units).
    #[serde(deserialize_with = "number_or_nan")]
    pub max: f64,
    /// Wöhler exponent (-).
    #[serde(deserialize_with = "number_or_nan")]
    pub m: f64,
    /// DEL at N_eq = analysed seconds (channel units).
    #[serde(deserialize_with = "number_or_nan")]
    pub del: f64,
    /// Σ nᵢ Sᵢᵐ (channel units to the power m).
    #[serde(deserialize_with = "number_or_nan")]
    pub damage_sum: f64,
}

/// A finished case.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseRecord {
    /// Case id.
    pub id: String,
    /// Hub-height wind speed (m/s).
    pub wind_speed: f64,
    /// The case's random-stream seed.
    pub seed: u64,
    /// Seed index within its wind speed.
    pub seed_index: u32,
    /// `ok`, `non_finite`, `overspeed`, or one of the controller library's failures
    /// (`controller_failed`, `controller_crashed`, `controller_timeout`).
    pub status: String,
    /// Why a failed case stopped, where gale knows more than its status (the controller
    /// library's message, its signal or exit code).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
    /// Analysed duration (s).
    pub analysed_s: f64,
    /// Channels in the order of the channel table.
    pub channels: Vec<ChannelRecord>,
}

impl CaseRecord {
    /// The record of a case result; `analysed_s` is the spec's analysed duration.
    pub fn new(r: &CaseResult, analysed_s: f64) -> CaseRecord {
        CaseRecord {
            id: r.case.id.clone(),
            wind_speed: r.case.wind_speed,
            seed: r.case.seed,
            seed_index: r.case.seed_index,
            status: r.status.as_str().to_string(),
            message: r.message.clone(),
            analysed_s,
            channels: r
                .channels
                .iter()
                .zip(CHANNELS.iter())
                .map(|(c, info)| ChannelRecord {
                    name: info.name.to_string(),
                    mean: c.stats.mean(),
                    std: c.stats.std(),
                    min: c.stats.min(),
                    max: c.stats.max(),
                    m: c.m,
                    del: c.del,
                    damage_sum: c.damage_sum,
                })
                .collect(),
        }
    }

    /// Whether the case ran to the end.
    pub fn ok(&self) -> bool {
        self.status == CaseStatus::Ok.as_str()
    }
}
