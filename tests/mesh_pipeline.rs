//! End-to-end checks of the mesh pipeline (issue 3) on the fixtures in
//! `fixtures/meshes/`.

mod common;

use fewlines::mesh::{
    analyse, draw_mesh, load, Analysis, Estimator, GraphKind, MeshOptions, Threshold, TriMesh, View,
};
use fewlines::{Drawing, LineKind};
use kurbo::{ParamCurve, Point};
use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    common::fixture(&format!("meshes/{name}"))
}

fn mesh(name: &str) -> TriMesh {
    load::load_obj_file(&fixture(name)).unwrap().0
}

fn view(az: f64, el: f64) -> View {
    View {
        azimuth: az,
        elevation: el,
        ..View::default()
    }
}

fn count(a: &Analysis, kind: LineKind) -> usize {
    a.edge_kinds.iter().filter(|&&k| k == Some(kind)).count()
}

fn chains(a: &Analysis, kind: LineKind) -> &[fewlines::mesh::Chain] {
    &a.chains.iter().find(|(k, _)| *k == kind).unwrap().1
}

#[test]
fn cube_along_a_body_diagonal_has_a_hexagonal_outline_and_three_creases() {
    let opts = MeshOptions {
        view: view(45.0, 35.264_389_682_754_654),
        order: 2,
        ..MeshOptions::default()
    };
    let m = mesh("cube-blender.obj");
    let a = analyse(&m, &opts).unwrap();
    assert_eq!(count(&a, LineKind::Silhouette), 6);
    assert_eq!(count(&a, LineKind::Crease), 3);
    assert_eq!(count(&a, LineKind::Cap) + count(&a, LineKind::Pit), 0);
    let sil = chains(&a, LineKind::Silhouette);
    assert_eq!(sil.len(), 1);
    assert!(sil[0].closed && sil[0].vertices.len() == 6);

    let d = draw_mesh(&fixture("cube-blender.obj"), &opts)
        .unwrap()
        .drawing;
    let outline: Vec<_> = d.strokes_of(LineKind::Silhouette, true).collect();
    assert_eq!(outline.len(), 1);
    assert!(outline[0].closed);
    assert_eq!(outline[0].points.len(), 6);
    // Order 2: each crease edge is one visible line segment.
    let crease_segments: usize = d
        .strokes_of(LineKind::Crease, true)
        .map(|s| s.curve.segments().count())
        .sum();
    assert_eq!(crease_segments, 3);
    assert_eq!(d.strokes_of(LineKind::Crease, false).count(), 0);
}

#[test]
fn uv_sphere_outline_is_one_closed_chain_without_creases_and_all_convex() {
    let m = mesh("uvsphere-blender.obj");
    for est in [Estimator::Turk, Estimator::Nomura, Estimator::Tensor] {
        let opts = MeshOptions {
            crease: (45.0, 180.0),
            curvature: est,
            cap_threshold: Threshold::Value(0.5),
            pit_threshold: Threshold::Value(0.5),
            ..MeshOptions::default()
        };
        let a = analyse(&m, &opts).unwrap();
        let sil = chains(&a, LineKind::Silhouette);
        assert_eq!(sil.len(), 1, "{est:?}");
        assert!(sil[0].closed);
        assert_eq!(count(&a, LineKind::Crease), 0);
        assert!(
            a.curvature.iter().all(|&w| w > 0.5),
            "{est:?}: min w {}",
            a.curvature.iter().cloned().fold(f32::INFINITY, f32::min)
        );
        assert_eq!(count(&a, LineKind::Pit), 0);
        assert!(count(&a, LineKind::Cap) > 100);
    }
}

/// Distance of a point from the torus axis (Y).
fn ring_radius(m: &TriMesh, v: u32) -> f32 {
    let p = m.positions[v as usize];
    (p[0] * p[0] + p[2] * p[2]).sqrt()
}

fn pit_radii(name: &str, est: Estimator, tau: f32) -> Vec<f32> {
    let m = mesh(name);
    let opts = MeshOptions {
        view: view(0.0, 50.0),
        curvature: est,
        cap_threshold: Threshold::Value(tau),
        pit_threshold: Threshold::Value(tau),
        ..MeshOptions::default()
    };
    let a = analyse(&m, &opts).unwrap();
    a.halfedge
        .edges
        .iter()
        .zip(&a.edge_kinds)
        .filter(|(_, &k)| k == Some(LineKind::Pit))
        .flat_map(|(e, _)| e.v.map(|v| ring_radius(&m, v)))
        .collect()
}

#[test]
fn torus_has_pit_edges_on_its_inner_ring() {
    // Blender's torus: ring radius 1, tube radius 0.35; inner ring at 0.65.
    let r = pit_radii("torus-blender.obj", Estimator::Turk, 1.0);
    assert!(r.len() >= 24, "{} pit vertices", r.len());
    assert!(r.iter().all(|&x| x < 1.0), "a pit off the inner side");
    assert!(r.iter().any(|&x| x < 0.7));
    // The mean-curvature estimator finds the inner ring concave on a fat
    // torus (ring radius 1 < 2 × tube radius 0.6).
    let r = pit_radii("fat-torus.obj", Estimator::Nomura, 0.3);
    assert!(r.len() >= 24, "{} pit vertices", r.len());
    assert!(r.iter().all(|&x| x < 1.0));
}

#[test]
fn directed_chaining_gives_more_and_shorter_chains() {
    let m = mesh("bunny-npm.obj");
    for seed in 0..3 {
        let run = |graph| {
            // Unpruned, so that both graphs' chains cover the same edges.
            let opts = MeshOptions {
                graph,
                seed,
                prune_length: 0.0,
                prune_strength: 0.0,
                ..MeshOptions::default()
            };
            let a = analyse(&m, &opts).unwrap();
            let all: Vec<_> = a.chains.iter().flat_map(|(_, c)| c.iter()).collect();
            let edges: usize = all
                .iter()
                .map(|c| c.vertices.len() - 1 + usize::from(c.closed))
                .sum();
            let len: usize = all
                .iter()
                .map(|c| c.vertices.len() + usize::from(c.closed))
                .sum();
            (all.len(), len as f64 / all.len() as f64, edges)
        };
        let (nu, lu, eu) = run(GraphKind::Undirected);
        let (nd, ld, ed) = run(GraphKind::Directed);
        assert_eq!(eu, ed, "both use every feature edge once");
        assert!(nd >= nu, "seed {seed}: n_c {nd} < {nu}");
        assert!(ld <= lu, "seed {seed}: l_c {ld} > {lu}");
        assert!(nd > nu, "directions should break chains on a real mesh");
    }
}

fn end_gaps(d: &Drawing) -> Vec<f64> {
    d.strokes
        .iter()
        .filter(|s| !s.closed && s.points.len() >= 6)
        .flat_map(|s| {
            let segs: Vec<_> = s.curve.segments().collect();
            let (a, b) = (segs[0].eval(0.0), segs[segs.len() - 1].eval(1.0));
            [
                a.distance(s.points[0]),
                b.distance(*s.points.last().unwrap()),
            ]
        })
        .collect()
}

#[test]
fn order_four_leaves_gaps_at_chain_ends_that_order_two_does_not() {
    let draw = |order| {
        let opts = MeshOptions {
            order,
            graph: GraphKind::Directed,
            ..MeshOptions::default()
        };
        draw_mesh(&fixture("bunny-npm.obj"), &opts).unwrap().drawing
    };
    let (d2, d4) = (draw(2), draw(4));
    let g2 = end_gaps(&d2);
    let g4 = end_gaps(&d4);
    assert!(!g2.is_empty() && !g4.is_empty());
    assert!(g2.iter().all(|&g| g < 1e-9), "order 2 reaches its ends");
    let mean4 = g4.iter().sum::<f64>() / g4.len() as f64;
    assert!(mean4 > 1.0, "order 4 mean end gap {mean4} px");
    // Order 4 also drops chains shorter than 4 vertices.
    assert!(d4.strokes.len() < d2.strokes.len());
}

#[test]
fn a_sphere_behind_a_cube_loses_its_hidden_outline() {
    let path = fixture("sphere-behind-cube.obj");
    let m = mesh("sphere-behind-cube.obj");
    let base = MeshOptions {
        view: view(0.0, 0.0),
        features: vec![LineKind::Silhouette],
        ..MeshOptions::default()
    };
    let cam = analyse(&m, &base).unwrap().camera;
    // The cube's front face on screen, shrunk by 4 px.
    let corner = |x: f64, y: f64| {
        let p = cam.project([x, y, 1.0]).unwrap();
        Point::new(p[0], p[1])
    };
    let (lo, hi) = (corner(-1.0, -1.0), corner(1.0, 1.0));
    let (x0, x1) = (lo.x.min(hi.x) + 4.0, lo.x.max(hi.x) - 4.0);
    let (y0, y1) = (lo.y.min(hi.y) + 4.0, lo.y.max(hi.y) - 4.0);
    let inside = |p: &Point| p.x > x0 && p.x < x1 && p.y > y0 && p.y < y1;
    let right_of_cube = |p: &Point| p.x > lo.x.max(hi.x) + 4.0;

    let d = draw_mesh(&path, &base).unwrap().drawing;
    let vis: Vec<&Point> = d
        .strokes_of(LineKind::Silhouette, true)
        .flat_map(|s| s.points.iter())
        .collect();
    assert!(
        vis.iter().any(|p| right_of_cube(p)),
        "the sphere's free half"
    );
    assert!(
        !vis.iter().any(|p| inside(p)),
        "no outline seen through the cube"
    );
    assert_eq!(d.strokes_of(LineKind::Silhouette, false).count(), 0);

    let hidden = MeshOptions {
        hidden: true,
        ..base
    };
    let d = draw_mesh(&path, &hidden).unwrap().drawing;
    let hid: Vec<&Point> = d
        .strokes_of(LineKind::Silhouette, false)
        .flat_map(|s| s.points.iter())
        .collect();
    assert!(hid.iter().filter(|p| inside(p)).count() >= 10, "{hid:?}");
}

#[test]
fn identical_seeds_give_identical_bytes_whatever_the_thread_count() {
    let opts = |seed| MeshOptions {
        graph: GraphKind::Directed,
        seed,
        hidden: true,
        ..MeshOptions::default()
    };
    let svg = |seed| {
        let d = draw_mesh(&fixture("bunny-npm.obj"), &opts(seed))
            .unwrap()
            .drawing;
        fewlines::render::svg::to_string(&d)
    };
    let a = svg(7);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let b = pool.install(|| svg(7));
    assert!(a == b, "same seed, different bytes");
    assert!(a != svg(8), "the seed should change the random chaining");
    assert!(a.contains("seed&quot;:7"), "the seed is in the metadata");
}

#[test]
fn the_drawing_carries_source_render_and_provenance() {
    let r = draw_mesh(&fixture("torus-blender.obj"), &MeshOptions::default()).unwrap();
    let d = &r.drawing;
    assert_eq!((d.width, d.height), (1024, 1024));
    match &d.source {
        fewlines::SourceImage::Encoded { mime, bytes } => {
            assert_eq!(*mime, "image/png");
            let img = image::load_from_memory(bytes).unwrap().to_luma8();
            assert_eq!(img.dimensions(), (1024, 1024));
            assert_eq!(img.get_pixel(2, 2).0[0], 255, "white background");
            let centre_ring = img.get_pixel(512 + 300, 512).0[0];
            assert!(
                (200..255).contains(&centre_ring),
                "shaded torus {centre_ring}"
            );
        }
        other => panic!("no embedded source render: {other:?}"),
    }
    let p = &d.provenance;
    assert_eq!(p.input_kind, "mesh");
    assert!(p.source.ends_with("torus-blender.obj"));
    assert_eq!(p.parameters["view"], serde_json::json!([30.0, 20.0]));
    assert!(p.parameters["camera"]["eye"].is_array());
    for s in &d.strokes {
        assert!(s.attributes.curvature.is_some());
        assert!(s.profile.iter().all(|&x| (0.25..=1.0).contains(&x)));
        assert_eq!(s.opacity, 1.0);
    }
    assert_eq!(r.stats.len(), 6);
}
