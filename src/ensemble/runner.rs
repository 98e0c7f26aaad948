//! The lockstep runner: advances every instance in chunks of steps on a [`Stepper`] (CPU or
//! GPU) and streams the decimated channels into per-case statistics and rainflow counts.

use std::time::Instant;

use rayon::prelude::*;

use crate::fatigue::del::DamageSum;
use crate::fatigue::{Rainflow, Stats};
use crate::kernel::types::{
    CaseInput, Dispatch, InstanceState, N_CHANNELS, STATUS_NON_FINITE, STATUS_OK, STATUS_OVERSPEED,
};
use crate::model::channels::CHANNELS;
use crate::model::{self, InitialOverride, ModelData, ModelError, StepSettings};
use crate::turbine::{SupervisorySpec, Turbine, TurbineError};

use super::cases::{Case, expand};
use super::spec::{FEATHER_PITCH_DEG, OperatingMode, Spec, SpecError};

/// Errors of a run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The spec is invalid.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// The turbine files are invalid.
    #[error(transparent)]
    Turbine(#[from] TurbineError),
    /// The model cannot be built from the settings.
    #[error("{origin}: {source}")]
    Model {
        /// The spec file.
        origin: String,
        /// The cause.
        source: ModelError,
    },
    /// The GPU failed.
    #[error("GPU: {0}")]
    Gpu(String),
    /// A stepper did not take every step it was asked for.
    #[error("{0}")]
    Incomplete(String),
    /// A controller library could not be loaded.
    #[error("controller: {0}")]
    Controller(String),
}

/// Advances all instances of an ensemble in lockstep, one chunk of steps at a time. A
/// stepper may hold up to [`Stepper::depth`] submitted chunks before the runner collects the
/// oldest, so that a GPU steps one chunk while the CPU counts the cycles of the one before.
pub trait Stepper {
    /// `cpu` or `gpu`.
    fn backend(&self) -> &'static str;
    /// Human-readable device name.
    fn device(&self) -> String;
    /// How instances map to the device's invocations, in words (GPU steppers).
    fn mapping(&self) -> Option<String> {
        None
    }
    /// Chunks of steps that may be submitted and not yet collected (-), at least 1.
    fn depth(&self) -> usize {
        1
    }
    /// Starts `d.n_steps` steps of every instance, after those of the chunks submitted
    /// before. `wind` holds the field slices of this chunk for every instance (see
    /// `kernel::inflow`), empty in steady mode; the stepper copies what it needs before it
    /// returns.
    fn submit(&mut self, d: &Dispatch, wind: &[f32]) -> Result<(), RunError>;
    /// Waits for the oldest submitted chunk not yet collected. When it records, writes its
    /// samples to `out`, laid out `[instance][sample][channel]` with `chunk_samples` samples
    /// per instance; otherwise leaves `out` alone.
    fn collect(&mut self, out: &mut [f32]) -> Result<(), RunError>;
    /// [`Stepper::submit`] and [`Stepper::collect`] of one chunk, with none in flight.
    fn advance(&mut self, d: &Dispatch, wind: &[f32], out: &mut [f32]) -> Result<(), RunError> {
        self.submit(d, wind)?;
        self.collect(out)
    }
    /// The current instance states, once every submitted chunk is collected.
    fn states(&mut self) -> Result<Vec<InstanceState>, RunError>;
    /// Per instance, how a failed controller library stopped it (status and message); empty
    /// where the stepper calls none.
    fn failures(&mut self) -> Vec<Option<(CaseStatus, String)>> {
        Vec::new()
    }
}

/// Most output samples per instance per chunk: 100 samples (5 s at 20 Hz) keep the output
/// buffer at 3.6 kB per instance while one readback still covers many steps.
pub const MAX_CHUNK_SAMPLES: u32 = 100;
/// Largest output or wind buffer of one instance (bytes): the storage-binding limit of the
/// devices we target. The GPU stepper puts as many instances in one chunk of buffers as fit
/// the device's own limit.
pub const MAX_OUTPUT_BYTES: u64 = 128 << 20;
/// Most host bytes of one chunk of steps: the outputs and the wind slices of all instances
/// together.
pub const MAX_HOST_CHUNK_BYTES: u64 = 1 << 30;

/// Samples per instance per chunk of steps: [`MAX_CHUNK_SAMPLES`], fewer where one
/// instance's outputs or wind would exceed [`MAX_OUTPUT_BYTES`] or all instances' together
/// [`MAX_HOST_CHUNK_BYTES`]. The device's binding limit is met by chunks of instances, not
/// by shorter chunks of steps.
fn chunk_samples(
    spec: &Spec,
    wind: Option<&super::inflow::WindPlan>,
    n: usize,
    hub_dx: f64,
) -> u32 {
    let bytes = |samples: u32| {
        let out = (samples as usize * N_CHANNELS * 4) as u64;
        let wind = wind.map_or(0, |w| {
            let steps = samples as u64 * spec.decimation as u64;
            let slices = w.layout.slices(steps, spec.dt_s, hub_dx);
            slices as u64 * (w.layout.ny * w.layout.nz) as u64 * 12
        });
        (out.max(wind), (out + wind) * n as u64)
    };
    let mut samples = MAX_CHUNK_SAMPLES;
    while samples > 1 && {
        let (one, all) = bytes(samples);
        one > MAX_OUTPUT_BYTES || all > MAX_HOST_CHUNK_BYTES
    } {
        samples -= 1;
    }
    samples
}

/// A spec expanded into everything a stepper needs.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// The spec.
    pub spec: Spec,
    /// The cases, in order.
    pub cases: Vec<Case>,
    /// Kernel data of the turbine.
    pub model: ModelData,
    /// Per-instance inputs.
    pub inputs: Vec<CaseInput>,
    /// Initial states.
    pub initial: Vec<InstanceState>,
    /// Initial aerodynamic element states, `model.params.aero_stride` values per instance.
    pub initial_aero: Vec<f32>,
    /// Wöhler exponent of each channel (-).
    pub wohler: Vec<f64>,
    /// Turbulent inflow, if any.
    pub wind: Option<super::inflow::WindPlan>,
    /// The turbine's host controller, if it has one: a library (CPU backend only) or the
    /// built-in ROSCO (both backends).
    pub host_controller: Option<crate::turbine::HostControllerSpec>,
}

impl Prepared {
    /// The same ensemble restricted to the cases at `indices` (in that order): the per-case
    /// numbers do not depend on which other cases run beside them.
    pub fn subset(&self, indices: &[usize]) -> Prepared {
        Prepared {
            spec: self.spec.clone(),
            cases: indices.iter().map(|&i| self.cases[i].clone()).collect(),
            model: self.model.clone(),
            inputs: indices.iter().map(|&i| self.inputs[i]).collect(),
            initial: indices.iter().map(|&i| self.initial[i]).collect(),
            initial_aero: indices
                .iter()
                .flat_map(|&i| {
                    let n = self.model.params.aero_stride as usize;
                    self.initial_aero[i * n..(i + 1) * n].iter().copied()
                })
                .collect(),
            wohler: self.wohler.clone(),
            wind: self.wind.clone(),
            host_controller: self.host_controller.clone(),
        }
    }
}

/// Expands a spec: cases, turbine, kernel data and initial states. `origin` is the spec's
/// path (turbine paths are relative to it) or a label for a built-in spec.
pub fn prepare(spec: &Spec, origin: &str) -> Result<Prepared, RunError> {
    let winds = spec.wind_speed_list(origin)?;
    let cases = expand(&winds, spec.seeds, spec.sweep_seed);
    if let Some(id) = spec
        .timeseries
        .iter()
        .find(|id| !cases.iter().any(|c| &c.id == *id))
    {
        return Err(RunError::Spec(SpecError::Value {
            path: origin.to_string(),
            key: "timeseries",
            message: format!(
                "no case `{id}` in this sweep; case ids look like `{}`",
                cases[0].id
            ),
        }));
    }
    // A built-in name passes through; a path is relative to the spec file.
    let turbine_ref = match std::path::Path::new(origin).parent() {
        Some(base) if !Turbine::BUILT_IN.contains(&spec.turbine.as_str()) => {
            base.join(&spec.turbine).display().to_string()
        }
        _ => spec.turbine.clone(),
    };
    let mut turbine = Turbine::load(&turbine_ref)?;
    let operating = matches!(
        spec.mode,
        OperatingMode::PowerProduction
            | OperatingMode::Startup
            | OperatingMode::Shutdown
            | OperatingMode::GridLoss
    );
    if spec.mode.is_event() {
        check_event_turbine(spec, origin, &turbine, &turbine_ref)?;
    }
    if !operating {
        // Idling and parked: the controller is off; no library is called.
        turbine.host_controller = None;
    }
    let host_controller = event_controller(spec, origin, &turbine, &turbine_ref)?;
    if operating && turbine.controller.is_none() && turbine.host_controller.is_none() {
        return Err(RunError::Model {
            origin: origin.to_string(),
            source: ModelError::Setting {
                field: "turbine",
                message: format!(
                    "`{turbine_ref}` has no [controller] section: add `kind = \"dll\"` with the controller library and its input, or the baseline controller's keys (docs/model.md)"
                ),
            },
        });
    }
    let mut wind = wind_plan(spec, origin, &turbine)?;
    if let Some(w) = wind.as_mut().filter(|w| w.layout.convection == 0.0) {
        // Convected at each case's speed: the slowest case sets the longest lag of the
        // tower's axis behind the rotor.
        w.layout.slowest = cases
            .iter()
            .map(|c| c.wind_speed)
            .fold(f64::INFINITY, f64::min);
    }
    let chunk_samples = chunk_samples(
        spec,
        wind.as_ref(),
        cases.len(),
        crate::model::rotor_centre_x(&turbine),
    );
    let settings = StepSettings {
        dt: spec.dt_s,
        controller_dt: spec.controller_dt(),
        decimation: spec.decimation,
        chunk_samples,
        wind: wind.as_ref().map(|w| w.layout),
        aero: spec.aero.settings(),
        structure: crate::model::StructureSettings {
            gen_locked: spec.mode == OperatingMode::Parked,
            ..spec.model.settings()
        },
    };
    let mut model = model::build(&turbine, &settings).map_err(|source| RunError::Model {
        origin: origin.to_string(),
        source,
    })?;
    let mut over = InitialOverride {
        rotor_speed: spec
            .initial
            .rotor_speed_rpm
            .map(|r| r * std::f64::consts::PI / 30.0),
        pitch: spec.initial.pitch_deg.map(f64::to_radians),
        gen_torque: None,
    };
    // ROSCO flies its own start-up and shutdown; the kernel's supervisory states stay off.
    let rosco_event = spec.mode.is_event()
        && matches!(
            turbine.host_controller,
            Some(crate::turbine::HostControllerSpec::Rosco(_))
        );
    if rosco_event && spec.mode == OperatingMode::Startup {
        // A start-up begins idling: feathered (at `[supervisory]`'s feather, else at
        // PC_MaxPit), generator off, at the idle speed below.
        if let Some(crate::turbine::HostControllerSpec::Rosco(r)) = &host_controller {
            let feather = match &turbine.supervisory {
                Some(sv) => sv.feather_pitch_deg.to_radians(),
                None => r.params.pc_max_pit as f64,
            };
            over.pitch = over.pitch.or(Some(feather));
            over.gen_torque = Some(0.0);
        }
    }
    if let Some(sv) = turbine
        .supervisory
        .as_ref()
        .filter(|_| spec.mode.is_event() && !rosco_event)
    {
        set_supervisory(&mut model.params, spec, sv);
        if spec.mode == OperatingMode::Startup {
            // A start-up begins idling: feathered, generator off, at the idle speed below.
            over.pitch = over.pitch.or(Some(sv.feather_pitch_deg.to_radians()));
            over.gen_torque = Some(0.0);
        }
    }
    if !operating {
        model.params.ctrl_mode = crate::kernel::types::CTRL_FIXED;
        over.pitch = over.pitch.or(Some(FEATHER_PITCH_DEG.to_radians()));
        over.gen_torque = Some(0.0);
        if spec.mode == OperatingMode::Parked {
            over.rotor_speed = Some(0.0);
        }
    }
    // A library controller gives gale no torque law to find the steady state with: start at
    // zero pitch and the rotor's best tip-speed ratio (capped as below), unless the spec
    // says otherwise; the library takes over from its first call.
    let dll_start = turbine.host_controller.is_some();
    if dll_start {
        over.pitch = over.pitch.or(Some(0.0));
    }
    let inputs: Vec<CaseInput> = cases
        .iter()
        .map(|c| CaseInput {
            wind_speed: c.wind_speed as f32,
            seed_lo: c.seed as u32,
            seed_hi: (c.seed >> 32) as u32,
            pad0: 0,
        })
        .collect();
    let tsr_opt = if dll_start { best_tsr(&model) } else { 0.0 };
    let initial: Vec<InstanceState> = inputs
        .par_iter()
        .map(|c| {
            let mut o = over;
            let idles = matches!(spec.mode, OperatingMode::Idling | OperatingMode::Startup);
            if idles && o.rotor_speed.is_none() {
                let pitch = o.pitch.unwrap_or(0.0) as f32;
                o.rotor_speed = Some(model::idle_speed(&model, c.wind_speed, pitch) as f64);
            }
            if dll_start && o.rotor_speed.is_none() {
                // The best TSR's speed at the case's wind, at most at 11 m/s (a guess at
                // rated wind).
                let w = (c.wind_speed as f64).min(11.0);
                o.rotor_speed = Some(tsr_opt * w / turbine.rotor.tip_radius_m);
            }
            model::initial_state(&model, c.wind_speed, &o)
        })
        .collect();
    let initial_aero = inputs
        .par_iter()
        .zip(initial.par_iter())
        .flat_map_iter(|(c, s)| model::initial_aero(&model, c.wind_speed, s))
        .collect();
    Ok(Prepared {
        spec: spec.clone(),
        cases,
        model,
        inputs,
        initial,
        initial_aero,
        wohler: spec.wohler_exponents(),
        wind,
        host_controller,
    })
}

/// The turbine's host controller for `spec`: for a shutdown with the built-in ROSCO, its
/// parameters with ROSCO's shutdown at the event time (`rosco::shutdown_at`), or an error
/// where neither DISCON.IN (SD_Mode 0) nor `[supervisory]` gives it one to fly.
fn event_controller(
    spec: &Spec,
    origin: &str,
    turbine: &Turbine,
    turbine_ref: &str,
) -> Result<Option<crate::turbine::HostControllerSpec>, RunError> {
    use crate::turbine::{HostControllerSpec, RoscoSpec};
    match &turbine.host_controller {
        Some(HostControllerSpec::Rosco(r)) if spec.mode == OperatingMode::Startup => {
            // `check_event_turbine` refused a DISCON.IN without SU_Mode 1.
            let at = spec.event_time_s.unwrap_or(spec.transient_s);
            Ok(Some(HostControllerSpec::Rosco(RoscoSpec {
                input: r.input.clone(),
                params: std::sync::Arc::new(super::rosco::startup_at(&r.params, at)),
            })))
        }
        Some(HostControllerSpec::Rosco(r)) if spec.mode == OperatingMode::Shutdown => {
            let at = spec.event_time_s.unwrap_or(spec.transient_s);
            let Some(params) =
                super::rosco::shutdown_at(&r.params, at, turbine.supervisory.as_ref())
            else {
                return Err(RunError::Model {
                    origin: origin.to_string(),
                    source: ModelError::Setting {
                        field: "mode",
                        message: format!(
                            "mode `shutdown` with the built-in ROSCO needs a shutdown to fly: `{}` has SD_Mode 0 and `{turbine_ref}` no [supervisory] section; set SD_Mode 1 with its stages in DISCON.IN, or add [supervisory] (docs/model.md)",
                            r.input.display()
                        ),
                    },
                });
            };
            Ok(Some(HostControllerSpec::Rosco(RoscoSpec {
                input: r.input.clone(),
                params: std::sync::Arc::new(params),
            })))
        }
        h => Ok(h.clone()),
    }
}

/// Refuses a start-up or shutdown where the turbine cannot fly one: it needs the built-in
/// baseline controller (a library's own supervisory logic is not driven yet) and a
/// `[supervisory]` section, or, for a shutdown, the built-in ROSCO (whose shutdown
/// `event_controller` sets up, or refuses where there is none to fly).
fn check_event_turbine(
    spec: &Spec,
    origin: &str,
    turbine: &Turbine,
    turbine_ref: &str,
) -> Result<(), RunError> {
    let refuse = |message: String| RunError::Model {
        origin: origin.to_string(),
        source: ModelError::Setting {
            field: "mode",
            message,
        },
    };
    let mode = spec.mode.as_str();
    match &turbine.host_controller {
        Some(crate::turbine::HostControllerSpec::Rosco(_))
            if spec.mode == OperatingMode::Shutdown =>
        {
            // ROSCO's own shutdown at the event time; `event_controller` finds its stages.
            return Ok(());
        }
        Some(crate::turbine::HostControllerSpec::Rosco(_))
            if spec.mode == OperatingMode::GridLoss =>
        {
            return Err(refuse(format!(
                "mode `{mode}` needs the built-in baseline controller with a [supervisory] section: `{turbine_ref}` flies the built-in ROSCO, whose response to a grid loss gale does not model"
            )));
        }
        Some(crate::turbine::HostControllerSpec::Rosco(r)) => {
            // A start-up: ROSCO's own (SU_Mode 1), begun at the event time.
            if r.params.su.is_some() {
                return Ok(());
            }
            return Err(refuse(format!(
                "mode `{mode}` with the built-in ROSCO flies ROSCO's start-up, but `{}` has SU_Mode 0: set SU_Mode 1 with its SU_ keys in DISCON.IN (SU_StartTime is replaced by event_time_s)",
                r.input.display()
            )));
        }
        Some(h) => {
            return Err(refuse(format!(
                "mode `{mode}` needs the built-in baseline controller or the built-in ROSCO; `{turbine_ref}` runs {}, whose own start-up and shutdown logic gale does not drive",
                h.describe()
            )));
        }
        None => {}
    }
    if turbine.supervisory.is_none() {
        return Err(refuse(format!(
            "mode `{mode}` needs the turbine's start-up and shutdown sequence: `{turbine_ref}` has no [supervisory] section (docs/model.md, operating modes)"
        )));
    }
    Ok(())
}

/// The torque rate of a grid loss (N·m/s): larger than any torque over one controller step,
/// so that the kernels' shutdown ramp takes the generator torque to 0 at its first step.
const GRID_LOSS_TORQUE_RATE: f32 = 1e30;

/// Sets the kernel's supervisory parameters of a start-up or shutdown sweep from the
/// turbine's `[supervisory]` section and the spec's event time.
fn set_supervisory(p: &mut crate::kernel::types::Params, spec: &Spec, sv: &SupervisorySpec) {
    use crate::kernel::types::{SUP_SHUTDOWN, SUP_STARTUP};
    let at = spec.event_time_s.unwrap_or(spec.transient_s);
    p.sup_step = (at / spec.dt_s).round() as u32;
    p.sup_torque_rate = sv.shutdown_torque_rate_nm_s as f32;
    match spec.mode {
        OperatingMode::Startup => {
            p.sup_mode = SUP_STARTUP;
            p.sup_pitch_rate = sv.startup_pitch_rate_deg_s.to_radians() as f32;
        }
        OperatingMode::GridLoss => {
            // The shutdown's sequence with the torque gone within the first controller step.
            p.sup_mode = SUP_SHUTDOWN;
            p.sup_pitch_rate = sv.grid_loss_pitch_rate().to_radians() as f32;
            p.sup_torque_rate = GRID_LOSS_TORQUE_RATE;
        }
        _ => {
            p.sup_mode = SUP_SHUTDOWN;
            p.sup_pitch_rate = sv.shutdown_pitch_rate_deg_s.to_radians() as f32;
        }
    }
    p.sup_engage_speed = (sv.startup_engage_speed_rpm * std::f64::consts::PI / 30.0) as f32;
    p.sup_feather = sv.feather_pitch_deg.to_radians() as f32;
}

/// The tip-speed ratio of the largest power coefficient at zero pitch, over 3–12 (-).
fn best_tsr(model: &ModelData) -> f64 {
    (0..=90)
        .map(|k| 3.0 + 0.1 * k as f64)
        .map(|tsr| {
            (
                tsr,
                crate::aero::rotor_coefficients(model, tsr, 0.0, 10.0).cp,
            )
        })
        .fold((7.0, f64::MIN), |a, b| if b.1 > a.1 { b } else { a })
        .0
}

/// The inflow plan of a spec: generated fields for a turbulence class, a TurbSim file, or
/// none (steady wind). The grid must cover the rotor.
fn wind_plan(
    spec: &Spec,
    origin: &str,
    turbine: &Turbine,
) -> Result<Option<super::inflow::WindPlan>, RunError> {
    use super::inflow::WindPlan;
    use crate::wind::TurbulenceClass;
    let t = spec.turbulence_settings();
    let bad = |key: &'static str, message: String| {
        RunError::Spec(SpecError::Value {
            path: origin.to_string(),
            key,
            message,
        })
    };
    let plan = if let Some(file) = &t.bts {
        let path = match std::path::Path::new(origin).parent() {
            Some(base) => base.join(file),
            None => file.into(),
        };
        let b =
            crate::wind::bts::Bts::read(&path).map_err(|e| bad("turbulence.bts", e.to_string()))?;
        if b.ny < 2 || b.nz < 2 {
            return Err(bad(
                "turbulence.bts",
                format!(
                    "{}: a {} × {} grid; at least 2 × 2 is needed",
                    path.display(),
                    b.ny,
                    b.nz
                ),
            ));
        }
        WindPlan::from_bts(&b)
    } else if let Some(g) = &spec.gust {
        let class = TurbulenceClass::parse(&g.turbulence_class).ok_or_else(|| {
            bad(
                "gust.turbulence_class",
                format!("unknown class `{}`", g.turbulence_class),
            )
        })?;
        let params = crate::wind::gust_field::GustParams {
            kind: g.kind,
            start_s: g.start_s,
            sign: g.sign,
            iref: class.iref(),
            v_ref: crate::wind::gust_field::v_ref(&spec.wind_class)
                .ok_or_else(|| bad("wind_class", format!("`{}` has no V_ref", spec.wind_class)))?,
            diameter_m: 2.0 * turbine.rotor.tip_radius_m,
            hub_height_m: turbine.rotor.hub_height_m,
        };
        WindPlan::gust(
            params,
            turbine.rotor.tip_radius_m,
            spec.transient_s + spec.duration_s,
        )
    } else if let Some(class) = &spec.turbulence_class {
        let class = TurbulenceClass::parse(class)
            .ok_or_else(|| bad("turbulence_class", format!("unknown class `{class}`")))?;
        WindPlan::generated(
            class,
            t.grid,
            t.size_m,
            t.dt_s,
            t.shear_exponent,
            turbine.rotor.hub_height_m,
            spec.transient_s + spec.duration_s,
        )
    } else {
        return Ok(None);
    };
    if !plan.covers(turbine.rotor.hub_height_m, turbine.rotor.tip_radius_m) {
        return Err(bad(
            "turbulence",
            format!(
                "the field grid ({} × {} points from y = {:.2} m, z = {:.2} m, spacing {:.3} × {:.3} m) does not cover the rotor (radius {} m about a hub at {} m)",
                plan.layout.ny,
                plan.layout.nz,
                plan.layout.y0,
                plan.layout.z0,
                plan.layout.dy,
                plan.layout.dz,
                turbine.rotor.tip_radius_m,
                turbine.rotor.hub_height_m
            ),
        ));
    }
    Ok(Some(plan))
}

/// How a case ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CaseStatus {
    /// Ran to the end.
    Ok,
    /// A state became NaN or infinite.
    NonFinite,
    /// The rotor exceeded the overspeed limit.
    Overspeed,
    /// The controller library returned an error (`aviFAIL` < 0) or non-finite demands.
    ControllerFailed,
    /// The controller library's worker process died: a signal (segmentation fault, abort)
    /// or an exit (Fortran `STOP`).
    ControllerCrashed,
    /// The controller library's worker process did not answer a call within its timeout.
    ControllerTimeout,
}

impl CaseStatus {
    /// Name written to outputs.
    pub fn as_str(&self) -> &'static str {
        match self {
            CaseStatus::Ok => "ok",
            CaseStatus::NonFinite => "non_finite",
            CaseStatus::Overspeed => "overspeed",
            CaseStatus::ControllerFailed => "controller_failed",
            CaseStatus::ControllerCrashed => "controller_crashed",
            CaseStatus::ControllerTimeout => "controller_timeout",
        }
    }
}

/// Statistics and DEL of one channel of one case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChannelResult {
    /// Streaming statistics over the analysed window.
    pub stats: Stats,
    /// Wöhler exponent used (-).
    pub m: f64,
    /// Damage-equivalent load at n_eq = analysed seconds (units of the channel).
    pub del: f64,
    /// Σ nᵢ Sᵢᵐ of the rainflow count (units of the channel to the power m).
    pub damage_sum: f64,
}

/// Results of one case.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseResult {
    /// The case.
    pub case: Case,
    /// How it ended.
    pub status: CaseStatus,
    /// Why it stopped, where more is known than the status (a controller library's message).
    pub message: Option<String>,
    /// One entry per channel of [`CHANNELS`].
    pub channels: Vec<ChannelResult>,
}

/// Progress of a run, passed to the caller's callback after each chunk.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Steps done per instance (-).
    pub steps_done: u64,
    /// Steps in all per instance (-).
    pub steps_total: u64,
    /// Wall time so far (s).
    pub elapsed_s: f64,
}

/// What a run returns.
#[derive(Clone, Debug)]
pub struct RunOutput {
    /// One per case, in case order.
    pub results: Vec<CaseResult>,
    /// `cpu` or `gpu`.
    pub backend: &'static str,
    /// Device name.
    pub device: String,
    /// Steps per instance (-).
    pub steps: u64,
    /// Wall time of the stepping, set-up excluded (s).
    pub wall_s: f64,
    /// Simulated seconds of all instances, transient included (s).
    pub sim_s: f64,
    /// Wall time the runner spent waiting in [`Stepper::collect`] (s). On a GPU with chunks
    /// in flight this is time the CPU had nothing to do; where it is near zero while the
    /// host work below is large, the GPU waited on the CPU instead.
    pub wait_s: f64,
    /// With [`RunOptions::capture`] or [`RunOptions::capture_cases`]: every analysed sample,
    /// `[case][sample][channel]` (empty for cases not captured).
    pub timeseries: Option<Vec<Vec<f32>>>,
}

impl RunOutput {
    /// Wall time of the host work between collections (s): turbulence slices read and
    /// uploaded, steps submitted, samples fed to the statistics and rainflow counts. On the
    /// CPU stepper the stepping itself is in `submit` and counted here.
    pub fn host_s(&self) -> f64 {
        self.wall_s - self.wait_s
    }
}

/// Options of a run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Keep every analysed sample of every case (memory grows with duration; for tests and
    /// small runs).
    pub capture: bool,
    /// Keep the analysed samples of these cases only (indices into the prepared cases).
    pub capture_cases: Vec<usize>,
    /// Bytes of spectra the turbulence generator holds at once (`wind::generate_spilled`);
    /// 0 for its default, `wind::field::BLOCK_BYTES`.
    pub field_block_bytes: usize,
    /// Hand every instance's state to [`run_observed`]'s observer every this many steps
    /// (a multiple of the decimation), 0 for never. Dispatches then end on these steps and
    /// none is queued ahead.
    pub states_every: u64,
}

struct ChannelAcc {
    stats: Stats,
    rainflow: Rainflow,
    damage: DamageSum,
}

/// Runs a prepared ensemble on a stepper.
pub fn run(
    prep: &Prepared,
    stepper: &mut dyn Stepper,
    opts: RunOptions,
    progress: &mut dyn FnMut(Progress),
) -> Result<RunOutput, RunError> {
    run_observed(prep, stepper, opts, progress, &mut |_, _| {})
}

/// [`run`], handing the instances' states and the steps done to `observe` every
/// `opts.states_every` steps (and once at step 0), for pictures of the motion.
pub fn run_observed(
    prep: &Prepared,
    stepper: &mut dyn Stepper,
    opts: RunOptions,
    progress: &mut dyn FnMut(Progress),
    observe: &mut dyn FnMut(u64, &[InstanceState]),
) -> Result<RunOutput, RunError> {
    let p = &prep.model.params;
    let every = opts.states_every;
    if every > 0 && !every.is_multiple_of(p.decimation as u64) {
        return Err(RunError::Incomplete(format!(
            "states every {every} steps: not a multiple of the decimation {}",
            p.decimation
        )));
    }
    let n = prep.cases.len();
    let per = p.chunk_samples as usize * N_CHANNELS;
    let chunk_steps = p.chunk_samples as u64 * p.decimation as u64;
    let transient = prep.spec.transient_steps();
    let analysed = prep.spec.analysed_steps();
    let total = transient + analysed;
    let mut out = vec![0.0f32; per * n];
    let mut accs: Vec<Vec<ChannelAcc>> = (0..n)
        .map(|_| {
            CHANNELS
                .iter()
                .enumerate()
                .map(|(k, _)| ChannelAcc {
                    stats: Stats::default(),
                    rainflow: Rainflow::new(),
                    damage: DamageSum::new(prep.wohler[k]),
                })
                .collect()
        })
        .collect();
    let keep: Vec<bool> = (0..n)
        .map(|i| opts.capture || opts.capture_cases.contains(&i))
        .collect();
    let mut series: Option<Vec<Vec<f32>>> = keep.iter().any(|k| *k).then(|| vec![Vec::new(); n]);
    let fields = match &prep.wind {
        Some(w) => w
            .fields(
                &prep.cases,
                match opts.field_block_bytes {
                    0 => crate::wind::field::BLOCK_BYTES,
                    b => b,
                },
            )
            .map_err(|e| RunError::Incomplete(format!("turbulence generation: {e}")))?,
        None => Vec::new(),
    };
    let mut wind_buf: Vec<f32> = Vec::new();
    let mut non_finite = vec![false; n];
    let start = Instant::now();
    let depth = if every > 0 { 1 } else { stepper.depth().max(1) };
    if every > 0 {
        observe(0, &stepper.states()?);
    }
    // Submitted chunks not yet collected, oldest first: (records, steps).
    let mut pending = std::collections::VecDeque::new();
    let mut submitted = 0u64;
    let mut done = 0u64;
    let mut wait_s = 0.0;
    while done < total {
        while pending.len() < depth && submitted < total {
            let record = submitted >= transient;
            let end = if record { total } else { transient };
            let mut steps = (end - submitted).min(chunk_steps);
            if every > 0 {
                steps = steps.min(every - submitted % every);
            }
            let mut d = Dispatch {
                step0: submitted as u32,
                n_steps: steps as u32,
                record: record as u32,
                n_instances: n as u32,
                ..Dispatch::default()
            };
            if let Some(w) = &prep.wind {
                // The field time of the tower's axis, the earliest any point samples.
                let first = submitted as f64 * prep.spec.dt_s / w.layout.dt + p.wind_shift as f64;
                let slice0 = first.floor().max(0.0) as usize;
                d.wind_slice0 = slice0 as u32;
                w.fill_chunk(&fields, slice0, p.wind_slices as usize, &mut wind_buf)
                    .map_err(|e| RunError::Incomplete(format!("turbulence: {e}")))?;
            }
            stepper.submit(&d, &wind_buf)?;
            pending.push_back((record, steps));
            submitted += steps;
        }
        let Some((record, steps)) = pending.pop_front() else {
            break;
        };
        let t = Instant::now();
        stepper.collect(&mut out)?;
        wait_s += t.elapsed().as_secs_f64();
        if record {
            let samples = steps.div_ceil(p.decimation as u64) as usize;
            let feed = |((acc, o), bad): ((&mut Vec<ChannelAcc>, &[f32]), &mut bool)| {
                for k in 0..samples {
                    for (c, a) in acc.iter_mut().enumerate() {
                        let x = o[k * N_CHANNELS + c];
                        if !x.is_finite() {
                            *bad = true;
                            continue;
                        }
                        a.stats.push(x as f64);
                        let damage = &mut a.damage;
                        a.rainflow.push(x as f64, &mut |cy| damage.add(cy));
                    }
                }
            };
            accs.par_iter_mut()
                .zip(out.par_chunks(per))
                .zip(non_finite.par_iter_mut())
                .for_each(feed);
            if let Some(ts) = series.as_mut() {
                for (i, s) in ts.iter_mut().enumerate().filter(|(i, _)| keep[*i]) {
                    s.extend_from_slice(&out[i * per..i * per + samples * N_CHANNELS]);
                }
            }
        }
        done += steps;
        if every > 0 && done.is_multiple_of(every) {
            observe(done, &stepper.states()?);
        }
        progress(Progress {
            steps_done: done,
            steps_total: total,
            elapsed_s: start.elapsed().as_secs_f64(),
        });
    }
    let states = stepper.states()?;
    let failures = stepper.failures();
    if let Some(s) = states
        .iter()
        .find(|s| s.status == STATUS_OK && s.steps_done as u64 != total)
    {
        return Err(RunError::Incomplete(format!(
            "an instance took {} of {} steps: the driver cut a dispatch short",
            s.steps_done, total
        )));
    }
    let wall_s = start.elapsed().as_secs_f64();
    let n_eq = prep.spec.duration_s;
    let results = accs
        .into_iter()
        .enumerate()
        .map(|(i, acc)| {
            let failure = failures.get(i).cloned().flatten();
            let status = match states[i].status {
                STATUS_OK if non_finite[i] => CaseStatus::NonFinite,
                STATUS_OK => CaseStatus::Ok,
                STATUS_NON_FINITE => CaseStatus::NonFinite,
                STATUS_OVERSPEED => CaseStatus::Overspeed,
                crate::kernel::types::STATUS_CONTROLLER => failure
                    .as_ref()
                    .map_or(CaseStatus::ControllerFailed, |f| f.0),
                _ => CaseStatus::NonFinite,
            };
            let channels = acc
                .into_iter()
                .map(|a| {
                    let mut damage = a.damage;
                    a.rainflow.finish(&mut |cy| damage.add(cy));
                    ChannelResult {
                        stats: a.stats,
                        m: damage.m,
                        del: damage.del(n_eq),
                        damage_sum: damage.sum,
                    }
                })
                .collect();
            CaseResult {
                case: prep.cases[i].clone(),
                status,
                message: failure.map(|f| f.1),
                channels,
            }
        })
        .collect();
    Ok(RunOutput {
        results,
        backend: stepper.backend(),
        device: stepper.device(),
        steps: total,
        wall_s,
        sim_s: n as f64 * total as f64 * prep.spec.dt_s,
        wait_s,
        timeseries: series,
    })
}
