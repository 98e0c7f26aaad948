//! Ensembles: specs, case expansion and the lockstep runners.

pub mod cases;
pub mod cpu;
pub mod runner;
pub mod spec;

pub use cases::Case;
pub use cpu::CpuStepper;
pub use runner::{
    CaseResult, CaseStatus, ChannelResult, Prepared, Progress, RunError, RunOptions, RunOutput,
    Stepper, prepare, run,
};
pub use spec::Spec;
