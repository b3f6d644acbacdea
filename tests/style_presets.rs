//! Every preset renders an image drawing and a mesh drawing to SVG, PDF and
//! PNG; PNGs are not blank and differ between styles; outputs are
//! deterministic; physical sizes come out right; bad styles are refused.

mod common_style;

use common_style::*;
use fewlines::render::{Format, PhysicalSize};
use std::process::Command;

const PRESETS: [&str; 6] = ["ink", "pastel", "crayon", "sumi", "technical", "pen"];

/// Share of pixels that differ from the top-left pixel (the paper) by more
/// than 40 levels in some channel.
fn inked_share(png: &[u8]) -> f64 {
    let img = image::load_from_memory(png).expect("png").to_rgb8();
    let paper = *img.get_pixel(0, 0);
    let inked = img
        .pixels()
        .filter(|p| (0..3).any(|c| p[c].abs_diff(paper[c]) > 40))
        .count();
    inked as f64 / (img.width() * img.height()) as f64
}

#[test]
fn every_preset_renders_both_drawings_to_every_format() {
    for (what, drawing) in [("image", image_drawing()), ("mesh", mesh_drawing())] {
        let mut pngs = Vec::new();
        for style in PRESETS {
            let o = options(style);
            let svg = String::from_utf8(bytes(&drawing, Format::Svg, &o)).unwrap();
            let tree = usvg::Tree::from_str(&svg, &usvg::Options::default())
                .unwrap_or_else(|e| panic!("{style} {what}: {e}"));
            assert!(tree.root().has_children(), "{style} {what}");
            for label in ["source", "lines", "centerlines", "guidance"] {
                assert!(
                    svg.contains(&format!("inkscape:label=\"{label}\"")),
                    "{style} {what} {label}"
                );
            }
            let pdf = bytes(&drawing, Format::Pdf, &o);
            assert!(pdf.starts_with(b"%PDF-"), "{style} {what}");
            let png = bytes(&drawing, Format::Png, &o);
            let share = inked_share(&png);
            assert!(share > 0.005, "{style} {what}: PNG is blank ({share})");
            pngs.push((style, png));
        }
        for i in 0..pngs.len() {
            for j in i + 1..pngs.len() {
                assert_ne!(
                    pngs[i].1, pngs[j].1,
                    "{what}: {} and {} look alike",
                    pngs[i].0, pngs[j].0
                );
            }
        }
    }
}

#[test]
fn identical_input_gives_identical_bytes() {
    let d = image_drawing();
    for style in ["pastel", "technical"] {
        let mut o = options(style);
        o.size = PhysicalSize::Page(210.0, 297.0);
        for f in [Format::Svg, Format::Pdf, Format::Png] {
            assert_eq!(bytes(&d, f, &o), bytes(&d, f, &o), "{style} {f:?}");
        }
    }
}

#[test]
fn svg_physical_size_keeps_the_pixel_grid() {
    let d = image_drawing();
    let mut o = options("ink");
    o.size = PhysicalSize::Page(210.0, 297.0);
    let svg = String::from_utf8(bytes(&d, Format::Svg, &o)).unwrap();
    // A page: the viewBox is the page in canvas pixels (190 mm for 256 px
    // inside the 10 mm margin), the canvas at the origin of user space.
    let s = 256.0 / 190.0;
    let vb = format!(
        "viewBox=\"{} {} {} {}\"",
        fewlines::render::svg::num(-10.0 * s),
        fewlines::render::svg::num(-53.5 * s),
        fewlines::render::svg::num(210.0 * s),
        fewlines::render::svg::num(297.0 * s)
    );
    assert!(
        svg.contains(&format!("width=\"210mm\" height=\"297mm\" {vb}")),
        "{}",
        &svg[..400]
    );
    o.size = PhysicalSize::Width(120.0);
    let svg = String::from_utf8(bytes(&d, Format::Svg, &o)).unwrap();
    assert!(svg.contains("width=\"120mm\" height=\"120mm\" viewBox=\"0 0 256 256\""));
    let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).unwrap();
    assert!((tree.size().width() - 120.0 * 96.0 / 25.4).abs() < 0.5);
}

#[test]
fn grain_defs_follow_the_metadata_and_passes_keep_ids() {
    let d = image_drawing();
    let svg = String::from_utf8(bytes(&d, Format::Svg, &options("pastel"))).unwrap();
    let meta_end = svg.find("</metadata>").unwrap();
    let defs = svg.find("<defs id=\"fewlines-defs\">").expect("defs");
    let source = svg.find("id=\"layer-source\"").unwrap();
    assert!(meta_end < defs && defs < source);
    assert!(svg.contains("mask=\"url(#fewlines-grain)\""));
    assert!(svg.contains("id=\"image-0001\"") && svg.contains("id=\"image-0001-p2\""));
    let ink = String::from_utf8(bytes(&d, Format::Svg, &options("ink"))).unwrap();
    assert!(!ink.contains("fewlines-defs"), "ink needs no defs");
    assert_eq!(
        ink,
        fewlines::render::svg::to_string(&d),
        "ink is the default style"
    );
}

#[test]
fn technical_dashes_hidden_lines_at_iso_widths() {
    let d = mesh_drawing();
    assert!(
        d.strokes.iter().any(|s| !s.visible),
        "the fixture has hidden lines"
    );
    let mut o = options("technical");
    // A metre wide, so the 3 mm dashes are short against the canvas's strokes.
    o.size = PhysicalSize::Width(1000.0);
    let svg = String::from_utf8(bytes(&d, Format::Svg, &o)).unwrap();
    let hidden = &svg
        [svg.find("id=\"layer-hidden\"").unwrap()..svg.find("id=\"layer-centerlines\"").unwrap()];
    let paths = hidden.matches("<path ").count();
    let subpaths = hidden.matches(" d=\"M").count() + hidden.matches(" M").count();
    assert!(
        paths > 0 && subpaths > 2 * paths,
        "hidden lines are dashed: {subpaths} dashes in {paths} paths"
    );
}

fn cli(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_fewlines"))
        .args(args)
        .output()
        .expect("run fewlines")
}

#[test]
fn bad_styles_exit_2_with_one_line_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.svg");
    let input = fixture("fixtures/images/disk.png");
    let r = cli(&[input.to_str().unwrap(), "-o", out.to_str().unwrap()]
        .iter()
        .fold(vec!["image"], |mut v, a| {
            v.push(a);
            v
        })
        .into_iter()
        .chain(["--style", "charcoal"])
        .collect::<Vec<_>>());
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("charcoal") && err.contains("ink, pastel, crayon, sumi, technical, pen"),
        "{err}"
    );
    assert!(!out.exists());

    let bad = dir.path().join("mine.toml");
    std::fs::write(&bad, "colour = \"#112233\"\n[opacity]\ngamma = \"steep\"\n").unwrap();
    let r = cli(&[
        "image",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--style",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("mine.toml") && err.contains("line 3") && err.contains("opacity.gamma"),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn styles_command_lists_every_preset() {
    let r = cli(&["styles"]);
    assert!(r.status.success());
    let text = String::from_utf8_lossy(&r.stdout);
    assert_eq!(text.lines().count(), PRESETS.len());
    for (line, name) in text.lines().zip(PRESETS) {
        assert!(
            line.starts_with(name) && line.len() > name.len() + 10,
            "{line}"
        );
    }
}
