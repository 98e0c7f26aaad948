//! Ensembles: specs, case expansion and the lockstep runners.

pub mod aero;
pub mod aggregate;
pub mod cases;
pub mod cpu;
pub mod dlc;
pub mod dll;
pub mod dll_worker;
pub mod inflow;
pub mod preflight;
pub mod record;
pub mod rosco;
pub mod runner;
pub mod spec;
pub mod sweep;

pub use cases::Case;
pub use cpu::CpuStepper;
pub use record::{CaseRecord, ChannelRecord};
pub use runner::{
    CaseResult, CaseStatus, ChannelResult, Prepared, Progress, RunError, RunOptions, RunOutput,
    Stepper, prepare, run, run_observed,
};
pub use spec::Spec;
