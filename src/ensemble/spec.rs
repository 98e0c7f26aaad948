//! The ensemble spec: a TOML file naming the turbine, the wind speeds and seeds of the sweep,
//! and the time settings. Unknown keys and bad values are errors that name the key.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::fatigue::WindDistribution;

/// Errors reading a spec.
#[derive(Debug, thiserror::Error)]
pub enum SpecError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The file.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// Not valid TOML, or a key is unknown, missing or mistyped.
    #[error("{path}: {message}")]
    Toml {
        /// The file.
        path: String,
        /// The parser's message, with line and key.
        message: String,
    },
    /// A value is out of range.
    #[error("{path}: key `{key}`: {message}")]
    Value {
        /// The file.
        path: String,
        /// The key.
        key: &'static str,
        /// What was expected.
        message: String,
    },
}

/// Wind speeds as a list (`[4, 6, 8]`) or a range string (`"4:24:2"`, start:stop:step with
/// stop included).
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum WindSpeeds {
    /// Explicit list (m/s).
    List(Vec<f64>),
    /// `start:stop:step` (m/s).
    Range(String),
}

/// Initial conditions overriding the steady operating point.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct InitialSpec {
    /// Initial rotor speed (rpm).
    pub rotor_speed_rpm: Option<f64>,
    /// Initial blade pitch (deg).
    pub pitch_deg: Option<f64>,
}

/// A Weibull distribution of the hub-height mean wind speed, overriding `wind_class`.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WeibullSpec {
    /// Mean wind speed (m/s).
    pub mean_speed_m_s: f64,
    /// Shape factor k (-).
    pub k: f64,
}

/// Turbulent inflow: a field generated per case (IEC Kaimal NTM of `turbulence_class`, seeded
/// by the case's seed) or one TurbSim file for every case.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TurbulenceSpec {
    /// Grid points per side of a generated field (-).
    #[serde(default = "default_grid")]
    pub grid: usize,
    /// Width and height of a generated field's grid, centred on the hub (m).
    #[serde(default = "default_size")]
    pub size_m: f64,
    /// Time step of a generated field (s).
    #[serde(default = "default_field_dt")]
    pub dt_s: f64,
    /// Power-law shear exponent of a generated field's mean wind (-).
    #[serde(default = "default_shear")]
    pub shear_exponent: f64,
    /// A TurbSim `.bts` file (relative to the spec) that every case runs in, instead of
    /// generated fields.
    pub bts: Option<String>,
}

fn default_grid() -> usize {
    15
}
fn default_size() -> f64 {
    145.0
}
fn default_field_dt() -> f64 {
    0.05
}
fn default_shear() -> f64 {
    0.2
}

impl Default for TurbulenceSpec {
    fn default() -> Self {
        TurbulenceSpec {
            grid: default_grid(),
            size_m: default_size(),
            dt_s: default_field_dt(),
            shear_exponent: default_shear(),
            bts: None,
        }
    }
}

/// Structural model of each component.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// Tower model: `modal` (default), `rigid`, or `fem` (the full FEM beam in the time domain,
    /// CPU only; its highest modes need a small `dt_s`).
    #[serde(default = "modal")]
    pub tower: String,
    /// Tower modes of the modal tower (-), 1..=6; the default 5 reaches the second fore-aft
    /// mode of the NREL 5-MW (its third mode is the tower's torsion).
    #[serde(default = "tower_modes")]
    pub tower_modes: usize,
    /// Keep the tower's torsion mode among the tower modes (default true); `false` picks the
    /// modes as ElastoDyn's torsion-free tower has them.
    #[serde(default = "yes")]
    pub tower_torsion: bool,
    /// Blade model: `modal` (default) or `rigid`.
    #[serde(default = "modal")]
    pub blades: String,
    /// Modes per modal blade (-), 1..=3; the default 3 are the first flap, first edge and
    /// second flap modes of the NREL 5-MW, as in ElastoDyn.
    #[serde(default = "blade_modes")]
    pub blade_modes: usize,
    /// Drivetrain: `torsion` (default: spring and damper between rotor and generator) or
    /// `rigid`.
    #[serde(default = "torsion")]
    pub drivetrain: String,
}

impl Default for ModelSpec {
    fn default() -> Self {
        ModelSpec {
            tower: modal(),
            tower_modes: tower_modes(),
            tower_torsion: true,
            blades: modal(),
            blade_modes: blade_modes(),
            drivetrain: torsion(),
        }
    }
}

fn modal() -> String {
    "modal".into()
}
fn torsion() -> String {
    "torsion".into()
}
fn tower_modes() -> usize {
    5
}
fn blade_modes() -> usize {
    3
}
fn yes() -> bool {
    true
}

impl ModelSpec {
    /// The model's structural settings.
    pub fn settings(&self) -> crate::model::StructureSettings {
        crate::model::StructureSettings {
            tower_modes: if self.tower == "modal" {
                self.tower_modes
            } else {
                0
            },
            drivetrain_torsion: self.drivetrain == "torsion",
            gen_locked: false,
            blade_modes: if self.blades == "modal" {
                self.blade_modes
            } else {
                0
            },
            tower_torsion: self.tower_torsion,
            tower_fem: self.tower == "fem",
        }
    }
}

/// A deterministic IEC 61400-1 ed. 3 wind event (section `[gust]`, or `gust` in a DLC), on
/// the normal wind profile, run as a field that every seed of a wind speed shares.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GustSpec {
    /// `nwp`, `eog`, `edc`, `ecd`, `ews_vertical` or `ews_horizontal`.
    pub kind: crate::wind::gust_field::GustKind,
    /// When the event begins, from the start of the simulation (s).
    #[serde(default)]
    pub start_s: f64,
    /// +1 or −1: the sense of the direction change (EDC, ECD) or of the shear (EWS) (-).
    #[serde(default = "plus_one")]
    pub sign: f64,
    /// Turbulence class whose normal turbulence model sets σ1 (`A+`, `A`, `B`, `C`); the
    /// wind class (the spec's `wind_class`) sets V_ref and V_e1.
    pub turbulence_class: String,
}

fn plus_one() -> f64 {
    1.0
}

/// What the turbine does in a sweep's cases (a DLC's operating mode).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OperatingMode {
    /// Power production under the turbine's controller (DLC 1.2).
    #[default]
    PowerProduction,
    /// Idling (DLC 6.4): blades at the feathered pitch, generator off, rotor free; it starts
    /// at the speed where the feathered rotor's aerodynamic torque is zero.
    Idling,
    /// Parked: blades feathered and the rotor locked (the generator side held).
    Parked,
    /// Start-up (DLC 3.1): from idling, at `event_time_s` the blades pitch down at the
    /// turbine's start-up rate, the generator engages at its start-up speed and the controller
    /// takes over (`[supervisory]` in `turbine.toml`).
    Startup,
    /// Normal shutdown (DLC 4.1): from power production, at `event_time_s` the blades pitch to
    /// feather at the shutdown rate and the generator torque ramps down to zero.
    Shutdown,
    /// Loss of the electrical network (a DLC 2.4 fault): from power production, at
    /// `event_time_s` the generator torque is lost at once and the blades pitch to feather at
    /// the turbine's grid-loss rate.
    GridLoss,
}

impl OperatingMode {
    /// The name a spec and the outputs use (`power_production`, `idling`, `parked`).
    pub fn as_str(self) -> &'static str {
        match self {
            OperatingMode::PowerProduction => "power_production",
            OperatingMode::Idling => "idling",
            OperatingMode::Parked => "parked",
            OperatingMode::Startup => "startup",
            OperatingMode::Shutdown => "shutdown",
            OperatingMode::GridLoss => "grid_loss",
        }
    }

    /// Whether the mode is an event (start-up, shutdown or grid loss), with a supervisory
    /// sequence.
    pub fn is_event(self) -> bool {
        matches!(
            self,
            OperatingMode::Startup | OperatingMode::Shutdown | OperatingMode::GridLoss
        )
    }
}

fn is_default_mode(m: &OperatingMode) -> bool {
    *m == OperatingMode::PowerProduction
}

/// One design load case of a spec's `[[dlc]]` table: its own operating mode, wind speeds,
/// seeds and turbulence, and its share of the lifetime. Keys left out take the spec's
/// top-level values.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DlcSpec {
    /// Identifier, e.g. `1.2` or `6.4`: the DLC's folder `dlc/<id>/` in the output.
    pub id: String,
    /// Operating mode.
    #[serde(default)]
    pub mode: OperatingMode,
    /// Hub-height wind speeds (m/s).
    pub wind_speeds: Option<WindSpeeds>,
    /// Seeds per wind speed (-).
    pub seeds: Option<u32>,
    /// IEC turbulence class, or `"none"` for steady wind.
    pub turbulence_class: Option<String>,
    /// Analysed duration (s).
    pub duration_s: Option<f64>,
    /// Transient (s).
    pub transient_s: Option<f64>,
    /// Initial conditions.
    pub initial: Option<InitialSpec>,
    /// Yaw misalignment (deg): the wind turned from +x towards +y by this angle, steady or
    /// turbulent (`aero.inflow_horizontal_deg`; the BEM's Pitt–Peters skew correction
    /// applies).
    pub yaw_misalignment_deg: Option<f64>,
    /// A deterministic wind event instead of turbulence (needs `turbulence_class = "none"`).
    pub gust: Option<GustSpec>,
    /// Fraction of the time in this DLC's wind-speed bins that the turbine spends in it (-):
    /// the availability for power production, the rest for idling or parked at the same
    /// winds, 1 for idling above cut-out. The bins are the DLC's wind speeds (edges halfway
    /// between them, the outer ones half a spacing beyond), weighted by the spec's wind
    /// distribution; a DLC of one wind speed takes the whole distribution. Give this or
    /// `events_per_year`.
    pub time_share: Option<f64>,
    /// Events a year at each of the DLC's wind speeds (-): an event-based share of the
    /// lifetime (start-up, shutdown), each case one event. Give this or `time_share`.
    pub events_per_year: Option<Vec<f64>>,
    /// When a start-up or shutdown begins, from the start of the simulation (s); default the
    /// end of the transient.
    pub event_time_s: Option<f64>,
    /// Case ids of this DLC whose time series are written.
    #[serde(default)]
    pub timeseries: Vec<String>,
}

impl DlcSpec {
    /// The factor f_d on the DLC's own lifetime damage (-): its `time_share`, or 1 for an
    /// event-based DLC, whose own sum already counts its events.
    pub fn lifetime_factor(&self) -> f64 {
        self.time_share.unwrap_or(1.0)
    }

    /// `time` or `events`: how the DLC's share of the lifetime is counted.
    pub fn share_basis(&self) -> &'static str {
        if self.events_per_year.is_some() {
            "events"
        } else {
            "time"
        }
    }
}

/// The feathered pitch of idling and parked cases unless `initial.pitch_deg` sets one (deg):
/// 90°, where the NREL 5-MW's and ROSCO's controllers feather the blades.
pub const FEATHER_PITCH_DEG: f64 = 90.0;

/// A sweep, as written in `ensembles/*.toml`.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// Name of the sweep, used in outputs.
    pub name: String,
    /// Turbine: `nrel5mw` (built in) or a path to a `turbine.toml`, relative to the spec.
    #[serde(default = "default_turbine")]
    pub turbine: String,
    /// Hub-height wind speeds (m/s).
    pub wind_speeds: WindSpeeds,
    /// Seeds per wind speed (-).
    #[serde(default = "default_seeds")]
    pub seeds: u32,
    /// Sweep seed from which every case's seed is derived (-).
    #[serde(default)]
    pub sweep_seed: u64,
    /// What the turbine does: `power_production` (default), `idling` or `parked`. Left out
    /// of the spec's hash while it is the default.
    #[serde(default, skip_serializing_if = "is_default_mode")]
    pub mode: OperatingMode,
    /// When a start-up or shutdown begins, from the start of the simulation (s); default the
    /// end of the transient. Left out of the spec's hash while absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub event_time_s: Option<f64>,
    /// Events a year at each wind speed (-): the sweep's lifetime damage is then the
    /// events' (each case one event, the seeds averaged), not the wind distribution's time.
    /// Left out of the spec's hash while absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub events_per_year: Option<Vec<f64>>,
    /// Analysed duration after the transient (s).
    pub duration_s: f64,
    /// Transient simulated and discarded before the analysed window (s).
    #[serde(default)]
    pub transient_s: f64,
    /// RK4 time step (s).
    pub dt_s: f64,
    /// Controller time step (s); a whole multiple of `dt_s`; default `dt_s`.
    pub controller_dt_s: Option<f64>,
    /// Integrator steps between output samples (-).
    #[serde(default = "default_decimation")]
    pub decimation: u32,
    /// Initial conditions; default: the steady operating point at each wind speed.
    #[serde(default)]
    pub initial: InitialSpec,
    /// IEC 61400-1 wind class of the lifetime distribution: `I`, `II` or `III` (Rayleigh with
    /// V_ave = 10, 8.5, 7.5 m/s).
    #[serde(default = "default_wind_class")]
    pub wind_class: String,
    /// A Weibull distribution instead of the class's Rayleigh.
    pub weibull: Option<WeibullSpec>,
    /// IEC turbulence class `A+`, `A`, `B` or `C`: every case runs in its own turbulent field
    /// (normal turbulence model); absent, the sweep runs in steady wind (unless
    /// `turbulence.bts` names a file).
    pub turbulence_class: Option<String>,
    /// Settings of the turbulent inflow.
    pub turbulence: Option<TurbulenceSpec>,
    /// A deterministic IEC wind event instead of steady wind or turbulence. Left out of the
    /// spec's hash while absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gust: Option<GustSpec>,
    /// Design lifetime (years of 365.25 days).
    #[serde(default = "default_lifetime")]
    pub lifetime_years: f64,
    /// Wöhler exponents by channel name, overriding the defaults (10 for blade channels, 4
    /// for the others).
    #[serde(default)]
    pub wohler: BTreeMap<String, f64>,
    /// Structural model per component.
    #[serde(default)]
    pub model: ModelSpec,
    /// Aerodynamic corrections and steady inflow.
    #[serde(default)]
    pub aero: super::aero::AeroSpec,
    /// Case ids whose analysed time series are written (in the formats of
    /// `timeseries_format`).
    #[serde(default)]
    pub timeseries: Vec<String>,
    /// Formats of those time series: `csv`, `out` (OpenFAST text) and `outb` (OpenFAST
    /// binary); `["csv", "out"]` where absent. Left out of the spec's hash while it is the
    /// default, so directories written before it existed still resume.
    #[serde(
        default = "default_timeseries_format",
        skip_serializing_if = "is_default_timeseries_format"
    )]
    pub timeseries_format: Vec<TimeseriesFormat>,
    /// Design load cases, each run as a sweep of its own into `dlc/<id>/`, with the lifetime
    /// damage summed over them. Empty: the spec is one sweep (a DLC 1.2).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub dlc: Vec<DlcSpec>,
}

/// A format that a spec's time series are written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum TimeseriesFormat {
    /// `timeseries/<case>.csv`: one header row, for pandas.
    Csv,
    /// `timeseries/<case>.out`: OpenFAST text output.
    Out,
    /// `timeseries/<case>.outb`: OpenFAST binary output (file format 4).
    Outb,
}

impl TimeseriesFormat {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            TimeseriesFormat::Csv => "csv",
            TimeseriesFormat::Out => "out",
            TimeseriesFormat::Outb => "outb",
        }
    }
}

fn default_timeseries_format() -> Vec<TimeseriesFormat> {
    vec![TimeseriesFormat::Csv, TimeseriesFormat::Out]
}

fn is_default_timeseries_format(v: &[TimeseriesFormat]) -> bool {
    v == default_timeseries_format().as_slice()
}

fn default_wind_class() -> String {
    "I".into()
}
fn default_lifetime() -> f64 {
    20.0
}

/// Most wind speeds in one spec (-): a step of 1 mm/s over gale's 0.5–60 m/s.
pub const MAX_WIND_SPEEDS: usize = 60_000;

/// Turbulence classes of IEC 61400-1 ed. 3 (with ed. 4's A+).
pub const TURBULENCE_CLASSES: [&str; 4] = ["A+", "A", "B", "C"];

fn default_turbine() -> String {
    "nrel5mw".into()
}
fn default_seeds() -> u32 {
    1
}
fn default_decimation() -> u32 {
    1
}

/// The default ensemble of `gale run`: `ensembles/quick.toml`, embedded.
pub const QUICK: &str = include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/ensembles/quick.toml"));

impl Spec {
    /// Parses and validates a spec; `origin` names the file in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Spec, SpecError> {
        let spec: Spec = toml::from_str(text).map_err(|e| SpecError::Toml {
            path: origin.to_string(),
            message: e.to_string(),
        })?;
        spec.validate(origin)?;
        Ok(spec)
    }

    /// Reads a spec file.
    pub fn read(path: &std::path::Path) -> Result<Spec, SpecError> {
        let text = std::fs::read_to_string(path).map_err(|source| SpecError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Spec::parse(&text, &path.display().to_string())
    }

    /// The sweeps of the `[[dlc]]` table, each a spec of its own (named `<name>-<id>`, with
    /// the DLC's keys over the top-level ones). Empty without a table.
    pub fn dlc_sweeps(&self) -> Vec<(DlcSpec, Spec)> {
        self.dlc
            .iter()
            .map(|d| {
                let mut s = self.clone();
                s.dlc = Vec::new();
                s.name = format!("{}-{}", self.name, d.id);
                s.mode = d.mode;
                if let Some(w) = &d.wind_speeds {
                    s.wind_speeds = w.clone();
                }
                s.seeds = d.seeds.unwrap_or(self.seeds);
                match d.turbulence_class.as_deref() {
                    Some("none") => {
                        s.turbulence_class = None;
                        s.turbulence = s.turbulence.filter(|t| t.bts.is_some());
                    }
                    Some(c) => s.turbulence_class = Some(c.to_string()),
                    None => {}
                }
                s.duration_s = d.duration_s.unwrap_or(self.duration_s);
                s.transient_s = d.transient_s.unwrap_or(self.transient_s);
                if let Some(i) = &d.initial {
                    s.initial = i.clone();
                }
                if let Some(y) = d.yaw_misalignment_deg {
                    s.aero.inflow_horizontal_deg = y;
                }
                s.timeseries = d.timeseries.clone();
                s.event_time_s = d.event_time_s.or(self.event_time_s);
                if let Some(g) = &d.gust {
                    s.gust = Some(g.clone());
                }
                s.events_per_year = d.events_per_year.clone();
                (d.clone(), s)
            })
            .collect()
    }

    /// The built-in default ensemble.
    pub fn quick() -> Spec {
        match Spec::parse(QUICK, "<built-in ensembles/quick.toml>") {
            Ok(s) => s,
            Err(e) => panic!("built-in quick.toml is invalid: {e}"),
        }
    }

    /// Controller time step (s).
    pub fn controller_dt(&self) -> f64 {
        self.controller_dt_s.unwrap_or(self.dt_s)
    }

    /// The wind speeds (m/s), expanded from a range if need be.
    pub fn wind_speed_list(&self, origin: &str) -> Result<Vec<f64>, SpecError> {
        let bad = |message: String| SpecError::Value {
            path: origin.to_string(),
            key: "wind_speeds",
            message,
        };
        let list = match &self.wind_speeds {
            WindSpeeds::List(v) => v.clone(),
            WindSpeeds::Range(s) => {
                let parts: Vec<&str> = s.split(':').collect();
                let nums: Result<Vec<f64>, _> = parts.iter().map(|p| p.trim().parse()).collect();
                let nums = match nums {
                    Ok(n) if n.len() == 3 && n[2] > 0.0 && n[1] >= n[0] => n,
                    _ => {
                        return Err(bad(format!(
                            "expected a list of numbers or \"start:stop:step\" with step > 0, found \"{s}\""
                        )));
                    }
                };
                let count = ((nums[1] - nums[0]) / nums[2] + 1e-9).floor() + 1.0;
                if count.is_nan() || count > MAX_WIND_SPEEDS as f64 {
                    return Err(bad(format!(
                        "\"{s}\" gives {count:.0} wind speeds, more than {MAX_WIND_SPEEDS}: is the step right?"
                    )));
                }
                let count = count as usize;
                (0..count).map(|i| nums[0] + nums[2] * i as f64).collect()
            }
        };
        if list.len() > MAX_WIND_SPEEDS {
            return Err(bad(format!(
                "{} wind speeds, more than {MAX_WIND_SPEEDS}",
                list.len()
            )));
        }
        if list.is_empty() {
            return Err(bad("at least one wind speed is needed".into()));
        }
        if let Some(v) = list.iter().find(|v| !(**v >= 0.5 && **v <= 60.0)) {
            return Err(bad(format!(
                "wind speeds must lie in 0.5..60 m/s, found {v}"
            )));
        }
        Ok(list)
    }

    fn validate(&self, origin: &str) -> Result<(), SpecError> {
        let bad = |key: &'static str, message: String| SpecError::Value {
            path: origin.to_string(),
            key,
            message,
        };
        let winds = self.wind_speed_list(origin)?;
        self.validate_dlc(origin)?;
        self.validate_events(origin, winds.len())?;
        for id in &self.timeseries {
            crate::io::names::check_name(id).map_err(|e| bad("timeseries", e))?;
        }
        if !self.timeseries.is_empty() && self.timeseries_format.is_empty() {
            return Err(bad(
                "timeseries_format",
                "at least one of \"csv\", \"out\", \"outb\" is needed to write the listed time series".into(),
            ));
        }
        if self.seeds == 0 {
            return Err(bad(
                "seeds",
                "at least 1 seed per wind speed is needed".into(),
            ));
        }
        if !(self.dt_s > 0.0 && self.dt_s <= 0.1) {
            return Err(bad(
                "dt_s",
                format!("expected 0 < dt_s <= 0.1 s, found {}", self.dt_s),
            ));
        }
        let ratio = self.controller_dt() / self.dt_s;
        if !(ratio.round() >= 1.0 && (ratio - ratio.round()).abs() < 1e-6) {
            return Err(bad(
                "controller_dt_s",
                format!(
                    "must be a whole multiple of dt_s = {} s, found {} s",
                    self.dt_s,
                    self.controller_dt()
                ),
            ));
        }
        if self.decimation == 0 {
            return Err(bad("decimation", "must be at least 1".into()));
        }
        if !(self.duration_s > 0.0 && self.duration_s.is_finite()) {
            return Err(bad(
                "duration_s",
                format!("expected a positive duration, found {}", self.duration_s),
            ));
        }
        if !(self.transient_s >= 0.0 && self.transient_s.is_finite()) {
            return Err(bad(
                "transient_s",
                format!("expected zero or more seconds, found {}", self.transient_s),
            ));
        }
        if self.analysed_steps() < 2 * self.decimation as u64 {
            return Err(bad(
                "duration_s",
                "the analysed window must hold at least two output samples".into(),
            ));
        }
        if WindDistribution::iec_class(&self.wind_class).is_none() {
            return Err(bad(
                "wind_class",
                format!(
                    "expected \"I\", \"II\" or \"III\", found \"{}\"",
                    self.wind_class
                ),
            ));
        }
        if let Some(w) = &self.weibull
            && !(w.mean_speed_m_s > 0.0
                && w.k > 0.0
                && w.mean_speed_m_s.is_finite()
                && w.k.is_finite())
        {
            return Err(bad(
                "weibull",
                format!(
                    "expected mean_speed_m_s > 0 and k > 0, found {} and {}",
                    w.mean_speed_m_s, w.k
                ),
            ));
        }
        if let Some(t) = &self.turbulence_class
            && !TURBULENCE_CLASSES.contains(&t.as_str())
        {
            return Err(bad(
                "turbulence_class",
                format!("expected one of \"A+\", \"A\", \"B\", \"C\", found \"{t}\""),
            ));
        }
        if let Some(t) = &self.turbulence {
            if t.bts.is_none() && self.turbulence_class.is_none() {
                return Err(bad(
                    "turbulence",
                    "give turbulence_class (to generate fields) or turbulence.bts (a TurbSim file)"
                        .into(),
                ));
            }
            if t.bts.is_some() && self.turbulence_class.is_some() {
                return Err(bad(
                    "turbulence.bts",
                    "a TurbSim file and turbulence_class exclude each other; remove one".into(),
                ));
            }
            if t.grid < 2 || t.grid > 101 {
                return Err(bad(
                    "turbulence.grid",
                    format!("expected 2..=101 points per side, found {}", t.grid),
                ));
            }
            if !(t.size_m > 0.0 && t.dt_s > 0.0 && t.size_m.is_finite() && t.dt_s.is_finite()) {
                return Err(bad("turbulence", "size_m and dt_s must be positive".into()));
            }
            if !t.shear_exponent.is_finite() {
                return Err(bad("turbulence.shear_exponent", "expected a number".into()));
            }
        }
        if !(self.lifetime_years > 0.0 && self.lifetime_years.is_finite()) {
            return Err(bad(
                "lifetime_years",
                format!(
                    "expected a positive number of years, found {}",
                    self.lifetime_years
                ),
            ));
        }
        for (name, m) in &self.wohler {
            if crate::model::channels::index_of(name).is_none() {
                let names: Vec<&str> = crate::model::channels::CHANNELS
                    .iter()
                    .map(|c| c.name)
                    .collect();
                return Err(bad(
                    "wohler",
                    format!(
                        "unknown channel `{name}`; the channels are {}",
                        names.join(", ")
                    ),
                ));
            }
            if !(*m > 0.0 && m.is_finite()) {
                return Err(bad(
                    "wohler",
                    format!("`{name}`: expected an exponent > 0, found {m}"),
                ));
            }
        }
        for (key, value, allowed) in [
            (
                "model.tower",
                &self.model.tower,
                &["modal", "rigid", "fem"][..],
            ),
            ("model.blades", &self.model.blades, &["modal", "rigid"][..]),
            (
                "model.drivetrain",
                &self.model.drivetrain,
                &["torsion", "rigid"][..],
            ),
        ] {
            if !allowed.contains(&value.as_str()) {
                let list: Vec<String> = allowed.iter().map(|a| format!("\"{a}\"")).collect();
                return Err(bad(
                    key,
                    format!(
                        "\"{value}\" is not available: expected {}",
                        list.join(" or ")
                    ),
                ));
            }
        }
        for (key, n, most) in [
            (
                "model.tower_modes",
                self.model.tower_modes,
                crate::kernel::types::MAX_TOWER_MODES,
            ),
            (
                "model.blade_modes",
                self.model.blade_modes,
                crate::kernel::types::MAX_BLADE_MODES,
            ),
        ] {
            if !(1..=most).contains(&n) {
                return Err(bad(key, format!("expected 1..={most}, found {n}")));
            }
        }
        if let Err((key, message)) = self.aero.validate() {
            return Err(bad(key, message));
        }
        if let Some(r) = self.initial.rotor_speed_rpm
            && !(0.0..=30.0).contains(&r)
        {
            return Err(bad(
                "initial.rotor_speed_rpm",
                format!("expected 0..30 rpm, found {r}"),
            ));
        }
        if let Some(p) = self.initial.pitch_deg
            && !(-10.0..=90.0).contains(&p)
        {
            return Err(bad(
                "initial.pitch_deg",
                format!("expected -10..90 deg, found {p}"),
            ));
        }
        Ok(())
    }

    fn validate_events(&self, origin: &str, n_winds: usize) -> Result<(), SpecError> {
        let bad = |key: &'static str, message: String| SpecError::Value {
            path: origin.to_string(),
            key,
            message,
        };
        if let Some(n) = &self.events_per_year {
            if n.len() != n_winds {
                return Err(bad(
                    "events_per_year",
                    format!(
                        "{} counts for {n_winds} wind speeds: give one count a year per wind speed",
                        n.len()
                    ),
                ));
            }
            if let Some(c) = n
                .iter()
                .find(|c| !(c.is_finite() && **c >= 0.0 && **c <= 1e7))
            {
                return Err(bad(
                    "events_per_year",
                    format!("expected counts of 0 to 1e7 a year, found {c}"),
                ));
            }
        }
        if let Some(g) = &self.gust {
            if self.turbulence_class.is_some() || self.turbulence_settings().bts.is_some() {
                return Err(bad(
                    "gust",
                    "a gust runs in its own deterministic field: leave out turbulence_class and turbulence.bts (in a [[dlc]], set turbulence_class = \"none\")".into(),
                ));
            }
            if !TURBULENCE_CLASSES.contains(&g.turbulence_class.as_str()) {
                return Err(bad(
                    "gust.turbulence_class",
                    format!(
                        "expected one of {}, found `{}`",
                        TURBULENCE_CLASSES.join(", "),
                        g.turbulence_class
                    ),
                ));
            }
            if g.sign != 1.0 && g.sign != -1.0 {
                return Err(bad(
                    "gust.sign",
                    format!("expected 1 or -1, found {}", g.sign),
                ));
            }
            let end = self.transient_s + self.duration_s;
            if !(g.start_s >= 0.0 && g.start_s < end) {
                return Err(bad(
                    "gust.start_s",
                    format!(
                        "expected a time within the simulation, 0 to {end} s, found {}",
                        g.start_s
                    ),
                ));
            }
            if crate::wind::gust_field::v_ref(&self.wind_class).is_none() {
                return Err(bad(
                    "wind_class",
                    format!(
                        "a gust needs wind class I, II or III for V_ref, found `{}`",
                        self.wind_class
                    ),
                ));
            }
        }
        if let Some(t) = self.event_time_s {
            let end = self.transient_s + self.duration_s;
            if !(t >= 0.0 && t < end) {
                return Err(bad(
                    "event_time_s",
                    format!("expected a time within the simulation, 0 to {end} s, found {t}"),
                ));
            }
        }
        Ok(())
    }

    fn validate_dlc(&self, origin: &str) -> Result<(), SpecError> {
        let bad = |key: &'static str, message: String| SpecError::Value {
            path: origin.to_string(),
            key,
            message,
        };
        if self.dlc.is_empty() {
            return Ok(());
        }
        if !self.timeseries.is_empty() {
            return Err(bad(
                "timeseries",
                "with a [[dlc]] table, list the time series in each [[dlc]]".into(),
            ));
        }
        for (k, d) in self.dlc.iter().enumerate() {
            crate::io::names::check_name(&d.id).map_err(|e| bad("dlc.id", e))?;
            if self.dlc[..k].iter().any(|o| o.id == d.id) {
                return Err(bad("dlc.id", format!("`{}` is given twice", d.id)));
            }
            match (d.time_share, &d.events_per_year) {
                (Some(f), None) if !(f > 0.0 && f <= 1.0) => {
                    return Err(bad(
                        "dlc.time_share",
                        format!(
                            "DLC {}: expected a fraction of the lifetime in (0, 1], found {f}",
                            d.id
                        ),
                    ));
                }
                (Some(_), None) | (None, Some(_)) => {}
                (Some(_), Some(_)) => {
                    return Err(bad(
                        "dlc.time_share",
                        format!(
                            "DLC {}: give time_share (a time-based share) or events_per_year (an event-based one), not both",
                            d.id
                        ),
                    ));
                }
                (None, None) => {
                    return Err(bad(
                        "dlc.time_share",
                        format!(
                            "DLC {}: its share of the lifetime is missing: give time_share (a fraction of the time) or events_per_year (events a year at each wind speed)",
                            d.id
                        ),
                    ));
                }
            }
            if self.events_per_year.is_some() {
                return Err(bad(
                    "events_per_year",
                    "with a [[dlc]] table, give events_per_year in each event-based [[dlc]]".into(),
                ));
            }
        }
        for (d, sub) in self.dlc_sweeps() {
            sub.validate(&format!("{origin} [[dlc]] {}", d.id))?;
        }
        Ok(())
    }

    /// The wind-speed distribution of the lifetime sums.
    pub fn wind_distribution(&self) -> WindDistribution {
        match &self.weibull {
            Some(w) => WindDistribution::Weibull {
                mean_speed: w.mean_speed_m_s,
                k: w.k,
            },
            None => WindDistribution::iec_class(&self.wind_class)
                .unwrap_or(WindDistribution::Rayleigh { mean_speed: 10.0 }),
        }
    }

    /// Wöhler exponent of each channel of the channel table, with the spec's overrides.
    pub fn wohler_exponents(&self) -> Vec<f64> {
        crate::model::channels::CHANNELS
            .iter()
            .map(|c| {
                self.wohler
                    .get(c.name)
                    .copied()
                    .unwrap_or(c.wohler_exponent())
            })
            .collect()
    }

    /// A hash of the spec's content (FNV-1a 64 of its canonical JSON), as 16 hex digits:
    /// two specs that run the same cases the same way hash alike.
    pub fn hash(&self) -> String {
        let text = serde_json::to_string(self).unwrap_or_default();
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in text.bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        format!("{h:016x}")
    }

    /// Whether the cases run in turbulent fields.
    pub fn turbulent(&self) -> bool {
        self.turbulence_class.is_some() || self.turbulence.as_ref().is_some_and(|t| t.bts.is_some())
    }

    /// Turbulence settings (defaults where the table is absent).
    pub fn turbulence_settings(&self) -> TurbulenceSpec {
        self.turbulence.clone().unwrap_or_default()
    }

    /// Integrator steps of the transient (-).
    pub fn transient_steps(&self) -> u64 {
        (self.transient_s / self.dt_s).round() as u64
    }

    /// Integrator steps of the analysed window (-).
    pub fn analysed_steps(&self) -> u64 {
        (self.duration_s / self.dt_s).round() as u64
    }
}
