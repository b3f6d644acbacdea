//! Plotter output: pen ordering on synthetic segments whose best order is
//! known, pen-up travel on a real drawing, and one SVG layer per pen.

mod common_style;

use common_style::*;
use fewlines::render::{encode, Format};
use fewlines::{Drawing, LineKind, Provenance, SourceImage, Stroke, StrokeAttributes};
use kurbo::BezPath;

fn segment(a: (f64, f64), b: (f64, f64)) -> Stroke {
    let mut curve = BezPath::new();
    curve.move_to(a);
    curve.line_to(b);
    Stroke {
        kind: LineKind::Image,
        points: vec![],
        profile: vec![],
        curve,
        closed: false,
        width: 1.0,
        opacity: 1.0,
        visible: true,
        attributes: StrokeAttributes::default(),
    }
}

fn drawing(strokes: Vec<Stroke>) -> Drawing {
    Drawing {
        width: 100,
        height: 100,
        strokes,
        source: SourceImage::None,
        provenance: Provenance {
            generator: "test".into(),
            input_kind: "image".into(),
            source: "synthetic".into(),
            parameters: serde_json::Value::Null,
            output: None,
            seed: 0,
            deleted: Vec::new(),
        },
        guides: Vec::new(),
    }
}

#[test]
fn shuffled_rungs_are_drawn_as_a_zigzag() {
    // Ten vertical rungs 10 px apart, 20 px long, listed shuffled and with
    // mixed directions. The best plan moves from the origin (0, 0) to the
    // first rung's top end (10 px away) and then zigzags along the tops and
    // bottoms: nine legs of 10 px, so pen-up 10 + 90 = 100.
    let order = [7, 2, 9, 0, 5, 3, 8, 1, 6, 4];
    let strokes: Vec<Stroke> = order
        .iter()
        .map(|&i| {
            let x = 10.0 + 10.0 * i as f64;
            if i % 3 == 0 {
                segment((x, 20.0), (x, 0.0))
            } else {
                segment((x, 0.0), (x, 20.0))
            }
        })
        .collect();
    let d = drawing(strokes);
    let (svg, report) = encode(&d, Format::Svg, &options("pen")).unwrap();
    let stats = report.plot.expect("pen style plans");
    assert!((stats.pen_down - 200.0).abs() < 1e-6, "{stats:?}");
    assert!((stats.pen_up - 100.0).abs() < 1e-6, "{stats:?}");
    let svg = String::from_utf8(svg).unwrap();
    // The rungs in x order: image-NNNN ids are numbered in listing order.
    let want: Vec<String> = (0..10)
        .map(|x| {
            format!(
                "image-{:04}",
                order.iter().position(|&i| i == x).unwrap() + 1
            )
        })
        .collect();
    let drawn: Vec<&str> = svg
        .split("data-strokes=\"")
        .skip(1)
        .map(|s| &s[..s.find('"').unwrap()])
        .collect();
    assert_eq!(drawn, want.iter().map(String::as_str).collect::<Vec<_>>());
}

#[test]
fn touching_ends_join_into_one_path() {
    // A square drawn as four segments listed out of order and direction.
    let d = drawing(vec![
        segment((50.0, 10.0), (50.0, 50.0)),
        segment((10.0, 10.0), (50.0, 10.0)),
        segment((10.0, 50.0), (10.0, 10.0)),
        segment((10.0, 50.0), (50.0, 50.0)),
    ]);
    let (svg, report) = encode(&d, Format::Svg, &options("pen")).unwrap();
    let stats = report.plot.unwrap();
    assert_eq!(stats.paths, 1, "{stats:?}");
    let svg = String::from_utf8(svg).unwrap();
    assert!(
        svg.contains("inkscape:label=\"pen 1 #000000 0.3mm\""),
        "one layer per pen"
    );
}

/// The goal: pen-up ≤ 0.3× the drawn length for the astronaut at
/// 512² (shared data, there in CI); the committed camera fixture at 512²,
/// whose strokes are fewer and farther apart, keeps a looser bound.
#[test]
fn pen_up_travel_is_small_on_a_photograph() {
    let astronaut = fixture("../shared/data/images/astronaut.png");
    let (name, path, bound) = if astronaut.is_file() {
        ("astronaut", astronaut, 0.3)
    } else {
        ("camera", fixture("fixtures/images/camera.png"), 0.45)
    };
    let img = image::open(&path).unwrap();
    let img = img.resize_exact(512, 512, image::imageops::FilterType::Triangle);
    let d = fewlines::pipeline::draw_image(&img, &fewlines::raster::ImageOptions::default());
    let (_, report) = encode(&d, Format::Svg, &options("pen")).unwrap();
    let s = report.plot.unwrap();
    let ratio = s.pen_up / s.pen_down;
    eprintln!(
        "{name} 512²: pen down {:.0} px, pen up {:.0} px, ratio {ratio:.3}",
        s.pen_down, s.pen_up
    );
    assert!(ratio <= bound, "{name}: pen-up {ratio:.3}× drawn length");
}
