//! The image pipeline's stages as plain functions, each from the outputs of
//! the one before and the options it depends on: fields (guidance-aware) →
//! ridges → linking → strokes. [`crate::pipeline::ImagePipeline`] runs them
//! and keeps their outputs; the `*_key` functions name what each stage
//! depends on, so it re-runs a stage only when that changed.

use super::cluster::{self, Cluster, ClusterParams};
use super::extract::{self, PixelPath, Scratch};
use super::fields::{self, FieldParams, Fields};
use super::gradient::{self, Gradient};
use super::guidance::{self, GuidanceField};
use super::options::ImageOptions;
use super::ridge::{self, Ridges};
use super::strokes::{self, StrokeParams};
use crate::Stroke;
use rayon::prelude::*;

/// The fields stage on the CPU: the gradient of `luminance` (bent by
/// `guide`, eqs. (12)–(13)), the fields of §4.3 over it, and the guided
/// renormalisation. (The GPU does all but the renormalisation in one go;
/// see [`renormalise`].)
pub fn cpu_fields(
    luminance: &[f32],
    (width, height): (usize, usize),
    params: &FieldParams,
    guide: Option<&GuidanceField>,
) -> (Gradient, Fields) {
    let mut gradient = gradient::sobel(luminance, width, height);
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
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkKey {
    /// Clustering thresholds and gap bridging.
    pub clusters: ClusterParams,
    /// Whether leftovers become strokes.
    pub branches: bool,
    /// The length a leftover needs, in pixels.
    pub min_pixels: usize,
}

/// The options the linking stage reads.
pub fn link_key(opts: &ImageOptions) -> LinkKey {
    LinkKey {
        clusters: opts.cluster_params(),
        branches: !opts.no_branches,
        min_pixels: opts.min_length.ceil() as usize,
    }
}

/// What linking produced: the pixel paths strokes are made from, and the
/// clusters they came from (for `--debug-dir`).
#[derive(Clone, Debug, Default)]
pub struct Linked {
    /// Ridge pixel clusters (§4.2.1).
    pub clusters: Vec<Cluster>,
    /// Ordered pixel paths (§4.2.2), one per future stroke.
    pub paths: Vec<PixelPath>,
}

/// The linking stage: ridge pixels into clusters (§4.2.1), and each
/// cluster into pixel paths (§4.2.2).
pub fn link(ridges: &Ridges, fields: &Fields, opts: &ImageOptions) -> Linked {
    let key = link_key(opts);
    let clusters = cluster::cluster_ridges(ridges, &fields.likelihood, &key.clusters);
    let branches = key.branches.then_some(extract::Branches {
        likelihood: &fields.likelihood,
        seed: opts.ridge_high,
        min_pixels: key.min_pixels,
    });
    // Clusters are independent: extract them in parallel, a few chunks a
    // thread, each with its own image-sized scratch buffers. Each cluster's
    // strokes depend only on the cluster, so the order and the bytes are the
    // same for any number of threads.
    let chunk = clusters
        .len()
        .div_ceil(2 * rayon::current_num_threads())
        .max(1);
    let pixels = ridges.width * ridges.height;
    let paths = clusters
        .par_chunks(chunk)
        .map(|group| {
            let mut scratch = Scratch::new(pixels);
            group
                .iter()
                .flat_map(|c| extract::extract_strokes(c, ridges, branches, &mut scratch))
                .collect::<Vec<_>>()
        })
        .collect::<Vec<_>>()
        .into_iter()
        .flatten()
        .collect();
    Linked { clusters, paths }
}

/// What stroke selection depends on besides the paths, ridges and fields.
pub fn strokes_key(opts: &ImageOptions) -> StrokeParams {
    opts.stroke_params()
}

/// The strokes stage: each path becomes a stroke with its width and
/// opacity (§5), or is left out (too short, too fine, too blurred).
pub fn strokes(
    paths: &[PixelPath],
    ridges: &Ridges,
    fields: &Fields,
    opts: &ImageOptions,
) -> Vec<Stroke> {
    let params = strokes_key(opts);
    paths
        .iter()
        .filter_map(|p| strokes::build_stroke(p, ridges, fields, &params))
        .collect()
}
