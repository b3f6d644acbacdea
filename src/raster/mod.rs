//! Image paper ("User-Guidable Abstract Line Drawing of 2D Images"): a
//! photograph becomes strokes along the ridges of a likelihood function.
//!
//! Data flows one way: luminance → [`gradient`] → [`fields`] (line fits,
//! likelihood, blurriness, feature scale) → [`ridge`] → [`cluster`] →
//! [`extract`] → [`strokes`] → a [`Drawing`].

pub mod backend;
pub mod cluster;
pub mod colour;
pub mod corners;
pub mod cost;
pub mod debug;
pub mod extract;
pub mod fields;
pub mod fit;
pub mod gradient;
pub mod guidance;
pub mod likelihood;
pub mod link;
pub mod load;
pub mod relative;
pub mod ridge;
pub mod strokes;

use crate::{Drawing, Provenance, Result, SourceImage};
use backend::{Backend, BackendReport};
use cluster::{Cluster, ClusterParams};
use colour::{GradientKind, Planes};
use extract::PixelPath;
use fields::{FieldParams, Fields};
use gradient::Gradient;
use image::DynamicImage;
use link::{LinkParams, Linking};
use ridge::Ridges;
use std::path::Path;
use strokes::StrokeParams;

pub use load::{load_image, ImageLimits};

/// Every parameter of the image pipeline, with the paper's defaults.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageOptions {
    /// Kernel radii h_d and h_b.
    pub fields: FieldParams,
    /// T_h: ridge pixels that seed clusters (default 0.1).
    pub ridge_high: f32,
    /// T_l: ridge pixels at or below this end a trace (default 0).
    pub ridge_low: f32,
    /// Stroke length, detail, focus and width parameters.
    pub strokes: StrokeParams,
    /// How ridge pixels are linked into strokes (default contour tracing).
    pub linking: Linking,
    /// What the gradient is taken of (default the colour gradient).
    pub gradient: GradientKind,
    /// Size limits for decoding untrusted files.
    pub limits: ImageLimits,
    /// Where the gradient, fields and ridges are computed (default CPU; the
    /// command line's default is [`Backend::Auto`]).
    pub backend: Backend,
}

impl Default for ImageOptions {
    fn default() -> Self {
        ImageOptions {
            fields: FieldParams::default(),
            ridge_high: 0.1,
            ridge_low: 0.0,
            strokes: StrokeParams::default(),
            linking: Linking::Contour,
            gradient: GradientKind::Colour,
            limits: ImageLimits::default(),
            backend: Backend::Cpu,
        }
    }
}

impl ImageOptions {
    /// The parameters as JSON, by their long option names, for provenance.
    pub fn to_json(&self) -> serde_json::Value {
        let s = &self.strokes;
        serde_json::json!({
            "small-kernel": self.fields.small_kernel,
            "large-kernel": self.fields.large_kernel,
            "ridge-high": self.ridge_high,
            "ridge-low": self.ridge_low,
            "min-length": s.min_length,
            "detail": [s.detail_low, s.detail_high],
            "focus": [s.focus_low, s.focus_high],
            "line-width": [s.min_width, s.max_width],
            "keep-details": s.keep_details,
            "linking": self.linking.name(),
            "gradient": self.gradient.name(),
        })
    }

    fn link_params(&self) -> LinkParams {
        LinkParams {
            linking: self.linking,
            high: self.ridge_high,
            low: self.ridge_low,
            bridge: self.fields.large_kernel,
        }
    }

    fn cluster_params(&self) -> ClusterParams {
        ClusterParams {
            high: self.ridge_high,
            low: self.ridge_low,
            bridge_radius: self.fields.large_kernel,
            bridge_cost: self.fields.large_kernel,
        }
    }
}

/// Every intermediate result of the pipeline, for debugging and tests.
pub struct Stages {
    /// Luminance in [0, 1].
    pub luminance: Vec<f32>,
    /// Gradient directions and magnitudes.
    pub gradient: Gradient,
    /// Likelihood, blurriness, feature scale and fitting errors.
    pub fields: Fields,
    /// Ridge pixels of the likelihood.
    pub ridges: Ridges,
    /// Ridge pixel clusters.
    pub clusters: Vec<Cluster>,
    /// The pixel paths extracted from the clusters.
    pub paths: Vec<PixelPath>,
    /// Where the gradient, fields and ridges were computed.
    pub backend: BackendReport,
}

/// Runs the pipeline on an image's planes up to the extracted paths, with
/// the gradient (a colour gradient where `planes` hold CIELAB), fields and
/// ridges on `opts.backend`. Fails only where
/// [`Backend::Gpu`] was asked for and the GPU failed ([`crate::Error::Gpu`]).
pub fn run_stages(
    planes: impl Into<Planes>,
    width: usize,
    height: usize,
    opts: &ImageOptions,
) -> Result<Stages> {
    let planes = planes.into();
    let luminance = planes.luminance.clone();
    let mut report = BackendReport::default();
    let gpu = backend::try_gpu(
        opts.backend,
        &planes,
        (width, height),
        &opts.fields,
        None,
        Some(opts.ridge_low),
        &mut report,
    )?;
    if let Some(out) = gpu {
        let ridges = match out.ridges {
            Some(r) => r,
            None => ridge::find_ridges(&out.fields.likelihood, width, height, opts.ridge_low),
        };
        return Ok(run_from_ridges(
            luminance,
            out.gradient,
            out.fields,
            ridges,
            opts,
            report,
        ));
    }
    let gradient = planes.gradient(width, height);
    let mut stages = run_from_gradient(luminance, gradient, opts);
    stages.backend = report;
    Ok(stages)
}

/// Runs the pipeline from a (possibly guided) gradient, on the CPU.
pub fn run_from_gradient(luminance: Vec<f32>, gradient: Gradient, opts: &ImageOptions) -> Stages {
    let fields = fields::compute_fields(&gradient, &opts.fields);
    run_from_fields(luminance, gradient, fields, opts)
}

/// Runs the pipeline from computed fields (ridges onwards, on the CPU).
pub fn run_from_fields(
    luminance: Vec<f32>,
    gradient: Gradient,
    fields: Fields,
    opts: &ImageOptions,
) -> Stages {
    let (width, height) = (gradient.width, gradient.height);
    let ridges = ridge::find_ridges(&fields.likelihood, width, height, opts.ridge_low);
    run_from_ridges(
        luminance,
        gradient,
        fields,
        ridges,
        opts,
        BackendReport::default(),
    )
}

/// Runs the pipeline from computed ridges (linking onwards).
fn run_from_ridges(
    luminance: Vec<f32>,
    gradient: Gradient,
    fields: Fields,
    ridges: Ridges,
    opts: &ImageOptions,
    backend: BackendReport,
) -> Stages {
    let params = opts.link_params();
    let (clusters, paths) = match opts.linking {
        Linking::Contour => (Vec::new(), link::link(&ridges, &fields.likelihood, &params)),
        Linking::Paper => {
            let clusters =
                cluster::cluster_ridges(&ridges, &fields.likelihood, &opts.cluster_params());
            let paths = link::paper_paths(&clusters, &ridges);
            (clusters, paths)
        }
    };
    Stages {
        luminance,
        gradient,
        fields,
        ridges,
        clusters,
        paths,
        backend,
    }
}

/// Runs the pipeline with user guidance (§6): the gradient is bent around
/// `curves` (polylines in pixel coordinates) by eqs. (12)–(13), with kernel
/// radius `radius` in pixels, before the fields are computed. The
/// guidance field is built on the CPU; the gradient, eqs. (12)–(13) and the
/// fields run on `opts.backend`, the renormalisation and ridges on the CPU.
pub fn run_guided(
    planes: impl Into<Planes>,
    width: usize,
    height: usize,
    curves: &[Vec<kurbo::Point>],
    radius: f32,
    opts: &ImageOptions,
) -> Result<Stages> {
    let planes = planes.into();
    let luminance = planes.luminance.clone();
    let guide = guidance::field(curves, width, height, radius);
    let mut report = BackendReport::default();
    let gpu = backend::try_gpu(
        opts.backend,
        &planes,
        (width, height),
        &opts.fields,
        Some(&guide),
        None,
        &mut report,
    )?;
    let (gradient, mut fields) = match gpu {
        Some(out) => (out.gradient, out.fields),
        None => {
            let mut gradient = planes.gradient(width, height);
            guidance::apply(&mut gradient, &guide);
            let fields = fields::compute_fields(&gradient, &opts.fields);
            (gradient, fields)
        }
    };
    guidance::renormalise(&mut fields, &guide);
    let mut stages = run_from_fields(luminance, gradient, fields, opts);
    stages.backend = report;
    Ok(stages)
}

/// The strokes of a finished pipeline run, as a drawing with no source and
/// default provenance.
pub fn drawing_from_stages(stages: &Stages, opts: &ImageOptions) -> Drawing {
    let relative = relative::Relative::measure(&stages.ridges, &stages.fields);
    let strokes = stages
        .paths
        .iter()
        .filter_map(|p| {
            strokes::build_stroke(p, &stages.ridges, &stages.fields, &relative, &opts.strokes)
        })
        .collect();
    Drawing {
        width: stages.gradient.width as u32,
        height: stages.gradient.height as u32,
        strokes,
        source: SourceImage::None,
        provenance: Provenance {
            generator: format!("fewlines {}", env!("CARGO_PKG_VERSION")),
            input_kind: "image".into(),
            source: String::new(),
            parameters: {
                let mut p = opts.to_json();
                p["backend"] = stages.backend.used().into();
                p
            },
            seed: 0,
        },
    }
}

/// Draws a decoded image (no source embedded). A GPU failure falls back to
/// the CPU here even under [`Backend::Gpu`] (see [`run_stages`] for the error).
pub fn draw_image(image: &DynamicImage, opts: &ImageOptions) -> Drawing {
    let (w, h) = (image.width() as usize, image.height() as usize);
    let planes = Planes::of(image, opts.gradient);
    let stages = run_stages(planes.clone(), w, h, opts).unwrap_or_else(|_| {
        // Only the GPU can fail, and the CPU path cannot.
        let cpu = ImageOptions {
            backend: Backend::Cpu,
            ..*opts
        };
        let gradient = planes.gradient(w, h);
        run_from_gradient(planes.luminance, gradient, &cpu)
    });
    drawing_from_stages(&stages, opts)
}

/// Reads, checks and draws an image file, embedding it as the source.
pub fn draw_image_file(path: &Path, opts: &ImageOptions) -> Result<(Drawing, Stages)> {
    let loaded = load_image(path, &opts.limits)?;
    let (w, h) = (
        loaded.image.width() as usize,
        loaded.image.height() as usize,
    );
    let stages = run_stages(Planes::of(&loaded.image, opts.gradient), w, h, opts)?;
    let mut drawing = drawing_from_stages(&stages, opts);
    drawing.source = loaded.source;
    drawing.provenance.source = path.display().to_string();
    Ok((drawing, stages))
}
