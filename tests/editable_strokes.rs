//! `--editable-strokes`: each solid stroke also carries an Inkscape Power
//! Stroke path effect whose knots reproduce the baked outline. Without
//! Inkscape: the markup is complete and the outlines are the same as
//! without the option. With Inkscape (CI installs it): Inkscape recomputes
//! the outlines from the effects to what the SVG holds, and an edited knot
//! or width moves the outline.

mod common_style;

use common_style::*;
use fewlines::render::{Format, OutputOptions};
use fewlines::Drawing;
use kurbo::{BezPath, ParamCurve, Point, Shape};
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

/// `style`'s output options with or without power strokes.
fn editable(style: &str, on: bool) -> OutputOptions {
    OutputOptions {
        editable_strokes: on,
        ..options(style)
    }
}

fn svg_text(drawing: &Drawing, o: &OutputOptions) -> String {
    String::from_utf8(bytes(drawing, Format::Svg, o)).unwrap()
}

/// `d` of every path in the `lines` and `hidden` layers, by id.
fn outlines(svg: &str) -> BTreeMap<String, String> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    doc.descendants()
        .filter(|n| n.has_tag_name("path"))
        .filter(|n| {
            n.ancestors()
                .any(|a| matches!(a.attribute("id"), Some("layer-lines" | "layer-hidden")))
        })
        .map(|n| {
            (
                n.attribute("id").unwrap().to_string(),
                n.attribute("d").unwrap().to_string(),
            )
        })
        .collect()
}

const INKSCAPE_NS: &str = "http://www.inkscape.org/namespaces/inkscape";

/// A path effect as written: its knots and cap.
struct Effect {
    knots: Vec<(f64, f64)>,
    cap: String,
}

/// Every path effect of `svg` by the id of the path that uses it, with
/// that path's centre line.
fn effects(svg: &str) -> BTreeMap<String, (Effect, BezPath)> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let by_id: BTreeMap<&str, roxmltree::Node> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "path-effect")
        .map(|n| (n.attribute("id").unwrap(), n))
        .collect();
    doc.descendants()
        .filter_map(|p| {
            let href = p.attribute((INKSCAPE_NS, "path-effect"))?;
            let e = by_id[href.trim_start_matches('#')];
            assert_eq!(e.attribute("effect"), Some("powerstroke"));
            let knots = e
                .attribute("offset_points")
                .unwrap()
                .split(" | ")
                .map(|kv| {
                    let (t, w) = kv.split_once(',').unwrap();
                    (t.parse().unwrap(), w.parse().unwrap())
                })
                .collect();
            let cap = e.attribute("start_linecap_type").unwrap().to_string();
            let centre = BezPath::from_svg(p.attribute((INKSCAPE_NS, "original-d")).unwrap())
                .expect("original-d parses");
            Some((
                p.attribute("id").unwrap().to_string(),
                (Effect { knots, cap }, centre),
            ))
        })
        .collect()
}

#[test]
fn every_solid_stroke_carries_a_power_stroke_and_keeps_its_outline() {
    let mut dashed_seen = 0;
    for (what, drawing) in [("image", image_drawing()), ("mesh", mesh_drawing())] {
        for style in ["ink", "pastel", "technical"] {
            let plain = svg_text(&drawing, &editable(style, false));
            let power = svg_text(&drawing, &editable(style, true));
            assert!(!plain.contains("powerstroke"), "{what} {style}");
            assert!(power.contains("powerstroke"), "{what} {style}");
            // The baked outlines are the very same: other programs draw what
            // they drew before.
            let baked = outlines(&power);
            assert!(!baked.is_empty(), "{what} {style}");
            assert_eq!(outlines(&plain), baked, "{what} {style}");
            let effects = effects(&power);
            let marks = baked.len();
            // Every mark but the dashed ones (hidden lines).
            let o = editable(style, true);
            let px_per_mm = o.placement(&drawing).unwrap().px_per_mm();
            let dashed = fewlines::style::resolve(&drawing, &o.style, px_per_mm)
                .iter()
                .flatten()
                .filter(|m| m.pieces.len() != 1)
                .count();
            dashed_seen += dashed;
            assert_eq!(effects.len(), marks - dashed, "{what} {style}");
            for (id, (e, centre)) in &effects {
                let segments = centre.segments().count() as f64;
                assert!(!e.knots.is_empty(), "{id}");
                for (t, w) in &e.knots {
                    assert!(*t > 0.0 && *t < segments, "{id}: knot at {t} of {segments}");
                    assert!(*w > 0.0 && *w < 20.0, "{id}: half-width {w}");
                }
                assert!(e.knots.windows(2).all(|k| k[0].0 < k[1].0), "{id}");
                assert!(["zerowidth", "round"].contains(&e.cap.as_str()), "{id}");
            }
            // resvg draws the two files alike.
            let a = fewlines::render::png::render_svg(&plain, 1.0).unwrap();
            let b = fewlines::render::png::render_svg(&power, 1.0).unwrap();
            assert_eq!(a, b, "{what} {style}");
        }
    }
    assert!(
        dashed_seen > 0,
        "the mesh's hidden lines are dashed in some style"
    );
}

/// Inkscape's own recomputation of every path effect of `input`, exported
/// as plain SVG to `output`; the number of effects it failed on (it keeps
/// the baked outline of those).
fn inkscape_recompute(inkscape: &Path, input: &Path, output: &Path) -> usize {
    let actions = format!(
        "select-all:all;transform-translate:0,0;export-filename:{};export-plain-svg;export-do",
        output.display()
    );
    let out = Command::new(inkscape)
        .arg(input)
        .arg(format!("--actions={actions}"))
        .output()
        .expect("run inkscape");
    assert!(out.status.success() && output.is_file(), "inkscape failed");
    String::from_utf8_lossy(&out.stderr)
        .matches("Exception during LPE")
        .count()
}

fn rgb(png: &[u8]) -> image::RgbImage {
    image::load_from_memory(png).unwrap().to_rgb8()
}

#[test]
fn inkscape_recomputes_the_outlines_the_svg_holds() {
    let Some(inkscape) = tool("inkscape") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    // Power strokes Inkscape failed on, of all.
    let mut all = (0, 0);
    for (what, drawing) in [("image", image_drawing()), ("mesh", mesh_drawing())] {
        for style in ["ink", "pastel"] {
            let power = svg_text(&drawing, &editable(style, true));
            let input = dir.path().join(format!("{what}-{style}.svg"));
            let output = dir.path().join(format!("{what}-{style}-inkscape.svg"));
            std::fs::write(&input, &power).unwrap();
            let failed = inkscape_recompute(&inkscape, &input, &output);
            let total = effects(&power).len();
            all.0 += failed;
            all.1 += total;
            let recomputed = std::fs::read_to_string(&output).unwrap();
            let baked = outlines(&power);
            let changed = outlines(&recomputed)
                .iter()
                .filter(|(id, d)| baked.get(*id) != Some(*d))
                .count();
            assert!(
                changed + failed >= total,
                "{what} {style}: {changed} recomputed"
            );
            let ours = rgb(&fewlines::render::png::render_svg(&power, 1.0).unwrap());
            let theirs = rgb(&fewlines::render::png::render_svg(&recomputed, 1.0).unwrap());
            let diff = mean_difference(&ours, &theirs);
            eprintln!("{what} {style}: {total} power strokes, {failed} failed, mean difference {diff:.3}/255");
            assert!(diff < 0.5, "{what} {style}: mean difference {diff:.3}/255");
        }
    }
    // Inkscape 1.2's offset throws on about one stroke in a hundred
    // (src/style/power.rs) and keeps the baked outline; allow 3 %.
    assert!(
        all.0 * 100 <= 3 * all.1,
        "Inkscape failed on {} of {} power strokes",
        all.0,
        all.1
    );
}

/// The id and effect of the longest open stroke of `svg`.
fn longest_open(svg: &str) -> (String, Effect, BezPath) {
    let (id, (e, centre)) = effects(svg)
        .into_iter()
        .filter(|(_, (e, _))| e.cap == "zerowidth")
        .max_by(|a, b| {
            let len = |p: &BezPath| {
                p.segments()
                    .map(|s| (s.end() - s.start()).hypot())
                    .sum::<f64>()
            };
            len(&a.1 .1).total_cmp(&len(&b.1 .1))
        })
        .expect("an open stroke");
    (id, e, centre)
}

/// The outline `d` of path `id` in `svg`, parsed.
fn outline_of(svg: &str, id: &str) -> BezPath {
    BezPath::from_svg(&outlines(svg)[id]).expect("outline parses")
}

fn nearest(path: &BezPath, p: Point) -> f64 {
    path.segments()
        .flat_map(|s| (0..=32).map(move |i| s.eval(f64::from(i) / 32.0)))
        .map(|q| (q - p).hypot())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn an_edited_knot_or_width_moves_the_outline_in_inkscape() {
    let Some(inkscape) = tool("inkscape") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let power = svg_text(&image_drawing(), &editable("ink", true));
    let (id, effect, centre) = longest_open(&power);
    let before = outline_of(&power, &id);

    // Drag the end node 12 px away, as the node tool would.
    let end = centre.segments().last().unwrap().end();
    let moved = end + kurbo::Vec2::new(12.0, 12.0);
    let mut edited_centre = centre.clone();
    if let Some(kurbo::PathEl::CurveTo(_, p2, p3)) = edited_centre.elements_mut().last_mut() {
        *p2 += moved - end;
        *p3 = moved;
    }
    let old_d = fewlines::render::svg::path_data(&centre);
    let new_d = fewlines::render::svg::path_data(&edited_centre);
    // Triple every width knot, as dragging the width handles would.
    let old_points: Vec<String> = effect
        .knots
        .iter()
        .map(|(t, w)| format!("{},{}", num(*t), num(*w)))
        .collect();
    let new_points: Vec<String> = effect
        .knots
        .iter()
        .map(|(t, w)| format!("{},{}", num(*t), num(3.0 * w)))
        .collect();
    let knot_edit = power.replacen(
        &format!("inkscape:original-d=\"{old_d}\""),
        &format!("inkscape:original-d=\"{new_d}\""),
        1,
    );
    assert_ne!(
        knot_edit, power,
        "the centre line is in the file as written"
    );
    let width_edit = power.replacen(&old_points.join(" | "), &new_points.join(" | "), 1);
    assert_ne!(width_edit, power, "the knots are in the file as written");

    let input = dir.path().join("knot.svg");
    let output = dir.path().join("knot-inkscape.svg");
    std::fs::write(&input, &knot_edit).unwrap();
    inkscape_recompute(&inkscape, &input, &output);
    let after = outline_of(&std::fs::read_to_string(&output).unwrap(), &id);
    assert!(
        nearest(&before, moved) > 10.0,
        "the baked outline ends elsewhere"
    );
    let reach = nearest(&after, moved);
    assert!(
        reach < 1.0,
        "the recomputed outline ends {reach:.2} px from the moved node"
    );

    let input = dir.path().join("width.svg");
    let output = dir.path().join("width-inkscape.svg");
    std::fs::write(&input, &width_edit).unwrap();
    inkscape_recompute(&inkscape, &input, &output);
    let wide = outline_of(&std::fs::read_to_string(&output).unwrap(), &id);
    let ratio = wide.area().abs() / before.area().abs();
    assert!(
        (2.4..3.6).contains(&ratio),
        "tripled knots gave {ratio:.2}× the area"
    );
}

fn num(v: f64) -> String {
    fewlines::render::svg::num(v)
}

#[test]
fn a_guide_rerun_keeps_the_power_strokes_and_a_plain_drawing_has_none() {
    let dir = tempfile::tempdir().unwrap();
    let first = dir.path().join("first.svg");
    let again = dir.path().join("again.svg");
    let exe = env!("CARGO_BIN_EXE_fewlines");
    let disk = fixture("fixtures/images/disk.png");
    let run = |args: &[&str]| {
        let out = Command::new(exe).args(args).output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    let path = |p: &Path| p.to_str().unwrap().to_string();
    run(&[
        "image",
        &path(&disk),
        "-o",
        &path(&first),
        "--editable-strokes",
    ]);
    let written = std::fs::read_to_string(&first).unwrap();
    assert!(!effects(&written).is_empty());
    assert!(
        written.contains("editable-strokes&quot;:true"),
        "the provenance records it"
    );
    // The options stored in the drawing bring the power strokes back.
    run(&["guide", &path(&first), "-o", &path(&again)]);
    let rerun = std::fs::read_to_string(&again).unwrap();
    assert_eq!(effects(&rerun).len(), effects(&written).len());
    // A drawing without the option stores nothing about it.
    let plain = dir.path().join("plain.svg");
    run(&["image", &path(&disk), "-o", &path(&plain)]);
    let plain = std::fs::read_to_string(&plain).unwrap();
    assert!(!plain.contains("editable-strokes") && !plain.contains("powerstroke"));
}
