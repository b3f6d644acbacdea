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
use super::link::{self, LinkParams, Linking};
use super::options::ImageOptions;
use super::ridge::{self, Ridges};
use super::strokes::{self, StrokeParams};
use crate::Stroke;
use rayon::prelude::*;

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

/// [`cpu_fields`], keeping the bands of the fields
/// ([`fields::compute_bands`]) and, given the gradient and bands of an
/// earlier run with the same `params`, recomputing only the bands that
/// read a row where the (guided) gradient changed: a new guide costs the
/// rows it reaches, with the same fields, bit for bit, as [`cpu_fields`].
pub fn cpu_fields_reusing(
    planes: &Planes,
    (width, height): (usize, usize),
    params: &FieldParams,
    guide: Option<&GuidanceField>,
    earlier: Option<(&Gradient, &[fields::Band])>,
) -> (Gradient, Fields, Vec<fields::Band>) {
    let mut gradient = planes.gradient(width, height);
    if let Some(g) = guide {
        guidance::apply(&mut gradient, g);
    }
    let redo = earlier.map(|(old, bands)| {
        let changed: Vec<bool> = (0..height)
            .map(|y| {
                let row = y * width..(y + 1) * width;
                let same_mag = gradient.mag[row.clone()]
                    .iter()
                    .zip(&old.mag[row.clone()])
                    .all(|(a, b)| a.to_bits() == b.to_bits());
                let same_dir = gradient.dir[row.clone()]
                    .iter()
                    .zip(&old.dir[row])
                    .all(|(a, b)| {
                        a[0].to_bits() == b[0].to_bits() && a[1].to_bits() == b[1].to_bits()
                    });
                !(same_mag && same_dir)
            })
            .collect();
        (
            bands,
            fields::bands_reading(&changed, height, params.large_kernel),
        )
    });
    let bands = fields::compute_bands(&gradient, params, redo.as_ref().map(|(b, r)| (*b, &r[..])));
    let mut out = fields::assemble(&bands, width, height);
    renormalise(&mut out, guide);
    (gradient, out, bands)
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

/// The options the linking stage reads. Under contour linking T_h only
/// cuts the traced chains by salience ([`cut`]), so it is left out: moving
/// T_h re-runs the cut, not the tracing.
pub fn link_key(opts: &ImageOptions) -> LinkKey {
    let mut key = opts.link_params();
    if key.linking == Linking::Contour {
        key.high = f32::NEG_INFINITY;
    }
    key
}

/// The linking stage ([`super::link`]): every contour chain with its
/// salience (cut by T_h in [`cut`]), or the paper's clusters (§4.2.1) with
/// one path each (§4.2.2). Salience weighs each stroke by the side contrast
/// of `planes` (CIELAB where they hold it) around it ([`link::sides`]),
/// except where `guided` (the guidance weights) is positive.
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
    let sides = || {
        let factors = link::sides::side_factors(ridges, &colour, opts.small_kernel, guided);
        Some(std::borrow::Cow::Owned(factors))
    };
    link::link_with(ridges, &fields.likelihood, sides, &link_key(opts))
}

/// The salience cut of contour linking: the paths of `linked` with
/// S ≥ T_h, in order (what [`link::link`] keeps at that T_h). `None` under
/// paper linking, whose T_h is part of the linking itself.
pub fn cut(linked: &Linked, opts: &ImageOptions) -> Option<Linked> {
    if opts.linking != Linking::Contour {
        return None;
    }
    let high = opts.ridge_high;
    let (paths, salience) = linked
        .paths
        .iter()
        .zip(&linked.salience)
        .filter(|(_, s)| **s >= high)
        .map(|(p, s)| (p.clone(), *s))
        .unzip();
    Some(Linked {
        clusters: Vec::new(),
        paths,
        salience,
    })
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
    let mut made: Vec<Stroke> = linked
        .paths
        .par_iter()
        .zip(&linked.salience)
        .filter_map(|(p, &s)| strokes::build_stroke(p, s, ridges, fields, &params))
        .collect();
    crate::curve::junction::close_stroke_junctions(&mut made);
    made
}
