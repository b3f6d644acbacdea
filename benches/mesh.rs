#![allow(missing_docs)] // criterion_group! generates undocumented items

//! Mesh pipeline benches (issue 3): the 69k-triangle Stanford bunny at
//! 1024² with all five feature types, and the same bunny subdivided twice
//! (1.1M triangles) to show that cost grows linearly.
//!
//! The bunny is read from `../shared/data/meshes/` (it may not be committed);
//! without it the public-domain npm bunny of `fixtures/` stands in. The
//! subdivided mesh is also written to `target/bunny-1m.obj` for whole-process
//! timings (`hyperfine`, `/usr/bin/time -v`), see docs/mesh.md.

#[path = "../tests/common/mesh_writers.rs"]
mod writers;

use criterion::{criterion_group, criterion_main, Criterion};
use fewlines::mesh::{draw_mesh, draw_trimesh, load, LoadReport, MeshOptions, TriMesh};
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};

fn bunny() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let shared = root.join("../shared/data/meshes/stanford-bunny.obj");
    if shared.exists() {
        shared
    } else {
        root.join("fixtures/meshes/bunny-npm.obj")
    }
}

/// One 1→4 midpoint subdivision.
fn subdivide(m: &TriMesh) -> TriMesh {
    let mut positions = m.positions.clone();
    let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
    let mut triangles = Vec::with_capacity(m.triangles.len() * 4);
    for t in &m.triangles {
        let mut e = [0u32; 3];
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            e[k] = *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let (p, q) = (m.positions[a as usize], m.positions[b as usize]);
                positions.push([0, 1, 2].map(|i| 0.5 * (p[i] + q[i])));
                positions.len() as u32 - 1
            });
        }
        triangles.push([t[0], e[0], e[2]]);
        triangles.push([t[1], e[1], e[0]]);
        triangles.push([t[2], e[2], e[1]]);
        triangles.push(e);
    }
    TriMesh {
        positions,
        triangles,
        parts: Vec::new(),
    }
}

fn write_obj(m: &TriMesh, path: &Path) {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    for p in &m.positions {
        writeln!(f, "v {} {} {}", p[0], p[1], p[2]).unwrap();
    }
    for t in &m.triangles {
        writeln!(f, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1).unwrap();
    }
}

fn benches(c: &mut Criterion) {
    let path = bunny();
    let opts = MeshOptions::default();
    let (mesh, _) = load::load_obj_file(&path).unwrap();
    let mut g = c.benchmark_group("mesh");
    g.sample_size(20);
    g.bench_function("bunny/load", |b| {
        b.iter(|| load::load_obj_file(&path).unwrap())
    });
    // The same bunny in every input format (issue 16), written once into
    // target/bunny-formats/ with the test suite's writers.
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bunny-formats");
    std::fs::create_dir_all(&dir).unwrap();
    let m = writers::Mesh {
        positions: mesh.positions.clone(),
        triangles: mesh.triangles.clone(),
    };
    let (n, nv) = (m.triangles.len(), m.positions.len());
    let formats: Vec<(&str, Vec<u8>)> = vec![
        ("obj", writers::obj(&[("bunny", &m)]).into_bytes()),
        ("stl-binary", writers::stl_binary(&m)),
        (
            "stl-ascii",
            writers::stl_ascii(&[("bunny", &m)]).into_bytes(),
        ),
        ("ply-ascii", writers::ply(&m, writers::Ply::Ascii, nv, n)),
        ("ply-le", writers::ply(&m, writers::Ply::Little, nv, n)),
        ("ply-be", writers::ply(&m, writers::Ply::Big, nv, n)),
        ("glb", writers::glb(&[("bunny", &m)])),
    ];
    for (name, bytes) in &formats {
        let file = dir.join(format!("bunny.{name}"));
        std::fs::write(&file, bytes).unwrap();
        g.bench_function(format!("bunny/load-{name}"), |b| {
            b.iter(|| fewlines::mesh::input::load_file(&file, false).unwrap())
        });
    }
    g.bench_function("bunny/pipeline", |b| {
        b.iter(|| draw_trimesh(&mesh, LoadReport::default(), "bunny", &opts).unwrap())
    });
    g.bench_function("bunny/draw_mesh", |b| {
        b.iter(|| draw_mesh(&path, &opts).unwrap())
    });
    let big = subdivide(&subdivide(&mesh));
    let target = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/bunny-1m.obj");
    if !target.exists() {
        write_obj(&big, &target);
    }
    g.sample_size(10);
    g.bench_function("bunny-1m/pipeline", |b| {
        b.iter(|| draw_trimesh(&big, LoadReport::default(), "bunny-1m", &opts).unwrap())
    });
    g.finish();
}

criterion_group!(mesh, benches);
criterion_main!(mesh);
