//! Where the PNG preview and the SVG (rendered by resvg) differ, preset by
//! preset: the mean difference of the full PNG from the SVG render, and
//! from PNGs with the stroke texture or the paper grain turned off.
//! `cargo run --release --example texture_budget`

use fewlines::pipeline::draw_image;
use fewlines::raster::ImageOptions;
use fewlines::render::{encode, Format, OutputOptions};

fn rgb(png: &[u8]) -> image::RgbImage {
    image::load_from_memory(png).unwrap().to_rgb8()
}

fn diff(a: &image::RgbImage, b: &image::RgbImage) -> f64 {
    let s: u64 = a
        .as_raw()
        .iter()
        .zip(b.as_raw())
        .map(|(&x, &y)| u64::from(x.abs_diff(y)))
        .sum();
    s as f64 / a.as_raw().len() as f64
}

fn main() {
    let img = image::open("fixtures/images/camera.png").unwrap();
    let img = img.resize_exact(256, 256, image::imageops::FilterType::Triangle);
    let d = draw_image(&img, &ImageOptions::default());
    for name in fewlines::style::presets::names() {
        let style = fewlines::style::preset(name).unwrap();
        let png = |s: &fewlines::style::Style| {
            rgb(&encode(&d, Format::Png, &OutputOptions::new(s.clone()))
                .unwrap()
                .0)
        };
        let full = png(&style);
        let svg = String::from_utf8(
            encode(&d, Format::Svg, &OutputOptions::new(style.clone()))
                .unwrap()
                .0,
        )
        .unwrap();
        let svg_img = rgb(&fewlines::render::png::render_svg(&svg, 1.0).unwrap());
        let mut no_tex = style.clone();
        no_tex.spec.texture.stroke_strength = 0.0;
        let mut no_grain = style.clone();
        no_grain.spec.texture.grain_strength = 0.0;
        let mut plain = no_tex.clone();
        plain.spec.texture.grain_strength = 0.0;
        println!(
            "{name:<10} png-svg {:.2}  png-notex {:.2}  png-nograin {:.2}  plain-svg {:.2}",
            diff(&full, &svg_img),
            diff(&full, &png(&no_tex)),
            diff(&full, &png(&no_grain)),
            diff(&png(&plain), &svg_img),
        );
    }
}
