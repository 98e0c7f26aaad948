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
}

impl CpuStepper {
    /// A stepper for these instances, starting from `states`.
    pub fn new(model: ModelData, cases: Vec<CaseInput>, states: Vec<InstanceState>) -> CpuStepper {
        CpuStepper {
            model,
            cases,
            states,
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

    fn advance(&mut self, d: &Dispatch, out: &mut [f32]) -> Result<(), RunError> {
        let m = &self.model;
        let per = m.params.chunk_samples as usize * N_CHANNELS;
        self.states
            .par_iter_mut()
            .zip(self.cases.par_iter())
            .zip(out.par_chunks_mut(per))
            .for_each(|((s, c), o)| step_instance(&m.params, &m.elements, &m.polars, c, s, d, o));
        Ok(())
    }

    fn states(&mut self) -> Result<Vec<InstanceState>, RunError> {
        Ok(self.states.clone())
    }
}
