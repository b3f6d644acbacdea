#![allow(missing_docs)] // criterion_group! generates undocumented items
//! Styling and writing speed: 5,000 strokes to SVG and to PDF (goal ≤ 30 ms
//! each), the camera drawing to a 2048² textured PNG (goal ≤ 300 ms), and
//! pen planning. Also prints the pen-up ratio of the astronaut at 512² when
//! `../shared/data/images/astronaut.png` is there.
//!
//! `cargo bench --bench render`

use criterion::{criterion_group, criterion_main, Criterion};
use fewlines::pipeline::draw_image;
use fewlines::raster::ImageOptions;
use fewlines::render::{encode, Format, OutputOptions};
use fewlines::Drawing;
use std::hint::black_box;
use std::path::Path;

#[path = "common/synthetic.rs"]
mod synthetic;
use synthetic::synthetic;

fn photo(path: &Path, side: u32) -> Option<Drawing> {
    let img = image::open(path).ok()?;
    let img = img.resize_exact(side, side, image::imageops::FilterType::Triangle);
    Some(draw_image(&img, &ImageOptions::default()))
}

fn preset(name: &str) -> OutputOptions {
    OutputOptions::new(fewlines::style::preset(name).expect("preset"))
}

fn bench(c: &mut Criterion) {
    let d = synthetic(5000);
    for style in ["ink", "pastel", "technical"] {
        let o = preset(style);
        let (svg, _) = encode(&d, Format::Svg, &o).unwrap();
        let (pdf, _) = encode(&d, Format::Pdf, &o).unwrap();
        println!(
            "5000 strokes {style}: SVG {} kB, PDF {} kB",
            svg.len() / 1000,
            pdf.len() / 1000
        );
        c.bench_function(&format!("svg 5000 strokes {style}"), |b| {
            b.iter(|| encode(black_box(&d), Format::Svg, &o).unwrap())
        });
        c.bench_function(&format!("pdf 5000 strokes {style}"), |b| {
            b.iter(|| encode(black_box(&d), Format::Pdf, &o).unwrap())
        });
    }
    let camera = photo(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/images/camera.png"),
        512,
    )
    .expect("camera fixture");
    for style in ["ink", "pastel", "crayon"] {
        let mut o = preset(style);
        o.scale = Some(4.0);
        c.bench_function(&format!("png 2048² camera {style}"), |b| {
            b.iter(|| encode(black_box(&camera), Format::Png, &o).unwrap())
        });
    }
    let pen = preset("pen");
    c.bench_function("pen plan camera 512²", |b| {
        b.iter(|| encode(black_box(&camera), Format::Svg, &pen).unwrap())
    });
    let astronaut =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/images/astronaut.png");
    for (name, drawing) in [
        ("camera", Some(camera)),
        ("astronaut", photo(&astronaut, 512)),
    ] {
        if let Some(d) = drawing {
            let (_, report) = encode(&d, Format::Svg, &pen).unwrap();
            if let Some(s) = report.plot {
                println!(
                    "{name} 512²: {} strokes, {} paths, pen down {:.0} px, pen up {:.0} px, ratio {:.3}",
                    d.strokes.len(),
                    s.paths,
                    s.pen_down,
                    s.pen_up,
                    s.pen_up / s.pen_down
                );
            }
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
