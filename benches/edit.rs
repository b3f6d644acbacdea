#![allow(missing_docs)] // criterion_group! generates undocumented items

//! The editor's answer times (issue 11), measured on the server side: a
//! change as the page sends it (JSON) → the answer it gets (JSON holding
//! the new SVG), through `Session::change`, which is all the server does
//! for a request besides the socket. Photographs at 512² (the fixture
//! camera.png, and the shared astronaut resized when present); orbiting
//! the 69k-triangle Stanford bunny at the default 1024² canvas (the npm
//! bunny of `fixtures/` stands in when the shared one is absent).

use criterion::{criterion_group, criterion_main, Criterion};
use fewlines::edit::Session;
use serde_json::json;
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The 512² photographs to time: camera.png, and astronaut.png resized
/// into the target folder when the shared data is there.
fn photos() -> Vec<PathBuf> {
    let mut out = vec![root().join("fixtures/images/camera.png")];
    let shared = root().join("../shared/data/images/astronaut.png");
    if let Ok(img) = image::open(&shared) {
        let small = img.resize_exact(512, 512, image::imageops::FilterType::Triangle);
        let path = std::env::temp_dir().join("fewlines-bench-astronaut-512.png");
        if small.save(&path).is_ok() {
            out.push(path);
        }
    }
    out
}

fn change(options: &serde_json::Value, guides: Option<serde_json::Value>) -> Vec<u8> {
    let mut body = json!({"options": options, "output": {"style": "ink"}});
    if let Some(g) = guides {
        body["guides"] = g;
    }
    body.to_string().into_bytes()
}

/// One request: the change applied and the answer serialised.
fn answer(session: &mut Session, body: &[u8]) -> usize {
    session.change(body).expect("a change").to_bytes().len()
}

fn image_benches(c: &mut Criterion) {
    for photo in photos() {
        let name = photo.file_stem().unwrap().to_string_lossy().into_owned();
        let mut session = Session::open(&photo).expect("open the photograph");
        let options = session.state().unwrap()["options"].clone();
        let mut group = c.benchmark_group(format!("edit/{name}"));
        group.sample_size(20);
        let mut k = 0;
        // Each slider between two values in turn: f_l and b_l re-run
        // stroke selection only, T_h the salience cut and selection.
        let sliders = [
            (
                "detail-slider",
                "detail",
                [json!([0.40, 0.7]), json!([0.45, 0.7])],
            ),
            (
                "focus-slider",
                "focus",
                [json!([0.2, 0.6]), json!([0.25, 0.6])],
            ),
            (
                "ridge-high-slider",
                "ridge-high",
                [json!(0.10), json!(0.12)],
            ),
        ];
        for (bench, key, values) in sliders {
            let bodies: Vec<Vec<u8>> = values
                .iter()
                .map(|v| {
                    let mut o = options.clone();
                    o[key] = v.clone();
                    change(&o, None)
                })
                .collect();
            group.bench_function(bench, |b| {
                b.iter(|| {
                    k += 1;
                    answer(&mut session, &bodies[k % 2])
                })
            });
        }
        // A new guide stroke each time (two guide lists in turn): every
        // stage runs, the fields under guidance first.
        let strokes: Vec<Vec<u8>> = [0.0, 9.0]
            .iter()
            .map(|dy| {
                let curve: Vec<[f64; 2]> = (0..40)
                    .map(|i| [100.0 + 7.0 * i as f64, 150.0 + dy + 4.0 * i as f64])
                    .collect();
                change(&options, Some(json!([curve])))
            })
            .collect();
        group.bench_function("guide-stroke", |b| {
            b.iter(|| {
                k += 1;
                answer(&mut session, &strokes[k % 2])
            })
        });
        group.finish();
    }
}

fn mesh_benches(c: &mut Criterion) {
    let shared = root().join("../shared/data/meshes/stanford-bunny.obj");
    let bunny = if shared.exists() {
        shared
    } else {
        root().join("fixtures/meshes/bunny-npm.obj")
    };
    let mut session = Session::open(&bunny).expect("open the bunny");
    let options = session.state().unwrap()["options"].clone();
    let views: Vec<Vec<u8>> = (0..8)
        .map(|k| {
            let mut o = options.clone();
            o["view"] = json!([30.0 + 2.0 * k as f64, 20.0]);
            change(&o, None)
        })
        .collect();
    let mut group = c.benchmark_group("edit/bunny");
    group.sample_size(20);
    let mut k = 0;
    group.bench_function("orbit-step", |b| {
        b.iter(|| {
            k += 1;
            answer(&mut session, &views[k % views.len()])
        })
    });
    group.finish();
}

criterion_group!(edit_benches, image_benches, mesh_benches);
criterion_main!(edit_benches);
