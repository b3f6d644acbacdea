//! The per-pixel stages of the image pipeline on a GPU, with wgpu compute
//! shaders (`shaders/*.wgsl`): gradient, the line fits of eqs. (1)–(2) at
//! both kernel sizes, the likelihood of eqs. (3), (7)–(9), blurriness and
//! feature scale (eqs. (6), (10)), their normalisation, the ridge test, and
//! the guidance update of eqs. (12)–(13).
//!
//! The CPU code in [`crate::raster`] is the reference; this module produces
//! the same [`Fields`] (and [`Ridges`]) within the tolerances that
//! `tests/gpu_parity.rs` checks. See `docs/gpu.md` for the design.
//!
//! Nothing here panics on a missing driver, a lost device or an image over
//! the adapter's limits: each is a [`GpuError`]. wgpu's default handler for
//! uncaptured errors panics; [`Gpu::new`] replaces it with one that records
//! the error, and every operation checks the record when it waits.

pub mod layout;
mod run;

pub use crate::error::GpuError;
pub use run::Frame;

use crate::raster::fields::Fields;
use crate::raster::gradient::Gradient;
use crate::raster::ridge::Ridges;
use std::sync::{Arc, Mutex, OnceLock};
use wgpu::{Adapter, AdapterInfo, DeviceType};

/// What the GPU stage reads back.
#[derive(Clone, Debug)]
pub struct GpuOutput {
    /// The (possibly guided) gradient.
    pub gradient: Gradient,
    /// The normalised fields and the fitting errors.
    pub fields: Fields,
    /// The ridges of the likelihood, where asked for.
    pub ridges: Option<Ridges>,
}

/// Which adapters may be used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AdapterPolicy {
    /// Hardware adapters only (discrete, integrated or virtual GPUs): what
    /// `--backend auto` may use. A software rasteriser such as lavapipe is
    /// slower than the CPU path.
    HardwareOnly,
    /// Any adapter, a hardware one first, else a software one
    /// (`AdapterInfo::device_type == Cpu`): what `--backend gpu` uses.
    Any,
}

/// A device, its queue and the compiled pipelines, ready for frames.
pub struct Gpu {
    info: AdapterInfo,
    device: wgpu::Device,
    queue: wgpu::Queue,
    limits: wgpu::Limits,
    pipelines: run::Pipelines,
    /// Errors wgpu reported outside any error scope, oldest first.
    errors: Arc<Mutex<Vec<String>>>,
    /// Set when the device was lost.
    lost: Arc<Mutex<Option<String>>>,
    /// The last frame's buffers, reused while the image size and kernels
    /// stay the same (a `--watch` re-run); also serialises GPU jobs.
    warm: Mutex<Option<Frame>>,
}

/// The adapters of the Vulkan backend, named, for messages and tests.
pub fn adapters() -> Vec<AdapterInfo> {
    match instance() {
        Some(i) => pollster::block_on(i.enumerate_adapters(wgpu::Backends::VULKAN))
            .iter()
            .map(|a| a.get_info())
            .collect(),
        None => Vec::new(),
    }
}

fn instance() -> Option<wgpu::Instance> {
    if wgpu::Instance::enabled_backend_features().is_empty() {
        return None;
    }
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::VULKAN;
    Some(wgpu::Instance::new(desc))
}

/// Whether the adapter is a software rasteriser.
pub fn is_software(info: &AdapterInfo) -> bool {
    info.device_type == DeviceType::Cpu
}

fn rank(device_type: DeviceType) -> u8 {
    match device_type {
        DeviceType::DiscreteGpu => 0,
        DeviceType::IntegratedGpu => 1,
        DeviceType::VirtualGpu => 2,
        DeviceType::Other => 3,
        DeviceType::Cpu => 4,
    }
}

fn pick(policy: AdapterPolicy) -> Result<Adapter, GpuError> {
    if policy == AdapterPolicy::HardwareOnly && !may_have_hardware_gpu() {
        return Err(GpuError {
            software_only: true,
            ..GpuError::new("no hardware GPU device node")
        });
    }
    let instance = instance()
        .ok_or_else(|| GpuError::new("no GPU: this build of wgpu has no backend here"))?;
    let mut all = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::VULKAN));
    let seen: Vec<String> = all
        .iter()
        .map(|a| {
            let i = a.get_info();
            format!("{} ({:?})", i.name, i.device_type)
        })
        .collect();
    all.retain(|a| policy == AdapterPolicy::Any || !is_software(&a.get_info()));
    all.sort_by_key(|a| rank(a.get_info().device_type));
    all.into_iter().next().ok_or_else(|| {
        if seen.is_empty() {
            GpuError::new("no GPU adapter found (is a Vulkan driver installed?)")
        } else {
            GpuError {
                software_only: true,
                ..GpuError::new(format!(
                    "no hardware GPU adapter (found only {}; --backend gpu uses it)",
                    seen.join(", ")
                ))
            }
        }
    })
}

/// False when this machine certainly has no hardware GPU, so that
/// [`AdapterPolicy::HardwareOnly`] (`--backend auto`) need not start Vulkan
/// to find out: starting the loader loads every installed driver (mesa's
/// pull in LLVM), which cost 25–75 ms and 50 MB of a 512² run here for
/// nothing. On Linux a hardware GPU shows itself as a DRM
/// render node (`/dev/dri/renderD*`), an NVIDIA device (`/dev/nvidia0`) or
/// WSL's `/dev/dxg`. When the user names Vulkan drivers explicitly
/// (`VK_ICD_FILENAMES`, `VK_DRIVER_FILES`) they are asked, whatever the
/// device nodes say. Elsewhere the loader is always asked.
fn may_have_hardware_gpu() -> bool {
    if !cfg!(target_os = "linux")
        || std::env::var_os("VK_ICD_FILENAMES").is_some()
        || std::env::var_os("VK_DRIVER_FILES").is_some()
    {
        return true;
    }
    let render_node = std::fs::read_dir("/dev/dri").is_ok_and(|entries| {
        entries
            .flatten()
            .any(|e| e.file_name().to_string_lossy().starts_with("renderD"))
    });
    render_node
        || std::path::Path::new("/dev/nvidia0").exists()
        || std::path::Path::new("/dev/dxg").exists()
}

impl Gpu {
    /// Opens the best adapter `policy` allows, creates a device with the
    /// adapter's own limits and compiles the shaders.
    pub fn new(policy: AdapterPolicy) -> Result<Gpu, GpuError> {
        let adapter = pick(policy)?;
        let info = adapter.get_info();
        let limits = adapter.limits();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("fewlines"),
            required_limits: limits.clone(),
            ..Default::default()
        }))
        .map_err(|e| GpuError::new(format!("{}: cannot open the device: {e}", info.name)))?;
        let errors = Arc::new(Mutex::new(Vec::new()));
        let sink = errors.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut v) = sink.lock() {
                v.push(e.to_string());
            }
        }));
        let lost = Arc::new(Mutex::new(None));
        let flag = lost.clone();
        device.set_device_lost_callback(move |reason, message| {
            if let Ok(mut v) = flag.lock() {
                *v = Some(format!("{reason:?}: {message}"));
            }
        });
        let pipelines = run::Pipelines::new(&device);
        let gpu = Gpu {
            info,
            device,
            queue,
            limits,
            pipelines,
            errors,
            lost,
            warm: Mutex::new(None),
        };
        gpu.wait()
            .map_err(|e| GpuError::new(format!("compiling the shaders: {e}")))?;
        Ok(gpu)
    }

    /// The process-wide device for `policy`, opened on first use; a failure
    /// is remembered too, so it is reported once per process and costs once.
    pub fn shared(policy: AdapterPolicy) -> Result<&'static Gpu, GpuError> {
        static HARDWARE: OnceLock<Result<Gpu, GpuError>> = OnceLock::new();
        static ANY: OnceLock<Result<Gpu, GpuError>> = OnceLock::new();
        let cell = match policy {
            AdapterPolicy::HardwareOnly => &HARDWARE,
            AdapterPolicy::Any => &ANY,
        };
        cell.get_or_init(|| Gpu::new(policy))
            .as_ref()
            .map_err(Clone::clone)
    }

    /// The adapter in use.
    pub fn info(&self) -> &AdapterInfo {
        &self.info
    }

    /// The device's limits (the adapter's own).
    pub fn limits(&self) -> &wgpu::Limits {
        &self.limits
    }

    /// Waits for the queue and reports any error wgpu recorded meanwhile,
    /// or a lost device.
    fn wait(&self) -> Result<(), GpuError> {
        let polled = self.device.poll(wgpu::PollType::wait_indefinitely());
        if let Some(reason) = self.lost.lock().ok().and_then(|v| v.clone()) {
            return Err(GpuError::new(format!(
                "{}: the device was lost ({reason})",
                self.info.name
            )));
        }
        let first = self
            .errors
            .lock()
            .ok()
            .and_then(|mut v| (!v.is_empty()).then(|| v.drain(..).next()).flatten());
        if let Some(e) = first {
            return Err(GpuError::new(format!("{}: {e}", self.info.name)));
        }
        polled
            .map(|_| ())
            .map_err(|e| GpuError::new(format!("{}: {e}", self.info.name)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn software_adapters_rank_last() {
        let cpu = rank(DeviceType::Cpu);
        for t in [
            DeviceType::DiscreteGpu,
            DeviceType::IntegratedGpu,
            DeviceType::VirtualGpu,
            DeviceType::Other,
        ] {
            assert!(rank(t) < cpu, "{t:?}");
        }
        assert!(rank(DeviceType::DiscreteGpu) < rank(DeviceType::IntegratedGpu));
    }
}
