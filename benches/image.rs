#![allow(missing_docs)] // criterion_group! generates undocumented items

//! Image pipeline benches: the gradient (luminance, and the default colour
//! one from its CIELAB planes), the fields (gradient → L, f, b), linking and
//! the whole drawing, on the shared photographs (skipped if they are absent).

use criterion::{criterion_group, criterion_main, Criterion};
use fewlines::pipeline::{backend::Backend, ImagePipeline};
use fewlines::raster::colour::{GradientKind, Planes};
use fewlines::raster::{fields, gradient, link, load, ImageOptions};
use std::path::Path;

fn photo(name: &str, side: u32) -> Option<image::DynamicImage> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/data/images")
        .join(name);
    let img = image::open(path).ok()?;
    let img = img.resize_exact(side, side, image::imageops::FilterType::Triangle);
    Some(img)
}

fn benches(c: &mut Criterion) {
    let opts = ImageOptions::default();
    for side in [512u32, 2048] {
        let Some(img) = photo("astronaut.png", side) else {
            eprintln!("../shared/data/images/astronaut.png is absent; skipping");
            return;
        };
        let lum = load::luminance(&img);
        let s = side as usize;
        let mut group = c.benchmark_group(format!("astronaut-{side}"));
        group.sample_size(10);
        group.bench_function("gradient", |b| b.iter(|| gradient::sobel(&lum, s, s)));
        // The default gradient: CIELAB planes, then their structure tensor.
        group.bench_function("colour planes", |b| {
            b.iter(|| Planes::of(&img, GradientKind::Colour))
        });
        let planes = Planes::of(&img, GradientKind::Colour);
        group.bench_function("colour gradient", |b| b.iter(|| planes.gradient(s, s)));
        let grad = gradient::sobel(&lum, s, s);
        group.bench_function("fields", |b| {
            b.iter(|| fields::compute_fields(&grad, &opts.field_params()))
        });
        group.bench_function("gradient+fields", |b| {
            b.iter(|| fields::compute_fields(&gradient::sobel(&lum, s, s), &opts.field_params()))
        });
        // Linking alone, on the ridges of a real run: its cost per ridge
        // pixel should stay flat from 512² to 2048² (linear growth).
        let mut staged = ImagePipeline::new(&img, Backend::Cpu);
        staged.set_options(opts.clone());
        staged.run().unwrap();
        let stages = staged.stages().unwrap();
        let ridge_pixels = stages.ridges.is_ridge.iter().filter(|&&r| r).count();
        eprintln!("astronaut-{side}: {ridge_pixels} ridge pixels");
        group.bench_function("linking", |b| {
            b.iter(|| {
                link::link(
                    stages.ridges,
                    &stages.fields.likelihood,
                    None,
                    &opts.link_params(),
                )
            })
        });
        group.bench_function("strokes", |b| {
            b.iter(|| {
                let mut p = ImagePipeline::new(&img, Backend::Cpu);
                p.set_options(opts.clone());
                p.drawing().unwrap()
            })
        });
        group.finish();
    }
}

criterion_group!(image_benches, benches);
criterion_main!(image_benches);
