//! GPU set-up: instance, adapter and device through wgpu, and the pipelines that step
//! ensembles on it.

pub mod adapter;
pub mod cache;
pub mod count;
pub mod layout;
pub mod limits;
pub mod mapping;
pub mod rosco;
pub mod shaders;
pub mod step;

pub use layout::Layout;
pub use mapping::Mapping;
pub use step::{GpuOptions, GpuStepper, Pipelines};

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

/// A device and its queue (handles: a clone shares them).
#[derive(Clone)]
pub struct GpuContext {
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// What the adapter says of itself.
    pub info: wgpu::AdapterInfo,
    /// The pipeline cache on disk, where the adapter supports one.
    pub cache: Option<cache::DiskCache>,
}

/// An adapter opened by [`GpuContext::open`], with the line that says why.
pub struct Opened {
    /// The context; `None` where no adapter qualifies (the caller runs on the CPU).
    pub context: Option<GpuContext>,
    /// One line: the adapter chosen, or none, and why each other adapter was passed over.
    pub report: String,
}

impl GpuContext {
    /// Opens the best Vulkan, Metal or DX12 adapter, software rasterisers included (tests and
    /// `--backend gpu` use lavapipe on purpose), with the adapter's own limits (the defaults
    /// are lower than what compute needs); an error where there is none.
    pub fn new() -> Result<GpuContext, GpuError> {
        let opened = Self::open(None, true)?;
        opened.context.ok_or(GpuError::NoAdapter(opened.report))
    }

    /// Opens the adapter [`adapter::choose`] picks among all listed ones: `pick` is the
    /// user's `--device`; `allow_software` lets a software rasteriser be chosen without one.
    pub fn open(
        pick: Option<&adapter::DevicePick>,
        allow_software: bool,
    ) -> Result<Opened, GpuError> {
        let instance = adapter::instance();
        let adapters = adapter::list(&instance);
        let summaries: Vec<adapter::AdapterSummary> = adapters
            .iter()
            .map(|a| adapter::AdapterSummary::of(&a.get_info()))
            .collect();
        let choice =
            adapter::choose(&summaries, pick, allow_software).map_err(GpuError::NoAdapter)?;
        let passed = if choice.passed_over.is_empty() {
            String::new()
        } else {
            format!("; passed over {}", choice.passed_over.join("; "))
        };
        let Some(i) = choice.chosen else {
            let report = if summaries.is_empty() {
                "no Vulkan, Metal or DX12 adapter".to_string()
            } else {
                "no hardware GPU adapter".to_string()
            };
            return Ok(Opened {
                context: None,
                report: report + &passed,
            });
        };
        let adapter = &adapters[i];
        let info = adapter.get_info();
        let context = Self::on_adapter(adapter, info)?;
        let report = format!("GPU adapter [{i}] {} chosen{passed}", context.device_name());
        Ok(Opened {
            context: Some(context),
            report,
        })
    }

    fn on_adapter(
        adapter: &wgpu::Adapter,
        info: wgpu::AdapterInfo,
    ) -> Result<GpuContext, GpuError> {
        let cacheable =
            cache::enabled() && adapter.features().contains(wgpu::Features::PIPELINE_CACHE);
        let required_features = if cacheable {
            wgpu::Features::PIPELINE_CACHE
        } else {
            wgpu::Features::empty()
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("gale"),
            required_features,
            required_limits: adapter.limits(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;
        let cache = if cacheable {
            cache::DiskCache::open(&device, &info)
        } else {
            None
        };
        Ok(GpuContext {
            device,
            queue,
            info,
            cache,
        })
    }

    /// Adapter name and backend, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)`, as
    /// the adapter listing labels it.
    pub fn device_name(&self) -> String {
        adapter::AdapterSummary::of(&self.info).label()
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
