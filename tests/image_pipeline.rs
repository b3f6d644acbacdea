//! The image pipeline end to end on synthetic pictures whose answer is known.

mod common;

use fewlines::pipeline::backend::Backend;
use fewlines::pipeline::{draw_image, ImagePipeline};
use fewlines::raster::ImageOptions;
use fewlines::{Drawing, LineKind};
use image::DynamicImage;
use kurbo::{ParamCurve, Point};

/// A noise-free supersampled picture of `f`.
fn gray(w: u32, h: u32, f: impl Fn(f32, f32) -> f32) -> DynamicImage {
    common::picture(w, h, 0.0, f)
}

fn disk_image() -> DynamicImage {
    gray(96, 96, |x, y| {
        if (x - 48.0).hypot(y - 48.0) < 30.0 {
            0.15
        } else {
            0.85
        }
    })
}

/// Points along every stroke's curve, 20 per segment.
fn curve_points(d: &Drawing) -> Vec<Vec<Point>> {
    d.strokes
        .iter()
        .map(|s| {
            s.curve
                .segments()
                .flat_map(|seg| (0..20).map(move |k| seg.eval(k as f64 / 20.0)))
                .collect()
        })
        .collect()
}

#[test]
fn a_disk_becomes_one_closed_stroke_on_its_circle() {
    let img = disk_image();
    let (w, h) = (96, 96);
    let mut pipeline = ImagePipeline::new(&img, Backend::Cpu);
    let drawing = pipeline.drawing().unwrap();
    let stages = pipeline.stages().unwrap();
    let ridge_pixels: Vec<usize> = (0..w * h).filter(|&i| stages.ridges.is_ridge[i]).collect();
    assert!(
        ridge_pixels.len() > 150,
        "{} ridge pixels",
        ridge_pixels.len()
    );
    for &i in &ridge_pixels {
        let (x, y) = ((i % w) as f32 + 0.5, (i / w) as f32 + 0.5);
        let r = (x - 48.0).hypot(y - 48.0);
        assert!((r - 30.0).abs() <= 1.0, "ridge pixel at radius {r}");
    }
    assert_eq!(drawing.strokes.len(), 1);
    let stroke = &drawing.strokes[0];
    assert!(stroke.closed);
    assert_eq!(stroke.kind, LineKind::Image);
    // Within the refit's tolerance of the smoothed ridge, which lies
    // within a fifth of a pixel of the circle.
    let tolerance = fewlines::curve::refit::IMAGE_TOLERANCE + 0.2;
    for p in &curve_points(&drawing)[0] {
        let r = (p.x - 48.0).hypot(p.y - 48.0);
        assert!((r - 30.0).abs() < tolerance, "curve point at radius {r}");
    }
}

#[test]
fn two_parallel_edges_three_pixels_apart_stay_two_strokes() {
    // A dark bar 3 px wide across the whole picture: its two edges run
    // 3 px apart and never meet.
    let img = gray(
        80,
        60,
        |x, _| if (38.5..41.5).contains(&x) { 0.1 } else { 0.9 },
    );
    let d = draw_image(&img, &ImageOptions::default());
    let vertical: Vec<f64> = d
        .strokes
        .iter()
        .filter(|s| kurbo::Shape::bounding_box(&s.curve).height() > 25.0)
        .map(|s| {
            // The median x of the stroke's points: where its long side runs.
            let mut xs: Vec<f64> = s.points.iter().map(|p| p.x).collect();
            xs.sort_by(f64::total_cmp);
            xs[xs.len() / 2]
        })
        .collect();
    assert_eq!(vertical.len(), 2, "{vertical:?}");
    let gap = (vertical[0] - vertical[1]).abs();
    assert!((gap - 3.0).abs() < 1.0, "the strokes lie {gap} px apart");
}

#[test]
fn an_edge_broken_by_a_three_pixel_gap_is_one_stroke() {
    // A step edge along y = 20 from x = 10 to 90, with no contrast at all
    // over x ∈ [49, 52).
    let img = gray(100, 40, |x, y| {
        let contrast = (10.0..90.0).contains(&x) && !(49.0..52.0).contains(&x);
        if !contrast {
            0.5
        } else if y < 20.0 {
            0.15
        } else {
            0.85
        }
    });
    let d = draw_image(&img, &ImageOptions::default());
    let long: Vec<_> = d
        .strokes
        .iter()
        .filter(|s| kurbo::Shape::bounding_box(&s.curve).width() > 50.0)
        .collect();
    assert_eq!(long.len(), 1, "{} strokes in all", d.strokes.len());
    let b = kurbo::Shape::bounding_box(&long[0].curve);
    assert!(b.x0 < 20.0 && b.x1 > 80.0, "{b:?}");
}

#[test]
fn the_blurred_half_has_higher_blurriness() {
    // Vertical stripes; the right half is blurred (a smooth ramp 6 px wide
    // instead of a step).
    let img = gray(160, 80, |x, _| {
        let period = 20.0;
        let phase = (x % period) - period / 2.0;
        if x < 80.0 {
            if phase.abs() < 5.0 {
                0.15
            } else {
                0.85
            }
        } else {
            let t = ((phase.abs() - 5.0) / 6.0 + 0.5).clamp(0.0, 1.0);
            0.15 + 0.7 * t
        }
    });
    let opts = ImageOptions {
        focus: (1.0, 1.0),
        keep_details: true,
        ..Default::default()
    };
    let d = draw_image(&img, &opts);
    let mean = |left: bool| {
        let b: Vec<f32> = d
            .strokes
            .iter()
            .filter(|s| (kurbo::Shape::bounding_box(&s.curve).center().x < 75.0) == left)
            .filter(|s| (kurbo::Shape::bounding_box(&s.curve).center().x - 80.0).abs() > 5.0)
            .map(|s| s.attributes.blurriness.unwrap())
            .collect();
        assert!(b.len() >= 3, "{} strokes on one half", b.len());
        b.iter().sum::<f32>() / b.len() as f32
    };
    let (sharp, blurred) = (mean(true), mean(false));
    assert!(blurred > sharp + 0.1, "sharp {sharp}, blurred {blurred}");
}

/// A large dark rectangle and a row of eight small letter-like glyphs
/// (E, H, T, L, 6 px high with strokes 1.1 px wide, set 8 px apart with a
/// ragged baseline).
fn shape_and_letters() -> DynamicImage {
    let bar = |gx: f32, gy: f32, x0: f32, x1: f32, y0: f32, y1: f32| {
        (x0..x1).contains(&gx) && (y0..y1).contains(&gy)
    };
    let glyph = move |k: usize, gx: f32, gy: f32| -> bool {
        match k % 4 {
            0 => {
                bar(gx, gy, 0.0, 1.5, 0.0, 8.0)
                    || bar(gx, gy, 0.0, 6.0, 0.0, 1.5)
                    || bar(gx, gy, 0.0, 5.0, 3.25, 4.75)
                    || bar(gx, gy, 0.0, 6.0, 6.5, 8.0)
            }
            1 => {
                bar(gx, gy, 0.0, 1.5, 0.0, 8.0)
                    || bar(gx, gy, 4.5, 6.0, 0.0, 8.0)
                    || bar(gx, gy, 0.0, 6.0, 3.25, 4.75)
            }
            2 => bar(gx, gy, 0.0, 6.0, 0.0, 1.5) || bar(gx, gy, 2.25, 3.75, 0.0, 8.0),
            _ => bar(gx, gy, 0.0, 1.5, 0.0, 8.0) || bar(gx, gy, 0.0, 6.0, 6.5, 8.0),
        }
    };
    let baseline = [0.0, 2.0, -1.0, 1.0, -2.0, 0.0, 1.0, -1.0];
    gray(200, 120, move |x, y| {
        if (20.0..90.0).contains(&x) && (20.0..100.0).contains(&y) {
            return 0.15;
        }
        for (k, dy) in baseline.iter().enumerate() {
            let gx = (x - (110.0 + 8.0 * k as f32)) / 0.75;
            let gy = (y - (50.0 + dy)) / 0.75;
            if glyph(k, gx, gy) {
                return 0.15;
            }
        }
        0.85
    })
}

#[test]
fn letters_have_lower_feature_scale_than_a_large_shape_and_detail_drops_them() {
    let img = shape_and_letters();
    let keep_all = ImageOptions {
        keep_details: true,
        focus: (1.0, 1.0),
        ..Default::default()
    };
    let d = draw_image(&img, &keep_all);
    let in_letters =
        |s: &&fewlines::Stroke| kurbo::Shape::bounding_box(&s.curve).center().x > 105.0;
    let letters: Vec<f32> = d
        .strokes
        .iter()
        .filter(in_letters)
        .map(|s| s.attributes.feature_scale.unwrap())
        .collect();
    let shape: Vec<f32> = d
        .strokes
        .iter()
        .filter(|s| !in_letters(s))
        .map(|s| s.attributes.feature_scale.unwrap())
        .collect();
    assert!(!letters.is_empty() && !shape.is_empty());
    let max_letter = letters.iter().copied().fold(0.0, f32::max);
    let min_shape = shape.iter().copied().fold(1.0, f32::min);
    assert!(
        max_letter < min_shape,
        "letters up to {max_letter}, shape from {min_shape}"
    );

    // A detail threshold between the two keeps the shape and drops the letters.
    let threshold = 0.5 * (max_letter + min_shape);
    let mut opts = keep_all;
    opts.keep_details = false;
    opts.detail = (threshold, threshold.max(0.7f32));
    let d = draw_image(&img, &opts);
    assert!(d.strokes.iter().all(|s| !in_letters(&s)));
    assert!(d
        .strokes
        .iter()
        .any(|s| kurbo::Shape::bounding_box(&s.curve).width() > 60.0));
}

#[test]
fn a_flat_image_and_a_single_pixel_have_no_strokes() {
    assert!(
        draw_image(&gray(40, 30, |_, _| 0.5), &ImageOptions::default())
            .strokes
            .is_empty()
    );
    assert!(
        draw_image(&gray(1, 1, |_, _| 0.0), &ImageOptions::default())
            .strokes
            .is_empty()
    );
}
