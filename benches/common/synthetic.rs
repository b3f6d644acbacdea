//! The synthetic drawing that the render bench and `examples/pdf_encode`
//! write: shared by path (`#[path]`), so both measure the same strokes.

use fewlines::{Drawing, LineKind, Provenance, SourceImage, Stroke, StrokeAttributes};
use kurbo::{BezPath, Point};

/// A deterministic drawing of `n` wavy strokes of 4 cubic segments on 1024².
pub fn synthetic(n: usize) -> Drawing {
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let strokes = (0..n)
        .map(|_| {
            let mut p = Point::new(next() * 1024.0, next() * 1024.0);
            let mut curve = BezPath::new();
            curve.move_to(p);
            let mut dir = next() * std::f64::consts::TAU;
            for _ in 0..4 {
                dir += (next() - 0.5) * 1.2;
                let step = kurbo::Vec2::new(dir.cos(), dir.sin()) * (8.0 + 12.0 * next());
                let q = p + step;
                curve.curve_to(p + step / 3.0, q - step / 3.0, q);
                p = q;
            }
            Stroke {
                kind: LineKind::Image,
                points: vec![],
                profile: vec![0.6, 1.0, 0.8],
                curve,
                closed: false,
                width: 0.6 + 2.0 * next(),
                opacity: 0.3 + 0.7 * next(),
                visible: true,
                attributes: StrokeAttributes {
                    feature_scale: Some(next() as f32),
                    blurriness: Some(next() as f32),
                    curvature: None,
                    salience: None,
                    cut_ends: [false; 2],
                },
            }
        })
        .collect();
    Drawing {
        width: 1024,
        height: 1024,
        strokes,
        source: SourceImage::None,
        provenance: Provenance {
            generator: "bench".into(),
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
