//! Sliver loops: on a scanned mesh the front/back boundary wanders across
//! single triangles and thin strips, and each such place is a closed
//! silhouette chain a pixel or less across — the Stanford bunny at the
//! default view had 65 of them among its 85 visible silhouette strokes,
//! most lying along its real outline and doubling it. A closed run whose
//! mean width on screen, 2 · area / perimeter (the radius for a circle,
//! half the width for a long thin strip), is under [`MEAN_WIDTH`] encloses
//! nothing a drawing can show, and is not drawn.

use super::visibility::Run;
use kurbo::Point;

/// The least mean width, in canvas pixels, of a closed run that is drawn.
pub const MEAN_WIDTH: f64 = 1.0;

/// Whether `run` is a whole closed loop thinner than [`MEAN_WIDTH`].
pub fn is_sliver(run: &Run) -> bool {
    run.closed && mean_width(&run.points) < MEAN_WIDTH
}

/// 2 · area / perimeter of the closed polygon through `points`.
fn mean_width(points: &[Point]) -> f64 {
    let n = points.len();
    if n < 3 {
        return 0.0;
    }
    let (mut twice_area, mut perimeter) = (0.0, 0.0);
    for i in 0..n {
        let (a, b) = (points[i], points[(i + 1) % n]);
        twice_area += a.x * b.y - b.x * a.y;
        perimeter += (b - a).hypot();
    }
    if perimeter <= 0.0 {
        return 0.0;
    }
    twice_area.abs() / perimeter
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(points: Vec<Point>, closed: bool) -> Run {
        let n = points.len();
        Run {
            points,
            weights: vec![1.0; n],
            facing: vec![1.0; n],
            span: (0.0, n as f64),
            closed,
            visible: true,
        }
    }

    fn circle(r: f64, n: usize) -> Vec<Point> {
        (0..n)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / n as f64;
                Point::new(50.0 + r * a.cos(), 50.0 + r * a.sin())
            })
            .collect()
    }

    #[test]
    fn a_circle_is_as_wide_as_its_radius() {
        assert!((mean_width(&circle(5.0, 64)) - 5.0).abs() < 0.05);
        assert!(!is_sliver(&run(circle(5.0, 64), true)));
        assert!(is_sliver(&run(circle(0.8, 16), true)));
    }

    #[test]
    fn a_thin_strip_is_a_sliver_and_an_open_run_never_is() {
        // 40 px long, 1 px wide: mean width 2·40/82 ≈ 0.98.
        let strip = vec![
            Point::new(0.0, 0.0),
            Point::new(40.0, 0.0),
            Point::new(40.0, 1.0),
            Point::new(0.0, 1.0),
        ];
        assert!(is_sliver(&run(strip.clone(), true)));
        assert!(!is_sliver(&run(strip, false)));
        let square = vec![
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Point::new(10.0, 10.0),
            Point::new(0.0, 10.0),
        ];
        assert!(!is_sliver(&run(square, true)));
    }
}
