//! The step stage on the GPU: buffers, pipeline, dispatch and readback for
//! `shaders/step.wgsl`. Turbine data and polars are uploaded once. Each chunk of steps is
//! submitted without waiting: its wind goes into one buffer of a ring, its dispatches are
//! queued, and its decimated channels are copied into one staging buffer of a ring and
//! mapped; the runner collects a chunk only after it has submitted the next, so the GPU
//! steps chunk k + 1 while the CPU uploads the wind of chunk k + 2 and counts the cycles of
//! chunk k.

use std::collections::VecDeque;
use std::sync::mpsc;

use wgpu::util::DeviceExt;

use crate::ensemble::runner::{RunError, Stepper};
use crate::kernel::types::{CaseInput, Dispatch, InstanceState, N_CHANNELS};
use crate::model::ModelData;

pub use super::layout::Layout;
pub use super::limits::{
    LAVAPIPE_LOOP_BUDGET, MAX_WORKGROUPS_PER_DIM, WORKGROUP_SIZE, groups_2d, instances_per_chunk,
    max_steps_per_dispatch, structural_loops, workgroups,
};
pub use super::mapping::{Mapping, WG_MAX_ELEMENTS};
use super::{GpuContext, GpuError};

/// Chunks of steps in flight by default: two, so that one is stepped while the other's
/// outputs are read and the next one's wind is uploaded.
pub const RING_DEPTH: usize = 2;
/// Most steps per dispatch of the instrumented kernel, whose counters are `u32` per
/// dispatch: about 2.5e5 flops and 4.9e5 bytes read per step (`tests/op_counts.rs`) keep
/// 1,000 steps well below 2³².
pub const COUNTED_STEPS_PER_DISPATCH: u32 = 1_000;
/// Steps of each calibration dispatch of [`Mapping::Measure`] (fewer where the chunk or the
/// adapter's dispatch limit is shorter).
pub const CALIBRATION_STEPS: u32 = 40;

/// How a [`GpuStepper`] lays out its work.
#[derive(Clone, Debug)]
pub struct GpuOptions {
    /// At most this many instances per chunk of buffers (else as many as the device's
    /// storage-binding limit allows).
    pub most_per_chunk: Option<u32>,
    /// Chunks of steps in flight (wind buffers and staging buffers in the ring), at least 1.
    pub ring: usize,
    /// The instrumented step module of [`super::count::counted_step_module`] to run instead
    /// of `shaders/step.wgsl`; each chunk of instances then binds its counters at binding 10
    /// ([`GpuStepper::op_counts`] reads them).
    pub counted: Option<naga::Module>,
    /// The instance-to-invocation mapping ([`Mapping::Auto`] by default).
    pub mapping: Mapping,
    /// The layout of the per-instance buffers ([`Layout::Interleaved`] by default); an
    /// instrumented module in `counted` must have been built with the same layout.
    pub layout: Layout,
    /// Pipelines of an earlier stepper on the same device ([`GpuStepper::pipelines`]), used
    /// instead of building new ones where they fit (same layout, not counted, the
    /// workgroup stage present where the mapping needs it, the built-in ROSCO in both or
    /// neither): a driver that compiles at the first dispatch (lavapipe) then compiles once
    /// for many steppers.
    pub pipelines: Option<Pipelines>,
    /// The built-in ROSCO's parameters (`[controller] kind = "rosco"`): the step stage is
    /// built with ROSCO (`shaders/shared/rosco.wgsl`), which every instance calls at each
    /// controller step. Such an ensemble runs one invocation per instance.
    pub rosco: Option<std::sync::Arc<crate::kernel::rosco::RoscoParams>>,
}

/// A stepper's compiled pipelines and their bind group layout, to share with later steppers
/// on the same device.
#[derive(Clone, Debug)]
pub struct Pipelines {
    layout: Layout,
    /// Whether they are the instrumented module's (their bind group layout has binding 10);
    /// such pipelines are never reused.
    counted: bool,
    /// Whether the step stage has the built-in ROSCO (bindings 10 and 11).
    rosco: bool,
    bind_layout: wgpu::BindGroupLayout,
    per_instance: wgpu::ComputePipeline,
    per_workgroup: Option<wgpu::ComputePipeline>,
}

impl Pipelines {
    /// The layout of the per-instance buffers they were compiled for.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// Whether they include the workgroup-per-instance stage.
    pub fn has_workgroup_stage(&self) -> bool {
        self.per_workgroup.is_some()
    }

    /// Whether the step stage has the built-in ROSCO.
    pub fn has_rosco(&self) -> bool {
        self.rosco
    }
}

impl Default for GpuOptions {
    fn default() -> Self {
        GpuOptions {
            most_per_chunk: None,
            ring: RING_DEPTH,
            counted: None,
            mapping: Mapping::Auto,
            layout: Layout::default(),
            pipelines: None,
            rosco: None,
        }
    }
}

/// Instances stepped on the GPU, in chunks of instances whose buffers each fit the device's
/// storage-binding limit; every chunk runs the same pipeline on its own buffers.
pub struct GpuStepper {
    ctx: GpuContext,
    /// One invocation per instance.
    per_instance: wgpu::ComputePipeline,
    /// One workgroup per instance, where that mapping may be used.
    per_workgroup: Option<wgpu::ComputePipeline>,
    /// The bind group layout of both pipelines.
    bind_layout: wgpu::BindGroupLayout,
    /// The mapping in use; [`Mapping::Measure`] until the first chunk of steps measures it.
    mapping: Mapping,
    /// Wall time per instance-step of the calibration dispatch with one invocation and with
    /// one workgroup per instance (s), once measured.
    measured: Option<(f64, f64)>,
    /// Staging buffer of the state readback.
    staging: wgpu::Buffer,
    chunks: Vec<Chunk>,
    n_instances: u32,
    max_steps: u32,
    decimation: u32,
    /// Output floats per instance per chunk of steps.
    per_out: usize,
    /// Wind floats per instance per chunk of steps.
    per_wind: usize,
    /// The layout of the element states and the outputs.
    layout: Layout,
    /// Ring slot of the next submitted chunk of steps.
    next_slot: usize,
    ring: usize,
    /// Submitted chunks of steps not yet collected, oldest first.
    in_flight: VecDeque<InFlight>,
    /// Which controller runs in the kernel besides its own, for the device line (empty
    /// without one).
    controller_note: String,
}

/// The buffers of one chunk of instances: instances `first..first + n` of the ensemble.
struct Chunk {
    first: u32,
    n: u32,
    /// One bind group per ring slot (they differ in the wind buffer).
    bind_groups: Vec<wgpu::BindGroup>,
    dispatch_buf: wgpu::Buffer,
    states_buf: wgpu::Buffer,
    aero_buf: wgpu::Buffer,
    /// The initial states and element states, kept while a measurement is due (it restores
    /// them).
    initial: Option<(Vec<u8>, Vec<u8>)>,
    out_buf: wgpu::Buffer,
    /// One wind buffer per ring slot.
    wind_bufs: Vec<wgpu::Buffer>,
    /// One staging buffer of the outputs per ring slot.
    out_staging: Vec<wgpu::Buffer>,
    /// The operation counters of an instrumented module (binding 10).
    counters: Option<wgpu::Buffer>,
    /// The built-in ROSCO's memory of each instance (binding 11), where it runs.
    rosco_states: Option<wgpu::Buffer>,
}

impl Chunk {
    /// Bytes of this chunk's outputs of one chunk of steps, at `per_out` floats per instance.
    fn out_bytes(&self, per_out: usize) -> u64 {
        self.n as u64 * per_out as u64 * 4
    }
}

/// A submitted chunk of steps.
struct InFlight {
    slot: usize,
    submission: Option<wgpu::SubmissionIndex>,
    /// One receiver per chunk of instances for the mapping of its staging buffer (empty when
    /// the chunk does not record).
    maps: Vec<mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>>,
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

fn plain(ctx: &GpuContext, label: &str, size: u64, usage: wgpu::BufferUsages) -> wgpu::Buffer {
    ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size.max(16),
        usage,
        mapped_at_creation: false,
    })
}

/// Copies the first `len` bytes of `src` through the mappable buffer `staging` into `dst`,
/// waiting for the device.
pub fn read_back(
    ctx: &GpuContext,
    src: &wgpu::Buffer,
    staging: &wgpu::Buffer,
    len: u64,
    dst: &mut [u8],
) -> Result<(), GpuError> {
    ctx.scoped("readback copy", || {
        let mut enc = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("readback"),
            });
        enc.copy_buffer_to_buffer(src, 0, staging, 0, len);
        ctx.queue.submit([enc.finish()]);
    })?;
    let slice = staging.slice(..len);
    let (tx, rx) = mpsc::channel();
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
    staging.unmap();
    Ok(())
}

/// The buffers shared by every chunk of instances.
struct Shared<'a> {
    params: &'a wgpu::Buffer,
    elements: &'a wgpu::Buffer,
    polars: &'a wgpu::Buffer,
    tower: &'a wgpu::Buffer,
    /// Whether the module is instrumented (each chunk binds counters at binding 10).
    counted: bool,
    /// The built-in ROSCO's packed parameters (binding 10), where it runs (each chunk then
    /// binds its instances' ROSCO memories at binding 11).
    rosco: Option<&'a wgpu::Buffer>,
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
        Self::with_options(ctx, model, cases, states, aero, GpuOptions::default())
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
        let opts = GpuOptions {
            most_per_chunk: most,
            ..GpuOptions::default()
        };
        Self::with_options(ctx, model, cases, states, aero, opts)
    }

    /// A stepper for a prepared ensemble, laid out by `opts`, with the turbine's built-in
    /// ROSCO where it has one. A controller library runs on the CPU only.
    pub fn for_prepared(
        ctx: GpuContext,
        prep: &crate::ensemble::Prepared,
        mut opts: GpuOptions,
    ) -> Result<GpuStepper, GpuError> {
        match &prep.host_controller {
            Some(crate::turbine::HostControllerSpec::Rosco(r)) => {
                opts.rosco = Some(r.params.clone());
            }
            Some(h) => {
                return Err(GpuError::Unsupported(format!(
                    "{} runs on the CPU backend only",
                    h.describe()
                )));
            }
            None => {}
        }
        if (prep.model.params.aero_flags & crate::kernel::types::AERO_ONCE_PER_STEP) != 0 {
            return Err(GpuError::Unsupported(
                "the aerodynamics once per step (aero.once_per_step) runs on the CPU backend only"
                    .into(),
            ));
        }
        let (m, c, s, a) = (&prep.model, &prep.inputs, &prep.initial, &prep.initial_aero);
        let mut stepper = Self::with_options(ctx, m, c, s, a, opts)?;
        if let Some(h) = &prep.host_controller {
            stepper.controller_note = format!(", {}", h.provenance());
        }
        Ok(stepper)
    }

    /// As [`GpuStepper::new`], laid out by `opts`.
    pub fn with_options(
        ctx: GpuContext,
        model: &ModelData,
        cases: &[CaseInput],
        states: &[InstanceState],
        aero: &[f32],
        opts: GpuOptions,
    ) -> Result<GpuStepper, GpuError> {
        if model.fem_tower.is_some() {
            return Err(GpuError::Unsupported(
                "the FEM tower (model.tower = \"fem\") runs on the CPU only".into(),
            ));
        }
        let p = &model.params;
        let n = cases.len() as u32;
        let ring = opts.ring.max(1);
        let limit = ctx.device.limits().max_storage_buffer_binding_size;
        let per_chunk = instances_per_chunk(limit, p)
            .min(opts.most_per_chunk.unwrap_or(u32::MAX))
            .max(1);
        let per_out = p.chunk_samples as usize * N_CHANNELS;
        let per_wind = if p.wind_mode == 1 {
            (p.wind_slices * p.wind_ny * p.wind_nz * 3) as usize
        } else {
            0
        };
        let per_aero = p.aero_stride as usize;
        let counted = opts.counted.is_some();
        let rosco = opts.rosco.as_deref().map(crate::kernel::rosco_tables::pack);
        if counted && rosco.is_some() {
            return Err(GpuError::Unsupported(
                "operation counts with the built-in ROSCO (the counted kernel has no ROSCO)".into(),
            ));
        }
        let software = ctx.info.device_type == wgpu::DeviceType::Cpu;
        let wg_fits = p.n_blades * p.n_elements <= WG_MAX_ELEMENTS;
        let mapping = match opts.mapping {
            Mapping::PerWorkgroup if rosco.is_some() => {
                return Err(GpuError::Unsupported(
                    "one workgroup per instance with the built-in ROSCO (it runs one invocation per instance)".into(),
                ));
            }
            Mapping::Auto | Mapping::Measure if rosco.is_some() => Mapping::PerInstance,
            Mapping::Auto if software || counted || !wg_fits => Mapping::PerInstance,
            Mapping::Auto => Mapping::Measure,
            Mapping::Measure if counted || !wg_fits => Mapping::PerInstance,
            Mapping::PerWorkgroup if counted => {
                return Err(GpuError::Unsupported(
                    "operation counts with one workgroup per instance (the counted kernel has one invocation per instance)".into(),
                ));
            }
            Mapping::PerWorkgroup if !wg_fits => {
                return Err(GpuError::Unsupported(format!(
                    "one workgroup per instance holds at most {WG_MAX_ELEMENTS} blade elements; this rotor has {}",
                    p.n_blades * p.n_elements
                )));
            }
            m => m,
        };
        let module = match opts.counted {
            Some(m) => wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(m)),
            None => wgpu::ShaderSource::Wgsl(
                super::shaders::step_source_with(opts.layout, rosco.is_some()).into(),
            ),
        };
        let reuse = opts.pipelines.as_ref().filter(|p| {
            p.layout == opts.layout
                && !counted
                && !p.counted
                && p.rosco == rosco.is_some()
                && (mapping == Mapping::PerInstance || p.per_workgroup.is_some())
        });
        let built = ctx.scoped("pipeline creation", || {
            let (layout, per_instance, per_workgroup) = match reuse {
                Some(p) => (
                    p.bind_layout.clone(),
                    p.per_instance.clone(),
                    p.per_workgroup.clone().map(Ok),
                ),
                None => {
                    let layout = super::mapping::bind_group_layout(&ctx, counted, rosco.is_some());
                    let per_instance =
                        super::mapping::pipeline(&ctx, &layout, "step", module, "main");
                    // Where the mapping is to be measured, a device that cannot build the
                    // workgroup stage still runs with one invocation per instance.
                    let per_workgroup = (mapping != Mapping::PerInstance).then(|| {
                        ctx.scoped("workgroup-per-instance pipeline", || {
                            let source = super::shaders::step_wg_source(opts.layout);
                            let source = wgpu::ShaderSource::Wgsl(source.into());
                            super::mapping::pipeline(&ctx, &layout, "step_wg", source, "main_wg")
                        })
                    });
                    (layout, per_instance, per_workgroup)
                }
            };
            let copy = wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
            let mut uploaded = model.params;
            if rosco.is_some() {
                uploaded.ctrl_mode = crate::kernel::types::CTRL_ROSCO;
            }
            let params = storage(&ctx, "params", bytemuck::bytes_of(&uploaded), copy);
            let rosco_tab = rosco
                .as_ref()
                .map(|t| storage(&ctx, "ROSCO tables", &t.bytes(), copy));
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
            let shared = Shared {
                params: &params,
                elements: &elements,
                polars: &polars,
                tower: &tower,
                counted,
                rosco: rosco_tab.as_ref(),
            };
            let mut chunks = Vec::new();
            let mut largest = 16u64;
            let mut first = 0u32;
            loop {
                let m = per_chunk.min(n - first);
                let range = first as usize..(first + m) as usize;
                let chunk_aero = if aero.is_empty() {
                    vec![0.0f32; 4]
                } else {
                    let own = &aero[range.start * per_aero..range.end * per_aero];
                    opts.layout.to_device(own, per_aero)
                };
                let mut c = Self::chunk(
                    &ctx,
                    &layout,
                    &shared,
                    ring,
                    first,
                    (&cases[range.clone()], &states[range.clone()], &chunk_aero),
                    (per_out, per_wind),
                );
                if mapping == Mapping::Measure {
                    c.initial = Some((
                        bytemuck::cast_slice(&states[range.clone()]).to_vec(),
                        bytemuck::cast_slice(&chunk_aero).to_vec(),
                    ));
                }
                largest = largest.max(c.states_buf.size());
                if let Some(k) = &c.counters {
                    largest = largest.max(k.size());
                }
                chunks.push(c);
                first += m;
                if first >= n {
                    break;
                }
            }
            let staging = plain(
                &ctx,
                "staging",
                largest,
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            );
            (layout, per_instance, per_workgroup, staging, chunks)
        })?;
        let (bind_layout, per_instance, per_workgroup, staging, chunks) = built;
        let (per_workgroup, mapping) = match per_workgroup {
            Some(Ok(pl)) => (Some(pl), mapping),
            Some(Err(e)) if mapping == Mapping::PerWorkgroup => return Err(e),
            Some(Err(_)) => (None, Mapping::PerInstance),
            None => (None, mapping),
        };
        let mut chunks = chunks;
        if mapping != Mapping::Measure {
            for c in &mut chunks {
                c.initial = None;
            }
        }
        let rosco_trips = rosco.as_ref().map_or(0, |t| t.loop_trips());
        let mut max_steps =
            super::limits::max_steps_per_dispatch_with(software, &model.params, rosco_trips);
        if counted {
            // The instrumented kernel's private counters are u32 per dispatch.
            let d = model.params.decimation;
            max_steps = max_steps.min((COUNTED_STEPS_PER_DISPATCH / d * d).max(d));
        }
        Ok(GpuStepper {
            max_steps,
            ctx,
            per_instance,
            per_workgroup,
            bind_layout,
            mapping,
            measured: None,
            staging,
            chunks,
            n_instances: n,
            decimation: model.params.decimation,
            per_out,
            per_wind,
            layout: opts.layout,
            next_slot: 0,
            ring,
            in_flight: VecDeque::new(),
            controller_note: String::new(),
        })
    }

    /// The buffers and bind groups of the chunk of instances from `first` with these cases,
    /// states and element states.
    fn chunk(
        ctx: &GpuContext,
        layout: &wgpu::BindGroupLayout,
        shared: &Shared,
        ring: usize,
        first: u32,
        (cases, states, aero): (&[CaseInput], &[InstanceState], &[f32]),
        (per_out, per_wind): (usize, usize),
    ) -> Chunk {
        let copy = wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
        let n = cases.len();
        let cases_buf = storage(ctx, "cases", bytemuck::cast_slice(cases), copy);
        let states_buf = storage(ctx, "states", bytemuck::cast_slice(states), copy);
        let out_len = (n * per_out * 4) as u64;
        let out_buf = plain(ctx, "outputs", out_len, wgpu::BufferUsages::STORAGE | copy);
        let dispatch_buf = plain(
            ctx,
            "dispatch",
            std::mem::size_of::<Dispatch>() as u64,
            wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        );
        let aero_buf = storage(ctx, "aero", bytemuck::cast_slice(aero), copy);
        let wind_bufs: Vec<wgpu::Buffer> = (0..ring)
            .map(|_| {
                plain(
                    ctx,
                    "wind",
                    (n * per_wind * 4) as u64,
                    wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                )
            })
            .collect();
        let counters = shared.counted.then(|| {
            let words = n * super::count::WORDS_PER_INSTANCE;
            storage(ctx, "operation counters", &vec![0u8; words * 4], copy)
        });
        // Every ROSCO memory starts zeroed: `RoscoState::default()`, before the first call.
        let rosco_states = shared.rosco.map(|_| {
            let zeros = vec![crate::kernel::rosco::RoscoState::default(); n];
            storage(ctx, "ROSCO states", bytemuck::cast_slice(&zeros), copy)
        });
        let out_staging = (0..ring)
            .map(|_| {
                plain(
                    ctx,
                    "output staging",
                    out_len,
                    wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                )
            })
            .collect();
        let bind_groups = wind_bufs
            .iter()
            .map(|wind_buf| {
                let mut buffers = vec![
                    shared.params,
                    shared.elements,
                    shared.polars,
                    &cases_buf,
                    &states_buf,
                    &out_buf,
                    &dispatch_buf,
                    wind_buf,
                    shared.tower,
                    &aero_buf,
                ];
                buffers.extend(counters.as_ref());
                buffers.extend(shared.rosco);
                buffers.extend(rosco_states.as_ref());
                let entries: Vec<wgpu::BindGroupEntry> = buffers
                    .iter()
                    .enumerate()
                    .map(|(i, b)| wgpu::BindGroupEntry {
                        binding: i as u32,
                        resource: b.as_entire_binding(),
                    })
                    .collect();
                ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("step"),
                    layout,
                    entries: &entries,
                })
            })
            .collect();
        Chunk {
            first,
            n: n as u32,
            bind_groups,
            dispatch_buf,
            states_buf,
            aero_buf,
            initial: None,
            out_buf,
            wind_bufs,
            out_staging,
            counters,
            rosco_states,
        }
    }

    /// Chunks of instances (-).
    pub fn chunks(&self) -> usize {
        self.chunks.len()
    }

    /// Copies `len` bytes of `src` to the state staging buffer and reads them back.
    fn read_back(&self, src: &wgpu::Buffer, len: u64, dst: &mut [u8]) -> Result<(), GpuError> {
        read_back(&self.ctx, src, &self.staging, len, dst)
    }

    /// What every instance executed so far, counted by the instrumented module
    /// ([`super::count`]); `None` for the plain module.
    pub fn op_counts(&mut self) -> Result<Option<Vec<super::count::OpCounts>>, GpuError> {
        let mut words = Vec::new();
        for c in &self.chunks {
            let Some(k) = &c.counters else {
                return Ok(None);
            };
            let mut part = vec![0u32; (k.size() / 4) as usize];
            self.read_back(k, k.size(), bytemuck::cast_slice_mut(&mut part))?;
            words.extend(part);
        }
        Ok(Some(super::count::decode(&words)))
    }

    /// The layout of the per-instance buffers.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// This stepper's pipelines, for [`GpuOptions::pipelines`] of later steppers on the same
    /// device.
    pub fn pipelines(&self) -> Pipelines {
        Pipelines {
            layout: self.layout,
            counted: self.chunks.iter().any(|c| c.counters.is_some()),
            rosco: self.chunks.iter().any(|c| c.rosco_states.is_some()),
            bind_layout: self.bind_layout.clone(),
            per_instance: self.per_instance.clone(),
            per_workgroup: self.per_workgroup.clone(),
        }
    }

    /// The mapping in use, and the calibration's wall times per instance-step (s) with one
    /// invocation and with one workgroup per instance where it measured them.
    pub fn chosen_mapping(&self) -> (Mapping, Option<(f64, f64)>) {
        (self.mapping, self.measured)
    }

    /// Submits `n_steps` steps from `d.step0 + first` (a part of chunk `d`) of every chunk of
    /// instances with ring slot `slot`'s wind, by `mapping`; with `copy`, the outputs go to
    /// the slot's staging buffers after.
    fn encode(
        &self,
        slot: usize,
        d: &Dispatch,
        first: u32,
        n_steps: u32,
        mapping: Mapping,
        copy: bool,
    ) -> Result<wgpu::SubmissionIndex, GpuError> {
        let ctx = &self.ctx;
        let (pipeline, per_group) = match (mapping, &self.per_workgroup) {
            (Mapping::PerWorkgroup, Some(p)) => (p, 1),
            _ => (&self.per_instance, WORKGROUP_SIZE),
        };
        ctx.scoped("dispatch", || {
            let mut enc = ctx
                .device
                .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("step"),
                });
            for c in &self.chunks {
                let sub = Dispatch {
                    step0: d.step0 + first,
                    n_steps,
                    slot0: d.slot0 + first.div_ceil(self.decimation),
                    n_instances: c.n,
                    ..*d
                };
                ctx.queue
                    .write_buffer(&c.dispatch_buf, 0, bytemuck::bytes_of(&sub));
                let (x, y) = groups_2d(c.n.div_ceil(per_group));
                let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                    label: Some("step"),
                    timestamp_writes: None,
                });
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, &c.bind_groups[slot], &[]);
                pass.dispatch_workgroups(x, y, 1);
            }
            if copy {
                for c in &self.chunks {
                    let len = c.out_bytes(self.per_out);
                    enc.copy_buffer_to_buffer(&c.out_buf, 0, &c.out_staging[slot], 0, len);
                }
            }
            ctx.queue.submit([enc.finish()])
        })
    }

    /// Times the first steps of chunk `d` (without outputs) with each mapping, twice each
    /// (the first run of a pipeline may include its set-up), keeps the faster, and restores
    /// the initial states, so the run goes on as if nothing had been stepped.
    fn measure(&mut self, slot: usize, d: &Dispatch) -> Result<(), GpuError> {
        let steps = d.n_steps.min(self.max_steps).clamp(1, CALIBRATION_STEPS);
        let probe = Dispatch { record: 0, ..*d };
        let mut best = [f64::INFINITY; 2];
        for round in 0..2 {
            for (k, m) in [Mapping::PerInstance, Mapping::PerWorkgroup]
                .into_iter()
                .enumerate()
            {
                self.restore()?;
                let t = std::time::Instant::now();
                let idx = self.encode(slot, &probe, 0, steps, m, false)?;
                self.ctx
                    .device
                    .poll(wgpu::PollType::Wait {
                        submission_index: Some(idx),
                        timeout: None,
                    })
                    .map_err(|e| GpuError::Readback(e.to_string()))?;
                if round == 1 {
                    best[k] = t.elapsed().as_secs_f64();
                }
            }
        }
        self.restore()?;
        for c in &mut self.chunks {
            c.initial = None;
        }
        let per = (steps as f64 * self.n_instances as f64).max(1.0);
        self.measured = Some((best[0] / per, best[1] / per));
        self.mapping = if best[1] < best[0] {
            Mapping::PerWorkgroup
        } else {
            Mapping::PerInstance
        };
        Ok(())
    }

    /// Writes the kept initial states and element states back to every chunk.
    fn restore(&self) -> Result<(), GpuError> {
        self.ctx.scoped("state restore", || {
            for c in &self.chunks {
                if let Some((states, aero)) = &c.initial {
                    self.ctx.queue.write_buffer(&c.states_buf, 0, states);
                    if !aero.is_empty() {
                        self.ctx.queue.write_buffer(&c.aero_buf, 0, aero);
                    }
                }
            }
        })
    }

    /// Uploads this chunk's wind into the wind buffers of ring slot `slot`.
    fn upload_wind(&self, slot: usize, wind: &[f32]) -> Result<(), RunError> {
        for c in &self.chunks {
            if wind.is_empty() {
                break;
            }
            let part = &wind[(c.first as usize * self.per_wind).min(wind.len())
                ..((c.first + c.n) as usize * self.per_wind).min(wind.len())];
            let buf = &c.wind_bufs[slot];
            if std::mem::size_of_val(part) as u64 > buf.size() {
                return Err(RunError::Gpu(format!(
                    "wind chunk of {} bytes exceeds the {}-byte wind buffer",
                    std::mem::size_of_val(part),
                    buf.size()
                )));
            }
            self.ctx
                .scoped("wind upload", || {
                    self.ctx
                        .queue
                        .write_buffer(buf, 0, bytemuck::cast_slice(part));
                })
                .map_err(|e| RunError::Gpu(e.to_string()))?;
        }
        Ok(())
    }
}

impl Stepper for GpuStepper {
    fn backend(&self) -> &'static str {
        "gpu"
    }

    fn device(&self) -> String {
        format!("{}{}", self.ctx.device_name(), self.controller_note)
    }

    fn depth(&self) -> usize {
        self.ring
    }

    fn mapping(&self) -> Option<String> {
        Some(match self.measured {
            Some((one, group)) => format!(
                "{} (measured on the first chunk: {:.3} µs per instance-step with one invocation per instance, {:.3} µs with one workgroup per instance)",
                self.mapping.describe(),
                1e6 * one,
                1e6 * group
            ),
            None => self.mapping.describe().to_string(),
        })
    }

    fn submit(&mut self, d: &Dispatch, wind: &[f32]) -> Result<(), RunError> {
        let gpu = |e: GpuError| RunError::Gpu(e.to_string());
        if self.in_flight.len() >= self.ring {
            return Err(RunError::Gpu(format!(
                "{} chunks of steps submitted and not collected; the ring holds {}",
                self.in_flight.len(),
                self.ring
            )));
        }
        let slot = self.next_slot;
        self.next_slot = (slot + 1) % self.ring;
        self.upload_wind(slot, wind)?;
        if self.mapping == Mapping::Measure {
            self.measure(slot, d).map_err(gpu)?;
        }
        let mut submission = None;
        let mut first = 0;
        while first < d.n_steps {
            let n_steps = (d.n_steps - first).min(self.max_steps);
            let last = first + n_steps >= d.n_steps;
            let copy = last && d.record != 0;
            submission = Some(
                self.encode(slot, d, first, n_steps, self.mapping, copy)
                    .map_err(gpu)?,
            );
            first += n_steps;
        }
        let mut maps = Vec::new();
        if d.record != 0 {
            for c in &self.chunks {
                let len = c.out_bytes(self.per_out);
                let (tx, rx) = mpsc::channel();
                c.out_staging[slot]
                    .slice(..len)
                    .map_async(wgpu::MapMode::Read, move |r| {
                        let _ = tx.send(r);
                    });
                maps.push(rx);
            }
        }
        self.in_flight.push_back(InFlight {
            slot,
            submission,
            maps,
        });
        Ok(())
    }

    fn collect(&mut self, out: &mut [f32]) -> Result<(), RunError> {
        let read = |e: String| RunError::Gpu(GpuError::Readback(e).to_string());
        let Some(f) = self.in_flight.pop_front() else {
            return Err(RunError::Gpu(
                "collect without a submitted chunk of steps".into(),
            ));
        };
        self.ctx
            .device
            .poll(wgpu::PollType::Wait {
                submission_index: f.submission,
                timeout: None,
            })
            .map_err(|e| read(e.to_string()))?;
        for (c, rx) in self.chunks.iter().zip(&f.maps) {
            rx.recv()
                .map_err(|e| read(e.to_string()))?
                .map_err(|e| read(e.to_string()))?;
            let len = c.out_bytes(self.per_out);
            let staging = &c.out_staging[f.slot];
            {
                let view = staging
                    .slice(..len)
                    .get_mapped_range()
                    .map_err(|e| read(e.to_string()))?;
                let range =
                    c.first as usize * self.per_out..(c.first + c.n) as usize * self.per_out;
                let dev: &[f32] = bytemuck::try_cast_slice(&view)
                    .map_err(|e| read(format!("output staging buffer: {e}")))?;
                self.layout.to_host(dev, self.per_out, &mut out[range]);
            }
            staging.unmap();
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
