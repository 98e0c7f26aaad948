//! Subcommands of the `gale` binary; each turns arguments into library calls and files.

pub mod aeromap;
pub mod bench;
pub mod campbell;
pub mod convergence;
pub mod fatigue;
pub mod import;
pub mod modes;
pub mod report;
pub mod run;
pub mod simulate;
pub mod suite;
pub mod wind;
