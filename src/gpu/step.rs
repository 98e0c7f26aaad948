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

/// Instances stepped on the GPU, in chunks of instances whose buffers each fit the device's
/// storage-binding limit; every chunk runs the same pipeline on its own buffers.
pub struct GpuStepper {
    ctx: GpuContext,
    pipeline: wgpu::ComputePipeline,
    staging: wgpu::Buffer,
    chunks: Vec<Chunk>,
    n_instances: u32,
    max_steps: u32,
    decimation: u32,
    /// Output floats per instance per chunk of steps.
    per_out: usize,
    /// Wind floats per instance per chunk of steps.
    per_wind: usize,
}

/// The buffers of one chunk of instances: instances `first..first + n` of the ensemble.
struct Chunk {
    first: u32,
    n: u32,
    bind_group: wgpu::BindGroup,
    dispatch_buf: wgpu::Buffer,
    states_buf: wgpu::Buffer,
    out_buf: wgpu::Buffer,
    wind_buf: wgpu::Buffer,
}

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
        Self::with_chunk_limit(ctx, model, cases, states, aero, None)
    }

    /// As [`GpuStepper::new`], with at most `most` instances per chunk (else as many as the
    /// device's storage-binding limit allows).
    pub fn with_chunk_limit(
        ctx: GpuContext,
        model: &ModelData,
        cases: &[CaseInput],
        states: &[InstanceState],
        aero: &[f32],
        most: Option<u32>,
    ) -> Result<GpuStepper, GpuError> {
        if model.fem_tower.is_some() {
            return Err(GpuError::Unsupported(
                "the FEM tower (model.tower = \"fem\") runs on the CPU only".into(),
            ));
        }
        let p = &model.params;
        let n = cases.len() as u32;
        let limit = ctx.device.limits().max_storage_buffer_binding_size;
        let per_chunk = instances_per_chunk(limit, p)
            .min(most.unwrap_or(u32::MAX))
            .max(1);
        let per_out = p.chunk_samples as usize * N_CHANNELS;
        let per_wind = if p.wind_mode == 1 {
            (p.wind_slices * p.wind_ny * p.wind_nz * 3) as usize
        } else {
            0
        };
        let per_aero = p.aero_stride as usize;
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
            let layout = pipeline.get_bind_group_layout(0);
            let mut chunks = Vec::new();
            let mut largest = 4u64;
            let mut first = 0u32;
            loop {
                let m = per_chunk.min(n - first);
                let range = first as usize..(first + m) as usize;
                let cases_buf = storage(
                    &ctx,
                    "cases",
                    bytemuck::cast_slice(&cases[range.clone()]),
                    copy,
                );
                let states_buf = storage(
                    &ctx,
                    "states",
                    bytemuck::cast_slice(&states[range.clone()]),
                    copy,
                );
                let out_len = (range.len() * per_out * 4) as u64;
                largest = largest.max(out_len).max(states_buf.size());
                let out_buf = ctx.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("outputs"),
                    size: out_len.max(4),
                    usage: wgpu::BufferUsages::STORAGE | copy,
                    mapped_at_creation: false,
                });
                let dispatch_buf = ctx.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("dispatch"),
                    size: std::mem::size_of::<Dispatch>() as u64,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                let chunk_aero = if aero.is_empty() {
                    &[0.0f32; 4][..]
                } else {
                    &aero[range.start * per_aero..range.end * per_aero]
                };
                let aero_buf = storage(&ctx, "aero", bytemuck::cast_slice(chunk_aero), copy);
                let wind_buf = ctx.device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("wind"),
                    size: ((range.len() * per_wind * 4) as u64).max(16),
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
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
                chunks.push(Chunk {
                    first,
                    n: range.len() as u32,
                    bind_group,
                    dispatch_buf,
                    states_buf,
                    out_buf,
                    wind_buf,
                });
                first += m;
                if first >= n {
                    break;
                }
            }
            let staging = ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("staging"),
                size: largest,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            (pipeline, staging, chunks)
        })?;
        let (pipeline, staging, chunks) = built;
        let software = ctx.info.device_type == wgpu::DeviceType::Cpu;
        let max_steps = max_steps_per_dispatch(software, &model.params);
        Ok(GpuStepper {
            max_steps,
            ctx,
            pipeline,
            staging,
            chunks,
            n_instances: n,
            decimation: model.params.decimation,
            per_out,
            per_wind,
        })
    }

    /// Chunks of instances (-).
    pub fn chunks(&self) -> usize {
        self.chunks.len()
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
        let gpu = |e: GpuError| RunError::Gpu(e.to_string());
        for c in &self.chunks {
            if wind.is_empty() {
                break;
            }
            let part = &wind[(c.first as usize * self.per_wind).min(wind.len())
                ..((c.first + c.n) as usize * self.per_wind).min(wind.len())];
            if std::mem::size_of_val(part) as u64 > c.wind_buf.size() {
                return Err(RunError::Gpu(format!(
                    "wind chunk of {} bytes exceeds the {}-byte wind buffer",
                    std::mem::size_of_val(part),
                    c.wind_buf.size()
                )));
            }
            ctx.scoped("wind upload", || {
                ctx.queue
                    .write_buffer(&c.wind_buf, 0, bytemuck::cast_slice(part));
            })
            .map_err(gpu)?;
        }
        let per_dispatch = self.max_steps;
        let mut first = 0;
        while first < d.n_steps {
            let n_steps = (d.n_steps - first).min(per_dispatch);
            for c in &self.chunks {
                let sub = Dispatch {
                    step0: d.step0 + first,
                    n_steps,
                    slot0: d.slot0 + first.div_ceil(self.decimation),
                    n_instances: c.n,
                    ..*d
                };
                let (x, y) = workgroups(c.n);
                ctx.scoped("dispatch", || {
                    ctx.queue
                        .write_buffer(&c.dispatch_buf, 0, bytemuck::bytes_of(&sub));
                    let mut enc =
                        ctx.device
                            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                                label: Some("step"),
                            });
                    {
                        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                            label: Some("step"),
                            timestamp_writes: None,
                        });
                        pass.set_pipeline(&self.pipeline);
                        pass.set_bind_group(0, &c.bind_group, &[]);
                        pass.dispatch_workgroups(x, y, 1);
                    }
                    ctx.queue.submit([enc.finish()]);
                })
                .map_err(gpu)?;
            }
            first += n_steps;
        }
        if d.record != 0 {
            for c in &self.chunks {
                let range =
                    c.first as usize * self.per_out..(c.first + c.n) as usize * self.per_out;
                let part = &mut out[range];
                let len = std::mem::size_of_val(part) as u64;
                self.read_back(&c.out_buf, len, bytemuck::cast_slice_mut(part))
                    .map_err(gpu)?;
            }
        } else {
            ctx.device
                .poll(wgpu::PollType::wait_indefinitely())
                .map_err(|e| RunError::Gpu(e.to_string()))?;
        }
        Ok(())
    }

    fn states(&mut self) -> Result<Vec<InstanceState>, RunError> {
        let mut states = vec![InstanceState::default(); self.n_instances as usize];
        for c in &self.chunks {
            let part = &mut states[c.first as usize..(c.first + c.n) as usize];
            let len = std::mem::size_of_val(part) as u64;
            self.read_back(&c.states_buf, len, bytemuck::cast_slice_mut(part))
                .map_err(|e| RunError::Gpu(e.to_string()))?;
        }
        Ok(states)
    }
}
