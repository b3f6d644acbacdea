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
use fewlines::{Drawing, LineKind, Provenance, SourceImage, Stroke, StrokeAttributes};
use kurbo::{BezPath, Point};
use std::hint::black_box;
use std::path::Path;

/// A deterministic drawing of `n` wavy strokes of 4 cubic segments on 1024².
fn synthetic(n: usize) -> Drawing {
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let strokes = (0..n)
        .map(|_| {
            let mut p = Point::new(next() * 1024.0, next() * 1024.0);
            let mut curve = BezPath::new();
            curve.move_to(p);
            let mut dir = next() * std::f64::consts::TAU;
            for _ in 0..4 {
                dir += (next() - 0.5) * 1.2;
                let step = kurbo::Vec2::new(dir.cos(), dir.sin()) * (8.0 + 12.0 * next());
                let q = p + step;
                curve.curve_to(p + step / 3.0, q - step / 3.0, q);
                p = q;
            }
            Stroke {
                kind: LineKind::Image,
                points: vec![],
                profile: vec![0.6, 1.0, 0.8],
                curve,
                closed: false,
                width: 0.6 + 2.0 * next(),
                opacity: 0.3 + 0.7 * next(),
                visible: true,
                attributes: StrokeAttributes {
                    feature_scale: Some(next() as f32),
                    blurriness: Some(next() as f32),
                    curvature: None,
                    salience: None,
                    cut_ends: [false; 2],
                },
            }
        })
        .collect();
    Drawing {
        width: 1024,
        height: 1024,
        strokes,
        source: SourceImage::None,
        provenance: Provenance {
            generator: "bench".into(),
            input_kind: "image".into(),
            source: "synthetic".into(),
            parameters: serde_json::Value::Null,
            output: None,
            seed: 0,
            deleted: Vec::new(),
        },
        guides: Vec::new(),
    }
}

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
