//! End-to-end checks of the mesh pipeline (issues 3 and 12) on the fixtures in
//! `fixtures/meshes/`.

mod common;

use fewlines::mesh::{
    analyse, draw_mesh, load, Analysis, Estimator, GraphKind, MeshOptions, PerKind, Threshold,
    TriMesh, View,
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
        order: PerKind::uniform(2),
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
                graph: PerKind::uniform(graph),
                seed,
                prune_length: 0.0,
                prune_strength: 0.0,
                ..MeshOptions::default()
            };
            let a = analyse(&m, &opts).unwrap();
            // Not silhouettes: their hidden concave ends are trimmed, and
            // where chains end depends on the graph (src/mesh/concave.rs).
            let all: Vec<_> = a
                .chains
                .iter()
                .filter(|(k, _)| *k != LineKind::Silhouette)
                .flat_map(|(_, c)| c.iter())
                .collect();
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

/// How far each stroke's curve ends lie from its chain's end points, for
/// the ends that are not junctions: an end carried onto (or cut back to)
/// another stroke's line lies on that line instead.
fn end_gaps(d: &Drawing) -> Vec<f64> {
    let on_another = |k: usize, p: kurbo::Point| {
        d.strokes.iter().enumerate().any(|(j, o)| {
            j != k
                && o.visible == d.strokes[k].visible
                && o.curve
                    .segments()
                    .any(|seg| kurbo::ParamCurveNearest::nearest(&seg, p, 1e-9).distance_sq < 1e-6)
        })
    };
    d.strokes
        .iter()
        .enumerate()
        .filter(|(_, s)| !s.closed && s.points.len() >= 6)
        .flat_map(|(k, s)| {
            let segs: Vec<_> = s.curve.segments().collect();
            let (a, b) = (segs[0].eval(0.0), segs[segs.len() - 1].eval(1.0));
            [
                (a, a.distance(s.points[0])),
                (b, b.distance(*s.points.last().unwrap())),
            ]
            .into_iter()
            .filter(move |&(p, _)| !on_another(k, p))
            .map(|(_, gap)| gap)
            .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn order_four_leaves_gaps_at_chain_ends_that_order_two_does_not() {
    let draw = |order| {
        let opts = MeshOptions {
            order: PerKind::uniform(order),
            graph: PerKind::uniform(GraphKind::Directed),
            ..MeshOptions::default()
        };
        draw_mesh(&fixture("bunny-npm.obj"), &opts).unwrap().drawing
    };
    let (d2, d4) = (draw(2), draw(4));
    let g2 = end_gaps(&d2);
    let g4 = end_gaps(&d4);
    assert!(!g2.is_empty() && !g4.is_empty());
    // Order 2 reaches its ends: exactly at chain ends, and within the
    // perspective difference between the 3D and the screen interpolation
    // where an occlusion cuts the chain's polyline.
    let worst = g2.iter().cloned().fold(0.0, f64::max);
    assert!(worst < 0.05, "order 2 end gap {worst} px");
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
        graph: PerKind::uniform(GraphKind::Directed),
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

/// A torus of ring radius 1 and tube radius 0.4 about Y (`nu` around the
/// axis, `nv` around the tube), as OBJ text.
fn torus_obj(nu: usize, nv: usize) -> String {
    let (a, r) = (1.0f32, 0.4f32);
    let mut s = String::new();
    for j in 0..nv {
        for i in 0..nu {
            let (su, cu) = (std::f32::consts::TAU * i as f32 / nu as f32).sin_cos();
            let (sv, cv) = (std::f32::consts::TAU * j as f32 / nv as f32).sin_cos();
            let rho = a + r * cv;
            s += &format!("v {} {} {}\n", rho * cu, r * sv, -rho * su);
        }
    }
    let id = |i: usize, j: usize| (j % nv) * nu + i % nu + 1;
    for j in 0..nv {
        for i in 0..nu {
            let (p, q, r_, t) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            s += &format!("f {p} {q} {r_}\nf {p} {r_} {t}\n");
        }
    }
    s
}

#[test]
fn a_slanted_torus_has_suggestive_contours_on_its_inner_half_and_a_sphere_none() {
    // κ_r = 0 needs a direction of negative curvature: on a torus only the
    // inner half (tube angle v with cos v < 0, ring radius < 1) has one.
    let obj = torus_obj(120, 48);
    let opts = MeshOptions {
        view: View {
            ortho: true,
            ..view(0.0, 30.0)
        },
        ..MeshOptions::default()
    };
    let (m, _) = load::load_obj_bytes(obj.as_bytes(), "torus.obj".as_ref()).unwrap();
    let a = analyse(&m, &opts).unwrap();
    let sg = a.suggestive.as_ref().expect("suggestive is a default kind");
    assert!(sg.segments.len() > 20, "{} segments", sg.segments.len());
    for p in &sg.positions {
        let ring = (p[0] * p[0] + p[2] * p[2]).sqrt();
        assert!(ring < 1.0 + 0.05, "a zero of κ_r on the convex half: {p:?}");
    }
    let r = fewlines::mesh::draw_mesh_bytes(obj.as_bytes(), "torus.obj", &opts).unwrap();
    let n = r.drawing.strokes_of(LineKind::Suggestive, true).count();
    assert!(n >= 1, "no visible suggestive stroke");
    let svg = fewlines::render::svg::to_string(&r.drawing);
    assert!(
        svg.contains("id=\"lines-suggestive\""),
        "the layer sub-group"
    );
    let st = r
        .stats
        .iter()
        .find(|s| s.kind == LineKind::Suggestive)
        .unwrap();
    assert_eq!(st.strokes, n);

    let sphere = mesh("uvsphere-blender.obj");
    let a = analyse(&sphere, &MeshOptions::default()).unwrap();
    assert!(
        a.suggestive.unwrap().segments.is_empty(),
        "κ_r > 0 everywhere"
    );
}

#[test]
fn without_suggestive_in_features_none_are_computed_or_drawn() {
    let opts = MeshOptions {
        features: vec![LineKind::Silhouette, LineKind::Cap, LineKind::Pit],
        ..MeshOptions::default()
    };
    let r = draw_mesh(&fixture("bunny-npm.obj"), &opts).unwrap();
    assert_eq!(r.drawing.strokes_of(LineKind::Suggestive, true).count(), 0);
    assert_eq!(r.stats.len(), 3);
}

fn strokes(r: &fewlines::mesh::MeshResult, kind: LineKind) -> usize {
    r.stats
        .iter()
        .find(|s| s.kind == kind)
        .map_or(0, |s| s.strokes)
}

#[test]
fn the_defaults_keep_the_npm_bunnys_caps_and_pits_but_fewer_than_its_outline() {
    let r = draw_mesh(&fixture("bunny-npm.obj"), &MeshOptions::default()).unwrap();
    let (cap, pit) = (strokes(&r, LineKind::Cap), strokes(&r, LineKind::Pit));
    assert!(cap >= 1 && pit >= 1, "caps {cap}, pits {pit}");
    assert!(
        cap + pit <= strokes(&r, LineKind::Silhouette),
        "caps {cap}, pits {pit}"
    );
    assert!(strokes(&r, LineKind::Suggestive) >= 1);
    // Pruning is what keeps it to a few: without it there are many more.
    let unpruned = MeshOptions {
        prune_length: 0.0,
        prune_strength: 0.0,
        ..MeshOptions::default()
    };
    let u = draw_mesh(&fixture("bunny-npm.obj"), &unpruned).unwrap();
    assert!(strokes(&u, LineKind::Cap) > cap);
    assert!(u.stats.iter().all(|s| s.pruned == 0));
    assert!(r.stats.iter().map(|s| s.pruned).sum::<usize>() > 0);
}

#[test]
fn a_percentile_threshold_is_the_percentile_of_the_meshs_curvature() {
    let m = mesh("bunny-npm.obj");
    let opts = MeshOptions {
        curvature: Estimator::Turk,
        smooth: 0.0,
        cap_threshold: Threshold::Percentile(90.0),
        pit_threshold: Threshold::Value(8.0),
        ..MeshOptions::default()
    };
    let a = analyse(&m, &opts).unwrap();
    let mut w = a.curvature.clone();
    w.sort_by(f32::total_cmp);
    let want = w[((w.len() - 1) as f64 * 0.9).round() as usize].max(1.0);
    assert_eq!(a.thresholds[0], want);
    assert_eq!(a.thresholds[1], 8.0);
    let d = draw_mesh(&fixture("bunny-npm.obj"), &opts).unwrap().drawing;
    assert_eq!(d.provenance.parameters["cap-threshold"], "90%");
    assert_eq!(
        d.provenance.parameters["thresholds"]["cap"]
            .as_f64()
            .unwrap() as f32,
        want
    );
}

/// A rounded box, as a machined part is: flat faces, cylindrical fillets of
/// radius `rho` along the edges, spherical corners; `n`×`n` quads a face.
fn rounded_box_obj(n: usize, rho: f32) -> String {
    let half = [1.0f32, 0.6, 0.4];
    let mut s = String::new();
    let mut faces = String::new();
    let mut count = 0;
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
            let base = count;
            for j in 0..=n {
                for i in 0..=n {
                    let mut q = [0f32; 3];
                    q[axis] = sign;
                    q[a] = 2.0 * i as f32 / n as f32 - 1.0;
                    q[b] = 2.0 * j as f32 / n as f32 - 1.0;
                    let q = [0, 1, 2].map(|k| q[k] * (half[k] + rho));
                    let c = [0, 1, 2].map(|k| q[k].clamp(-half[k], half[k]));
                    let d = [0, 1, 2].map(|k| q[k] - c[k]);
                    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                    let p = [0, 1, 2].map(|k| c[k] + rho * d[k] / l);
                    s += &format!("v {} {} {}\n", p[0], p[1], p[2]);
                    count += 1;
                }
            }
            let id = |i: usize, j: usize| base + j * (n + 1) + i + 1;
            for j in 0..n {
                for i in 0..n {
                    let (p, q, r, t) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                    if sign > 0.0 {
                        faces += &format!("f {p} {q} {r}\nf {p} {r} {t}\n");
                    } else {
                        faces += &format!("f {p} {r} {q}\nf {p} {t} {r}\n");
                    }
                }
            }
        }
    }
    s + &faces
}

#[test]
fn a_machined_part_gets_no_caps_or_pits_along_its_fillets() {
    let obj = rounded_box_obj(40, 0.15);
    let draw = |opts: &MeshOptions| {
        let (m, _) = load::load_obj_bytes(obj.as_bytes(), "part.obj".as_ref()).unwrap();
        (analyse(&m, opts).unwrap(), m)
    };
    let (a, m) = draw(&MeshOptions::default());
    assert!(a.halfedge.non_manifold == 0 && a.halfedge.inconsistent == 0);
    assert_eq!(count(&a, LineKind::Boundary), 0, "the faces weld shut");
    // Elliptic caps lie on the spherical corners only, never on a fillet
    // (a cylinder) or a flat face.
    let corner = |p: [f32; 3]| {
        [1.0f32, 0.6, 0.4]
            .iter()
            .zip(p)
            .all(|(h, x)| x.abs() > h - 0.01)
    };
    for (kind, chains) in &a.chains {
        if matches!(kind, LineKind::Cap | LineKind::Pit) {
            for c in chains {
                for &v in &c.vertices {
                    assert!(corner(m.positions[v as usize]), "{kind:?} off a corner");
                }
            }
        }
    }
    assert_eq!(count(&a, LineKind::Pit), 0);
    // Turk's estimator with the old fixed thresholds marks the fillets.
    let turk = MeshOptions {
        curvature: Estimator::Turk,
        cap_threshold: Threshold::Value(4.0),
        prune_length: 0.0,
        ..MeshOptions::default()
    };
    let (t, _) = draw(&turk);
    assert!(
        count(&t, LineKind::Cap) > 100,
        "{}",
        count(&t, LineKind::Cap)
    );
}

#[test]
fn the_command_line_takes_percentiles_and_the_sixth_kind() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b.svg");
    let bunny = fixture("bunny-npm.obj");
    let o = common::fewlines(&[
        "mesh",
        common::s(&bunny),
        "-o",
        common::s(&out),
        "--features",
        "silhouette,suggestive,cap",
        "--cap-threshold",
        "95%",
        "--suggestive-threshold",
        "2",
        "--smooth",
        "0.02",
        "--stats",
    ]);
    let err = common::stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("suggestive") && err.contains("pruned"),
        "{err}"
    );
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(
        svg.contains("cap-threshold&quot;:&quot;95%"),
        "recorded as given"
    );
    let bad = common::fewlines(&[
        "mesh",
        common::s(&bunny),
        "-o",
        common::s(&out),
        "--cap-threshold",
        "120%",
    ]);
    assert!(!bad.status.success());
    assert!(common::stderr(&bad).contains("0..=100"));
}

#[test]
fn order_and_graph_can_differ_per_kind() {
    // Order 4 drops the cube's one-edge crease chains (fewer than m points);
    // crease=2 keeps them while the outline stays a closed order-4 loop.
    let diag = view(45.0, 35.264_389_682_754_654);
    let mut order = PerKind::uniform(4);
    let draw = |order: &PerKind<usize>| {
        let opts = MeshOptions {
            view: diag,
            order: order.clone(),
            ..MeshOptions::default()
        };
        draw_mesh(&fixture("cube-blender.obj"), &opts)
            .unwrap()
            .drawing
    };
    assert_eq!(draw(&order).strokes_of(LineKind::Crease, true).count(), 0);
    order.kinds.insert(LineKind::Crease, 2);
    let d = draw(&order);
    let creases: usize = d
        .strokes_of(LineKind::Crease, true)
        .map(|s| s.curve.segments().count())
        .sum();
    assert_eq!(creases, 3, "order 2: one line segment per crease edge");
    let outline: Vec<_> = d.strokes_of(LineKind::Silhouette, true).collect();
    assert!(outline.len() == 1 && outline[0].closed);
    // Order 3: the hexagon's B-spline, curved (a handle off its chord).
    let curved = outline[0].curve.segments().any(|seg| {
        let c = seg.to_cubic();
        let chord = kurbo::Line::new(c.p0, c.p3);
        [c.p1, c.p2]
            .iter()
            .any(|&p| kurbo::ParamCurveNearest::nearest(&chord, p, 1e-9).distance_sq > 1.0)
    });
    assert!(curved, "{:?}", outline[0].curve);

    // Directed silhouettes only: more silhouette chains, caps untouched in kind.
    let m = mesh("bunny-npm.obj");
    let chains_of = |graph: PerKind<GraphKind>| {
        let a = analyse(
            &m,
            &MeshOptions {
                graph,
                ..MeshOptions::default()
            },
        )
        .unwrap();
        chains(&a, LineKind::Silhouette).len()
    };
    let mut g = PerKind::uniform(GraphKind::Undirected);
    let undirected = chains_of(g.clone());
    g.kinds.insert(LineKind::Silhouette, GraphKind::Directed);
    assert!(chains_of(g) > undirected);
}

#[test]
fn a_style_file_sets_order_and_graph_per_kind_and_the_command_line_wins() {
    let dir = tempfile::tempdir().unwrap();
    let style = dir.path().join("s.toml");
    std::fs::write(&style, "[kinds.crease]\norder = 2\ngraph = \"directed\"\n").unwrap();
    let out = dir.path().join("c.svg");
    let cube = fixture("cube-blender.obj");
    let run = |order: &str| {
        let args = [
            "mesh",
            common::s(&cube),
            "-o",
            common::s(&out),
            "--view",
            "45,35.264389682754654",
            "--order",
            order,
            "--style",
            common::s(&style),
        ];
        let o = common::fewlines(&args);
        assert!(o.status.success(), "{}", common::stderr(&o));
        std::fs::read_to_string(&out).unwrap()
    };
    let svg = run("4");
    assert!(
        svg.contains("id=\"lines-crease\""),
        "the style's crease=2 keeps them"
    );
    assert!(svg.contains("&quot;crease&quot;:2"), "recorded per kind");
    let svg = run("4,crease=4");
    assert!(
        !svg.contains("id=\"lines-crease\""),
        "the command line wins"
    );
}

#[test]
fn the_ribbon_weight_keeps_outlines_and_thins_lines_seen_face_on() {
    use fewlines::mesh::weight::WeightMode;
    let mean_profile = |file: &str, v: View, kind: LineKind, weight: WeightMode| {
        let opts = MeshOptions {
            view: v,
            weight,
            order: PerKind::uniform(2),
            ..MeshOptions::default()
        };
        let d = draw_mesh(&fixture(file), &opts).unwrap().drawing;
        let p: Vec<f32> = d
            .strokes_of(kind, true)
            .flat_map(|s| s.profile.iter().copied())
            .collect();
        assert!(!p.is_empty(), "{file}: no {kind:?} strokes");
        p.iter().sum::<f32>() / p.len() as f32
    };
    // A sphere's outline has its normals square to the line of sight.
    let sv = view(30.0, 20.0);
    let (s, r) = (
        mean_profile(
            "uvsphere-blender.obj",
            sv,
            LineKind::Silhouette,
            WeightMode::Screen,
        ),
        mean_profile(
            "uvsphere-blender.obj",
            sv,
            LineKind::Silhouette,
            WeightMode::Ribbon,
        ),
    );
    assert!(
        (r / s - 1.0).abs() < 0.15,
        "outline: screen {s}, ribbon {r}"
    );
    // The cube's three front creases meet at the corner whose normal points
    // at the eye: their ribbons are seen nearly edge on there.
    let cv = view(45.0, 35.264_389_682_754_654);
    let (s, r) = (
        mean_profile("cube-blender.obj", cv, LineKind::Crease, WeightMode::Screen),
        mean_profile("cube-blender.obj", cv, LineKind::Crease, WeightMode::Ribbon),
    );
    assert!(r < 0.9 * s, "creases: screen {s}, ribbon {r}");
}

#[test]
fn strokes_fitted_on_whole_chains_cut_cleanly_at_occlusions() {
    // The sphere's outline is one closed chain; the cube hides part of it,
    // so its visible run has two occlusion cuts and no chain end.
    let gaps = |fit| {
        let opts = MeshOptions {
            view: view(0.0, 0.0),
            features: vec![LineKind::Silhouette],
            order: PerKind::uniform(4),
            fit,
            ..MeshOptions::default()
        };
        let d = draw_mesh(&fixture("sphere-behind-cube.obj"), &opts)
            .unwrap()
            .drawing;
        end_gaps(&d)
    };
    let chain = gaps(fewlines::mesh::FitMode::Chain);
    let run = gaps(fewlines::mesh::FitMode::Run);
    assert!(!chain.is_empty() && !run.is_empty());
    let worst = chain.iter().cloned().fold(0.0, f64::max);
    assert!(worst < 0.5, "a clean cut: end gap {worst} px");
    let mean = run.iter().sum::<f64>() / run.len() as f64;
    assert!(
        mean > 1.0,
        "fitted per run, each cut gets a Fig. 9 gap ({mean} px)"
    );
}
