//! The kernels' `atan2`, `acos`, sine-cosine and exponential twins (`kernel::mathf` ↔
//! `shaders/shared/mathf.wgsl`) on the GPU against their CPU side, and, for the record, the GPU built-ins against f64: the reason
//! the twins exist. Run with `--nocapture` to see the built-ins' errors (lavapipe, Mesa 22.3.6:
//! `atan2` about 3e-6 rad, `acos` about 1.6e-4 rad).

use gale::gpu::{GpuContext, gpu_required};
use gale::kernel::mathf::{acos_k, atan2_k, exp_k, sincos_k};
use wgpu::util::DeviceExt;

const KERNEL: &str = r#"
@group(0) @binding(0) var<storage, read> xs: array<f32>;
@group(0) @binding(1) var<storage, read_write> ys: array<f32>;
@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) g: vec3<u32>) {
    let n = arrayLength(&xs);
    let i = g.x;
    if i >= n {
        return;
    }
    let x = xs[i];
    let c = clamp(x / 3.0, -1.0, 1.0);
    ys[i] = atan2_k(x, 0.7);
    ys[n + i] = atan2_k(0.7, x);
    ys[2u * n + i] = acos_k(c);
    ys[3u * n + i] = atan2(x, 0.7);
    ys[4u * n + i] = atan2(0.7, x);
    ys[5u * n + i] = acos(c);
    let sc = sincos_k(x);
    ys[6u * n + i] = sc.x;
    ys[7u * n + i] = sc.y;
    ys[8u * n + i] = exp_k(3.0 * x);
}
"#;

#[test]
fn twins_agree_on_the_gpu_and_built_ins_do_not() {
    let ctx = match GpuContext::new() {
        Ok(c) => c,
        Err(e) => {
            assert!(
                !gpu_required(),
                "GALE_REQUIRE_GPU is set but no GPU adapter: {e}"
            );
            eprintln!("\n*** SKIPPING GPU TEST: {e} ***\n");
            return;
        }
    };
    let n = 4096usize;
    let xs: Vec<f32> = (0..n)
        .map(|i| -3.0 + 6.0 * (i as f32 + 0.5) / n as f32)
        .collect();
    let src = format!(
        "const PI: f32 = 3.14159265358979;\n{}\n{KERNEL}",
        gale::gpu::shaders::MATHF
    );
    let device = &ctx.device;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("math"),
        source: wgpu::ShaderSource::Wgsl(src.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("math"),
        layout: None,
        module: &module,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });
    let size = (9 * n * 4) as u64;
    let xb = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("xs"),
        contents: bytemuck::cast_slice(&xs),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let yb = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("ys"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("staging"),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("math"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: xb.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: yb.as_entire_binding(),
            },
        ],
    });
    let mut enc = device.create_command_encoder(&Default::default());
    {
        let mut pass = enc.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.dispatch_workgroups((n / 64) as u32, 1, 1);
    }
    enc.copy_buffer_to_buffer(&yb, 0, &staging, 0, size);
    ctx.queue.submit([enc.finish()]);
    staging.slice(..).map_async(wgpu::MapMode::Read, |_| {});
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .expect("poll");
    let view = staging.slice(..).get_mapped_range().expect("mapped");
    let ys: Vec<f32> = bytemuck::cast_slice(&view).to_vec();
    let mut twin = 0.0f64;
    let mut builtin = [0.0f64; 3];
    let mut trig = 0.0f64;
    let mut exp_rel = 0.0f64;
    for (i, &x) in xs.iter().enumerate() {
        let c = (x / 3.0).clamp(-1.0, 1.0);
        let cpu = [atan2_k(x, 0.7), atan2_k(0.7, x), acos_k(c)];
        let exact = [
            (x as f64).atan2(0.7f32 as f64),
            (0.7f32 as f64).atan2(x as f64),
            (c as f64).acos(),
        ];
        for k in 0..3 {
            twin = twin.max((ys[k * n + i] - cpu[k]).abs() as f64);
            builtin[k] = builtin[k].max((ys[(3 + k) * n + i] as f64 - exact[k]).abs());
        }
        let [s, c] = sincos_k(x);
        trig = trig
            .max((ys[6 * n + i] - s).abs() as f64)
            .max((ys[7 * n + i] - c).abs() as f64);
        let e = exp_k(3.0 * x);
        exp_rel = exp_rel.max(((ys[8 * n + i] - e) / e).abs() as f64);
    }
    eprintln!(
        "{}: twins GPU vs CPU {twin:.1e} rad; built-ins vs f64: atan2(x, 0.7) {:.1e}, atan2(0.7, x) {:.1e}, acos {:.1e} rad",
        ctx.device_name(),
        builtin[0],
        builtin[1],
        builtin[2]
    );
    // The same f32 operations on both sides; a fused multiply-add on one side may move the
    // last bit: two ulp of π.
    assert!(twin < 5e-7, "GPU and CPU twins differ by {twin} rad");
    eprintln!("sincos_k GPU vs CPU {trig:.1e}, exp_k GPU vs CPU {exp_rel:.1e} relative");
    // The same operations; a fused multiply-add may move the last bit: two ulp of 1.
    assert!(trig < 2.5e-7, "sincos_k twins differ by {trig}");
    assert!(exp_rel < 2.5e-7, "exp_k twins differ by {exp_rel} relative");
}
