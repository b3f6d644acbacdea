//! The image pipeline's stages as plain functions, each from the outputs of
//! the one before and the options it depends on: fields (guidance-aware) →
//! ridges → linking → strokes. [`crate::pipeline::ImagePipeline`] runs them
//! and keeps their outputs; the `*_key` functions name what each stage
//! depends on, so it re-runs a stage only when that changed.

use super::colour::Planes;
use super::fields::{self, FieldParams, Fields};
use super::gradient::Gradient;
use super::guidance::{self, GuidanceField};
pub use super::link::Linked;
use super::link::{self, LinkParams};
use super::options::ImageOptions;
use super::ridge::{self, Ridges};
use super::strokes::{self, StrokeParams};
use crate::Stroke;

/// The fields stage on the CPU: the gradient of `planes` (colour where they
/// hold CIELAB, else luminance; bent by `guide`, eqs. (12)–(13)), the fields
/// of §4.3 over it, and the guided renormalisation. (The GPU does all but
/// the renormalisation in one go; see [`renormalise`].)
pub fn cpu_fields(
    planes: &Planes,
    (width, height): (usize, usize),
    params: &FieldParams,
    guide: Option<&GuidanceField>,
) -> (Gradient, Fields) {
    let mut gradient = planes.gradient(width, height);
    if let Some(g) = guide {
        guidance::apply(&mut gradient, g);
    }
    let mut fields = fields::compute_fields(&gradient, params);
    renormalise(&mut fields, guide);
    (gradient, fields)
}

/// The guided renormalisation of the fields (§6), which always runs on the
/// CPU; nothing without guidance.
pub fn renormalise(fields: &mut Fields, guide: Option<&GuidanceField>) {
    if let Some(g) = guide {
        guidance::renormalise(fields, g);
    }
}

/// What the ridges stage depends on besides the fields: T_l.
pub fn ridges_key(opts: &ImageOptions) -> f32 {
    opts.ridge_low
}

/// The ridges stage: ridge pixels of the likelihood above T_l.
pub fn ridges(fields: &Fields, opts: &ImageOptions) -> Ridges {
    ridge::find_ridges(
        &fields.likelihood,
        fields.width,
        fields.height,
        opts.ridge_low,
    )
}

/// What the linking stage depends on besides the ridges and the fields.
pub type LinkKey = LinkParams;

/// The options the linking stage reads.
pub fn link_key(opts: &ImageOptions) -> LinkKey {
    opts.link_params()
}

/// The linking stage ([`super::link`]): contour chains kept by salience, or
/// the paper's clusters (§4.2.1) with one path each (§4.2.2). Salience
/// weighs each stroke by the side contrast of `planes` (CIELAB where they
/// hold it) around it ([`link::sides`]), except where `guided` (the
/// guidance weights) is positive.
pub fn link(
    ridges: &Ridges,
    fields: &Fields,
    planes: &Planes,
    guided: Option<&[f32]>,
    opts: &ImageOptions,
) -> Linked {
    let colour: Vec<&[f32]> = match &planes.lab {
        Some(lab) => lab.iter().map(Vec::as_slice).collect(),
        None => vec![planes.luminance.as_slice()],
    };
    let sides = link::sides::side_factors(ridges, &colour, opts.small_kernel, guided);
    link::link(ridges, &fields.likelihood, Some(&sides), &link_key(opts))
}

/// What stroke selection depends on besides the paths, ridges and fields.
pub fn strokes_key(opts: &ImageOptions) -> StrokeParams {
    opts.stroke_params()
}

/// The strokes stage: each path becomes a stroke with its width and
/// opacity (§5), or is left out (too short, too fine, too blurred).
pub fn strokes(
    linked: &Linked,
    ridges: &Ridges,
    fields: &Fields,
    opts: &ImageOptions,
) -> Vec<Stroke> {
    let params = strokes_key(opts);
    linked
        .paths
        .iter()
        .zip(&linked.salience)
        .filter_map(|(p, &s)| strokes::build_stroke(p, s, ridges, fields, &params))
        .collect()
}
