//! The built-in ROSCO's GPU twin fed recorded measurements (`shaders/rosco_open_loop.wgsl`):
//! the demands of every call of every history, computed by the same WGSL update the step
//! stage calls, so that it can be compared open loop with the CPU twin
//! ([`crate::kernel::rosco::rosco_update`]) and with ROSCO's own library.

use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;

use crate::kernel::rosco::{Demand, Measured, RoscoParams, RoscoState};
use crate::kernel::rosco_tables::pack;

use super::{GpuContext, GpuError};

/// The open-loop stage's uniform. Keep in sync with `OpenLoop` in
/// `shaders/rosco_open_loop.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
struct OpenLoop {
    n_instances: u32,
    calls: u32,
    first: u32,
    n_calls: u32,
    dt: f32,
    pad: [u32; 3],
}

/// The demands of the GPU twin for each of `histories` (one fresh controller each, every
/// history as long as the first), called at step `dt` (s) with the parameters `r`.
pub fn open_loop(
    ctx: &GpuContext,
    r: &RoscoParams,
    histories: &[Vec<Measured>],
    dt: f32,
) -> Result<Vec<Vec<Demand>>, GpuError> {
    let n = histories.len();
    let calls = histories.first().map_or(0, Vec::len);
    if n == 0 || calls == 0 {
        return Ok(vec![Vec::new(); n]);
    }
    if histories.iter().any(|h| h.len() != calls) {
        return Err(GpuError::Unsupported(
            "open-loop histories of different lengths".into(),
        ));
    }
    let tables = pack(r);
    // Calls per dispatch within lavapipe's loop limiter (each call's own loops counted).
    let per_dispatch = (super::limits::LAVAPIPE_LOOP_BUDGET / (tables.loop_trips() + 1)).max(1);
    let dev = &ctx.device;
    let flat: Vec<Measured> = histories.iter().flatten().copied().collect();
    let init = |label: &str, contents: &[u8], usage: wgpu::BufferUsages| {
        dev.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage,
        })
    };
    let storage = wgpu::BufferUsages::STORAGE;
    let copy = wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::COPY_DST;
    let measured = init("measured", bytemuck::cast_slice(&flat), storage);
    let zeros = vec![Demand::default(); n * calls];
    let demands = init("demands", bytemuck::cast_slice(&zeros), storage | copy);
    let uniform = init(
        "open loop",
        bytemuck::bytes_of(&OpenLoop::default()),
        wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
    );
    let tab = init("ROSCO tables", &tables.bytes(), storage);
    let fresh = vec![RoscoState::default(); n];
    let states = init("ROSCO states", bytemuck::cast_slice(&fresh), storage);
    let staging = dev.create_buffer(&wgpu::BufferDescriptor {
        label: Some("demands staging"),
        size: demands.size(),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let source = super::shaders::rosco_open_loop_source();
    let pipeline = ctx.scoped("ROSCO open-loop pipeline", || {
        let module = dev.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("rosco_open_loop"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        dev.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("rosco_open_loop"),
            layout: None,
            module: &module,
            entry_point: Some("rosco_open_loop"),
            compilation_options: Default::default(),
            cache: None,
        })
    })?;
    let bind = ctx.scoped("ROSCO open-loop bind group", || {
        let buffers = [
            (0, &measured),
            (1, &demands),
            (2, &uniform),
            (10, &tab),
            (11, &states),
        ];
        let entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .map(|&(binding, b)| wgpu::BindGroupEntry {
                binding,
                resource: b.as_entire_binding(),
            })
            .collect();
        dev.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("rosco_open_loop"),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &entries,
        })
    })?;
    let mut first = 0u32;
    while (first as usize) < calls {
        let n_calls = per_dispatch.min(calls as u32 - first);
        let u = OpenLoop {
            n_instances: n as u32,
            calls: calls as u32,
            first,
            n_calls,
            dt,
            pad: [0; 3],
        };
        ctx.scoped("ROSCO open-loop dispatch", || {
            ctx.queue.write_buffer(&uniform, 0, bytemuck::bytes_of(&u));
            let mut enc = dev.create_command_encoder(&Default::default());
            {
                let mut pass = enc.begin_compute_pass(&Default::default());
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &bind, &[]);
                pass.dispatch_workgroups((n as u32).div_ceil(64), 1, 1);
            }
            ctx.queue.submit([enc.finish()]);
        })?;
        first += n_calls;
    }
    let mut out = vec![Demand::default(); n * calls];
    super::step::read_back(
        ctx,
        &demands,
        &staging,
        demands.size(),
        bytemuck::cast_slice_mut(&mut out),
    )?;
    Ok(out.chunks(calls).map(<[Demand]>::to_vec).collect())
}
