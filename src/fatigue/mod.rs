//! Fatigue: streaming statistics, rainflow counting and damage-equivalent loads.

pub mod del;
pub mod rainflow;
pub mod stats;

pub use del::damage_equivalent_load;
pub use rainflow::{Cycle, Rainflow};
pub use stats::Stats;
