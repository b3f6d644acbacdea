//! `--debug-dir`: the pipeline's fields as PNG images, so a user can see the
//! paper's Figs. 2–4 for their own picture.

use super::Stages;
use crate::{render::write_atomic, Error, Result};
use image::{GrayImage, ImageFormat, Luma, Rgb, RgbImage};
use std::io::Cursor;
use std::path::Path;

/// Writes gradient magnitude, both fitting errors, likelihood, blurriness,
/// feature scale, ridge pixels and coloured clusters into `dir`, one PNG
/// each, named by what they show.
pub fn write_debug_images(stages: &Stages, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Write {
        path: dir.to_path_buf(),
        source,
    })?;
    let (w, h) = (stages.gradient.width as u32, stages.gradient.height as u32);
    let f = &stages.fields;
    let scaled = |v: &[f32]| {
        let max = v.iter().copied().fold(0.0f32, f32::max);
        let k = if max > 0.0 { 1.0 / max } else { 0.0 };
        v.iter().map(|x| x * k).collect::<Vec<f32>>()
    };
    let gray: [(&str, Vec<f32>); 6] = [
        ("gradient", stages.gradient.mag.clone()),
        ("error-small", scaled(&f.error_small)),
        ("error-large", scaled(&f.error_large)),
        ("likelihood", f.likelihood.clone()),
        ("blurriness", f.blurriness.clone()),
        ("feature-scale", f.feature_scale.clone()),
    ];
    for (name, values) in gray {
        let img = GrayImage::from_fn(w, h, |x, y| {
            let v = values[(y * w + x) as usize];
            Luma([(v.clamp(0.0, 1.0) * 255.0).round() as u8])
        });
        save(dir, name, &image::DynamicImage::ImageLuma8(img))?;
    }
    let ridge = GrayImage::from_fn(w, h, |x, y| {
        let i = (y * w + x) as usize;
        Luma([if stages.ridges.is_ridge[i] { 0 } else { 255 }])
    });
    save(dir, "ridges", &image::DynamicImage::ImageLuma8(ridge))?;
    let mut clusters = RgbImage::from_pixel(w, h, Rgb([255, 255, 255]));
    for (k, c) in stages.clusters.iter().enumerate() {
        let colour = palette(k);
        for &i in c {
            clusters.put_pixel(i as u32 % w, i as u32 / w, colour);
        }
    }
    save(dir, "clusters", &image::DynamicImage::ImageRgb8(clusters))
}

/// A distinct, saturated colour for cluster `k` (golden-angle hues).
fn palette(k: usize) -> Rgb<u8> {
    let hue = (k as f32 * 137.508) % 360.0;
    let x = 1.0 - ((hue / 60.0) % 2.0 - 1.0).abs();
    let (r, g, b) = match (hue / 60.0) as u32 {
        0 => (1.0, x, 0.0),
        1 => (x, 1.0, 0.0),
        2 => (0.0, 1.0, x),
        3 => (0.0, x, 1.0),
        4 => (x, 0.0, 1.0),
        _ => (1.0, 0.0, x),
    };
    let c = |v: f32| (v * 200.0) as u8;
    Rgb([c(r), c(g), c(b)])
}

fn save(dir: &Path, name: &str, img: &image::DynamicImage) -> Result<()> {
    let path = dir.join(format!("{name}.png"));
    let mut bytes = Vec::new();
    img.write_to(&mut Cursor::new(&mut bytes), ImageFormat::Png)
        .map_err(|e| Error::Internal(format!("encoding {}: {e}", path.display())))?;
    write_atomic(&path, &bytes)
}
