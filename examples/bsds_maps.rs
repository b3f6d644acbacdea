//! Boundary maps for tuning linking quickly: each image is drawn once with
//! T_h = 0 and the strokes with salience ≥ T are rasterised 1 px wide for
//! each T of the bsds-sweep protocol, as `ID_tKK.png` in OUT
//! (`tools/bsds_eval.py eval --pred OUT` scores them). The real score is
//! `tools/quality.sh`, which goes through the CLI and its SVG.
//!
//! `cargo run --release --example bsds_maps -- OUT IMAGE...`

use fewlines::pipeline::{backend::Backend, ImagePipeline};
use fewlines::raster::colour::GradientKind;
use fewlines::raster::ImageOptions;
use image::{GrayImage, Luma};
use kurbo::PathEl;
use rayon::prelude::*;
use std::path::{Path, PathBuf};

const THRESHOLDS: [f32; 8] = [0.04, 0.06, 0.08, 0.10, 0.13, 0.17, 0.22, 0.30];

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (out, images) = args.split_first().expect("usage: bsds_maps OUT IMAGE...");
    let out = PathBuf::from(out);
    std::fs::create_dir_all(&out).expect("output directory");
    images.par_iter().for_each(|img| draw(Path::new(img), &out));
}

fn draw(path: &Path, out: &Path) {
    let img = image::open(path).expect("image");
    let (w, h) = (img.width() as usize, img.height() as usize);
    let mut opts = ImageOptions {
        ridge_high: 0.0,
        ..ImageOptions::default()
    };
    // Experiment knobs: FL_KEEP=1 keeps strokes below f_l, FL_FOCUS=1 keeps
    // blurred ones, FL_LUMINANCE=1 takes the paper's gradient.
    if std::env::var_os("FL_KEEP").is_some() {
        opts.keep_details = true;
    }
    if std::env::var_os("FL_FOCUS").is_some() {
        opts.focus.1 = 2.0;
    }
    if let Some(bh) = std::env::var("FL_BH").ok().and_then(|v| v.parse().ok()) {
        opts.focus.1 = bh;
    }
    if std::env::var_os("FL_LUMINANCE").is_some() {
        opts.gradient = GradientKind::Luminance;
    }
    let mut pipeline = ImagePipeline::new(&img, Backend::Cpu);
    pipeline.set_options(opts);
    let drawing = pipeline.drawing().expect("cpu run");
    let stages = pipeline.stages().expect("ran");
    let id = path.file_stem().unwrap().to_string_lossy().to_string();
    for (k, &t) in THRESHOLDS.iter().enumerate() {
        let mut map = GrayImage::new(w as u32, h as u32);
        if std::env::var_os("FL_RIDGES").is_some() {
            for i in 0..w * h {
                if stages.ridges.is_ridge[i] && stages.fields.likelihood[i] >= t {
                    map.put_pixel((i % w) as u32, (i / w) as u32, Luma([255]));
                }
            }
            map.save(out.join(format!("{id}_t{k:02}.png")))
                .expect("write");
            continue;
        }
        for s in drawing
            .strokes
            .iter()
            .filter(|s| s.attributes.salience.unwrap_or(0.0) >= t)
        {
            let mut last = None;
            let mut first = None;
            kurbo::flatten(&s.curve, 0.2, |el| match el {
                PathEl::MoveTo(p) => {
                    last = Some(p);
                    first = Some(p);
                }
                PathEl::LineTo(p) => {
                    if let Some(a) = last {
                        line(&mut map, a, p);
                    }
                    last = Some(p);
                }
                PathEl::ClosePath => {
                    if let (Some(a), Some(b)) = (last, first) {
                        line(&mut map, a, b);
                    }
                }
                _ => {}
            });
        }
        map.save(out.join(format!("{id}_t{k:02}.png")))
            .expect("write");
    }
}

fn line(map: &mut GrayImage, a: kurbo::Point, b: kurbo::Point) {
    let steps = ((b.x - a.x).abs().max((b.y - a.y).abs()) * 2.0)
        .ceil()
        .max(1.0) as usize;
    for k in 0..=steps {
        let t = k as f64 / steps as f64;
        let (x, y) = (a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t);
        if x >= 0.0 && y >= 0.0 && (x as u32) < map.width() && (y as u32) < map.height() {
            map.put_pixel(x as u32, y as u32, Luma([255]));
        }
    }
}
