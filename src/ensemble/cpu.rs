//! The CPU stepper: every instance through the CPU twin of the step kernel, rayon across
//! instances. Each instance is independent, so the thread count changes who computes an
//! instance, never what is computed.

use rayon::prelude::*;

use crate::kernel::step::step_instance;
use crate::kernel::types::{CaseInput, Dispatch, InstanceState, N_CHANNELS};
use crate::model::ModelData;

use super::runner::{RunError, Stepper};

/// Instances stepped on the CPU.
pub struct CpuStepper {
    model: ModelData,
    cases: Vec<CaseInput>,
    states: Vec<InstanceState>,
    aero: Vec<f32>,
}

impl CpuStepper {
    /// A stepper for these instances, starting from `states` and the aerodynamic element
    /// states `aero` (`aero_stride` values per instance).
    pub fn new(
        model: ModelData,
        cases: Vec<CaseInput>,
        states: Vec<InstanceState>,
        aero: Vec<f32>,
    ) -> CpuStepper {
        CpuStepper {
            model,
            cases,
            states,
            aero,
        }
    }
}

impl Stepper for CpuStepper {
    fn backend(&self) -> &'static str {
        "cpu"
    }

    fn device(&self) -> String {
        format!("CPU, {} rayon threads", rayon::current_num_threads())
    }

    fn advance(&mut self, d: &Dispatch, wind: &[f32], out: &mut [f32]) -> Result<(), RunError> {
        let m = &self.model;
        let p = &m.params;
        let per = p.chunk_samples as usize * N_CHANNELS;
        let per_wind = if p.wind_mode == 1 {
            (p.wind_slices * p.wind_ny * p.wind_nz * 3) as usize
        } else {
            0
        };
        let stride = p.aero_stride as usize;
        let buffers = m.buffers();
        let aero_parts: Vec<&mut [f32]> = if stride > 0 {
            self.aero.chunks_mut(stride).collect()
        } else {
            self.states
                .iter()
                .map(|_| <&mut [f32]>::default())
                .collect()
        };
        self.states
            .par_iter_mut()
            .zip(self.cases.par_iter())
            .zip(out.par_chunks_mut(per))
            .zip(aero_parts.into_par_iter())
            .enumerate()
            .for_each(|(i, (((s, c), o), a))| {
                let w = &wind[(i * per_wind).min(wind.len())..((i + 1) * per_wind).min(wind.len())];
                step_instance(&buffers, c, w, a, s, d, o)
            });
        Ok(())
    }

    fn states(&mut self) -> Result<Vec<InstanceState>, RunError> {
        Ok(self.states.clone())
    }
}
