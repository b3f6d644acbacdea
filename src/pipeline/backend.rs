//! Where the per-pixel stages (gradient, fields, ridges) run: on the CPU
//! ([`crate::raster`], the reference) or on a GPU ([`crate::gpu`], cargo
//! feature `gpu`). This dispatch sits above both, so neither engine names
//! the other; [`super::ImagePipeline`] is its one caller.
//!
//! The rule: [`Backend::Auto`] uses a hardware adapter if there is one and
//! the CPU otherwise; a software adapter (lavapipe, llvmpipe: slower than
//! the CPU path) only when [`Backend::Gpu`] asks for a GPU. Under `Auto` any
//! GPU failure (no driver, a lost device, an image over the adapter's
//! limits) falls back to the CPU and is noted in the [`BackendReport`]; under
//! `Gpu` it is an [`Error::Gpu`].

use crate::error::GpuError;
use crate::raster::colour::Planes;
use crate::raster::fields::{FieldParams, Fields};
use crate::raster::gradient::Gradient;
use crate::raster::guidance::GuidanceField;
pub use crate::raster::options::Backend;
use crate::raster::ridge::Ridges;
use crate::{Error, Result};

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

/// What the per-pixel stages computed on the GPU.
#[derive(Clone, Debug)]
pub struct PixelStages {
    /// The (possibly guided) gradient.
    pub gradient: Gradient,
    /// The normalised fields and the fitting errors.
    pub fields: Fields,
    /// The ridges of the likelihood, where asked for.
    pub ridges: Option<Ridges>,
}

/// Runs the GPU stage on `planes` (the colour gradient where they hold
/// CIELAB) if `backend` allows it: `Ok(Some)` with its results, `Ok(None)`
/// where the CPU must run (with the reason in `report`), or the error under
/// [`Backend::Gpu`].
pub(crate) fn try_gpu(
    backend: Backend,
    planes: &Planes,
    (width, height): (usize, usize),
    params: &FieldParams,
    guide: Option<&GuidanceField>,
    ridge_low: Option<f32>,
    report: &mut BackendReport,
) -> Result<Option<PixelStages>> {
    if backend == Backend::Cpu {
        return Ok(None);
    }
    match run_gpu(backend, planes, (width, height), params, guide, ridge_low) {
        Ok((out, name)) => {
            report.adapter = Some(name);
            Ok(Some(out))
        }
        Err(e) if backend == Backend::Gpu => Err(Error::Gpu(e)),
        Err(e) => {
            report.fallback = Some(e.message);
            report.fallback_expected = e.software_only;
            Ok(None)
        }
    }
}

#[cfg(feature = "gpu")]
fn run_gpu(
    backend: Backend,
    planes: &Planes,
    (width, height): (usize, usize),
    params: &FieldParams,
    guide: Option<&GuidanceField>,
    ridge_low: Option<f32>,
) -> std::result::Result<(PixelStages, String), GpuError> {
    use crate::gpu::{AdapterPolicy, Gpu};
    let policy = if backend == Backend::Gpu {
        AdapterPolicy::Any
    } else {
        AdapterPolicy::HardwareOnly
    };
    // wgpu reports its errors through the handler `Gpu::new` installs; this
    // catches a panic inside wgpu or a driver wrapper, the last resort that
    // keeps one from ending the run.
    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let gpu = Gpu::shared(policy)?;
        let out = gpu.compute(planes, width, height, params, guide, ridge_low)?;
        Ok((out, gpu.info().name.clone()))
    }));
    match run {
        Ok(Ok((out, name))) => Ok((
            PixelStages {
                gradient: out.gradient,
                fields: out.fields,
                ridges: out.ridges,
            },
            name,
        )),
        Ok(Err(e)) => Err(e),
        Err(_) => Err(GpuError::new("wgpu panicked")),
    }
}

#[cfg(not(feature = "gpu"))]
fn run_gpu(
    _: Backend,
    _: &Planes,
    _: (usize, usize),
    _: &FieldParams,
    _: Option<&GuidanceField>,
    _: Option<f32>,
) -> std::result::Result<(PixelStages, String), GpuError> {
    Err(GpuError {
        message: "this fewlines was built without the gpu feature".into(),
        software_only: true,
    })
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
