//! The effects of user guidance (image paper §6, Figs. 5 and 8) on the
//! fixture saved by Inkscape 1.2 (`fixtures/guide/edited-inkscape.svg`,
//! made as `fixtures/README.md` says): each guide curve changes the lines
//! near it, and the same document without the guides does not.

mod common;

use common::GUIDE_FIXTURE as FIXTURE;
use fewlines::guide::{self, Rerun};
use fewlines::render::OutputSettings;
use fewlines::Drawing;
use kurbo::{ParamCurve, Point, Shape};
use std::path::Path;

fn fixture() -> String {
    std::fs::read_to_string(FIXTURE).unwrap()
}

/// Re-runs `text` with the options stored in the fixture: the defaults and
/// `--keep-details` (the soft band's large feature scale would otherwise
/// push the sharp edges under f_l, §5.2), and the default guide radius h_b.
fn rerun(text: &str) -> Rerun {
    let edited = guide::Edited::parse(Path::new("edited-inkscape.svg"), text, None).unwrap();
    let mut opts = edited.stored_options().unwrap();
    assert!(opts.keep_details);
    // T_h between the weak step's salience without guides (about 0.08) and
    // with them (about 0.16), as the fixture's T_l/T_h were for clusters.
    opts.ridge_high = 0.12;
    assert_eq!(opts.guide_radius_or_default(), 7.0);
    edited.rerun(&opts, &OutputSettings::default()).unwrap()
}

/// The document with the guide curves whose ids are listed taken out.
fn without(text: &str, ids: &[&str]) -> String {
    let doc = roxmltree::Document::parse(text).unwrap();
    let mut cuts: Vec<_> = doc
        .descendants()
        .filter(|n| n.attribute("id").is_some_and(|id| ids.contains(&id)))
        .map(|n| n.range())
        .collect();
    assert_eq!(cuts.len(), ids.len());
    cuts.sort_by_key(|r| std::cmp::Reverse(r.start));
    let mut out = text.to_string();
    for r in cuts {
        out.replace_range(r, "");
    }
    out
}

const ALL_GUIDES: [&str; 3] = ["guide-weak", "guide-gap", "guide-turn"];

/// Points along every stroke's centre curve, 20 per segment, with the
/// stroke's index.
fn samples(d: &Drawing) -> Vec<(usize, Point)> {
    d.strokes
        .iter()
        .enumerate()
        .flat_map(|(k, s)| {
            s.curve
                .segments()
                .flat_map(|seg| (0..=20).map(move |i| seg.eval(f64::from(i) / 20.0)))
                .map(move |p| (k, p))
                .collect::<Vec<_>>()
        })
        .collect()
}

/// The strokes running along y ≈ `y` (within 3 px) for more than `len` px
/// at x > `x0`, as their x extents there.
fn along(d: &Drawing, y: f64, x0: f64, len: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for k in 0..d.strokes.len() {
        let xs: Vec<f64> = samples(d)
            .into_iter()
            .filter(|(i, p)| *i == k && (p.y - y).abs() < 3.0 && p.x > x0)
            .map(|(_, p)| p.x)
            .collect();
        let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if hi - lo > len {
            out.push((lo, hi));
        }
    }
    out
}

#[test]
fn a_weak_edge_gets_a_stroke_only_with_guidance() {
    // Fig. 8: the step at y = 90 is 0.16 deep against 0.6 elsewhere; its
    // likelihood is under T_h without guidance.
    let plain = rerun(&without(&fixture(), &ALL_GUIDES));
    let none = along(&plain.drawing, 90.0, 0.0, 20.0);
    assert!(none.is_empty(), "{none:?}");
    let guided = rerun(&without(&fixture(), &["guide-gap", "guide-turn"]));
    let strokes = along(&guided.drawing, 90.0, 0.0, 60.0);
    assert_eq!(strokes.len(), 1, "{strokes:?}");
    assert!(strokes[0].0 < 20.0 && strokes[0].1 > 170.0, "{strokes:?}");
}

#[test]
fn a_guide_across_a_gap_joins_two_collinear_segments() {
    // Fig. 5a–c: the blocks' lower edges at y = 60 have a 9 px gap at x = 96.
    let plain = rerun(&without(&fixture(), &ALL_GUIDES));
    let parts = along(&plain.drawing, 60.0, 0.0, 40.0);
    assert_eq!(parts.len(), 2, "{parts:?}");
    assert!(
        parts.iter().all(|(a, b)| *b < 96.0 || *a > 96.0),
        "{parts:?}"
    );
    let guided = rerun(&without(&fixture(), &["guide-weak", "guide-turn"]));
    let joined = along(&guided.drawing, 60.0, 0.0, 40.0);
    assert_eq!(joined.len(), 1, "{joined:?}");
    assert!(joined[0].0 < 25.0 && joined[0].1 > 165.0, "{joined:?}");
}

/// The direction in degrees of the stroke along y ≈ 136 between x = 86 and
/// x = 106, around where the guide crosses it (positive: y grows with x),
/// from the stroke's ridge samples: the turn is a fraction of a pixel over
/// 20 px, within what the centre line's refit may straighten.
fn angle_at_crossing(d: &Drawing) -> f64 {
    let near = |x: f64| {
        d.strokes
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|p| (p.y - 136.0).abs() < 4.0)
            .min_by(|a, b| (a.x - x).abs().total_cmp(&(b.x - x).abs()))
            .unwrap()
    };
    let (a, b) = (near(86.0), near(106.0));
    (b.y - a.y).atan2(b.x - a.x).to_degrees()
}

#[test]
fn a_guide_at_20_degrees_turns_the_stroke_toward_it() {
    // Fig. 5d–f: the band's top edge at y = 136 is level; the guide crosses
    // it at x = 96 rising 20° (y grows with x).
    let plain = rerun(&without(&fixture(), &ALL_GUIDES));
    let level = angle_at_crossing(&plain.drawing);
    assert!(level.abs() < 0.2, "{level}°");
    let text = without(&fixture(), &["guide-weak", "guide-gap"]);
    let turned = angle_at_crossing(&rerun(&text).drawing);
    assert!(turned > 1.0, "{turned}°");
    // The mirror image of the guide turns the stroke the other way.
    let (a, b) = (
        "M 58.412,122.319 L 133.588,149.681",
        "M 58.412,149.681 L 133.588,122.319",
    );
    assert!(text.contains(a));
    let mirrored = angle_at_crossing(&rerun(&text.replace(a, b)).drawing);
    assert!(mirrored < -1.0, "{mirrored}°");
}

#[test]
fn guides_change_only_the_lines_near_them_and_are_never_drawn() {
    let plain = rerun(&without(&fixture(), &ALL_GUIDES)).drawing;
    let guided = rerun(&fixture()).drawing;
    // The right side of the right block (x = 176, y < 58) is far from every
    // guide: its stroke keeps its place, and its width and opacity within
    // 1 % (they are normalised over the image, §8, by extremes now taken
    // outside the guides' kernels).
    let rect = |d: &Drawing| {
        d.strokes
            .iter()
            .filter(|s| {
                let b = s.curve.bounding_box();
                b.x0 > 170.0 && b.y1 < 60.0
            })
            .cloned()
            .collect::<Vec<_>>()
    };
    let (before, after) = (rect(&plain), rect(&guided));
    assert_eq!(before.len(), 1);
    assert_eq!(after.len(), 1);
    let (a, b) = (&before[0], &after[0]);
    assert_eq!(a.curve.elements().len(), b.curve.elements().len());
    for (p, q) in a.points.iter().zip(&b.points) {
        assert!(p.distance(*q) < 0.01, "{p:?} {q:?}");
    }
    assert!(
        (a.width / b.width - 1.0).abs() < 0.01,
        "{} {}",
        a.width,
        b.width
    );
    assert!((a.opacity - b.opacity).abs() < 0.01);
    // No stroke runs along the part of the 20° guide away from any edge.
    let a = 20f64.to_radians();
    let off_edge = Point::new(96.0 - 30.0 * a.cos(), 136.0 - 30.0 * a.sin());
    assert!(samples(&guided)
        .iter()
        .all(|(_, p)| p.distance(off_edge) > 3.0));
}
