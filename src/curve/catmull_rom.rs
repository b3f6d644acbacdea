//! Catmull-Rom splines through sampled stroke points, as cubic Béziers
//! (image paper §5.1).

use kurbo::{BezPath, Point};

/// A uniform Catmull-Rom spline through `points`, one cubic per pair of
/// neighbours: c1 = p1 + (p2 − p0)/6, c2 = p2 − (p3 − p1)/6. An open curve
/// repeats its end points as the missing neighbours; a closed one wraps and
/// ends with `close_path`.
pub fn catmull_rom(points: &[Point], closed: bool) -> BezPath {
    let mut path = BezPath::new();
    let n = points.len();
    if n == 0 {
        return path;
    }
    path.move_to(points[0]);
    if n == 1 {
        return path;
    }
    let at = |i: isize| -> Point {
        if closed {
            points[i.rem_euclid(n as isize) as usize]
        } else {
            points[i.clamp(0, n as isize - 1) as usize]
        }
    };
    let segments = if closed { n } else { n - 1 };
    for k in 0..segments as isize {
        let (p0, p1, p2, p3) = (at(k - 1), at(k), at(k + 1), at(k + 2));
        let c1 = p1 + (p2 - p0) / 6.0;
        let c2 = p2 - (p3 - p1) / 6.0;
        path.curve_to(c1, c2, p2);
    }
    if closed {
        path.close_path();
    }
    path
}

#[cfg(test)]
mod tests {
    use super::*;
    use kurbo::{ParamCurve, PathSeg};

    #[test]
    fn passes_through_every_point() {
        let pts = [
            Point::new(0.0, 0.0),
            Point::new(3.0, 1.0),
            Point::new(5.0, 4.0),
            Point::new(9.0, 4.0),
        ];
        let path = catmull_rom(&pts, false);
        let segs: Vec<PathSeg> = path.segments().collect();
        assert_eq!(segs.len(), 3);
        for (k, s) in segs.iter().enumerate() {
            assert!((s.eval(0.0) - pts[k]).hypot() < 1e-12);
            assert!((s.eval(1.0) - pts[k + 1]).hypot() < 1e-12);
        }
    }

    #[test]
    fn tangent_is_continuous_at_joints() {
        let pts: Vec<Point> = (0..6)
            .map(|k| Point::new(k as f64 * 2.0, (k as f64).sin() * 3.0))
            .collect();
        let path = catmull_rom(&pts, true);
        let cubics: Vec<kurbo::CubicBez> = path
            .segments()
            .map(|s| match s {
                PathSeg::Cubic(c) => c,
                _ => panic!("not a cubic"),
            })
            .collect();
        assert_eq!(cubics.len(), 6);
        for k in 0..cubics.len() {
            let a = cubics[k];
            let b = cubics[(k + 1) % cubics.len()];
            let out = a.p3 - a.p2;
            let inn = b.p1 - b.p0;
            assert!((out - inn).hypot() < 1e-12, "C1 at joint {k}");
        }
    }
}
