//! The PDF passes `qpdf --check`, has one optional content group per layer,
//! renders with `pdftoppm` like resvg renders the SVG, has the asked-for
//! physical size, and writes black as K only with `--cmyk`.

mod common_style;

use common_style::*;
use fewlines::render::{Format, PhysicalSize};
use fewlines::Drawing;

/// Mean difference (0..255 per channel) allowed between pdftoppm's rendering
/// of the PDF and resvg's rendering of the SVG: both anti-alias the same
/// outlines a little differently along every edge.
const RENDER_TOLERANCE: f64 = 1.5;

fn write_pdf(
    dir: &std::path::Path,
    name: &str,
    d: &Drawing,
    style: &str,
    size: PhysicalSize,
) -> std::path::PathBuf {
    let mut o = options(style);
    o.size = size;
    let path = dir.join(name);
    std::fs::write(&path, bytes(d, Format::Pdf, &o)).unwrap();
    path
}

#[test]
fn every_preset_passes_qpdf_check() {
    let Some(qpdf) = tool("qpdf") else { return };
    let dir = tempfile::tempdir().unwrap();
    for (what, d) in [("image", image_drawing()), ("mesh", mesh_drawing())] {
        for style in ["ink", "pastel", "crayon", "sumi", "technical", "pen"] {
            let p = write_pdf(
                dir.path(),
                &format!("{what}-{style}.pdf"),
                &d,
                style,
                PhysicalSize::Page(210.0, 297.0),
            );
            let out = run(&qpdf, &["--check", p.to_str().unwrap()]);
            assert!(
                out.contains("No syntax or stream encoding errors"),
                "{what} {style}: {out}"
            );
        }
    }
}

#[test]
fn one_optional_content_group_per_layer() {
    let Some(qpdf) = tool("qpdf") else { return };
    let dir = tempfile::tempdir().unwrap();
    for (d, layers) in [
        (
            image_drawing(),
            vec!["source", "lines", "centerlines", "guidance"],
        ),
        (
            mesh_drawing(),
            vec!["source", "lines", "hidden", "centerlines", "guidance"],
        ),
    ] {
        let p = write_pdf(dir.path(), "x.pdf", &d, "ink", PhysicalSize::Pixels);
        let json = run(&qpdf, &["--json", p.to_str().unwrap()]);
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let objects = v["qpdf"][1].as_object().expect("objects");
        let mut names: Vec<String> = objects
            .values()
            .filter(|o| o["value"]["/Type"] == "/OCG")
            .map(|o| {
                o["value"]["/Name"]
                    .as_str()
                    .unwrap_or("")
                    .trim_start_matches("u:")
                    .to_string()
            })
            .collect();
        names.sort();
        let mut want: Vec<String> = layers.iter().map(|s| s.to_string()).collect();
        want.sort();
        assert_eq!(names, want);
        let svg = String::from_utf8(bytes(&d, Format::Svg, &options("ink"))).unwrap();
        for l in &layers {
            assert!(
                svg.contains(&format!("inkscape:label=\"{l}\"")),
                "SVG has layer {l}"
            );
        }
    }
}

#[test]
fn pdftoppm_matches_resvg_on_the_svg() {
    let Some(pdftoppm) = tool("pdftoppm") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    for (what, d) in [("image", image_drawing()), ("mesh", mesh_drawing())] {
        for style in ["ink", "technical"] {
            // Without a physical size a canvas pixel is 1/96 in, so 96 dpi
            // gives the canvas's pixel grid.
            let p = write_pdf(dir.path(), "r.pdf", &d, style, PhysicalSize::Pixels);
            let prefix = dir.path().join("r");
            run(
                &pdftoppm,
                &[
                    "-r",
                    "96",
                    "-png",
                    "-singlefile",
                    p.to_str().unwrap(),
                    prefix.to_str().unwrap(),
                ],
            );
            let pdf_img = image::open(dir.path().join("r.png")).unwrap().to_rgb8();
            let svg = String::from_utf8(bytes(&d, Format::Svg, &options(style))).unwrap();
            let svg_png = fewlines::render::png::render_svg(&svg, 1.0).unwrap();
            let svg_img = image::load_from_memory(&svg_png).unwrap().to_rgb8();
            let diff = mean_difference(&pdf_img, &svg_img);
            eprintln!("{what} {style}: mean difference {diff:.3}");
            assert!(
                diff < RENDER_TOLERANCE,
                "{what} {style}: mean difference {diff}"
            );
        }
    }
}

#[test]
fn a4_is_210_by_297_mm_and_width_sets_the_page() {
    let Some(pdfinfo) = tool("pdfinfo") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let d = image_drawing();
    let p = write_pdf(
        dir.path(),
        "a4.pdf",
        &d,
        "ink",
        PhysicalSize::Page(210.0, 297.0),
    );
    let info = run(&pdfinfo, &[p.to_str().unwrap()]);
    assert!(info.contains("595.276 x 841.89 pts (A4)"), "{info}");
    assert!(info.contains("Pages:           1"), "{info}");
    let p = write_pdf(dir.path(), "w.pdf", &d, "ink", PhysicalSize::Width(120.0));
    let info = run(&pdfinfo, &[p.to_str().unwrap()]);
    assert!(info.contains("340.157 x 340.157 pts"), "{info}");
}

#[test]
fn cmyk_writes_black_as_k_only() {
    let Some(qpdf) = tool("qpdf") else { return };
    let dir = tempfile::tempdir().unwrap();
    let d = mesh_drawing();
    let mut o = options("technical");
    o.cmyk = true;
    let p = dir.path().join("k.pdf");
    std::fs::write(&p, bytes(&d, Format::Pdf, &o)).unwrap();
    let q = dir.path().join("q.pdf");
    run(
        &qpdf,
        &[
            "--qdf",
            "--object-streams=disable",
            p.to_str().unwrap(),
            q.to_str().unwrap(),
        ],
    );
    let text = String::from_utf8_lossy(&std::fs::read(&q).unwrap()).into_owned();
    assert!(text.contains("0 0 0 1 k"), "black fills as K");
    assert!(
        !text.contains(" rg\n") && !text.contains(" RG\n"),
        "no RGB colours"
    );
}
