//! Backend selection: `auto` takes a real GPU adapter where there is one and otherwise runs
//! on the CPU, saying so.

use crate::ensemble::{CpuStepper, Prepared, RunError, Stepper};
use crate::gpu::{GpuContext, GpuOptions, GpuStepper, Mapping};

/// Which backend the user asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BackendChoice {
    /// A GPU adapter if one is found, else the CPU.
    Auto,
    /// The GPU; an error if there is none.
    Gpu,
    /// The CPU (rayon).
    Cpu,
}

/// Builds the stepper for a prepared ensemble. With `Auto`, a missing GPU is reported through
/// `note` and the CPU is used.
pub fn make_stepper(
    choice: BackendChoice,
    prep: &Prepared,
    note: &mut dyn FnMut(&str),
) -> Result<Box<dyn Stepper>, RunError> {
    make_stepper_mapped(choice, prep, note, Mapping::Auto)
}

/// [`make_stepper`] with the GPU's instance-to-invocation mapping `mapping`.
pub fn make_stepper_mapped(
    choice: BackendChoice,
    prep: &Prepared,
    note: &mut dyn FnMut(&str),
    mapping: Mapping,
) -> Result<Box<dyn Stepper>, RunError> {
    let cpu = || {
        Box::new(CpuStepper::new(
            prep.model.clone(),
            prep.inputs.clone(),
            prep.initial.clone(),
            prep.initial_aero.clone(),
        )) as Box<dyn Stepper>
    };
    if choice == BackendChoice::Cpu {
        return Ok(cpu());
    }
    if prep.model.fem_tower.is_some() {
        if choice == BackendChoice::Gpu {
            return Err(RunError::Gpu(
                "the FEM tower (model.tower = \"fem\") runs on the CPU only; use --backend cpu or auto".into(),
            ));
        }
        note("the FEM tower (model.tower = \"fem\") runs on the CPU only; running on the CPU");
        return Ok(cpu());
    }
    match GpuContext::new().and_then(|ctx| {
        let opts = GpuOptions {
            mapping,
            ..GpuOptions::default()
        };
        GpuStepper::for_prepared(ctx, prep, opts)
    }) {
        Ok(g) => Ok(Box::new(g)),
        Err(e) if choice == BackendChoice::Auto => {
            note(&format!("no usable GPU ({e}); running on the CPU"));
            Ok(cpu())
        }
        Err(e) => Err(RunError::Gpu(e.to_string())),
    }
}
