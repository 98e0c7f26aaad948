//! How instances map to GPU invocations, and the pipelines of each mapping.
//!
//! - **One invocation per instance** (`shaders/step.wgsl`, entry `main`): 64 instances per
//!   workgroup, each invocation steps its instance alone.
//! - **One workgroup per instance** (`shaders/step_wg.wgsl`, entry `main_wg`): the 64
//!   invocations of a workgroup step the same instance; its blade elements are spread over
//!   them and every invocation adds their loads in element order, so both mappings compute
//!   the same bits (`tests/gpu_cpu_parity.rs`). It pays where there are too few instances to
//!   fill the device with one invocation each.
//!
//! Which one is faster depends on the device and the ensemble, so by default
//! ([`Mapping::Auto`]) a hardware adapter times both on the first chunk of steps and keeps
//! the faster ([`Mapping::Measure`]); a software adapter (lavapipe) takes one invocation per
//! instance without measuring, as a CPU gains nothing from spreading the elements and would
//! compile a second kernel for a minute and a half.

use super::GpuContext;

/// Invocations per workgroup of the workgroup-per-instance stage; keep in sync with
/// `WG_LANES` in `shaders/shared/aero_wg.wgsl`.
pub const WG_LANES: u32 = 64;
/// Most blade elements (all blades) the workgroup-per-instance stage holds; keep in sync with
/// `WG_MAX_ELEMENTS` in `shaders/shared/aero_wg.wgsl`.
pub const WG_MAX_ELEMENTS: u32 = 192;

/// The instance-to-invocation mapping asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Mapping {
    /// [`Mapping::Measure`] on a hardware adapter, [`Mapping::PerInstance`] on a software one.
    #[default]
    Auto,
    /// One invocation per instance.
    PerInstance,
    /// One workgroup per instance, its blade elements across the invocations.
    PerWorkgroup,
    /// Both timed on the first chunk of steps (from the initial states, which are restored
    /// afterwards), the faster kept.
    Measure,
}

impl Mapping {
    /// The mapping in words, as `gale bench` prints it.
    pub fn describe(self) -> &'static str {
        match self {
            Mapping::Auto => "chosen by the adapter",
            Mapping::PerInstance => "one invocation per instance",
            Mapping::PerWorkgroup => {
                "one workgroup per instance, blade elements across its invocations"
            }
            Mapping::Measure => "measured",
        }
    }
}

/// The bind group layout both stages share: bindings 0–9 as declared in `shaders/step.wgsl`;
/// binding 10 (the operation counters of `gpu::count`) when `counted`; bindings 10 and 11
/// (the built-in ROSCO's tables and memories, `shaders/shared/rosco.wgsl`) when `rosco`.
/// Not both.
pub fn bind_group_layout(ctx: &GpuContext, counted: bool, rosco: bool) -> wgpu::BindGroupLayout {
    let storage = |binding: u32, read_only: bool| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    let mut entries = vec![
        storage(0, true),
        storage(1, true),
        storage(2, true),
        storage(3, true),
        storage(4, false),
        storage(5, false),
        wgpu::BindGroupLayoutEntry {
            binding: 6,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        },
        storage(7, true),
        storage(8, true),
        storage(9, false),
    ];
    if counted {
        entries.push(storage(10, false));
    } else if rosco {
        entries.push(storage(10, true));
        entries.push(storage(11, false));
    }
    ctx.device
        .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("step"),
            entries: &entries,
        })
}

/// A compute pipeline of `source` at entry point `entry` with the shared layout, through the
/// context's pipeline cache where it has one (written back to disk after each pipeline).
pub fn pipeline(
    ctx: &GpuContext,
    layout: &wgpu::BindGroupLayout,
    label: &str,
    source: wgpu::ShaderSource,
    entry: &str,
) -> wgpu::ComputePipeline {
    let module = ctx
        .device
        .create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source,
        });
    let pl = ctx
        .device
        .create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(label),
            bind_group_layouts: &[Some(layout)],
            immediate_size: 0,
        });
    let pipeline = ctx
        .device
        .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(label),
            layout: Some(&pl),
            module: &module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            cache: ctx.cache.as_ref().map(|c| &c.cache),
        });
    // The cache is a convenience: a run goes on whether or not it can be written.
    if let Some(c) = &ctx.cache {
        let _ = c.save();
    }
    pipeline
}
