//! Bad OBJ input ends in `Error::BadInput` naming the file (and line), and
//! in the CLI with exit code 2, one line on stderr and no output file.

use fewlines::mesh::{analyse_with_camera, draw_mesh, load, render, Camera, MeshOptions, View};
use std::path::{Path, PathBuf};
use std::process::Command;

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// (file name, contents, text the error must contain).
fn cases() -> Vec<(&'static str, Vec<u8>, &'static str)> {
    let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    vec![
        ("empty.obj", Vec::new(), "empty"),
        ("blank.obj", b"\n  \n".to_vec(), "empty"),
        (
            "range.obj",
            format!("{tri}f 1 2 9\n").into_bytes(),
            "line 4",
        ),
        ("zero.obj", format!("{tri}f 0 1 2\n").into_bytes(), "line 4"),
        (
            "negative.obj",
            format!("{tri}f 1 2 -7\n").into_bytes(),
            "line 4",
        ),
        (
            "nan.obj",
            b"v 0 0 0\nv NaN 0 0\nv 0 1 0\nf 1 2 3\n".to_vec(),
            "line 2",
        ),
        (
            "inf.obj",
            b"v 0 0 0\nv 1 0 0\nv 0 -inf 0\nf 1 2 3\n".to_vec(),
            "line 3",
        ),
        (
            "word.obj",
            b"v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n".to_vec(),
            "line 2",
        ),
        ("noface.obj", tri.as_bytes().to_vec(), "no faces"),
        (
            "binary.obj",
            vec![
                0x7f, b'E', b'L', b'F', 2, 1, 1, 0, 0, 0, 0xff, 0xfe, b'\n', 3,
            ],
            "binary",
        ),
        (
            "flat.obj",
            format!("{tri}v 2 0 0\nf 1 2 4\n").into_bytes(),
            "degenerate",
        ),
    ]
}

#[test]
fn every_bad_input_is_a_bad_input_error_naming_file_and_cause() {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes, why) in cases() {
        let p = write(dir.path(), name, &bytes);
        let e = draw_mesh(&p, &MeshOptions::default()).unwrap_err();
        assert!(e.is_bad_input(), "{name}: {e}");
        let msg = e.to_string();
        assert!(msg.contains(name), "{name}: {msg}");
        assert!(msg.contains(why), "{name}: {msg}");
        assert!(!msg.contains('\n'), "{name}: one line");
    }
    let missing = draw_mesh(&dir.path().join("missing.obj"), &MeshOptions::default());
    assert!(missing.unwrap_err().is_bad_input());
    let folder = draw_mesh(dir.path(), &MeshOptions::default()).unwrap_err();
    assert!(folder.is_bad_input() && folder.to_string().contains("directory"));
}

#[test]
fn bad_parameters_are_refused() {
    let m = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/meshes/cube-blender.obj");
    for opts in [
        MeshOptions {
            order: fewlines::mesh::PerKind::uniform(7),
            ..MeshOptions::default()
        },
        MeshOptions {
            order: fewlines::mesh::PerKind {
                default: 3,
                kinds: [(fewlines::LineKind::Crease, 1)].into(),
            },
            ..MeshOptions::default()
        },
        MeshOptions {
            cap_threshold: fewlines::mesh::Threshold::Percentile(101.0),
            ..MeshOptions::default()
        },
        MeshOptions {
            smooth: -1.0,
            ..MeshOptions::default()
        },
        MeshOptions {
            crease: (90.0, 45.0),
            ..MeshOptions::default()
        },
        MeshOptions {
            view: View {
                fov: 180.0,
                ..View::default()
            },
            ..MeshOptions::default()
        },
    ] {
        assert!(draw_mesh(&m, &opts).unwrap_err().is_bad_input());
    }
}

#[test]
fn repairs_are_counted_not_fatal() {
    // Two triangles sharing an edge, one face given twice with split
    // vertices, a zero-area face, and a third face on the shared edge.
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0.5\nv 1 0 0\nv 2 0 0\nv 0.5 0.5 -1\n\
               f 1 2 3\nf 5 4 3\nf 1 5 6\nf 2 3 7\n";
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "repair.obj", obj.as_bytes());
    let r = draw_mesh(&p, &MeshOptions::default()).unwrap();
    assert_eq!(r.load.welded, 1);
    assert_eq!(r.load.degenerate, 1);
    assert!(r.warnings.iter().any(|w| w.contains("degenerate")));
    assert!(
        r.warnings.iter().any(|w| w.contains("non-manifold")),
        "{:?}",
        r.warnings
    );
}

#[test]
fn a_mesh_wholly_outside_the_view_gives_an_empty_drawing_and_a_warning() {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/meshes/uvsphere-blender.obj");
    let (m, report) = load::load_obj_file(&p).unwrap();
    let opts = MeshOptions::default();
    let he = fewlines::mesh::halfedge::HalfEdgeMesh::build(&m);
    // Looking away from the sphere, and looking past it.
    for target in [[0.0, 0.0, 20.0], [50.0, 0.0, 0.0]] {
        let cam = Camera::look_at([0.0, 0.0, 10.0], target, &opts.view, 1.0);
        let a = analyse_with_camera(&m, he.clone(), ([0.0; 3], 1.0), cam, &opts);
        let r = render(&m, a, report.clone(), "sphere", &opts);
        assert!(r.drawing.strokes.is_empty());
        assert!(r.warnings.iter().any(|w| w.contains("outside the view")));
    }
}

fn fewlines(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_fewlines"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn cli_exits_2_with_one_line_and_no_output_on_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes, why) in cases() {
        let p = write(dir.path(), name, &bytes);
        let out = dir.path().join(format!("{name}.svg"));
        let (code, err) = fewlines(&["mesh", p.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert_eq!(code, 2, "{name}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{name}: {err}");
        assert!(err.contains(name) && err.contains(why), "{name}: {err}");
        assert!(!out.exists(), "{name}: no output file");
    }
    let (code, _) = fewlines(&["mesh", "nowhere.obj", "-o", "x.svg", "--order", "9"]);
    assert_eq!(code, 2);
}

#[test]
fn cli_draws_an_svg_with_stats_and_hidden_layer() {
    let dir = tempfile::tempdir().unwrap();
    let scene =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/meshes/sphere-behind-cube.obj");
    let out = dir.path().join("scene.svg");
    let (code, err) = fewlines(&[
        "mesh",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--view",
        "0,0",
        "--size",
        "400x300",
        "--hidden",
        "--stats",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("silhouette") && err.contains("n_c"), "{err}");
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.contains("inkscape:label=\"hidden\""));
    assert!(svg.contains("data-curvature"));
    assert!(svg.contains("image/png"));
}
