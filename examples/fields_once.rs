//! Computes the fields of one image once (for instruction-count profiling
//! with callgrind): `cargo run --release --example fields_once -- IMAGE`.

use fewlines::raster::{fields, gradient, load};

fn main() {
    let path = std::env::args().nth(1).expect("usage: fields_once IMAGE");
    let img = image::open(path).expect("image");
    let (w, h) = (img.width() as usize, img.height() as usize);
    let grad = gradient::sobel(&load::luminance(&img), w, h);
    let f = fields::compute_fields(&grad, &fields::FieldParams::default());
    println!(
        "max L {}",
        f.likelihood.iter().copied().fold(0.0f32, f32::max)
    );
}
