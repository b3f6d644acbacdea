//! Uniform B-splines of order m as kurbo Béziers (mesh paper §3.4).
//!
//! The chain's n points are the control points P_0..P_{n−1} of a uniform,
//! unclamped B-spline of order m (degree m − 1). Span j (0 ≤ j ≤ n − m, or
//! 0 ≤ j < n for a closed chain, indices mod n) is
//! S_j(u) = Σ_{i<m} B_m(m − 1 + u − i) · P_{j+i}, u ∈ [0, 1], with the
//! cardinal B-spline B_1 = 1 on [0, 1) and
//! B_m(x) = (x·B_{m−1}(x) + (m − x)·B_{m−1}(x − 1)) / (m − 1).
//! An open curve so starts near the mean of its first m − 1 points, not at
//! P_0, which is what pulls higher orders in at the ends (the gaps and
//! enclosures of Fig. 9), and a chain of fewer than m points has no curve.
//!
//! Conversion: m = 2 is the control polygon itself (lines); m = 3 and m = 4
//! become one cubic per span, exactly, from the span's end points and end
//! derivatives (Hermite form: c₁ = S(0) + S′(0)/3, c₂ = S(1) − S′(1)/3, which
//! reproduces a quadratic or cubic exactly); m ≥ 5 is converted densely, two
//! Hermite cubics per span (C¹, within a small fraction of the control
//! polygon's size of the true curve).

use kurbo::{BezPath, Point, Vec2};

/// The cardinal B-spline B_m(x) of order `m`.
fn cardinal(m: usize, x: f64) -> f64 {
    if m == 1 {
        return if (0.0..1.0).contains(&x) { 1.0 } else { 0.0 };
    }
    let k = (m - 1) as f64;
    (x * cardinal(m - 1, x) + (m as f64 - x) * cardinal(m - 1, x - 1.0)) / k
}

/// Weights of the m control points of a span at local parameter `u`:
/// positions and first derivatives.
fn basis(m: usize, u: f64) -> (Vec<f64>, Vec<f64>) {
    (0..m)
        .map(|i| {
            let x = (m - 1) as f64 + u - i as f64;
            (
                cardinal(m, x),
                cardinal(m - 1, x) - cardinal(m - 1, x - 1.0),
            )
        })
        .unzip()
}

/// The number of spans of a curve of order `order` on `n` control points.
pub fn span_count(n: usize, order: usize, closed: bool) -> usize {
    let m = order.max(2);
    if closed {
        if n >= 3 {
            n
        } else {
            0
        }
    } else if n >= m {
        n - m + 1
    } else {
        0
    }
}

/// An open uniform B-spline of `order` m (clamped to ≥ 2) on `control`.
/// Empty when there are fewer than m control points.
pub fn uniform_bspline(control: &[Point], order: usize) -> BezPath {
    bspline(control, order, false)
}

/// A closed uniform B-spline: the control points wrap around, giving n spans
/// and a closed path (empty below 3 points).
pub fn uniform_bspline_closed(control: &[Point], order: usize) -> BezPath {
    bspline(control, order, true)
}

fn bspline(control: &[Point], order: usize, closed: bool) -> BezPath {
    let m = order.max(2);
    let n = control.len();
    let spans = span_count(n, m, closed);
    let mut path = BezPath::new();
    if spans == 0 {
        return path;
    }
    let cp = |k: usize| control[k % n].to_vec2();
    let eval = |j: usize, w: &[f64]| -> Vec2 {
        w.iter()
            .enumerate()
            .fold(Vec2::ZERO, |acc, (i, &wi)| acc + cp(j + i) * wi)
    };
    if m == 2 {
        path.move_to(control[0]);
        for k in 1..spans + usize::from(!closed) {
            path.line_to(control[k % n]);
        }
        if closed {
            path.close_path();
        }
        return path;
    }
    let pieces = if m <= 4 { 1 } else { 2 };
    let knots: Vec<(Vec<f64>, Vec<f64>)> = (0..=pieces)
        .map(|k| basis(m, k as f64 / pieces as f64))
        .collect();
    let h = 1.0 / pieces as f64 / 3.0;
    path.move_to(eval(0, &knots[0].0).to_point());
    for j in 0..spans {
        for k in 0..pieces {
            let (p0, d0) = (eval(j, &knots[k].0), eval(j, &knots[k].1));
            let (p1, d1) = (eval(j, &knots[k + 1].0), eval(j, &knots[k + 1].1));
            path.curve_to(
                (p0 + d0 * h).to_point(),
                (p1 - d1 * h).to_point(),
                p1.to_point(),
            );
        }
    }
    if closed {
        path.close_path();
    }
    path
}

/// The same B-spline applied to scalars (a width profile): values at
/// `per_span` even steps of every span and at the end, so that sample k lies
/// at curve parameter k / (spans · per_span). Empty when there is no curve.
pub fn uniform_bspline_values(
    values: &[f64],
    order: usize,
    closed: bool,
    per_span: usize,
) -> Vec<f64> {
    let m = order.max(2);
    let n = values.len();
    let spans = span_count(n, m, closed);
    if spans == 0 {
        return Vec::new();
    }
    let per = per_span.max(1);
    let weights: Vec<Vec<f64>> = (0..=per)
        .map(|k| basis(m, k as f64 / per as f64).0)
        .collect();
    let mut out = Vec::with_capacity(spans * per + 1);
    for j in 0..spans {
        for (k, w) in weights.iter().enumerate() {
            if k == per && j + 1 < spans {
                continue;
            }
            out.push(
                w.iter()
                    .enumerate()
                    .map(|(i, wi)| wi * values[(j + i) % n])
                    .sum(),
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use kurbo::{ParamCurve, PathSeg};

    fn pts() -> Vec<Point> {
        [
            (0.0, 0.0),
            (10.0, 0.0),
            (10.0, 10.0),
            (20.0, 10.0),
            (30.0, 0.0),
            (40.0, 5.0),
        ]
        .iter()
        .map(|&(x, y)| Point::new(x, y))
        .collect()
    }

    fn ends(p: &BezPath) -> (Point, Point) {
        let segs: Vec<PathSeg> = p.segments().collect();
        (segs[0].eval(0.0), segs[segs.len() - 1].eval(1.0))
    }

    #[test]
    fn order_two_is_the_control_polygon() {
        let p = uniform_bspline(&pts(), 2);
        assert_eq!(p.segments().count(), 5);
        assert_eq!(ends(&p), (pts()[0], pts()[5]));
    }

    #[test]
    fn order_three_starts_at_the_first_midpoint() {
        let p = uniform_bspline(&pts(), 3);
        assert_eq!(p.segments().count(), 4);
        let (a, b) = ends(&p);
        assert!((a - Point::new(5.0, 0.0)).hypot() < 1e-9);
        assert!((b - Point::new(35.0, 2.5)).hypot() < 1e-9);
    }

    #[test]
    fn order_four_matches_the_cubic_b_spline_exactly() {
        let c = pts();
        let p = uniform_bspline(&c, 4);
        let segs: Vec<PathSeg> = p.segments().collect();
        assert_eq!(segs.len(), 3);
        let want0 = (c[0].to_vec2() + c[1].to_vec2() * 4.0 + c[2].to_vec2()) / 6.0;
        assert!((segs[0].eval(0.0).to_vec2() - want0).hypot() < 1e-9);
        // Midpoint of span 1: (P1 + 23 P2 + 23 P3 + P4) / 48.
        let mid = (c[1].to_vec2() + c[2].to_vec2() * 23.0 + c[3].to_vec2() * 23.0 + c[4].to_vec2())
            / 48.0;
        assert!((segs[1].eval(0.5).to_vec2() - mid).hypot() < 1e-9);
        // C1 at the join.
        if let (PathSeg::Cubic(a), PathSeg::Cubic(b)) = (segs[0], segs[1]) {
            assert!(((a.p3 - a.p2) - (b.p1 - b.p0)).hypot() < 1e-9);
        } else {
            panic!("cubics expected");
        }
    }

    #[test]
    fn higher_orders_pull_in_further_and_vanish_when_short() {
        let c = pts();
        let gap = |m: usize| (ends(&uniform_bspline(&c, m)).0 - c[0]).hypot();
        assert!(gap(2) < 1e-12 && gap(3) < gap(4) && gap(4) < gap(5));
        assert!(uniform_bspline(&c[..3], 4).is_empty());
        assert!(!uniform_bspline(&c, 6).is_empty());
    }

    #[test]
    fn order_five_conversion_is_close_to_the_true_curve() {
        let c = pts();
        let p = uniform_bspline(&c, 5);
        let segs: Vec<PathSeg> = p.segments().collect();
        assert_eq!(segs.len(), 4);
        // Quarter point of span 0 = halfway along the first cubic.
        let (w, _) = basis(5, 0.25);
        let want = (0..5).fold(Vec2::ZERO, |a, i| a + c[i].to_vec2() * w[i]);
        assert!((segs[0].eval(0.5).to_vec2() - want).hypot() < 0.05);
    }

    #[test]
    fn closed_curves_wrap_and_close() {
        let sq: Vec<Point> = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]
            .iter()
            .map(|&(x, y)| Point::new(x, y))
            .collect();
        let p = uniform_bspline_closed(&sq, 3);
        assert_eq!(p.segments().count(), 4);
        let (a, b) = ends(&p);
        assert!((a - b).hypot() < 1e-9);
    }

    #[test]
    fn scalar_profile_has_two_samples_per_span_plus_one() {
        let v = [1.0, 1.0, 1.0, 1.0, 1.0];
        let s = uniform_bspline_values(&v, 3, false, 2);
        assert_eq!(s.len(), 3 * 2 + 1);
        assert!(s.iter().all(|x| (x - 1.0).abs() < 1e-12));
        assert_eq!(uniform_bspline_values(&v, 3, true, 2).len(), 5 * 2 + 1);
    }
}
