//! Compiled pipelines kept on disk between runs (wgpu's `PipelineCache`, Vulkan only), so a
//! second start on the same adapter and driver does not compile the step kernels again.
//!
//! The file is `<cache dir>/<wgpu's key for the adapter>.bin`, where the cache directory is
//! `$GALE_CACHE_DIR`, else `$XDG_CACHE_HOME/gale`, else `$HOME/.cache/gale`. It is written
//! to a temporary name and renamed, so a run that is killed never leaves half a cache; data
//! that the driver does not accept (another driver version) is dropped and rebuilt.
//! `GALE_PIPELINE_CACHE=0` turns the cache off.

use std::path::{Path, PathBuf};

/// Environment variable that turns the pipeline cache off where it is `0`.
pub const CACHE_ENV: &str = "GALE_PIPELINE_CACHE";

/// Whether the pipeline cache is on (it is unless [`CACHE_ENV`] is `0`).
pub fn enabled() -> bool {
    std::env::var(CACHE_ENV).map_or(true, |v| v != "0")
}

/// The directory the cache files go in, if one can be named.
pub fn dir() -> Option<PathBuf> {
    let from = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    from("GALE_CACHE_DIR")
        .or_else(|| from("XDG_CACHE_HOME").map(|d| d.join("gale")))
        .or_else(|| from("HOME").map(|d| d.join(".cache").join("gale")))
}

/// A device's pipeline cache and the file it came from and goes back to.
#[derive(Clone)]
pub struct DiskCache {
    /// The cache that pipelines are created with.
    pub cache: wgpu::PipelineCache,
    /// The file.
    pub path: PathBuf,
    /// Bytes read from the file at start (0: a cold start).
    pub loaded_bytes: usize,
}

impl DiskCache {
    /// The cache for `device` (which must have [`wgpu::Features::PIPELINE_CACHE`]), seeded
    /// from its file where one exists; `None` where the backend has no cache key or no
    /// directory can be named.
    pub fn open(device: &wgpu::Device, info: &wgpu::AdapterInfo) -> Option<DiskCache> {
        let key = wgpu::util::pipeline_cache_key(info)?;
        let path = dir()?.join(format!("{key}.bin"));
        let data = std::fs::read(&path).ok();
        // SAFETY: the data, where there is any, is what `PipelineCache::get_data` returned on
        // an adapter of the same vendor and device (the file is named by wgpu's key for
        // them), written whole by `save`; wgpu and the driver check its header and, with
        // `fallback`, start empty where it does not match.
        let cache = unsafe {
            device.create_pipeline_cache(&wgpu::PipelineCacheDescriptor {
                label: Some("gale"),
                data: data.as_deref(),
                fallback: true,
            })
        };
        Some(DiskCache {
            cache,
            path,
            loaded_bytes: data.map_or(0, |d| d.len()),
        })
    }

    /// Writes the cache back where it holds more than was loaded. A failure to write is
    /// returned for the caller to mention; it never fails a run.
    pub fn save(&self) -> std::io::Result<()> {
        let Some(data) = self.cache.get_data() else {
            return Ok(());
        };
        if data.len() <= self.loaded_bytes {
            return Ok(());
        }
        write(&self.path, &data)
    }
}

fn write(path: &Path, data: &[u8]) -> std::io::Result<()> {
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent)?;
    }
    crate::io::write_atomic(path, data)
}
