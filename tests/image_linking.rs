//! Contour linking (the default) and the paper's linking on pictures whose
//! strokes are known: closed outlines, crossings, junctions, gaps, a grid of
//! disks on texture, and the nesting of stroke sets across T_h.

use fewlines::pipeline::backend::Backend;
mod common;

use common::picture;
use fewlines::pipeline::{draw_image, ImagePipeline};
use fewlines::raster::link::Linking;
use fewlines::raster::ImageOptions;
use fewlines::Drawing;
use image::DynamicImage;
use kurbo::{ParamCurve, ParamCurveArclen, Point};

/// Points along a stroke's curve, 20 per segment.
/// Points about 1 px apart along a stroke's curve (so a count is a length).
fn points(s: &fewlines::Stroke) -> Vec<Point> {
    s.curve
        .segments()
        .flat_map(|seg| {
            let n = (seg.arclen(0.1).ceil() as usize).max(1);
            (0..n).map(move |k| seg.eval(k as f64 / n as f64))
        })
        .collect()
}

/// Length of a stroke's curve in pixels.
fn length(s: &fewlines::Stroke) -> f64 {
    s.curve.segments().map(|seg| seg.arclen(0.1)).sum()
}

/// Distance from `p` to the line through `a` with direction `d` (unit).
fn off_line(p: Point, a: Point, d: (f64, f64)) -> f64 {
    ((p.x - a.x) * d.1 - (p.y - a.y) * d.0).abs()
}

/// Draws with every stroke kept whatever its feature scale: these tests are
/// about linking, and in a picture of two or three lines the relative
/// feature scale (`raster::relative`) calls one of them the smallest.
fn draw(img: &DynamicImage) -> Drawing {
    let opts = ImageOptions {
        keep_details: true,
        ..ImageOptions::default()
    };
    draw_image(img, &opts)
}

#[test]
fn a_disk_on_a_noisy_background_is_one_closed_stroke() {
    let img = picture(128, 128, 0.08, |x, y| {
        if (x - 64.0).hypot(y - 64.0) < 40.0 {
            0.25
        } else {
            0.75
        }
    });
    let d = draw_image(&img, &ImageOptions::default());
    let long: Vec<_> = d.strokes.iter().filter(|s| length(s) > 60.0).collect();
    assert_eq!(long.len(), 1, "{} strokes", d.strokes.len());
    assert!(long[0].closed);
    for p in points(long[0]) {
        let r = (p.x - 64.0).hypot(p.y - 64.0);
        assert!((r - 40.0).abs() < 2.0, "point {p:?} at radius {r}");
    }
}

#[test]
fn two_edges_crossing_at_sixty_degrees_stay_two_straight_strokes() {
    // Regions alternate light and dark across each of two lines through
    // the centre, one horizontal and one at 60°: both are edges their whole
    // length, and they cross.
    let c = Point::new(80.0, 80.0);
    let (d1, d2) = ((1.0, 0.0), (0.5, 0.75f64.sqrt()));
    let side = |x: f32, y: f32, d: (f64, f64)| {
        (f64::from(x) - c.x) * d.1 - (f64::from(y) - c.y) * d.0 > 0.0
    };
    let img = picture(160, 160, 0.0, |x, y| {
        if side(x, y, d1) ^ side(x, y, d2) {
            0.2
        } else {
            0.8
        }
    });
    let d = draw(&img);
    let long: Vec<_> = d.strokes.iter().filter(|s| points(s).len() > 100).collect();
    assert_eq!(long.len(), 2, "{} strokes", d.strokes.len());
    for s in long {
        let pts = points(s);
        let on = |dir| pts.iter().all(|&p| off_line(p, c, dir) < 3.0);
        assert!(on(d1) || on(d2), "a stroke leaves both lines");
        let span = pts
            .iter()
            .map(|p| (p.x - c.x) * 1.0 + (p.y - c.y) * 0.0)
            .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
        assert!(span.0 < -40.0 && span.1 > 40.0, "passes through: {span:?}");
    }
}

#[test]
fn a_t_junction_gives_two_strokes() {
    // A dark top; below it a light left and a lighter right: the bar runs
    // across the whole width, the stem down from its middle.
    let img = picture(160, 120, 0.0, |x, y| {
        if y < 40.0 {
            0.15
        } else if x < 80.0 {
            0.55
        } else {
            0.95
        }
    });
    let d = draw(&img);
    let long: Vec<_> = d.strokes.iter().filter(|s| points(s).len() > 40).collect();
    assert_eq!(long.len(), 2, "{} strokes", d.strokes.len());
    let horizontal = long
        .iter()
        .filter(|s| points(s).iter().all(|p| (p.y - 40.0).abs() < 3.0))
        .count();
    let vertical = long
        .iter()
        .filter(|s| points(s).iter().all(|p| (p.x - 80.0).abs() < 3.0))
        .count();
    assert_eq!((horizontal, vertical), (1, 1));
}

#[test]
fn a_dashed_edge_with_gaps_shorter_than_h_b_is_one_stroke() {
    // A horizontal edge whose contrast vanishes over 4 px of every 24.
    let img = picture(200, 60, 0.0, |x, y| {
        let gap = (x - 10.0).rem_euclid(24.0) < 4.0 && x > 10.0 && x < 190.0;
        if y < 30.0 && !gap {
            0.2
        } else {
            0.8
        }
    });
    let d = draw(&img);
    let along: Vec<_> = d
        .strokes
        .iter()
        .filter(|s| points(s).iter().all(|p| (p.y - 30.0).abs() < 3.0))
        .collect();
    assert_eq!(along.len(), 1, "{} strokes along the edge", along.len());
    let xs = points(along[0]);
    let (lo, hi) = xs
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.x), b.max(p.x)));
    assert!(lo < 30.0 && hi > 170.0, "spans {lo}..{hi}");
}

#[test]
fn twenty_four_disks_on_texture_are_outlined() {
    // 6×4 disks of contrast 0.12 to 0.5 against a background with a
    // fine texture and noise.
    let (cols, rows, r, pitch) = (6, 4, 22.0f32, 64.0f32);
    let centre = |k: usize| {
        (
            pitch * (k % cols) as f32 + pitch / 2.0,
            pitch * (k / cols) as f32 + pitch / 2.0,
        )
    };
    let contrast = |k: usize| 0.12 + 0.38 * k as f32 / 23.0;
    let img = picture(
        (cols as f32 * pitch) as u32,
        (rows as f32 * pitch) as u32,
        0.06,
        |x, y| {
            let texture = 0.05 * ((x * 1.3).sin() * (y * 1.7).cos());
            for k in 0..24 {
                let (cx, cy) = centre(k);
                if (x - cx).hypot(y - cy) < r {
                    return 0.5 - contrast(k) * if k % 2 == 0 { 1.0 } else { -1.0 } * 0.9;
                }
            }
            0.5 + texture
        },
    );
    let d = draw(&img);
    let pts: Vec<Point> = d.strokes.iter().flat_map(points).collect();
    // What linking found lies within 2 px of the circle; the centre line
    // may lie up to the refit's tolerance from that.
    let reach = 2.0 + fewlines::curve::refit::IMAGE_TOLERANCE;
    for k in 0..24 {
        let (cx, cy) = centre(k);
        let covered = (0..180)
            .filter(|&a| {
                let t = a as f32 / 180.0 * std::f32::consts::TAU;
                let q = Point::new(f64::from(cx + r * t.cos()), f64::from(cy + r * t.sin()));
                pts.iter().any(|p| p.distance(q) < reach)
            })
            .count();
        assert!(
            covered as f32 >= 0.9 * 180.0,
            "disk {k} (contrast {}): {covered}/180",
            contrast(k)
        );
    }
}

fn fixture(name: &str) -> DynamicImage {
    image::open(format!(
        "{}/fixtures/images/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

#[test]
fn raising_t_h_only_removes_strokes() {
    for name in ["coffee.png", "camera.png", "text.png"] {
        let img = fixture(name);
        let at = |t: f32| {
            let d = draw_image(
                &img,
                &ImageOptions {
                    ridge_high: t,
                    ..ImageOptions::default()
                },
            );
            // The strokes' ridge samples: an end carried onto a line that
            // a higher T_h removes stays where it stopped instead.
            d.strokes
                .iter()
                .map(|s| s.points.clone())
                .collect::<Vec<_>>()
        };
        let (a, b, c) = (at(0.05), at(0.1), at(0.2));
        assert!(
            a.len() > b.len() && b.len() > c.len(),
            "{name}: {} {} {}",
            a.len(),
            b.len(),
            c.len()
        );
        for s in &c {
            assert!(b.contains(s), "{name}: a stroke at T_h 0.2 is not at 0.1");
        }
        for s in &b {
            assert!(a.contains(s), "{name}: a stroke at T_h 0.1 is not at 0.05");
        }
    }
}

#[test]
fn paper_linking_gives_one_stroke_per_cluster() {
    let img = fixture("coffee.png");
    let mut paper = ImagePipeline::new(&img, Backend::Cpu);
    paper.set_options(ImageOptions {
        linking: Linking::Paper,
        ..ImageOptions::default()
    });
    paper.run().unwrap();
    let stages = paper.stages().unwrap();
    assert!(stages.clusters.len() > 5);
    let clusters = stages.clusters.iter().filter(|c| c.len() >= 2).count();
    assert_eq!(
        stages.paths.len(),
        clusters,
        "one path per cluster of two pixels or more"
    );
    let mut contour = ImagePipeline::new(&img, Backend::Cpu);
    contour.run().unwrap();
    let stages = contour.stages().unwrap();
    assert!(stages.clusters.is_empty());
    assert!(stages.paths.len() > clusters);
}
