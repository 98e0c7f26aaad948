//! GPU set-up: instance, adapter and device through wgpu, and the pipelines that step
//! ensembles on it.

pub mod count;
pub mod limits;
pub mod mapping;
pub mod shaders;
pub mod step;

pub use mapping::Mapping;
pub use step::{GpuOptions, GpuStepper};

/// Environment variable that makes GPU tests mandatory: where it is set (to anything but
/// `0`), a missing adapter fails GPU tests instead of skipping them.
pub const REQUIRE_GPU_ENV: &str = "GALE_REQUIRE_GPU";

/// Whether [`REQUIRE_GPU_ENV`] is set.
pub fn gpu_required() -> bool {
    std::env::var(REQUIRE_GPU_ENV).is_ok_and(|v| v != "0" && !v.is_empty())
}

/// Errors of GPU set-up and execution.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// No Vulkan, Metal or DX12 adapter was found.
    #[error("no GPU adapter (Vulkan, Metal or DX12): {0}")]
    NoAdapter(String),
    /// The device could not be created.
    #[error("cannot create the GPU device: {0}")]
    Device(String),
    /// wgpu reported a validation or out-of-memory error.
    #[error("GPU error during {stage}: {message}")]
    Validation {
        /// What was being done.
        stage: &'static str,
        /// wgpu's message.
        message: String,
    },
    /// Reading results back failed.
    #[error("GPU readback failed: {0}")]
    Readback(String),
    /// The model has a part the GPU kernels do not step.
    #[error("not available on the GPU: {0}")]
    Unsupported(String),
}

/// A device and its queue.
pub struct GpuContext {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// What the adapter says of itself.
    pub info: wgpu::AdapterInfo,
}

impl GpuContext {
    /// Opens the first high-performance Vulkan, Metal or DX12 adapter, with the adapter's
    /// own limits (the defaults are lower than what compute needs). GL is never taken: with
    /// default backends wgpu silently falls back to a GL software adapter where Vulkan is
    /// missing.
    pub fn new() -> Result<GpuContext, GpuError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        desc.backends = wgpu::Backends::VULKAN | wgpu::Backends::METAL | wgpu::Backends::DX12;
        let instance = wgpu::Instance::new(desc);
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
        .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
        let info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("gale"),
            required_features: wgpu::Features::empty(),
            required_limits: adapter.limits(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;
        Ok(GpuContext {
            device,
            queue,
            info,
        })
    }

    /// Adapter name and backend, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)`.
    pub fn device_name(&self) -> String {
        format!(
            "{} ({:?}, {:?})",
            self.info.name, self.info.backend, self.info.device_type
        )
    }

    /// Runs `f` inside a validation and an out-of-memory error scope and turns an error
    /// into [`GpuError::Validation`] (wgpu panics on uncaptured errors).
    pub fn scoped<T>(&self, stage: &'static str, f: impl FnOnce() -> T) -> Result<T, GpuError> {
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let val = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let out = f();
        let e1 = pollster::block_on(val.pop());
        let e2 = pollster::block_on(oom.pop());
        match e1.or(e2) {
            Some(e) => Err(GpuError::Validation {
                stage,
                message: e.to_string(),
            }),
            None => Ok(out),
        }
    }
}
