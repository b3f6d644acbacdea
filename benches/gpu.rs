#![allow(missing_docs)] // criterion_group! generates undocumented items

//! The per-pixel stage (gradient → fields → ridges) on both backends at
//! 512², 2048² and 4096², with the GPU's upload, dispatch and readback timed
//! apart and its one-time start-up (instance, adapter, device, shaders)
//! printed once. The picture is `fixtures/images/camera.png` resized.
//!
//! `cargo bench --bench gpu`; `FEWLINES_BENCH_SIDES=512,2048` picks sizes.
//! Without an adapter only the CPU runs. On lavapipe (a software adapter)
//! the GPU numbers say nothing about a real GPU.

use criterion::{criterion_group, criterion_main, Criterion};
use fewlines::gpu::{AdapterPolicy, Gpu};
use fewlines::raster::colour::Planes;
use fewlines::raster::fields::{compute_fields, FieldParams};
use fewlines::raster::gradient::sobel;
use fewlines::raster::ridge::find_ridges;
use fewlines::raster::{guidance, load};
use kurbo::Point;
use std::path::Path;
use std::time::{Duration, Instant};

fn picture(side: u32) -> Vec<f32> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/images/camera.png");
    let img = image::open(path).expect("fixtures/images/camera.png");
    let img = img.resize_exact(side, side, image::imageops::FilterType::Triangle);
    load::luminance(&img)
}

fn sides() -> Vec<u32> {
    std::env::var("FEWLINES_BENCH_SIDES")
        .ok()
        .map(|v| v.split(',').filter_map(|s| s.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![512, 2048, 4096])
}

fn benches(c: &mut Criterion) {
    let params = FieldParams::default();
    let started = Instant::now();
    let gpu = match Gpu::new(AdapterPolicy::Any) {
        Ok(g) => {
            println!(
                "GPU start-up (instance, adapter, device, shaders): {:.1} ms on {} ({:?})",
                started.elapsed().as_secs_f64() * 1e3,
                g.info().name,
                g.info().device_type
            );
            Some(g)
        }
        Err(e) => {
            println!("no GPU adapter ({e}); CPU only");
            None
        }
    };
    for side in sides() {
        let s = side as usize;
        let planes = Planes::from(picture(side));
        let lum = &planes.luminance;
        let mut group = c.benchmark_group(format!("fields-{side}"));
        group.sample_size(10);
        if side >= 2048 {
            group.warm_up_time(Duration::from_millis(500));
            group.measurement_time(Duration::from_secs(5));
        }
        group.bench_function("cpu", |b| {
            b.iter(|| {
                let g = sobel(lum, s, s);
                let f = compute_fields(&g, &params);
                find_ridges(&f.likelihood, s, s, 0.0)
            })
        });
        let Some(gpu) = &gpu else {
            group.finish();
            continue;
        };
        let frame = Instant::now();
        let mut f = match gpu.frame(s, s, &params) {
            Ok(f) => f,
            Err(e) => {
                println!("{side}²: {e}; GPU skipped");
                group.finish();
                continue;
            }
        };
        println!(
            "{side}²: allocating the frame's buffers: {:.1} ms",
            frame.elapsed().as_secs_f64() * 1e3
        );
        group.bench_function("gpu upload", |b| {
            b.iter(|| gpu.upload(&mut f, &planes, None, 0.0).unwrap())
        });
        gpu.upload(&mut f, &planes, None, 0.0).unwrap();
        if fewlines::gpu::is_software(gpu.info()) && side > 512 {
            // A software adapter needs seconds to minutes a dispatch here;
            // criterion's 11 runs at least would take most of an hour, so
            // one run is timed and printed instead.
            let t = Instant::now();
            gpu.dispatch(&f, true).unwrap();
            println!(
                "fields-{side}/gpu dispatch: one run {:.3} s (software adapter)",
                t.elapsed().as_secs_f64()
            );
        } else {
            group.bench_function("gpu dispatch", |b| {
                b.iter(|| gpu.dispatch(&f, true).unwrap())
            });
            group.bench_function("gpu total (warm)", |b| {
                b.iter(|| {
                    gpu.compute(&planes, s, s, &params, None, Some(0.0))
                        .unwrap()
                })
            });
        }
        group.bench_function("gpu readback", |b| b.iter(|| gpu.read(&f, true).unwrap()));
        if side == 512 {
            // A guided re-run with everything warm, as in `guide --watch`:
            // the guidance field on the CPU, then upload, passes, readback.
            let curves = vec![vec![Point::new(40.0, 60.5), Point::new(470.0, 400.0)]];
            group.bench_function("gpu guided re-run (warm)", |b| {
                b.iter(|| {
                    let g = guidance::field(&curves, s, s, params.large_kernel);
                    gpu.compute(&planes, s, s, &params, Some(&g), None).unwrap()
                })
            });
        }
        group.finish();
    }
}

criterion_group!(gpu_benches, benches);
criterion_main!(gpu_benches);
