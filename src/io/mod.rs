//! Outputs: `cases.csv`, `summary.json`, written atomically.

pub mod atomic;
pub mod cases_csv;
pub mod summary;

pub use atomic::write_atomic;
