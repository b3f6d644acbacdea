//! fewlines turns photographs and 3D meshes into line drawings people can use:
//! layered SVG that opens cleanly in vector editors, and a PNG preview.
//!
//! Both inputs become one [`Drawing`]: a list of [`Stroke`]s with smooth
//! centre curves, widths and opacities. Writers in [`render`] read only that.
//!
//! ```
//! use fewlines::pipeline::draw_image;
//! use fewlines::raster::ImageOptions;
//! use image::{GrayImage, Luma};
//!
//! // A dark disk on white: its outline becomes one closed stroke.
//! let img = GrayImage::from_fn(64, 64, |x, y| {
//!     let (dx, dy) = (x as f32 - 32.0, y as f32 - 32.0);
//!     Luma([if dx * dx + dy * dy < 400.0 { 0 } else { 255 }])
//! });
//! let drawing = draw_image(&image::DynamicImage::ImageLuma8(img), &ImageOptions::default());
//! assert_eq!(drawing.strokes.len(), 1);
//! let svg = fewlines::render::svg::to_string(&drawing);
//! assert!(svg.contains("inkscape:label=\"lines\""));
//! ```

pub mod curve;
pub mod drawing;
#[cfg(feature = "edit")]
pub mod edit;
pub mod error;
pub mod export;
#[doc(hidden)]
pub mod fuzzing;
#[cfg(feature = "gpu")]
pub mod gpu;
pub mod guide;
pub mod line_stats;
pub mod mesh;
pub mod parts;
pub mod percent;
pub mod pipeline;
pub mod raster;
pub mod render;
pub mod rounding;
pub mod style;
pub mod vocabulary;

pub use drawing::{Drawing, LineKind, Provenance, SourceImage, Stroke, StrokeAttributes};
pub use error::{Error, Result};
pub use parts::PartLayers;
