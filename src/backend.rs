//! Backend selection: `auto` takes a hardware GPU adapter where there is one and otherwise
//! runs on the CPU; a software rasteriser (lavapipe, SwiftShader, WARP) is never taken by
//! `auto`, since gale's own CPU path is many times faster than a GPU kernel emulated on the
//! same cores. One line says which adapter was chosen and why the others were passed over.

use crate::ensemble::{CpuStepper, Prepared, RunError, Stepper};
use crate::gpu::adapter::DevicePick;
use crate::gpu::{GpuContext, GpuOptions, GpuStepper, Layout, Mapping};

/// Which backend the user asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BackendChoice {
    /// A hardware GPU adapter if one is found, else the CPU (never a software rasteriser).
    Auto,
    /// A GPU adapter, a software rasteriser such as lavapipe included; an error if there is
    /// none.
    Gpu,
    /// The CPU (rayon).
    Cpu,
}

/// The `--backend` and `--device` options every command that steps a turbine takes.
#[derive(Clone, Debug, clap::Args)]
pub struct BackendArgs {
    /// Where to run: `auto` takes a hardware GPU and otherwise the CPU; `gpu` takes any GPU
    /// adapter, software ones included.
    #[arg(long, value_enum, default_value_t = BackendChoice::Auto)]
    pub backend: BackendChoice,
    /// The GPU adapter, by its index in the listing gale prints or by a part of its name
    /// (case-insensitive); with `auto` a named adapter is taken even if it is software.
    #[arg(long, value_name = "NAME|INDEX")]
    pub device: Option<String>,
}

impl BackendArgs {
    /// `--backend` alone, no `--device`.
    pub fn of(backend: BackendChoice) -> BackendArgs {
        BackendArgs {
            backend,
            device: None,
        }
    }
}

/// Builds the stepper for a prepared ensemble. The choice of adapter, and a fall-back to the
/// CPU, are reported through `note`.
pub fn make_stepper(
    choice: BackendChoice,
    prep: &Prepared,
    note: &mut dyn FnMut(&str),
) -> Result<Box<dyn Stepper>, RunError> {
    make_stepper_on(
        &BackendArgs::of(choice),
        prep,
        note,
        Mapping::Auto,
        Layout::default(),
    )
}

/// [`make_stepper`] with `--device`, the GPU's instance-to-invocation mapping `mapping` and the
/// layout of its per-instance buffers `layout`.
pub fn make_stepper_on(
    args: &BackendArgs,
    prep: &Prepared,
    note: &mut dyn FnMut(&str),
    mapping: Mapping,
    layout: Layout,
) -> Result<Box<dyn Stepper>, RunError> {
    let choice = args.backend;
    let cpu =
        || -> Result<Box<dyn Stepper>, RunError> { Ok(Box::new(CpuStepper::for_prepared(prep)?)) };
    if choice == BackendChoice::Cpu {
        if args.device.is_some() {
            return Err(RunError::Gpu(
                "--device names a GPU adapter, but --backend cpu runs on the CPU".into(),
            ));
        }
        return cpu();
    }
    // A controller library runs on the host; the built-in ROSCO runs in the GPU's kernel.
    let library = prep
        .host_controller
        .as_ref()
        .filter(|h| matches!(h, crate::turbine::HostControllerSpec::Library(_)));
    if let Some(h) = library {
        if choice == BackendChoice::Gpu {
            return Err(RunError::Gpu(format!(
                "{} runs on the CPU backend only; use --backend cpu or auto",
                h.describe()
            )));
        }
        note(&format!(
            "{} runs on the CPU only; running on the CPU",
            h.describe()
        ));
        return cpu();
    }
    if (prep.model.params.aero_flags & crate::kernel::types::AERO_ONCE_PER_STEP) != 0 {
        if choice == BackendChoice::Gpu {
            return Err(RunError::Gpu(
                "the aerodynamics once per step (aero.once_per_step) runs on the CPU only; use --backend cpu or auto".into(),
            ));
        }
        note(
            "the aerodynamics once per step (aero.once_per_step) runs on the CPU only; running on the CPU",
        );
        return cpu();
    }
    if prep.model.fem_tower.is_some() {
        if choice == BackendChoice::Gpu {
            return Err(RunError::Gpu(
                "the FEM tower (model.tower = \"fem\") runs on the CPU only; use --backend cpu or auto".into(),
            ));
        }
        note("the FEM tower (model.tower = \"fem\") runs on the CPU only; running on the CPU");
        return cpu();
    }
    let pick = args.device.as_deref().map(DevicePick::parse);
    let opened = match GpuContext::open(pick.as_ref(), choice == BackendChoice::Gpu) {
        Ok(o) => o,
        // A named adapter that does not exist is an error whatever the backend.
        Err(e) if pick.is_some() => return Err(RunError::Gpu(e.to_string())),
        Err(e) if choice == BackendChoice::Auto => {
            note(&format!("no usable GPU ({e}); running on the CPU"));
            return cpu();
        }
        Err(e) => return Err(RunError::Gpu(e.to_string())),
    };
    let Some(ctx) = opened.context else {
        if choice == BackendChoice::Auto {
            note(&format!("{}; running on the CPU", opened.report));
            return cpu();
        }
        return Err(RunError::Gpu(opened.report));
    };
    let opts = GpuOptions {
        mapping,
        layout,
        ..GpuOptions::default()
    };
    match GpuStepper::for_prepared(ctx, prep, opts) {
        Ok(g) => {
            note(&opened.report);
            Ok(Box::new(g))
        }
        Err(e) if choice == BackendChoice::Auto && pick.is_none() => {
            note(&format!(
                "{}, but it cannot run the kernels ({e}); running on the CPU",
                opened.report
            ));
            cpu()
        }
        Err(e) => Err(RunError::Gpu(e.to_string())),
    }
}
