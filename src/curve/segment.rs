//! Small facts about one Bézier segment that the centre-line steps share
//! (`refit`, `junction`).

use kurbo::{ParamCurve, ParamCurveDeriv, PathSeg, Vec2};

/// The derivative of `seg` at `t`, or its chord where that vanishes (a
/// cubic whose handle sits on its end point).
pub(crate) fn derivative_or_chord(seg: PathSeg, t: f64) -> Vec2 {
    let d = match seg {
        PathSeg::Line(l) => l.p1 - l.p0,
        PathSeg::Quad(q) => q.deriv().eval(t).to_vec2(),
        PathSeg::Cubic(c) => c.deriv().eval(t).to_vec2(),
    };
    if d.hypot() > 1e-9 {
        d
    } else {
        seg.end() - seg.start()
    }
}

/// The length of a segment's control polygon, at least its arc length.
pub(crate) fn polygon_length(seg: PathSeg) -> f64 {
    match seg {
        PathSeg::Line(l) => (l.p1 - l.p0).hypot(),
        PathSeg::Quad(q) => (q.p1 - q.p0).hypot() + (q.p2 - q.p1).hypot(),
        PathSeg::Cubic(c) => (c.p1 - c.p0).hypot() + (c.p2 - c.p1).hypot() + (c.p3 - c.p2).hypot(),
    }
}
