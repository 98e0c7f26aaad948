//! The CPU stepper: every instance through the CPU twin of the step kernel, rayon across
//! instances. Each instance is independent, so the thread count changes who computes an
//! instance, never what is computed. A model with the FEM tower (`model::fem_tower`) steps
//! here too, each instance with its FEM DOFs beside the kernel states.

use rayon::prelude::*;

use crate::kernel::aero::Buffers;
use crate::kernel::step::{step_instance, step_instance_with};
use crate::kernel::types::{CaseInput, Dispatch, InstanceState, N_CHANNELS};
use crate::model::ModelData;
use crate::model::fem_tower::FemState;

use super::runner::{RunError, Stepper};

/// Instances stepped on the CPU.
pub struct CpuStepper {
    model: ModelData,
    cases: Vec<CaseInput>,
    states: Vec<InstanceState>,
    aero: Vec<f32>,
    /// The FEM tower's DOFs of every instance (empty without a FEM tower).
    fem: Vec<FemState>,
    /// Samples of the submitted chunk, `[instance][sample][channel]`.
    out: Vec<f32>,
    /// Whether a submitted chunk awaits collection, and whether it recorded.
    pending: Option<bool>,
    /// One host controller per instance (`[controller] kind = "dll"` or `"rosco"`), else
    /// empty.
    controllers: Vec<HostController>,
    /// Which host controller, for the device line (empty without one).
    controller_note: String,
}

/// A controller stepped on the host at every controller step: a library's private copy, or
/// the built-in ROSCO.
pub enum HostController {
    /// A Bladed-style library.
    Library(super::dll::DllController),
    /// gale's built-in ROSCO.
    Rosco(super::rosco::RoscoController),
}

impl HostController {
    /// The controller of instance `instance` for `spec`.
    pub fn load(
        spec: &crate::turbine::HostControllerSpec,
        instance: usize,
    ) -> Result<HostController, String> {
        Ok(match spec {
            crate::turbine::HostControllerSpec::Library(l) => {
                HostController::Library(super::dll::DllController::load(l, instance)?)
            }
            crate::turbine::HostControllerSpec::Rosco(r) => {
                HostController::Rosco(super::rosco::RoscoController::new(r.params.clone()))
            }
        })
    }

    /// One controller step at `time` (s) with hub-height wind `wind` (m/s): the demands into
    /// `s`, or the reason the case stops.
    pub fn step(
        &mut self,
        p: &crate::kernel::types::Params,
        s: &mut InstanceState,
        time: f64,
        wind: f32,
    ) -> Result<(), String> {
        match self {
            HostController::Library(c) => c.step(p, s, time, wind),
            HostController::Rosco(c) => c.step(p, s, time, wind),
        }
    }

    /// How it failed the case, if it did: a library's status and message.
    fn failure(&self) -> Option<(super::CaseStatus, String)> {
        match self {
            HostController::Library(c) => c.failure.as_ref().map(|f| (f.status, f.message.clone())),
            HostController::Rosco(_) => None,
        }
    }
}

impl CpuStepper {
    /// A stepper for these instances, starting from `states` and the aerodynamic element
    /// states `aero` (`aero_stride` values per instance).
    pub fn new(
        model: ModelData,
        cases: Vec<CaseInput>,
        states: Vec<InstanceState>,
        aero: Vec<f32>,
    ) -> CpuStepper {
        let fem = cases
            .iter()
            .zip(&states)
            .filter_map(|(c, s)| crate::model::initial_fem(&model, c.wind_speed, s))
            .collect();
        CpuStepper {
            model,
            cases,
            states,
            aero,
            fem,
            out: Vec::new(),
            pending: None,
            controllers: Vec::new(),
            controller_note: String::new(),
        }
    }

    /// The stepper of a prepared ensemble, with its controller library where the turbine has
    /// one.
    pub fn for_prepared(prep: &super::Prepared) -> Result<CpuStepper, RunError> {
        let s = CpuStepper::new(
            prep.model.clone(),
            prep.inputs.clone(),
            prep.initial.clone(),
            prep.initial_aero.clone(),
        );
        match &prep.host_controller {
            Some(spec) => s.with_host_controller(spec),
            None => Ok(s),
        }
    }

    /// Each instance with its own host controller `spec` (a private copy of a library, or
    /// the built-in ROSCO), called at every controller step instead of the kernel's
    /// controller.
    pub fn with_host_controller(
        mut self,
        spec: &crate::turbine::HostControllerSpec,
    ) -> Result<CpuStepper, RunError> {
        if self.model.fem_tower.is_some() {
            return Err(RunError::Incomplete(format!(
                "{} with the FEM tower is not supported",
                spec.describe()
            )));
        }
        self.controllers = (0..self.states.len())
            .map(|i| HostController::load(spec, i))
            .collect::<Result<_, _>>()
            .map_err(RunError::Controller)?;
        self.controller_note = format!(", {}", spec.provenance());
        Ok(self)
    }
}

/// `step_instance` with a host controller: it is called at every controller step (the
/// kernel's own controller is off, `CTRL_FIXED`, and holds the demands between calls). A
/// failed call stops the instance with `STATUS_CONTROLLER`; the message is printed.
#[allow(clippy::too_many_arguments)]
fn step_with_library(
    m: &Buffers,
    case: &CaseInput,
    wind: &[f32],
    aero: &mut [f32],
    s: &mut InstanceState,
    d: &Dispatch,
    out: &mut [f32],
    ctl: &mut HostController,
) {
    let p = m.p;
    let mut call = |step: u32, s: &mut InstanceState| {
        if !step.is_multiple_of(p.ctrl_every) {
            return;
        }
        let time = step as f64 * p.dt as f64;
        if let Err(msg) = ctl.step(p, s, time, case.wind_speed) {
            eprintln!(
                "gale: the case at {} m/s stopped at {time} s: {msg}",
                case.wind_speed
            );
            s.status = crate::kernel::types::STATUS_CONTROLLER;
        }
    };
    step_instance_with(m, case, wind, aero, s, d, out, &mut call);
}

impl Stepper for CpuStepper {
    fn backend(&self) -> &'static str {
        "cpu"
    }

    fn device(&self) -> String {
        let fem = if self.model.fem_tower.is_some() {
            ", FEM tower"
        } else {
            ""
        };
        format!(
            "CPU, {} rayon threads{fem}{}",
            rayon::current_num_threads(),
            self.controller_note
        )
    }

    /// Steps the chunk at once (the CPU has nothing to overlap it with: the rainflow
    /// counting uses the same cores).
    fn submit(&mut self, d: &Dispatch, wind: &[f32]) -> Result<(), RunError> {
        if self.pending.is_some() {
            return Err(RunError::Incomplete(
                "the CPU stepper holds one chunk of steps; collect it first".into(),
            ));
        }
        let m = &self.model;
        let p = &m.params;
        let per = p.chunk_samples as usize * N_CHANNELS;
        self.out.resize(per * self.states.len(), 0.0);
        let out = &mut self.out;
        let per_wind = if p.wind_mode == 1 {
            (p.wind_slices * p.wind_ny * p.wind_nz * 3) as usize
        } else {
            0
        };
        let stride = p.aero_stride as usize;
        let buffers = m.buffers();
        let aero_parts: Vec<&mut [f32]> = if stride > 0 {
            self.aero.chunks_mut(stride).collect()
        } else {
            self.states
                .iter()
                .map(|_| <&mut [f32]>::default())
                .collect()
        };
        let wind_of =
            |i: usize| &wind[(i * per_wind).min(wind.len())..((i + 1) * per_wind).min(wind.len())];
        let instances = self
            .states
            .par_iter_mut()
            .zip(self.cases.par_iter())
            .zip(out.par_chunks_mut(per))
            .zip(aero_parts.into_par_iter())
            .enumerate();
        if !self.controllers.is_empty() {
            instances.zip(self.controllers.par_iter_mut()).for_each(
                |((i, (((s, c), o), a)), ctl)| {
                    step_with_library(&buffers, c, wind_of(i), a, s, d, o, ctl)
                },
            );
            self.pending = Some(d.record != 0);
            return Ok(());
        }
        match &m.fem_tower {
            Some(fem) => {
                instances
                    .zip(self.fem.par_iter_mut())
                    .for_each(|((i, (((s, c), o), a)), f)| {
                        fem.step_instance(&buffers, c, wind_of(i), a, s, f, d, o)
                    })
            }
            None => instances.for_each(|(i, (((s, c), o), a))| {
                step_instance(&buffers, c, wind_of(i), a, s, d, o)
            }),
        }
        self.pending = Some(d.record != 0);
        Ok(())
    }

    fn collect(&mut self, out: &mut [f32]) -> Result<(), RunError> {
        match self.pending.take() {
            Some(true) => {
                out.copy_from_slice(&self.out);
                Ok(())
            }
            Some(false) => Ok(()),
            None => Err(RunError::Incomplete(
                "collect without a submitted chunk of steps".into(),
            )),
        }
    }

    fn states(&mut self) -> Result<Vec<InstanceState>, RunError> {
        Ok(self.states.clone())
    }

    fn failures(&mut self) -> Vec<Option<(super::CaseStatus, String)>> {
        self.controllers
            .iter()
            .map(HostController::failure)
            .collect()
    }
}
