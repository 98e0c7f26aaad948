//! The per-instance step as CPU twins of the WGSL kernels.
//!
//! Each file here mirrors a file of `shaders/` of the same name: `types` ↔
//! `shared/types.wgsl`, `bem` ↔ `shared/bem.wgsl`, `controller` ↔ `shared/controller.wgsl`,
//! `inflow` ↔ `shared/inflow.wgsl`, `mathf` ↔ `shared/mathf.wgsl`, `tower` ↔ `shared/tower.wgsl`, `unsteady` ↔
//! `shared/unsteady.wgsl`, `hgm` ↔ `shared/hgm.wgsl`, `aero` ↔ `shared/aero.wgsl`, `dynamics` ↔
//! `shared/dynamics.wgsl`, `step` ↔ `step.wgsl`. Plain loops, f32, fixed-size work, no allocation: the two sides are
//! meant to be read side by side and to compute the same function. `lanes` and
//! `polar_index` are the CPU's alone: lanes of the BEM solve, and a faster polar search that
//! finds the shader's cells.

pub mod aero;
pub mod bem;
pub mod controller;
pub mod dynamics;
pub mod hgm;
pub mod inflow;
pub mod lanes;
pub mod mathf;
pub mod polar_index;
pub mod rosco;
pub mod rosco_tables;
pub mod step;
pub mod tower;
pub mod types;
pub mod unsteady;

/// WGSL's `clamp(e, lo, hi)`, defined as `min(max(e, lo), hi)`. Unlike `f32::clamp` it never
/// panics (a NaN bound in a diverging instance must not abort the sweep).
#[inline]
pub fn clampf(e: f32, lo: f32, hi: f32) -> f32 {
    e.max(lo).min(hi)
}
