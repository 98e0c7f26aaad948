//! The limits a dispatch of the step stage must keep: instances per chunk of buffers within
//! the storage-binding limit, steps per dispatch within lavapipe's loop limiter, and
//! workgroup counts within 65,535 per dimension.

use crate::kernel::types::{InstanceState, N_CHANNELS};

/// Invocations per workgroup; keep in sync with `@workgroup_size` in `shaders/step.wgsl`.
pub const WORKGROUP_SIZE: u32 = 64;
/// Most workgroups per dispatch dimension (WebGPU limit); larger dispatches go 2-D.
pub const MAX_WORKGROUPS_PER_DIM: u32 = 65_535;
/// Instances per chunk: the most whose largest per-instance buffer (outputs, wind, element
/// states, instance states) fits `limit` bytes, at least one.
pub fn instances_per_chunk(limit: u64, p: &crate::kernel::types::Params) -> u32 {
    let out = p.chunk_samples as u64 * N_CHANNELS as u64 * 4;
    let wind = if p.wind_mode == 1 {
        (p.wind_slices * p.wind_ny * p.wind_nz * 3) as u64 * 4
    } else {
        0
    };
    let aero = p.aero_stride as u64 * 4;
    let state = std::mem::size_of::<InstanceState>() as u64;
    let largest = out.max(wind).max(aero).max(state).max(1);
    (limit / largest).clamp(1, u32::MAX as u64) as u32
}
/// Loop iterations lavapipe (llvmpipe) runs inside one outermost shader loop before it
/// silently ends the loop (Mesa gallivm's loop limiter, 65,535), less a margin.
pub const LAVAPIPE_LOOP_BUDGET: u32 = 60_000;

/// Most steps one dispatch may take. On a CPU (software) adapter the step loop must stay
/// within [`LAVAPIPE_LOOP_BUDGET`] iterations of its inner loops: per step, 4 RK4 stages ×
/// blades × elements, each element taking `BEM_ITERATIONS` + 1 loop trips, 3 more for the
/// field sampling, one per tower node for the shadow's diameter, two per element state and
/// two per blade mode, plus the structural loops of each stage ([`structural_loops`]) and
/// one per tower node for the drag of a recorded step. Rounded down to whole output
/// intervals so that samples stay on the global decimation grid.
pub fn max_steps_per_dispatch(software: bool, p: &crate::kernel::types::Params) -> u32 {
    max_steps_per_dispatch_with(software, p, 0)
}

/// [`max_steps_per_dispatch`] with `controller_trips` more loop trips at each controller step
/// (the built-in ROSCO's, `RoscoTables::loop_trips`).
pub fn max_steps_per_dispatch_with(
    software: bool,
    p: &crate::kernel::types::Params,
    controller_trips: u32,
) -> u32 {
    if !software {
        return u32::MAX;
    }
    let per_step = 4
        * p.n_blades
        * (p.n_elements
            * (crate::kernel::types::BEM_ITERATIONS
                + 4
                + p.n_tower
                + 2 * crate::kernel::types::AERO_STATES as u32
                + 2 * crate::kernel::types::MAX_BLADE_MODES as u32)
            + 1)
        + 4 * structural_loops(p)
        + p.n_tower
        + 8
        + controller_trips;
    let steps = (LAVAPIPE_LOOP_BUDGET / per_step).max(1);
    (steps / p.decimation * p.decimation).max(p.decimation)
}

/// Loop trips of one evaluation of the equations of motion besides the aerodynamics, and of
/// the loads of a recorded sample, counted from the loops of `shaders/shared/dynamics.wgsl`
/// (an upper bound: every loop at its full length).
pub fn structural_loops(p: &crate::kernel::types::Params) -> u32 {
    let nb = p.n_blades;
    let nbm = p.n_blade_modes;
    let nt = p.n_tower_modes;
    let n = p.n_dof;
    let nbd = crate::kernel::types::N_BLADE_DOF as u32;
    let coupling = nb * (4 + nbm * (7 + nt));
    let forces = nb * (1 + nbm + nbm * (4 + nbm + nt));
    let spin = nb * (1 + nbm * (4 + nbm));
    let solve =
        n * (1 + nbd + n * (1 + nbd)) + n * (1 + n + n * n) + 2 * n * (1 + n) + nbd * (1 + n);
    let rest = 2 * nbd + 7 * nt + nt * (1 + nbd) + nb * (1 + 7 * nbm);
    let sample = nb * (6 + 7 * nbm) + nbm + 2 * nt;
    coupling + forces + spin + solve + rest + sample
}

/// Workgroup counts (x, y) covering `n` instances at one invocation each, split 2-D past
/// 65,535 workgroups.
pub fn workgroups(n: u32) -> (u32, u32) {
    groups_2d(n.div_ceil(WORKGROUP_SIZE))
}

/// `groups` workgroups as counts (x, y), split 2-D past 65,535 (at least one).
pub fn groups_2d(groups: u32) -> (u32, u32) {
    let groups = groups.max(1);
    if groups <= MAX_WORKGROUPS_PER_DIM {
        (groups, 1)
    } else {
        let y = groups.div_ceil(MAX_WORKGROUPS_PER_DIM);
        (groups.div_ceil(y), y)
    }
}
