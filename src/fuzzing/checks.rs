//! The contracts the fuzz bodies check on every execution (a broken one
//! panics, which is what libFuzzer and the tests report).

use crate::{Drawing, Error};

/// Panics unless `e` is a bad input (exit code 2) whose message is one line
/// starting with `name` (when `name` is not empty).
pub fn expect_bad_input(e: &Error, name: &str) {
    let line = e.to_string();
    assert!(e.is_bad_input(), "not a bad-input error: {line}");
    assert!(!line.contains('\n'), "an error is one line: {line:?}");
    if !name.is_empty() {
        assert!(line.starts_with(name), "the error names {name}: {line}");
    }
}

/// Panics unless every point and curve coordinate of `drawing` is finite.
pub fn check_drawing(drawing: &Drawing) {
    for (i, s) in drawing.strokes.iter().enumerate() {
        let finite = s.points.iter().all(|p| p.x.is_finite() && p.y.is_finite())
            && s.curve.elements().iter().all(|el| {
                let (a, b, c) = match *el {
                    kurbo::PathEl::MoveTo(p) | kurbo::PathEl::LineTo(p) => (p, p, p),
                    kurbo::PathEl::QuadTo(p, q) => (p, q, q),
                    kurbo::PathEl::CurveTo(p, q, r) => (p, q, r),
                    kurbo::PathEl::ClosePath => return true,
                };
                [a, b, c].iter().all(|p| p.x.is_finite() && p.y.is_finite())
            })
            && s.width.is_finite()
            && s.opacity.is_finite();
        assert!(finite, "stroke {i} has a non-finite coordinate or weight");
    }
}

/// Attributes that hold numbers in fewlines' SVG.
fn numeric(name: &str) -> bool {
    matches!(
        name,
        "d" | "viewBox"
            | "transform"
            | "x"
            | "y"
            | "width"
            | "height"
            | "stroke-width"
            | "opacity"
            | "fill-opacity"
            | "stroke-opacity"
            | "stroke-dasharray"
    ) || name.starts_with("data-")
}

/// Panics unless `svg` parses as XML and no numeric attribute holds `NaN`
/// or `inf`.
pub fn check_svg(svg: &str) {
    let doc = match roxmltree::Document::parse(svg) {
        Ok(d) => d,
        Err(e) => panic!("the SVG written does not parse: {e}"),
    };
    for n in doc.descendants().filter(|n| n.is_element()) {
        for a in n.attributes() {
            if numeric(a.name()) && (a.value().contains("NaN") || a.value().contains("inf")) {
                panic!(
                    "<{}> {}=\"{}\" is not finite",
                    n.tag_name().name(),
                    a.name(),
                    a.value()
                );
            }
        }
    }
}
