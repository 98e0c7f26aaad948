//! The step stage on the GPU: buffers, pipeline, dispatch and readback for
//! `shaders/step.wgsl`. Turbine data and polars are uploaded once; each chunk of steps is
//! one dispatch followed, when it records, by one readback of the output buffer.

use wgpu::util::DeviceExt;

use crate::ensemble::runner::{RunError, Stepper};
use crate::kernel::types::{CaseInput, Dispatch, InstanceState, N_CHANNELS};
use crate::model::ModelData;

use super::{GpuContext, GpuError};

/// Invocations per workgroup; keep in sync with `@workgroup_size` in `shaders/step.wgsl`.
pub const WORKGROUP_SIZE: u32 = 64;
/// Most workgroups per dispatch dimension (WebGPU limit); larger dispatches go 2-D.
pub const MAX_WORKGROUPS_PER_DIM: u32 = 65_535;

/// Instances stepped on the GPU.
pub struct GpuStepper {
    ctx: GpuContext,
    pipeline: wgpu::ComputePipeline,
    bind_group: wgpu::BindGroup,
    dispatch_buf: wgpu::Buffer,
    states_buf: wgpu::Buffer,
    out_buf: wgpu::Buffer,
    staging: wgpu::Buffer,
    wind_buf: wgpu::Buffer,
    n_instances: u32,
    max_steps: u32,
    decimation: u32,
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
        + 8;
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

/// Workgroup counts (x, y) covering `n` instances, split 2-D past 65,535 workgroups.
pub fn workgroups(n: u32) -> (u32, u32) {
    let groups = n.div_ceil(WORKGROUP_SIZE).max(1);
    if groups <= MAX_WORKGROUPS_PER_DIM {
        (groups, 1)
    } else {
        let y = groups.div_ceil(MAX_WORKGROUPS_PER_DIM);
        (groups.div_ceil(y), y)
    }
}

fn storage(
    ctx: &GpuContext,
    label: &str,
    contents: &[u8],
    extra: wgpu::BufferUsages,
) -> wgpu::Buffer {
    ctx.device
        .create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage: wgpu::BufferUsages::STORAGE | extra,
        })
}

impl GpuStepper {
    /// Uploads the model and the instances and builds the pipeline.
    pub fn new(
        ctx: GpuContext,
        model: &ModelData,
        cases: &[CaseInput],
        states: &[InstanceState],
        aero: &[f32],
    ) -> Result<GpuStepper, GpuError> {
        if model.fem_tower.is_some() {
            return Err(GpuError::Unsupported(
                "the FEM tower (model.tower = \"fem\") runs on the CPU only".into(),
            ));
        }
        let n = cases.len() as u32;
        let out_len = (n as u64) * model.params.chunk_samples as u64 * N_CHANNELS as u64 * 4;
        let source = super::shaders::step_source();
        let built = ctx.scoped("pipeline creation", || {
            let module = ctx
                .device
                .create_shader_module(wgpu::ShaderModuleDescriptor {
                    label: Some("step.wgsl"),
                    source: wgpu::ShaderSource::Wgsl(source.into()),
                });
            let pipeline = ctx
                .device
                .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some("step"),
                    layout: None,
                    module: &module,
                    entry_point: Some("main"),
                    compilation_options: Default::default(),
                    cache: None,
                });
            let copy = wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
            let params = storage(&ctx, "params", bytemuck::bytes_of(&model.params), copy);
            let elements = storage(
                &ctx,
                "elements",
                bytemuck::cast_slice(&model.elements),
                copy,
            );
            let polars = storage(&ctx, "polars", bytemuck::cast_slice(&model.polars), copy);
            let cases_buf = storage(&ctx, "cases", bytemuck::cast_slice(cases), copy);
            let states_buf = storage(&ctx, "states", bytemuck::cast_slice(states), copy);
            let out_buf = ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("outputs"),
                size: out_len.max(4),
                usage: wgpu::BufferUsages::STORAGE | copy,
                mapped_at_creation: false,
            });
            let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("staging"),
                size: out_len.max(states_buf.size()).max(4),
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let dispatch_buf = ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("dispatch"),
                size: std::mem::size_of::<Dispatch>() as u64,
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let no_tower = [crate::kernel::types::TowerNode {
                d: 1.0,
                ..Default::default()
            }];
            let tower = storage(
                &ctx,
                "tower",
                bytemuck::cast_slice(if model.tower.is_empty() {
                    &no_tower[..]
                } else {
                    model.tower.as_slice()
                }),
                copy,
            );
            let aero_buf = storage(
                &ctx,
                "aero",
                bytemuck::cast_slice(if aero.is_empty() { &[0.0f32; 4] } else { aero }),
                copy,
            );
            let p = &model.params;
            let wind_len = if p.wind_mode == 1 {
                n as u64 * (p.wind_slices * p.wind_ny * p.wind_nz * 3) as u64 * 4
            } else {
                0
            };
            let wind_buf = ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("wind"),
                size: wind_len.max(16),
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let layout = pipeline.get_bind_group_layout(0);
            let entries: Vec<wgpu::BindGroupEntry> = [
                &params,
                &elements,
                &polars,
                &cases_buf,
                &states_buf,
                &out_buf,
                &dispatch_buf,
                &wind_buf,
                &tower,
                &aero_buf,
            ]
            .iter()
            .enumerate()
            .map(|(i, b)| wgpu::BindGroupEntry {
                binding: i as u32,
                resource: b.as_entire_binding(),
            })
            .collect();
            let bind_group = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("step"),
                layout: &layout,
                entries: &entries,
            });
            (
                pipeline,
                bind_group,
                dispatch_buf,
                states_buf,
                out_buf,
                staging,
                wind_buf,
            )
        })?;
        let (pipeline, bind_group, dispatch_buf, states_buf, out_buf, staging, wind_buf) = built;
        let software = ctx.info.device_type == wgpu::DeviceType::Cpu;
        let max_steps = max_steps_per_dispatch(software, &model.params);
        Ok(GpuStepper {
            max_steps,
            ctx,
            pipeline,
            bind_group,
            dispatch_buf,
            states_buf,
            out_buf,
            staging,
            wind_buf,
            n_instances: n,
            decimation: model.params.decimation,
        })
    }

    /// Copies `len` bytes of `src` to the staging buffer and reads them back.
    fn read_back(&self, src: &wgpu::Buffer, len: u64, dst: &mut [u8]) -> Result<(), GpuError> {
        let ctx = &self.ctx;
        ctx.scoped("readback copy", || {
            let mut enc = ctx
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("readback"),
                });
            enc.copy_buffer_to_buffer(src, 0, &self.staging, 0, len);
            ctx.queue.submit([enc.finish()]);
        })?;
        let slice = self.staging.slice(..len);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        ctx.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        rx.recv()
            .map_err(|e| GpuError::Readback(e.to_string()))?
            .map_err(|e| GpuError::Readback(e.to_string()))?;
        {
            let view = slice
                .get_mapped_range()
                .map_err(|e| GpuError::Readback(e.to_string()))?;
            dst.copy_from_slice(&view);
        }
        self.staging.unmap();
        Ok(())
    }
}

impl Stepper for GpuStepper {
    fn backend(&self) -> &'static str {
        "gpu"
    }

    fn device(&self) -> String {
        self.ctx.device_name()
    }

    fn advance(&mut self, d: &Dispatch, wind: &[f32], out: &mut [f32]) -> Result<(), RunError> {
        let ctx = &self.ctx;
        if !wind.is_empty() {
            if std::mem::size_of_val(wind) as u64 > self.wind_buf.size() {
                return Err(RunError::Gpu(format!(
                    "wind chunk of {} bytes exceeds the {}-byte wind buffer",
                    std::mem::size_of_val(wind),
                    self.wind_buf.size()
                )));
            }
            ctx.scoped("wind upload", || {
                ctx.queue
                    .write_buffer(&self.wind_buf, 0, bytemuck::cast_slice(wind));
            })
            .map_err(|e| RunError::Gpu(e.to_string()))?;
        }
        let (x, y) = workgroups(self.n_instances);
        let per_dispatch = self.max_steps;
        let mut first = 0;
        while first < d.n_steps {
            let sub = Dispatch {
                step0: d.step0 + first,
                n_steps: (d.n_steps - first).min(per_dispatch),
                slot0: d.slot0 + first.div_ceil(self.decimation),
                ..*d
            };
            ctx.scoped("dispatch", || {
                ctx.queue
                    .write_buffer(&self.dispatch_buf, 0, bytemuck::bytes_of(&sub));
                let mut enc = ctx
                    .device
                    .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                        label: Some("step"),
                    });
                {
                    let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                        label: Some("step"),
                        timestamp_writes: None,
                    });
                    pass.set_pipeline(&self.pipeline);
                    pass.set_bind_group(0, &self.bind_group, &[]);
                    pass.dispatch_workgroups(x, y, 1);
                }
                ctx.queue.submit([enc.finish()]);
            })
            .map_err(|e| RunError::Gpu(e.to_string()))?;
            first += sub.n_steps;
        }
        if d.record != 0 {
            let len = std::mem::size_of_val(out) as u64;
            self.read_back(&self.out_buf, len, bytemuck::cast_slice_mut(out))
                .map_err(|e| RunError::Gpu(e.to_string()))?;
        } else {
            ctx.device
                .poll(wgpu::PollType::wait_indefinitely())
                .map_err(|e| RunError::Gpu(e.to_string()))?;
        }
        Ok(())
    }

    fn states(&mut self) -> Result<Vec<InstanceState>, RunError> {
        let mut states = vec![InstanceState::default(); self.n_instances as usize];
        let len = std::mem::size_of_val(states.as_slice()) as u64;
        self.read_back(&self.states_buf, len, bytemuck::cast_slice_mut(&mut states))
            .map_err(|e| RunError::Gpu(e.to_string()))?;
        Ok(states)
    }
}
