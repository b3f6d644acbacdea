//! Silhouettes and boundaries against an independent depth-buffer
//! reference (issue 12, item 7; `tests/common/depth_reference.rs`): recall
//! (reference outline points within 2 px of a drawn centre line) and
//! precision (drawn centre-line points within 2 px of a reference point)
//! of the visible silhouette and boundary centre lines of the SVG.

mod common;
#[path = "common/depth_reference.rs"]
mod depth_reference;

use depth_reference::{outline_points, recall_precision, sample_paths, RefCamera, RefMesh};
use kurbo::{BezPath, Point};

/// Tolerance of a match, canvas px.
const TOL: f64 = 2.0;

/// The visible silhouette and boundary centre lines of an SVG.
fn centre_lines(svg: &str) -> Vec<BezPath> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    doc.descendants()
        .filter(|n| {
            matches!(
                n.attribute("id"),
                Some("centerlines-silhouette" | "centerlines-boundary")
            )
        })
        .flat_map(|g| g.descendants().filter(|n| n.has_tag_name("path")))
        .map(|p| BezPath::from_svg(p.attribute("d").unwrap()).expect("path data"))
        .collect()
}

/// Draws `fixtures/meshes/NAME` from `view` (AZ, EL) with `args` and
/// measures it: (recall, precision, reference points, drawn points).
/// `FEWLINES_REFERENCE_DUMP=DIR` writes a picture of each comparison.
fn measure(name: &str, view: (f64, f64), args: &[&str]) -> (f64, f64, usize, usize) {
    let input = common::fixture(&format!("meshes/{name}"));
    let dir = std::env::temp_dir().join(format!("fewlines-ref-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("d.svg");
    let v = format!("--view={},{}", view.0, view.1);
    let mut all = vec!["mesh", common::s(&input), "-o", common::s(&out), &v];
    all.extend_from_slice(features());
    all.extend_from_slice(args);
    let run = common::fewlines(&all);
    assert!(run.status.success(), "{}", common::stderr(&run));
    let svg = std::fs::read_to_string(&out).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let drawn = sample_paths(&centre_lines(&svg), 0.5);
    let mesh = RefMesh::from_obj(&std::fs::read_to_string(&input).unwrap());
    let cam = RefCamera::frame(&mesh, view.0, view.1, 30.0, 1024, 1024);
    let reference = outline_points(&mesh, &cam);
    let (r, p) = recall_precision(&reference, &drawn, TOL);
    if let Some(dir) = std::env::var_os("FEWLINES_REFERENCE_DUMP") {
        let tag = format!("{name}-{}-{}-{}", view.0, view.1, args.join(""));
        let path = std::path::Path::new(&dir).join(format!("{tag}.png"));
        depth_reference::dump(&path, 1024, 1024, &reference, &drawn, TOL);
    }
    eprintln!(
        "{name} {view:?} {args:?}: recall {r:.4}, precision {p:.4} ({} reference, {} drawn points)",
        reference.len(),
        drawn.len()
    );
    (r, p, reference.len(), drawn.len())
}

/// Only the lines the reference stands for.
fn features() -> &'static [&'static str] {
    &["--features", "silhouette,boundary"]
}

/// The README's default view, one from below and behind, one low from
/// the other side.
const VIEWS: [(f64, f64); 3] = [(30.0, 20.0), (-120.0, -25.0), (150.0, 10.0)];

#[test]
fn closed_meshes_meet_the_silhouette_targets() {
    // At the README camera. (From other views the coarse UV sphere's
    // 32-gon outline loses recall to the B-spline's rounding of its
    // corners, and the scanned bunny's underside precision to contour
    // fragments the 3×3 depth test of §3.5 lets through: docs/mesh.md.)
    for name in [
        "uvsphere-blender.obj",
        "torus-blender.obj",
        "fat-torus.obj",
        "bunny-npm.obj",
    ] {
        let (r, p, nr, nd) = measure(name, VIEWS[0], &[]);
        assert!(nr > 1000 && nd > 1000, "{name}: {nr} / {nd} points");
        assert!(r >= 0.98, "{name}: recall {r:.4}");
        assert!(p >= 0.95, "{name}: precision {p:.4}");
        // As polylines, from every view, what is drawn is what is seen.
        for view in VIEWS {
            let (r, _, _, _) = measure(name, view, &["--order", "2"]);
            assert!(r >= 0.99, "{name} {view:?}, order 2: recall {r:.4}");
        }
    }
}

#[test]
fn faceted_closed_meshes_meet_the_targets_as_polylines() {
    // A B-spline of order m > 2 rounds a polygon's corners by design
    // (Fig. 9); the cube's outline has only its six corners as control
    // points, so it is measured at order 2.
    for name in ["cube-blender.obj", "sphere-behind-cube.obj"] {
        for view in VIEWS {
            let (r, p, _, _) = measure(name, view, &["--order", "2"]);
            assert!(r >= 0.98, "{name} {view:?}: recall {r:.4}");
            assert!(p >= 0.95, "{name} {view:?}: precision {p:.4}");
        }
    }
}

#[test]
fn an_open_mesh_with_non_manifold_fans_meets_the_open_targets() {
    // fixtures/meshes/open-fan.obj: an open bowl with a band of flipped
    // triangles, a fin on a meridian and a three-page book (README).
    for view in VIEWS {
        let (r, p, nr, nd) = measure("open-fan.obj", view, &[]);
        assert!(nr > 1000 && nd > 1000, "{nr} / {nd} points");
        assert!(r >= 0.95, "{view:?}: recall {r:.4}");
        assert!(p >= 0.90, "{view:?}: precision {p:.4}");
        // As polylines (no B-spline rounding, no Fig. 9 end gaps) what is
        // drawn is what the depth buffer sees, almost to the pixel.
        let (r, p, _, _) = measure("open-fan.obj", view, &["--order", "2"]);
        assert!(r >= 0.99, "{view:?}, order 2: recall {r:.4}");
        assert!(p >= 0.98, "{view:?}, order 2: precision {p:.4}");
    }
}

#[test]
fn the_open_fixture_is_reoriented_and_its_fans_are_one_edge_each() {
    let opts = fewlines::mesh::MeshOptions::default();
    let r = fewlines::mesh::draw_mesh(&common::fixture("meshes/open-fan.obj"), &opts).unwrap();
    // The band of 8 segments × 31 triangles written the other way round.
    assert_eq!(r.load.reoriented, 248);
    let said = |s: &str| r.warnings.iter().any(|w| w.contains(s));
    assert!(said("248 triangles turned over"), "{:?}", r.warnings);
    // The fin's 16 meridian edges and the book's 16 spine edges.
    assert!(said("32 non-manifold edges"), "{:?}", r.warnings);
    assert!(!said("could not be made to agree"), "{:?}", r.warnings);
}

#[test]
fn the_reference_outlines_a_square_seen_head_on_and_nothing_inside() {
    // A unit square in the plane z = 0, seen from +z (AZ 0, EL 0).
    let obj = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n";
    let mesh = RefMesh::from_obj(obj);
    let cam = RefCamera::frame(&mesh, 0.0, 0.0, 30.0, 200, 200);
    let pts = outline_points(&mesh, &cam);
    let corner = |x: f64, y: f64| {
        let p = cam.project([x, y, 0.0]);
        Point::new(p[0], p[1])
    };
    let (lo, hi) = (corner(-1.0, 1.0), corner(1.0, -1.0));
    let on_edge = |p: &Point| {
        let d = (p.x - lo.x)
            .abs()
            .min((p.x - hi.x).abs())
            .min((p.y - lo.y).abs())
            .min((p.y - hi.y).abs());
        d <= 1.0
    };
    assert!(pts.len() > 400, "{}", pts.len());
    assert!(pts.iter().all(on_edge), "a point off the outline");
    // Every side is there: points near each side's middle.
    let mid = [
        Point::new(0.5 * (lo.x + hi.x), lo.y),
        Point::new(0.5 * (lo.x + hi.x), hi.y),
        Point::new(lo.x, 0.5 * (lo.y + hi.y)),
        Point::new(hi.x, 0.5 * (lo.y + hi.y)),
    ];
    for m in mid {
        assert!(pts.iter().any(|p| p.distance(m) < 1.0), "{m:?}");
    }
    // A drawn line along the top side only: recall about a quarter.
    let top: Vec<Point> = (0..=100)
        .map(|k| lo.lerp(Point::new(hi.x, lo.y), k as f64 / 100.0))
        .collect();
    let (r, p) = recall_precision(&pts, &top, 2.0);
    assert!((0.2..0.3).contains(&r), "recall {r}");
    assert_eq!(p, 1.0);
}
