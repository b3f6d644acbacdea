//! Operations on centre lines: dashing by arc length, a smooth hand-drawn
//! wobble (jitter), and flattening to points.

use kurbo::{BezPath, CubicBez, ParamCurve, ParamCurveArclen, PathEl, PathSeg, Point, Vec2};

/// Accuracy of arc lengths, in canvas pixels.
const ACCURACY: f64 = 1e-2;

/// The cubic segments of `curve` (lines and quads raised).
pub fn cubics(curve: &BezPath) -> Vec<CubicBez> {
    curve
        .segments()
        .map(|s| match s {
            PathSeg::Cubic(c) => c,
            PathSeg::Quad(q) => q.raise(),
            PathSeg::Line(l) => CubicBez::new(
                l.p0,
                l.p0.lerp(l.p1, 1.0 / 3.0),
                l.p0.lerp(l.p1, 2.0 / 3.0),
                l.p1,
            ),
        })
        .collect()
}

/// Arc length of `curve`.
pub fn length(curve: &BezPath) -> f64 {
    curve.segments().map(|s| s.arclen(ACCURACY)).sum()
}

/// The "on" pieces of `curve` under the dash `pattern` (alternating on and
/// off lengths in canvas pixels). An empty pattern gives the curve itself.
pub fn dash(curve: &BezPath, pattern: &[f64]) -> Vec<BezPath> {
    let total: f64 = pattern.iter().sum();
    if pattern.len() < 2 || total <= 1e-6 {
        return vec![curve.clone()];
    }
    let mut pieces = Vec::new();
    let mut current = BezPath::new();
    let (mut k, mut left) = (0usize, pattern[0]);
    for seg in cubics(curve) {
        let len = seg.arclen(ACCURACY);
        let mut s = 0.0;
        // Bound the work on absurd patterns: at most 10,000 dashes a segment.
        let mut guard = 0;
        while s < len && guard < 10_000 {
            guard += 1;
            let step = left.min(len - s);
            let on = k % 2 == 0;
            if on {
                let t0 = seg.inv_arclen(s, ACCURACY);
                let t1 = seg.inv_arclen(s + step, ACCURACY);
                let piece = seg.subsegment(t0..t1);
                if current.elements().is_empty() {
                    current.move_to(piece.p0);
                }
                current.curve_to(piece.p1, piece.p2, piece.p3);
            }
            s += step;
            left -= step;
            if left <= 1e-9 {
                if on && !current.elements().is_empty() {
                    pieces.push(std::mem::take(&mut current));
                }
                k = (k + 1) % pattern.len();
                left = pattern[k];
            }
        }
    }
    if !current.elements().is_empty() {
        pieces.push(current);
    }
    pieces
}

/// A hash of three integers to −1..1.
fn hash(a: u64, b: u64, c: u64) -> f64 {
    let mut h = a.wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ b.wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
        ^ c.wrapping_mul(0x1656_67B1_9E37_79F9);
    h ^= h >> 31;
    h = h.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    h ^= h >> 29;
    (h >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// `curve` with every node moved by up to `amount` pixels in a direction
/// hashed from `seed` and the node's number; each node's handles move with
/// it, so the curve stays as smooth as it was.
pub fn jitter(curve: &BezPath, amount: f64, seed: u64) -> BezPath {
    if amount <= 0.0 {
        return curve.clone();
    }
    let offset = |node: u64| Vec2::new(hash(seed, node, 1), hash(seed, node, 2)) * amount;
    let mut out = BezPath::new();
    let mut node = 0u64;
    for el in curve.elements() {
        match *el {
            PathEl::MoveTo(p) => {
                out.move_to(p + offset(node));
            }
            PathEl::LineTo(p) => {
                node += 1;
                out.line_to(p + offset(node));
            }
            PathEl::QuadTo(a, p) => {
                let (o0, o1) = (offset(node), offset(node + 1));
                node += 1;
                out.quad_to(a + (o0 + o1) * 0.5, p + o1);
            }
            PathEl::CurveTo(a, b, p) => {
                let (o0, o1) = (offset(node), offset(node + 1));
                node += 1;
                out.curve_to(a + o0, b + o1, p + o1);
            }
            PathEl::ClosePath => out.close_path(),
        }
    }
    out
}

/// Points along `curve` no farther apart than `step` pixels (each segment
/// split evenly in its parameter, which is close to arc length for the
/// gentle segments strokes are made of), with the global curve parameter
/// u ∈ [0, 1] of each (segment index + local t, over the segment count).
pub fn flatten(curve: &BezPath, step: f64) -> Vec<(Point, f64)> {
    let segs = cubics(curve);
    let n = segs.len();
    let mut out = Vec::new();
    for (k, c) in segs.iter().enumerate() {
        let chord = (c.p1 - c.p0).hypot() + (c.p2 - c.p1).hypot() + (c.p3 - c.p2).hypot();
        let parts = ((chord / step.max(1e-3)).ceil() as usize).clamp(1, 4096);
        let first = if k == 0 { 0 } else { 1 };
        for i in first..=parts {
            let t = i as f64 / parts as f64;
            out.push((c.eval(t), (k as f64 + t) / n as f64));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(len: f64) -> BezPath {
        let mut p = BezPath::new();
        p.move_to((0.0, 0.0));
        p.line_to((len, 0.0));
        p
    }

    #[test]
    fn dashes_follow_the_pattern() {
        let pieces = dash(&line(10.0), &[3.0, 1.0]);
        assert_eq!(pieces.len(), 3, "3 on, 1 off, 3 on, 1 off, 2 on");
        let lens: Vec<f64> = pieces.iter().map(length).collect();
        assert!(
            (lens[0] - 3.0).abs() < 2e-2 && (lens[2] - 2.0).abs() < 2e-2,
            "{lens:?}"
        );
        assert_eq!(dash(&line(10.0), &[]).len(), 1);
    }

    #[test]
    fn jitter_is_bounded_and_deterministic() {
        let a = jitter(&line(10.0), 0.5, 7);
        assert_eq!(a, jitter(&line(10.0), 0.5, 7));
        assert_ne!(a, jitter(&line(10.0), 0.5, 8));
        for el in a.elements() {
            if let PathEl::LineTo(p) | PathEl::MoveTo(p) = el {
                assert!(p.y.abs() <= 0.5);
            }
        }
    }

    #[test]
    fn flattening_covers_the_curve() {
        let pts = flatten(&line(10.0), 1.0);
        assert_eq!(pts.len(), 11);
        assert_eq!(pts[10].1, 1.0);
    }
}
