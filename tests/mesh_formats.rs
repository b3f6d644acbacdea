//! Mesh inputs beyond OBJ (issue 16): the same cube read from OBJ, STL,
//! PLY and GLB draws the same; an assembly's parts become sub-layers with
//! visibility across parts; a glTF may not reach outside its folder; each
//! malformed file is one line and exit code 2; `--model-scale` sizes the
//! page from the model.

mod common;
#[path = "common/mesh_writers.rs"]
mod writers;

use common::{fewlines, s, stderr, INKSCAPE_NS};
use fewlines::mesh::{draw_mesh, MeshOptions, View};
use std::path::{Path, PathBuf};
use writers::{cube, Mesh, Ply};

fn put(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

/// The SVG without its provenance (which names the input file).
fn svg_without_provenance(path: &Path, opts: &MeshOptions) -> String {
    let r = draw_mesh(path, opts).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let svg = fewlines::render::svg::to_string(&r.drawing);
    svg.lines()
        .filter(|l| !l.starts_with("<metadata"))
        .collect::<Vec<_>>()
        .join("\n")
}

fn view(az: f64, el: f64) -> MeshOptions {
    MeshOptions {
        view: View {
            azimuth: az,
            elevation: el,
            width: 300,
            height: 300,
            ..View::default()
        },
        hidden: true,
        ..MeshOptions::default()
    }
}

#[test]
fn the_same_cube_draws_the_same_in_every_format() {
    let dir = tempfile::tempdir().unwrap();
    let c = cube(1.0);
    let n = c.triangles.len();
    let files = [
        put(dir.path(), "cube.obj", writers::obj(&[("cube", &c)])),
        put(dir.path(), "cube-bin.stl", writers::stl_binary(&c)),
        put(
            dir.path(),
            "cube-ascii.stl",
            writers::stl_ascii(&[("cube", &c)]),
        ),
        put(
            dir.path(),
            "cube-ascii.ply",
            writers::ply(&c, Ply::Ascii, 8, n),
        ),
        put(
            dir.path(),
            "cube-le.ply",
            writers::ply(&c, Ply::Little, 8, n),
        ),
        put(dir.path(), "cube-be.ply", writers::ply(&c, Ply::Big, 8, n)),
        put(dir.path(), "cube.glb", writers::glb(&[("cube", &c)])),
        // Content decides: a GLB named .stl is still read as GLB.
        put(dir.path(), "misnamed.stl", writers::glb(&[("cube", &c)])),
    ];
    let opts = view(30.0, 20.0);
    let reference = svg_without_provenance(&files[0], &opts);
    assert!(
        reference.contains("silhouette-0001"),
        "the cube draws lines"
    );
    for f in &files[1..] {
        assert_eq!(
            svg_without_provenance(f, &opts),
            reference,
            "{} draws differently from the OBJ",
            f.display()
        );
    }
    let r = draw_mesh(&files[7], &opts).unwrap();
    assert!(
        r.warnings.iter().any(|w| w.contains("content is GLB")),
        "{:?}",
        r.warnings
    );
    // STL gives every triangle its own corners; welding finds the 8.
    let r = draw_mesh(&files[1], &opts).unwrap();
    assert_eq!(r.load.welded, 3 * n - 8);
}

/// The labels of the part sub-layers of the layer with `id`.
fn part_labels(svg: &str, id: &str) -> Vec<(String, usize)> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let Some(layer) = doc.descendants().find(|n| n.attribute("id") == Some(id)) else {
        return Vec::new();
    };
    layer
        .children()
        .filter(|n| n.attribute((INKSCAPE_NS, "groupmode")) == Some("layer"))
        .map(|n| {
            let paths = n.descendants().filter(|d| d.has_tag_name("path")).count();
            (
                n.attribute((INKSCAPE_NS, "label")).unwrap().to_string(),
                paths,
            )
        })
        .collect()
}

/// A cube in front and a second one behind it, half covered.
fn assembly() -> (Mesh, Mesh) {
    (cube(1.0), cube(1.0).moved([1.2, 0.4, -4.0]))
}

#[test]
fn parts_are_sub_layers_and_the_front_part_hides_the_back_one() {
    let dir = tempfile::tempdir().unwrap();
    let (front, back) = assembly();
    let parts = [("front", &front), ("back", &back)];
    let inputs = [
        put(dir.path(), "pair.obj", writers::obj(&parts)),
        put(dir.path(), "pair.stl", writers::stl_ascii(&parts)),
        put(dir.path(), "pair.glb", writers::glb(&parts)),
    ];
    let alone = put(dir.path(), "back.obj", writers::obj(&[("back", &back)]));
    for input in &inputs {
        let out = dir.path().join("pair.svg");
        let args = [
            "mesh",
            s(input),
            "-o",
            s(&out),
            "--parts",
            "--hidden",
            "--view",
            "0,0",
            "--size",
            "400x300",
        ];
        let o = fewlines(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let svg = std::fs::read_to_string(&out).unwrap();
        let lines = part_labels(&svg, "layer-lines");
        assert_eq!(
            lines.iter().map(|(l, _)| l.as_str()).collect::<Vec<_>>(),
            ["front", "back"],
            "{}",
            input.display()
        );
        assert!(lines.iter().all(|(_, n)| *n > 0));
        let hidden = part_labels(&svg, "layer-hidden");
        let back_hidden = hidden.iter().find(|(l, _)| l == "back").map_or(0, |x| x.1);
        assert!(back_hidden > 0, "{}: {hidden:?}", input.display());
        assert!(svg.contains("id=\"lines-part-2-silhouette\""));
        // The same command gives the same bytes.
        let again = dir.path().join("again.svg");
        let mut args2 = args;
        args2[3] = s(&again);
        assert!(fewlines(&args2).status.success());
        assert_eq!(std::fs::read(&again).unwrap(), svg.as_bytes());
    }
    // Alone, the back cube hides nothing of itself from this side: its
    // hidden lines above come from the front part.
    let out = dir.path().join("alone.svg");
    let o = fewlines(&[
        "mesh",
        s(&alone),
        "-o",
        s(&out),
        "--parts",
        "--hidden",
        "--view",
        "0,0",
        "--size",
        "400x300",
    ]);
    assert!(o.status.success());
    let svg = std::fs::read_to_string(&out).unwrap();
    let hidden = part_labels(&svg, "layer-hidden");
    assert!(hidden.iter().all(|(_, n)| *n == 0), "{hidden:?}");
    // Without --parts the layers are as before: no sub-layers.
    let plain = dir.path().join("plain.svg");
    assert!(
        fewlines(&["mesh", s(&inputs[0]), "-o", s(&plain), "--hidden"])
            .status
            .success()
    );
    let svg = std::fs::read_to_string(&plain).unwrap();
    assert!(part_labels(&svg, "layer-lines").is_empty());
    assert!(svg.contains("id=\"lines-silhouette\""));
}

#[test]
fn parts_are_nested_optional_content_groups_in_the_pdf() {
    let dir = tempfile::tempdir().unwrap();
    let (front, back) = assembly();
    let input = put(
        dir.path(),
        "pair.glb",
        writers::glb(&[("front", &front), ("back", &back)]),
    );
    let out = dir.path().join("pair.pdf");
    let o = fewlines(&[
        "mesh",
        s(&input),
        "-o",
        s(&out),
        "--parts",
        "--hidden",
        "--view",
        "0,0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let pdf = String::from_utf8_lossy(&std::fs::read(&out).unwrap()).into_owned();
    for name in ["(lines)", "(hidden)", "(front)", "(back)"] {
        assert!(pdf.contains(&format!("/Name {name}")), "no OCG {name}");
    }
    // lines is followed by the array of its parts in /Order.
    let order = pdf.split("/Order [").nth(1).unwrap();
    let order = &order[..order.find("/OFF").unwrap()];
    assert!(
        order.matches('[').count() >= 2,
        "nested part groups: {order}"
    );
}

#[test]
fn a_gltf_may_not_reach_outside_its_folder_or_the_network() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("model");
    std::fs::create_dir(&folder).unwrap();
    let c = cube(1.0);
    // A FIFO: opening it to read would block, so a run that ends at all
    // never opened it.
    let secret = dir.path().join("secret.bin");
    let made = std::process::Command::new("mkfifo").arg(&secret).status();
    if !made.is_ok_and(|s| s.success()) {
        std::fs::write(&secret, b"secret").unwrap();
    }
    for (name, uri, why) in [
        ("up.gltf", "../secret.bin", "leads outside"),
        (
            "web.gltf",
            "http://127.0.0.1:9/cube.bin",
            "nothing is downloaded",
        ),
        ("abs.gltf", &*s(&secret).to_string(), "absolute path"),
    ] {
        let (json, _) = writers::gltf_parts(&[("cube", &c)], Some(uri));
        let input = put(&folder, name, json);
        let out = folder.join(format!("{name}.svg"));
        let o = fewlines(&["mesh", s(&input), "-o", s(&out)]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{name}: {err}");
        assert!(err.contains(name) && err.contains(why), "{name}: {err}");
        assert!(!out.exists());
    }
    // A buffer beside the file is read.
    let (json, bin) = writers::gltf_parts(&[("cube", &c)], Some("cube%20data.bin"));
    put(&folder, "cube data.bin", bin);
    let input = put(&folder, "beside.gltf", json);
    let r = draw_mesh(&input, &MeshOptions::default()).unwrap();
    assert_eq!(r.drawing.provenance.input_kind, "mesh");
    assert!(!r.drawing.strokes.is_empty());
}

#[test]
fn malformed_files_give_one_line_and_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let c = cube(1.0);
    let n = c.triangles.len();
    let stl = writers::stl_binary(&c);
    let mut glb = writers::glb(&[("cube", &c)]);
    let json_len = u32::from_le_bytes([glb[12], glb[13], glb[14], glb[15]]);
    glb[12..16].copy_from_slice(&(json_len + 4000).to_le_bytes());
    let mut ply_le = writers::ply(&c, Ply::Little, 100, n);
    ply_le.truncate(ply_le.len() - 3);
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "short.stl",
            stl[..stl.len() - 10].to_vec(),
            "truncated binary STL",
        ),
        ("tiny.stl", stl[..40].to_vec(), "truncated binary STL"),
        (
            "faces.ply",
            writers::ply(&c, Ply::Ascii, 8, n + 5),
            "promises 17 `face`",
        ),
        ("verts.ply", ply_le, "promises 100 `vertex`"),
        (
            "fewer.ply",
            writers::ply(&c, Ply::Big, 8, n - 2),
            "after the last element",
        ),
        ("chunk.glb", glb, "chunk 0 claims"),
        (
            "ascii.stl",
            b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n".to_vec(),
            "line 4",
        ),
    ];
    for (name, bytes, why) in cases {
        let input = put(dir.path(), name, bytes);
        let out = dir.path().join(format!("{name}.svg"));
        let o = fewlines(&["mesh", s(&input), "-o", s(&out)]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{name}: {err}");
        assert!(err.contains(name) && err.contains(why), "{name}: {err}");
        assert!(!out.exists(), "{name}: no output file");
    }
}

/// The SVG's width in mm and the silhouette's width in mm on the page.
fn page_and_outline_mm(svg: &str) -> (f64, f64) {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let root = doc.root_element();
    let width_mm: f64 = root
        .attribute("width")
        .unwrap()
        .trim_end_matches("mm")
        .parse()
        .unwrap();
    let view_w: f64 = root
        .attribute("viewBox")
        .unwrap()
        .split(' ')
        .nth(2)
        .unwrap()
        .parse()
        .unwrap();
    let xs: Vec<f64> = doc
        .descendants()
        .filter(|n| {
            n.attribute("id")
                .is_some_and(|i| i.starts_with("silhouette-") && i.ends_with("-c"))
        })
        .flat_map(|n| {
            let d = n.attribute("d").unwrap().replace(['M', 'L', 'C', 'Z'], " ");
            let v: Vec<f64> = d.split_whitespace().map(|t| t.parse().unwrap()).collect();
            v.chunks(2).map(|p| p[0]).collect::<Vec<_>>()
        })
        .collect();
    let span =
        xs.iter().cloned().fold(f64::MIN, f64::max) - xs.iter().cloned().fold(f64::MAX, f64::min);
    (width_mm, span * width_mm / view_w)
}

#[test]
fn model_scale_prints_the_model_to_scale_in_its_units() {
    let dir = tempfile::tempdir().unwrap();
    // A cube 2 m wide: at 1:100 its front face is 20 mm on paper.
    let input = put(
        dir.path(),
        "cube.glb",
        writers::glb(&[("cube", &cube(1.0))]),
    );
    let draw = |scale: &str, extra: &[&str]| {
        let out = dir.path().join("scaled.svg");
        let mut args = vec![
            "mesh",
            s(&input),
            "-o",
            s(&out),
            "--ortho",
            "--view",
            "0,0",
            "--order",
            "2",
            "--model-scale",
            scale,
        ];
        args.extend_from_slice(extra);
        let o = fewlines(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        page_and_outline_mm(&std::fs::read_to_string(&out).unwrap())
    };
    let (page, outline) = draw("1:100", &[]);
    assert!((outline - 20.0).abs() < 0.05, "outline {outline} mm");
    // The canvas spans 2·1.05·R model units, R = √3 m.
    assert!(
        (page - 2.1 * 3f64.sqrt() * 10.0).abs() < 1e-3,
        "page {page} mm"
    );
    let (half, _) = draw("1:200", &[]);
    assert!((half - page / 2.0).abs() < 1e-3);
    // In millimetres (STL's default) the same cube is 2 mm; at 10:1, 20 mm.
    let (_, mm) = draw("10:1", &["--units", "mm"]);
    assert!((mm - 20.0).abs() < 0.05, "{mm}");
    // A page too small for the drawing at that scale is refused.
    let out = dir.path().join("x.pdf");
    let o = fewlines(&[
        "mesh",
        s(&input),
        "-o",
        s(&out),
        "--model-scale",
        "1:1",
        "--page",
        "A4",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--model-scale") && !out.exists());
}
