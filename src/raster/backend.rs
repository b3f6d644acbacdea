//! Where the per-pixel stages (gradient, fields, ridges) run: on the CPU
//! (the reference) or on a GPU through [`crate::gpu`] (cargo feature `gpu`).
//!
//! The rule: [`Backend::Auto`] uses a hardware adapter if there is one and
//! the CPU otherwise; a software adapter (lavapipe, llvmpipe: slower than
//! the CPU path) only when [`Backend::Gpu`] asks for a GPU. Under `Auto` any
//! GPU failure (no driver, a lost device, an image over the adapter's
//! limits) falls back to the CPU and is noted in the [`BackendReport`]; under
//! `Gpu` it is an [`Error::Gpu`].

use super::fields::FieldParams;
use super::guidance::GuidanceField;
use crate::{Error, Result};

/// Where the per-pixel stages run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Backend {
    /// The CPU (rayon), the reference. The library's default.
    #[default]
    Cpu,
    /// A GPU, software adapters included; a failure is an error.
    Gpu,
    /// A hardware GPU if there is one, else the CPU; a GPU failure falls
    /// back to the CPU. The command line's default.
    Auto,
}

impl Backend {
    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Cpu => "cpu",
            Backend::Gpu => "gpu",
            Backend::Auto => "auto",
        }
    }
}

impl std::str::FromStr for Backend {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Backend, String> {
        match s {
            "cpu" => Ok(Backend::Cpu),
            "gpu" => Ok(Backend::Gpu),
            "auto" => Ok(Backend::Auto),
            _ => Err(format!("'{s}' is not a backend (cpu, gpu, auto)")),
        }
    }
}

/// What ran the per-pixel stages of one run.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BackendReport {
    /// The adapter's name when the GPU ran them; `None` for the CPU.
    pub adapter: Option<String>,
    /// Why the CPU ran them although a GPU was allowed ([`Backend::Auto`]).
    pub fallback: Option<String>,
    /// True when `fallback` is only that no hardware adapter exists (the
    /// expected case on a machine without a GPU, not worth a warning).
    pub fallback_expected: bool,
}

impl BackendReport {
    /// "gpu" or "cpu", for provenance.
    pub fn used(&self) -> &'static str {
        if self.adapter.is_some() {
            "gpu"
        } else {
            "cpu"
        }
    }

    /// The warning to show for a fallback to the CPU, if it deserves one
    /// (not for the mere absence of a hardware adapter).
    pub fn warning(&self) -> Option<String> {
        match &self.fallback {
            Some(why) if !self.fallback_expected => {
                Some(format!("GPU backend unavailable, using the CPU: {why}"))
            }
            _ => None,
        }
    }
}

/// The GPU stage's results, where the GPU ran.
#[cfg(feature = "gpu")]
pub(crate) type GpuResult = crate::gpu::GpuOutput;
/// The GPU stage's results (never made without the `gpu` feature).
#[cfg(not(feature = "gpu"))]
pub(crate) enum GpuResult {}

/// Runs the GPU stage if `backend` allows it: `Ok(Some)` with its results,
/// `Ok(None)` where the CPU must run (with the reason in `report`), or the
/// error under [`Backend::Gpu`] when `strict`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn try_gpu(
    backend: Backend,
    strict: bool,
    luminance: &[f32],
    (width, height): (usize, usize),
    params: &FieldParams,
    guide: Option<&GuidanceField>,
    ridge_low: Option<f32>,
    report: &mut BackendReport,
) -> Result<Option<GpuResult>> {
    if backend == Backend::Cpu {
        return Ok(None);
    }
    let outcome = run_gpu(
        backend,
        luminance,
        (width, height),
        params,
        guide,
        ridge_low,
    );
    match outcome {
        Ok((out, name)) => {
            report.adapter = Some(name);
            Ok(Some(out))
        }
        Err((message, _)) if backend == Backend::Gpu && strict => Err(Error::Gpu(message)),
        Err((message, expected)) => {
            report.fallback = Some(message);
            report.fallback_expected = expected;
            Ok(None)
        }
    }
}

#[cfg(feature = "gpu")]
fn run_gpu(
    backend: Backend,
    luminance: &[f32],
    (width, height): (usize, usize),
    params: &FieldParams,
    guide: Option<&GuidanceField>,
    ridge_low: Option<f32>,
) -> std::result::Result<(GpuResult, String), (String, bool)> {
    use crate::gpu::{AdapterPolicy, Gpu};
    let policy = if backend == Backend::Gpu {
        AdapterPolicy::Any
    } else {
        AdapterPolicy::HardwareOnly
    };
    if policy == AdapterPolicy::HardwareOnly && !may_have_hardware_gpu() {
        return Err(("no GPU device node".into(), true));
    }
    // wgpu reports its errors through the handler `Gpu::new` installs; this
    // catches a panic inside wgpu or a driver wrapper, the last resort that
    // keeps one from ending the run.
    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let gpu = Gpu::shared(policy)?;
        let out = gpu.compute(luminance, width, height, params, guide, ridge_low)?;
        Ok((out, gpu.info().name.clone()))
    }));
    match run {
        Ok(Ok(done)) => Ok(done),
        Ok(Err(e)) => {
            let e: crate::gpu::GpuError = e;
            Err((e.message, e.software_only))
        }
        Err(_) => Err(("wgpu panicked".to_string(), false)),
    }
}

/// False when this machine certainly has no hardware GPU, so that `auto`
/// need not start Vulkan to find out: starting the loader loads every
/// installed driver (mesa's pull in LLVM), which cost 25–75 ms and 50 MB of a
/// 512² run here for nothing. On Linux a hardware GPU shows itself as a DRM
/// render node (`/dev/dri/renderD*`), an NVIDIA device (`/dev/nvidia0`) or
/// WSL's `/dev/dxg`. When the user names Vulkan drivers explicitly
/// (`VK_ICD_FILENAMES`, `VK_DRIVER_FILES`) they are asked, whatever the
/// device nodes say. Elsewhere the loader is always asked.
#[cfg(feature = "gpu")]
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

#[cfg(not(feature = "gpu"))]
fn run_gpu(
    _: Backend,
    _: &[f32],
    _: (usize, usize),
    _: &FieldParams,
    _: Option<&GuidanceField>,
    _: Option<f32>,
) -> std::result::Result<(GpuResult, String), (String, bool)> {
    Err((
        "this fewlines was built without the gpu feature".into(),
        true,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_cpu_is_the_library_default() {
        for b in [Backend::Cpu, Backend::Gpu, Backend::Auto] {
            assert_eq!(b.name().parse::<Backend>(), Ok(b));
        }
        assert!("vulkan".parse::<Backend>().is_err());
        assert_eq!(Backend::default(), Backend::Cpu);
        assert_eq!(BackendReport::default().used(), "cpu");
    }
}
