//! Centre curves: Catmull-Rom splines through sampled stroke points (image
//! paper §5.1), uniform B-splines of order m (mesh paper §3.4), and the point
//! sampling of eq. (11).

pub mod bspline;
pub mod catmull_rom;
mod fit_cubic;
pub mod junction;
pub mod refit;
pub mod sampling;
mod segment;

pub use bspline::uniform_bspline;
pub use catmull_rom::catmull_rom;
pub use junction::close_junctions;
pub use refit::refit;
