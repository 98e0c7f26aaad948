//! gale: GPU aeroelastic load ensembles.
//!
//! Computes wind-turbine loads for whole load-case sweeps at once: every case of a sweep is
//! an instance advanced in lockstep with fixed-step RK4, on the GPU (WGSL through wgpu) or on
//! the CPU (rayon), and its load channels stream into statistics and rainflow counting.
//! Data flow: `turbine` files → `model` (kernel data, initial states) → `ensemble` (cases,
//! lockstep runner on a `kernel` CPU twin or the `gpu` stepper) → `fatigue` → `io` outputs.

pub mod aero;
pub mod backend;
pub mod ensemble;
pub mod fatigue;
pub mod gpu;
pub mod io;
pub mod kernel;
pub mod model;
pub mod report;
pub mod structure;
pub mod turbine;
pub mod wind;
