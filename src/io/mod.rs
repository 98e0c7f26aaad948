//! Inputs and outputs: `cases.csv`, `summary.json` (written atomically), time-series
//! readers for post-processing (CSV, OpenFAST `.out` and `.outb`), OpenFAST's writers and
//! ParaView's VTK files.

pub mod atomic;
pub mod cases_csv;
pub mod names;
pub mod openfast;
pub mod results;
pub mod summary;
pub mod timeseries;
pub mod vtk;

pub use atomic::write_atomic;
