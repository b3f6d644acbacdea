//! What the PNG preview shows is what the SVG holds: for every preset, the
//! SVG rendered by resvg is within 4/255 mean difference of the PNG, on an
//! image drawing and on a mesh drawing with hidden lines; the paper colour
//! and grain, the stroke texture and the hidden lines are in both.

mod common_style;

use common_style::*;
use fewlines::render::Format;

const PRESETS: [&str; 6] = ["ink", "pastel", "crayon", "sumi", "technical", "pen"];

/// The largest mean difference (per channel, 0..255) allowed.
const TOLERANCE: f64 = 4.0;

fn rgb(png: &[u8]) -> image::RgbImage {
    image::load_from_memory(png).expect("png").to_rgb8()
}

#[test]
fn every_preset_previews_what_its_svg_holds() {
    let mut worst = (0.0, "");
    for (what, drawing) in [("image", image_drawing()), ("mesh", mesh_drawing())] {
        for style in PRESETS {
            let o = options(style);
            let png = rgb(&bytes(&drawing, Format::Png, &o));
            let svg = String::from_utf8(bytes(&drawing, Format::Svg, &o)).unwrap();
            let svg_png = rgb(&fewlines::render::png::render_svg(&svg, 1.0).unwrap());
            let diff = mean_difference(&png, &svg_png);
            eprintln!("{what} {style}: mean difference {diff:.2}/255");
            assert!(
                diff < TOLERANCE,
                "{what} {style}: mean difference {diff:.2}/255"
            );
            if diff > worst.0 {
                worst = (diff, style);
            }
        }
    }
    eprintln!("worst: {} {:.2}", worst.1, worst.0);
}

#[test]
fn the_png_draws_hidden_lines_as_the_style_says() {
    let mut o = fewlines::mesh::MeshOptions::default();
    (o.view.width, o.view.height, o.hidden) = (256, 256, true);
    let d = fewlines::mesh::draw_mesh(&fixture("fixtures/meshes/fat-torus.obj"), &o)
        .expect("torus fixture")
        .drawing;
    let mut without = d.clone();
    without.strokes.retain(|s| s.visible);
    assert!(
        without.strokes.len() < d.strokes.len(),
        "the fixture has hidden lines"
    );
    for style in ["technical", "pastel"] {
        let o = options(style);
        let with = rgb(&bytes(&d, Format::Png, &o));
        let bare = rgb(&bytes(&without, Format::Png, &o));
        let changed = with
            .pixels()
            .zip(bare.pixels())
            .filter(|(a, b)| (0..3).any(|c| a[c].abs_diff(b[c]) > 10))
            .count();
        assert!(
            changed > 100,
            "{style}: hidden lines change {changed} pixels"
        );
    }
}

#[test]
fn textured_svgs_carry_paper_grain_and_texture_tone() {
    let d = image_drawing();
    let svg = String::from_utf8(bytes(&d, Format::Svg, &options("pastel"))).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let by_id = |id: &str| doc.descendants().find(|n| n.attribute("id") == Some(id));
    let paper = by_id("layer-paper").expect("a paper layer");
    assert_eq!(
        paper.attribute(("http://www.inkscape.org/namespaces/inkscape", "label")),
        Some("paper")
    );
    assert_eq!(
        by_id("paper-colour").unwrap().attribute("fill"),
        Some("#fbf7ee")
    );
    assert!(by_id("fewlines-grain-tile").is_some() && by_id("fewlines-grain").is_some());
    // The stroke texture's mean coverage is in each path's opacity: a
    // stroke of opacity 1 is drawn at 1 − 0.7 · (1 − mean texel) < 0.8.
    let opacities: Vec<f64> = by_id("layer-lines")
        .unwrap()
        .descendants()
        .filter_map(|n| n.attribute("fill-opacity"))
        .map(|v| v.parse().unwrap())
        .collect();
    let top = opacities.iter().cloned().fold(0.0, f64::max);
    assert!(top > 0.3 && top < 0.8, "strongest opacity {top}");
    let ink = String::from_utf8(bytes(&d, Format::Svg, &options("ink"))).unwrap();
    assert!(!ink.contains("layer-paper") && !ink.contains("fewlines-defs"));
}
