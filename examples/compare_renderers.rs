//! Renders the camera fixture's drawing in every preset as SVG with resvg,
//! headless Chromium and Inkscape (where installed) and prints the mean
//! difference of each from resvg's rendering, per channel on 0..255. The
//! PNGs are left in the output folder for looking at.
//!
//! `cargo run --release --example compare_renderers -- OUT_DIR`

use fewlines::pipeline::draw_image;
use fewlines::raster::ImageOptions;
use fewlines::render::{encode, Format, OutputOptions};
use std::path::Path;
use std::process::Command;

fn mean_difference(a: &image::RgbImage, b: &image::RgbImage) -> Option<f64> {
    if a.dimensions() != b.dimensions() {
        return None;
    }
    let sum: u64 = a
        .as_raw()
        .iter()
        .zip(b.as_raw())
        .map(|(&x, &y)| u64::from(x.abs_diff(y)))
        .sum();
    Some(sum as f64 / a.as_raw().len() as f64)
}

fn load(path: &Path) -> Option<image::RgbImage> {
    let img = image::open(path).ok()?.to_rgba8();
    // Flatten on white: Chromium and Inkscape may leave the page transparent.
    Some(image::RgbImage::from_fn(
        img.width(),
        img.height(),
        |x, y| {
            let p = img.get_pixel(x, y);
            let a = f32::from(p[3]) / 255.0;
            image::Rgb([0, 1, 2].map(|c| (f32::from(p[c]) * a + 255.0 * (1.0 - a)).round() as u8))
        },
    ))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "compare".into());
    let out = Path::new(&out);
    std::fs::create_dir_all(out)?;
    let camera = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/images/camera.png");
    let img = image::open(camera)?.resize_exact(384, 384, image::imageops::FilterType::Triangle);
    let drawing = draw_image(&img, &ImageOptions::default());
    for name in fewlines::style::presets::names() {
        let o = OutputOptions::new(fewlines::style::preset(name)?);
        let svg = String::from_utf8(encode(&drawing, Format::Svg, &o)?.0)?;
        let svg_path = out.join(format!("{name}.svg"));
        std::fs::write(&svg_path, &svg)?;
        let resvg_path = out.join(format!("{name}-resvg.png"));
        std::fs::write(&resvg_path, fewlines::render::png::render_svg(&svg, 1.0)?)?;
        let reference = load(&resvg_path).ok_or("resvg output")?;
        let chromium_path = out.join(format!("{name}-chromium.png"));
        let chromium = Command::new("chromium")
            .args([
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--hide-scrollbars",
                "--force-device-scale-factor=1",
                &format!("--window-size={},{}", drawing.width, drawing.height),
                &format!("--screenshot={}", chromium_path.display()),
            ])
            .arg(&svg_path)
            .output();
        let inkscape_path = out.join(format!("{name}-inkscape.png"));
        let inkscape = Command::new("inkscape")
            .args([
                "--export-type=png",
                "--export-background=white",
                "--export-background-opacity=1",
                &format!("--export-filename={}", inkscape_path.display()),
            ])
            .arg(&svg_path)
            .output();
        let report = |ran: std::io::Result<std::process::Output>, path: &Path| match ran {
            Ok(o) if o.status.success() => load(path)
                .and_then(|i| mean_difference(&reference, &i))
                .map_or("size differs".to_string(), |d| format!("{d:.2}")),
            _ => "not run".to_string(),
        };
        println!(
            "{name:<10} chromium {:>12}  inkscape {:>12}",
            report(chromium, &chromium_path),
            report(inkscape, &inkscape_path)
        );
    }
    Ok(())
}
