//! The PDF passes `qpdf --check` and defines every graphics state it uses, has one optional content group per layer,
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

/// `pdf` rendered by pdftoppm at 96 dpi (a canvas pixel per pixel without
/// a physical size), beside it.
fn render_pdf(pdftoppm: &std::path::Path, pdf: &std::path::Path) -> image::RgbImage {
    let prefix = pdf.with_extension("");
    run(
        pdftoppm,
        &[
            "-r",
            "96",
            "-png",
            "-singlefile",
            pdf.to_str().unwrap(),
            prefix.to_str().unwrap(),
        ],
    );
    image::open(prefix.with_extension("png")).unwrap().to_rgb8()
}

/// `pdf` as qpdf's QDF text: streams uncompressed, one object at a time.
fn uncompressed(qpdf: &std::path::Path, pdf: &std::path::Path) -> String {
    let q = pdf.with_extension("qdf.pdf");
    run(
        qpdf,
        &[
            "--qdf",
            "--object-streams=disable",
            pdf.to_str().unwrap(),
            q.to_str().unwrap(),
        ],
    );
    String::from_utf8_lossy(&std::fs::read(&q).unwrap()).into_owned()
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
            // qpdf does not check that each graphics state the content
            // names is in the page's resources; pdftoppm then warns and
            // draws the stroke opaque.
            let text = uncompressed(&qpdf, &p);
            for name in text.lines().filter_map(|l| l.strip_suffix(" gs")) {
                let entry = format!("{name} ");
                assert!(
                    text.lines()
                        .any(|l| l.trim_start().starts_with(&entry) && l.ends_with(" 0 R")),
                    "{what} {style}: graphics state {name} is used but not defined"
                );
            }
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
            let pdf_img = render_pdf(&pdftoppm, &p);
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
    // The (hidden) source image of a photograph is CMYK too.
    let mut d = image_drawing();
    d.source = fewlines::SourceImage::Encoded {
        mime: "image/png",
        bytes: std::fs::read(fixture("fixtures/images/camera.png")).unwrap(),
    };
    std::fs::write(&p, bytes(&d, Format::Pdf, &o)).unwrap();
    std::fs::remove_file(&q).unwrap();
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
    assert!(text.contains("/DeviceCMYK"), "a CMYK source image");
    assert!(!text.contains("/DeviceRGB"), "nothing in RGB");
}

#[test]
fn textured_pdfs_carry_the_paper_and_the_texture_tone() {
    let Some(pdftoppm) = tool("pdftoppm") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let d = image_drawing();
    for style in ["pastel", "sumi", "crayon"] {
        let p = write_pdf(dir.path(), "t.pdf", &d, style, PhysicalSize::Pixels);
        let pdf_img = render_pdf(&pdftoppm, &p);
        let png = bytes(&d, Format::Png, &options(style));
        let png_img = image::load_from_memory(&png).unwrap().to_rgb8();
        let diff = mean_difference(&pdf_img, &png_img);
        eprintln!("{style}: PDF against the PNG preview {diff:.2}/255");
        // The PDF leaves out only the grain's thinning of the strokes.
        assert!(diff < 4.0, "{style}: mean difference {diff:.2}");
    }
}

#[test]
fn a_page_places_the_drawing_alike_in_svg_and_pdf_at_the_styles_widths() {
    let d = mesh_drawing();
    let mut o = options("technical");
    o.size = PhysicalSize::Page(148.0, 210.0);
    o.margin = 15.0;
    let svg = String::from_utf8(bytes(&d, Format::Svg, &o)).unwrap();
    // One user unit is mm_per_px mm: the viewBox is the page in canvas px.
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let root = doc.root_element();
    assert_eq!(root.attribute("width"), Some("148mm"));
    let vb: Vec<f64> = root
        .attribute("viewBox")
        .unwrap()
        .split(' ')
        .map(|v| v.parse().unwrap())
        .collect();
    let mm_per_unit = 148.0 / vb[2];
    assert!((210.0 / vb[3] - mm_per_unit).abs() < 1e-4, "{vb:?}");
    // 256 px inside 118 mm: the canvas is centred inside the margin.
    assert!((256.0 * mm_per_unit - 118.0).abs() < 1e-3, "{mm_per_unit}");
    assert!((-vb[0] * mm_per_unit - 15.0).abs() < 1e-3, "{vb:?}");
    assert!((-vb[1] * mm_per_unit - 46.0).abs() < 1e-3, "{vb:?}");
    // The centre lines carry the style's widths: silhouettes 0.5 mm.
    let widths: Vec<f64> = doc
        .descendants()
        .filter(|n| {
            n.attribute("id")
                .is_some_and(|i| i.starts_with("silhouette-0"))
        })
        .filter(|n| n.attribute("id").is_some_and(|i| i.ends_with("-c")))
        .map(|n| n.attribute("stroke-width").unwrap().parse::<f64>().unwrap() * mm_per_unit)
        .collect();
    assert!(!widths.is_empty());
    for w in widths {
        assert!((w - 0.5).abs() < 0.01, "a silhouette {w} mm wide");
    }
    // And the PDF puts the ink where the SVG does.
    let Some(pdftoppm) = tool("pdftoppm") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("a5.pdf");
    std::fs::write(&p, bytes(&d, Format::Pdf, &o)).unwrap();
    let pdf_img = render_pdf(&pdftoppm, &p);
    let svg_img = image::load_from_memory(&fewlines::render::png::render_svg(&svg, 1.0).unwrap())
        .unwrap()
        .to_rgb8();
    let ink_box = |img: &image::RgbImage| {
        let mut b = (u32::MAX, u32::MAX, 0, 0);
        for (x, y, p) in img.enumerate_pixels() {
            if p[0] < 128 {
                b = (b.0.min(x), b.1.min(y), b.2.max(x), b.3.max(y));
            }
        }
        b
    };
    let (a, b) = (ink_box(&pdf_img), ink_box(&svg_img));
    let near = |u: u32, v: u32| u.abs_diff(v) <= 2;
    assert!(
        near(a.0, b.0) && near(a.1, b.1) && near(a.2, b.2) && near(a.3, b.3),
        "ink at {a:?} in the PDF, {b:?} in the SVG"
    );
    let margin_px = (15.0 / 25.4 * 96.0) as u32;
    assert!(
        b.0 >= margin_px && b.1 >= margin_px,
        "{b:?} inside the margin"
    );
}
