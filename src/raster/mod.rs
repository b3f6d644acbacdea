//! Image paper ("User-Guidable Abstract Line Drawing of 2D Images"): a
//! photograph becomes strokes along the ridges of a likelihood function.
//!
//! Data flows one way: luminance or [`colour`] → [`gradient`] → [`fields`]
//! (line fits, likelihood, blurriness, feature scale; bent by [`guidance`])
//! → [`ridge`] → [`link`] (contour tracing, or the paper's [`cluster`] and
//! [`extract`]) → [`strokes`]. The
//! stages are the functions of [`stages`]; [`crate::pipeline`] runs them.

pub mod bit_plane;
pub mod box_means;
pub mod cluster;
pub mod colour;
pub mod cost;
pub mod debug;
pub mod eight_bit;
pub mod extract;
pub mod fields;
pub mod fit;
pub mod fit_block;
pub mod gradient;
pub mod guidance;
pub mod likelihood;
pub mod link;
pub mod load;
pub mod options;
pub mod ridge;
pub mod simd;
pub mod stages;
pub mod strokes;

pub use load::{load_image, ImageLimits};
pub use options::ImageOptions;

/// Every intermediate result of one run, borrowed from the pipeline that
/// holds them, for `--debug-dir` and tests.
#[derive(Clone, Copy)]
pub struct Stages<'a> {
    /// Luminance in [0, 1].
    pub luminance: &'a [f32],
    /// Gradient directions and magnitudes.
    pub gradient: &'a gradient::Gradient,
    /// Likelihood, blurriness, feature scale and fitting errors.
    pub fields: &'a fields::Fields,
    /// Ridge pixels of the likelihood.
    pub ridges: &'a ridge::Ridges,
    /// Ridge pixel clusters (`--linking paper` only).
    pub clusters: &'a [cluster::Cluster],
    /// The pixel paths extracted from the clusters.
    pub paths: &'a [extract::PixelPath],
}
