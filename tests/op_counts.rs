//! The operation counts of `gpu::count`: an instrumented kernel counts what it executes.
//!
//! A small kernel of known work checks the counting rules against counts worked out by hand
//! from its source, with an instance-dependent loop and a data-dependent branch; the step
//! kernel checks that instrumentation changes no output bit and that the counts do not
//! depend on how instances are chunked.

mod common;

use gale::gpu::GpuOptions;
use gale::gpu::count::{OpCounts, WORDS_PER_INSTANCE, counted_step_module, decode, instrument};

/// Instance `i` loops `i` times over `wind`: per trip a 4-byte load (a per-instance buffer by
/// its name), a vec3 multiply-add (6 flops) in a function, and where `wind[k] > 0.5` a square
/// root (1 flop, 1 special); then one add and a 4-byte store. Its guard loads
/// `disp.n_instances` from the uniform buffer (4 shared bytes).
const KNOWN: &str = r#"
struct Dispatch { step0: u32, n_steps: u32, record: u32, n_instances: u32, slot0: u32, wind_slice0: u32, pad1: u32, pad2: u32 }
@group(0) @binding(0) var<storage, read> wind: array<f32>;
@group(0) @binding(5) var<storage, read_write> outputs: array<f32>;
@group(0) @binding(6) var<uniform> disp: Dispatch;
const WORKGROUP_SIZE: u32 = 64u;

fn axpy(a: f32, x: vec3<f32>, y: vec3<f32>) -> vec3<f32> {
    return a * x + y;
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) nwg: vec3<u32>) {
    let inst = gid.x + gid.y * nwg.x * WORKGROUP_SIZE;
    if inst >= disp.n_instances {
        return;
    }
    var acc = vec3<f32>(0.0, 0.0, 0.0);
    for (var k = 0u; k < inst; k++) {
        let x = wind[k];
        acc = axpy(x, acc, vec3<f32>(1.0, 2.0, 3.0));
        if x > 0.5 {
            acc.x = sqrt(acc.x);
        }
    }
    outputs[inst] = acc.x + acc.y;
}
"#;

#[test]
fn a_kernel_of_known_work_counts_it() {
    let module = instrument(KNOWN).expect("instrumented");
    let Some(ctx) = common::gpu_context() else {
        return;
    };
    use wgpu::util::DeviceExt;
    let n = 100u32;
    let xs: Vec<f32> = (0..n).map(|k| ((k * 37) % 100) as f32 / 100.0).collect();
    let dev = &ctx.device;
    let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC;
    let buf = |label: &str, bytes: &[u8], usage: wgpu::BufferUsages| {
        dev.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytes,
            usage,
        })
    };
    let xs_buf = buf("xs", bytemuck::cast_slice(&xs), usage);
    let out_buf = buf("out", &vec![0u8; n as usize * 4], usage);
    let disp = [0u32, 1, 0, n, 0, 0, 0, 0];
    let disp_buf = buf(
        "disp",
        bytemuck::cast_slice(&disp),
        wgpu::BufferUsages::UNIFORM,
    );
    let words = n as usize * WORDS_PER_INSTANCE;
    let counts_buf = buf("counts", &vec![0u8; words * 4], usage);
    let read = dev.create_buffer(&wgpu::BufferDescriptor {
        label: Some("read"),
        size: words as u64 * 4,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let sm = dev.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("known"),
        source: wgpu::ShaderSource::Naga(std::borrow::Cow::Owned(module)),
    });
    let pipeline = dev.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("known"),
        layout: None,
        module: &sm,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });
    let entries: Vec<wgpu::BindGroupEntry> = [
        (0, &xs_buf),
        (5, &out_buf),
        (6, &disp_buf),
        (10, &counts_buf),
    ]
    .into_iter()
    .map(|(binding, b)| wgpu::BindGroupEntry {
        binding,
        resource: b.as_entire_binding(),
    })
    .collect();
    let bg = dev.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &entries,
    });
    let mut enc = dev.create_command_encoder(&Default::default());
    {
        let mut pass = enc.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bg, &[]);
        // Two dispatches: the counts accumulate.
        pass.dispatch_workgroups(n.div_ceil(64), 1, 1);
        pass.dispatch_workgroups(n.div_ceil(64), 1, 1);
    }
    enc.copy_buffer_to_buffer(&counts_buf, 0, &read, 0, words as u64 * 4);
    ctx.queue.submit([enc.finish()]);
    read.slice(..)
        .map_async(wgpu::MapMode::Read, |r| r.expect("map"));
    dev.poll(wgpu::PollType::wait_indefinitely()).expect("poll");
    let got: Vec<u32> = bytemuck::cast_slice(&read.slice(..).get_mapped_range().unwrap()).to_vec();
    let got = decode(&got);
    for (i, c) in got.iter().enumerate() {
        // Worked out from the source above, per dispatch.
        let roots = xs[..i].iter().filter(|&&x| x > 0.5).count() as u64;
        let one = OpCounts {
            flops: 6 * i as u64 + roots + 1,
            special: roots,
            bytes_read_shared: 4,
            bytes_read_instance: 4 * i as u64,
            bytes_written: 4,
        };
        let want = OpCounts {
            flops: 2 * one.flops,
            special: 2 * one.special,
            bytes_read_shared: 2 * one.bytes_read_shared,
            bytes_read_instance: 2 * one.bytes_read_instance,
            bytes_written: 2 * one.bytes_written,
        };
        assert_eq!(*c, want, "instance {i}");
    }
}

/// The instrumented step kernel validates (naga), with no adapter needed; a stage whose
/// entry point is not written as the wrapper expects is refused.
#[test]
fn instrumenting_refuses_a_stage_without_the_entry_point() {
    counted_step_module(gale::gpu::Layout::default())
        .expect("the step kernel instruments and validates");
    let e = instrument(&KNOWN.replace(
        "@compute @workgroup_size(64)\n",
        "@compute @workgroup_size(32)\n",
    ))
    .expect_err("refused");
    assert!(e.to_string().contains("entry point"), "{e}");
}

const SPEC: &str = r#"
name = "counts"
wind_speeds = [6.0, 11.0, 18.0]
seeds = 2
duration_s = 1.0
transient_s = 0.0
dt_s = 0.0125
decimation = 2
[aero]
tower_shadow = true
dynamic_wake = true
dynamic_stall = true
"#;

/// Runs `prep` on the instrumented kernel; the outputs and the counts per instance.
fn counted(
    prep: &gale::ensemble::Prepared,
    most: Option<u32>,
) -> Option<(gale::ensemble::RunOutput, Vec<OpCounts>)> {
    let opts = GpuOptions {
        most_per_chunk: most,
        counted: Some(counted_step_module(gale::gpu::Layout::default()).expect("instrumented")),
        ..GpuOptions::default()
    };
    let (out, mut s) = common::run_gpu_stepper(prep, true, opts)?;
    let counts = s.op_counts().expect("read").expect("counters");
    Some((out, counts))
}

#[test]
fn the_counted_step_kernel_computes_the_same_bits() {
    let prep = common::prepared(SPEC);
    let Some(plain) = common::run_gpu(&prep, true) else {
        return;
    };
    let (out, counts) = counted(&prep, None).expect("GPU");
    assert_eq!(plain.timeseries, out.timeseries);
    let steps = out.steps;
    for (i, c) in counts.iter().enumerate() {
        eprintln!(
            "case {i}: {:.0} flops, {:.1} special, {:.0} B shared and {:.0} B own read, {:.0} B written per step",
            c.flops as f64 / steps as f64,
            c.special as f64 / steps as f64,
            c.bytes_read_shared as f64 / steps as f64,
            c.bytes_read_instance as f64 / steps as f64,
            c.bytes_written as f64 / steps as f64
        );
        assert!(
            c.flops > 0
                && c.bytes_read_shared > 0
                && c.bytes_read_instance > 0
                && c.bytes_written > 0,
            "{c:?}"
        );
    }
    let (_, chunked) = counted(&prep, Some(4)).expect("GPU");
    assert_eq!(counts, chunked, "chunks of 4 instances");
}
