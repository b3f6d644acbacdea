//! Where the per-pixel stages (gradient, fields, ridges) run: on the CPU
//! (the reference) or on a GPU through [`crate::gpu`] (cargo feature `gpu`).
//!
//! The rule: [`Backend::Auto`] uses a hardware adapter if there is one and
//! the CPU otherwise; a software adapter (lavapipe, llvmpipe: slower than
//! the CPU path) only when [`Backend::Gpu`] asks for a GPU. Under `Auto` any
//! GPU failure (no driver, a lost device, an image over the adapter's
//! limits) falls back to the CPU and is noted in the [`BackendReport`]; under
//! `Gpu` it is an [`Error::Gpu`].

use super::colour::Planes;
use super::fields::{FieldParams, Fields};
use super::gradient::Gradient;
use super::guidance::GuidanceField;
use super::ridge::Ridges;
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

/// What the GPU stage reads back (made only with the `gpu` feature).
#[derive(Clone, Debug)]
pub struct GpuOutput {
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
) -> Result<Option<GpuOutput>> {
    if backend == Backend::Cpu {
        return Ok(None);
    }
    let outcome = run_gpu(backend, planes, (width, height), params, guide, ridge_low);
    match outcome {
        Ok((out, name)) => {
            report.adapter = Some(name);
            Ok(Some(out))
        }
        Err((message, _)) if backend == Backend::Gpu => Err(Error::Gpu(message)),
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
    planes: &Planes,
    (width, height): (usize, usize),
    params: &FieldParams,
    guide: Option<&GuidanceField>,
    ridge_low: Option<f32>,
) -> std::result::Result<(GpuOutput, String), (String, bool)> {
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
        Ok(Ok(done)) => Ok(done),
        Ok(Err(e)) => {
            let e: crate::gpu::GpuError = e;
            Err((e.message, e.software_only))
        }
        Err(_) => Err(("wgpu panicked".to_string(), false)),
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
) -> std::result::Result<(GpuOutput, String), (String, bool)> {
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
