//! Which GPU adapter to open: every Vulkan, Metal and DX12 adapter is listed, software
//! rasterisers (wgpu's [`wgpu::DeviceType::Cpu`]: lavapipe, SwiftShader, WARP) are told
//! apart from hardware, and one is chosen by preference or by the user's `--device`.
//!
//! The choice itself ([`choose`]) is a plain function of the adapters' descriptions, so it is
//! tested without any GPU.

/// What gale needs to know of an adapter to choose it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AdapterSummary {
    /// The adapter's name, e.g. `llvmpipe (LLVM 15.0.6, 256 bits)`.
    pub name: String,
    /// Discrete, integrated, virtual, other or software (`Cpu`).
    pub device_type: wgpu::DeviceType,
    /// Vulkan, Metal or DX12.
    pub backend: wgpu::Backend,
}

impl AdapterSummary {
    /// The summary of a wgpu adapter's info.
    pub fn of(info: &wgpu::AdapterInfo) -> AdapterSummary {
        AdapterSummary {
            name: info.name.clone(),
            device_type: info.device_type,
            backend: info.backend,
        }
    }

    /// Whether this is a software rasteriser running on the CPU.
    pub fn is_software(&self) -> bool {
        self.device_type == wgpu::DeviceType::Cpu
    }

    /// `name (backend, type)`, as gale prints adapters everywhere.
    pub fn label(&self) -> String {
        format!("{} ({:?}, {:?})", self.name, self.backend, self.device_type)
    }

    /// Preference among hardware adapters: lower is better.
    fn rank(&self) -> u8 {
        match self.device_type {
            wgpu::DeviceType::DiscreteGpu => 0,
            wgpu::DeviceType::IntegratedGpu => 1,
            wgpu::DeviceType::VirtualGpu => 2,
            wgpu::DeviceType::Other => 3,
            wgpu::DeviceType::Cpu => 4,
        }
    }
}

/// The user's `--device`: an adapter's index in the list, or a part of its name
/// (case-insensitive).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DevicePick {
    /// The adapter at this 0-based index of the listed adapters.
    Index(usize),
    /// The one adapter whose name contains this text (case-insensitive).
    Name(String),
}

impl DevicePick {
    /// Parses `--device`: a whole number is an index, anything else a part of a name.
    pub fn parse(s: &str) -> DevicePick {
        match s.trim().parse::<usize>() {
            Ok(i) => DevicePick::Index(i),
            Err(_) => DevicePick::Name(s.trim().to_string()),
        }
    }
}

/// The outcome of [`choose`]: the index of the adapter to open, and why each other adapter
/// was passed over.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Choice {
    /// Index into the listed adapters; `None`: no adapter qualifies (run on the CPU).
    pub chosen: Option<usize>,
    /// `[index] label: reason` for every adapter not chosen, in list order.
    pub passed_over: Vec<String>,
}

/// Chooses among `adapters`. Without `pick`, the best hardware adapter (discrete, then
/// integrated, virtual, other); a software adapter only where `allow_software` is set
/// (`--backend gpu`) and no hardware adapter exists. With `pick`, that adapter, software or
/// not, since the user named it; an error where it matches none or several.
pub fn choose(
    adapters: &[AdapterSummary],
    pick: Option<&DevicePick>,
    allow_software: bool,
) -> Result<Choice, String> {
    let listing = || {
        if adapters.is_empty() {
            "no adapters are listed".to_string()
        } else {
            let all: Vec<String> = adapters
                .iter()
                .enumerate()
                .map(|(i, a)| format!("[{i}] {}", a.label()))
                .collect();
            format!("the adapters are {}", all.join(", "))
        }
    };
    let chosen = match pick {
        Some(DevicePick::Index(i)) => {
            if *i >= adapters.len() {
                return Err(format!(
                    "--device {i}: no adapter of that index; {}",
                    listing()
                ));
            }
            Some(*i)
        }
        Some(DevicePick::Name(n)) => {
            let want = n.to_ascii_lowercase();
            let hits: Vec<usize> = (0..adapters.len())
                .filter(|&i| adapters[i].name.to_ascii_lowercase().contains(&want))
                .collect();
            match hits.as_slice() {
                [one] => Some(*one),
                [] => {
                    return Err(format!(
                        "--device `{n}`: no adapter's name contains it; {}",
                        listing()
                    ));
                }
                _ => {
                    return Err(format!(
                        "--device `{n}`: {} adapters' names contain it (give the index instead); {}",
                        hits.len(),
                        listing()
                    ));
                }
            }
        }
        None => (0..adapters.len())
            .filter(|&i| allow_software || !adapters[i].is_software())
            .min_by_key(|&i| (adapters[i].rank(), i)),
    };
    let passed_over = adapters
        .iter()
        .enumerate()
        .filter(|(i, _)| Some(*i) != chosen)
        .map(|(i, a)| {
            let why = if pick.is_some() {
                "not the one --device names"
            } else if a.is_software() && !allow_software {
                "a software rasteriser on the CPU, slower than gale's own CPU path (--backend gpu takes it)"
            } else if a.is_software() {
                "a software rasteriser; a hardware adapter is preferred"
            } else {
                "a better-ranked adapter was found (discrete, integrated, virtual, other)"
            };
            format!("[{i}] {}: {why}", a.label())
        })
        .collect();
    Ok(Choice {
        chosen,
        passed_over,
    })
}

/// Every Vulkan, Metal and DX12 adapter on this machine, in wgpu's order. GL is never listed:
/// with default backends wgpu falls back to a GL software adapter where Vulkan is missing.
pub fn list(instance: &wgpu::Instance) -> Vec<wgpu::Adapter> {
    pollster::block_on(instance.enumerate_adapters(backends()))
}

/// The backends gale opens adapters on.
pub fn backends() -> wgpu::Backends {
    wgpu::Backends::VULKAN | wgpu::Backends::METAL | wgpu::Backends::DX12
}

/// The wgpu instance for [`backends`]. Mesa prints `error: XDG_RUNTIME_DIR is invalid or not
/// set in the environment.` when it is made where that variable is unset; the command line
/// sets it first (see [`private_runtime_dir`]).
pub fn instance() -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    desc.backends = backends();
    wgpu::Instance::new(desc)
}

/// The private runtime directory the command line sets `XDG_RUNTIME_DIR` to where it is
/// unset: `$TMPDIR/gale-runtime-<uid>` (created with mode 0700). `None` where it cannot be
/// made (Mesa's message then stays).
pub fn private_runtime_dir() -> Option<std::path::PathBuf> {
    let uid = std::fs::metadata("/proc/self")
        .ok()
        .map(|m| {
            #[cfg(unix)]
            {
                use std::os::unix::fs::MetadataExt;
                m.uid()
            }
            #[cfg(not(unix))]
            {
                let _ = m;
                0
            }
        })
        .unwrap_or(0);
    let dir = std::env::temp_dir().join(format!("gale-runtime-{uid}"));
    std::fs::create_dir_all(&dir).ok()?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).ok()?;
    }
    Some(dir)
}
