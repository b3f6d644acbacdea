//! A stroke's width as the knots of Inkscape's Power Stroke path effect
//! (`--editable-strokes`), so that an illustrator can drag the width and
//! the centre line of a generated stroke in Inkscape and see its outline
//! follow. The knots reproduce the baked outline of [`super::outline`]: see
//! docs/ARCHITECTURE.md, "Editable strokes".

use super::brush::{outline_tolerance, Brush, Centre};
use kurbo::BezPath;

/// The half-width is sampled at the sevenths of each Bézier segment
/// (`k + j/7`, j = 1…6) before the samples are thinned to the few the
/// interpolation needs. Not at halves, quarters or segment ends: Inkscape
/// 1.2's offset throws (lib2geom "Invariants violation", and the outline is
/// then not recomputed) on many strokes whose knots fall where it splits
/// the centre line itself, at dyadic fractions of a segment.
const SEVENTHS: usize = 7;

/// How far inside the ends a round-ended or closed stroke's end knots sit,
/// in path time (Inkscape holds the width from there to the end).
const END_INSET: f64 = 1.0 / 14.0;

/// A stroke as Inkscape's Power Stroke sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct PowerStroke {
    /// The centre line the knots' path time refers to: the stroke's
    /// segments that have a length, all as cubics (Inkscape's
    /// `inkscape:original-d`).
    pub centre: BezPath,
    /// `(path time, half-width)` knots, path time being segment index plus
    /// the fraction along it, in increasing order; between two knots the
    /// width eases from one to the other as [`ease`] says.
    pub knots: Vec<(f64, f64)>,
    /// True when the ends taper to points (Inkscape's `zerowidth` caps:
    /// the width falls linearly from the first and last knot to nothing at
    /// the ends); false for round ends or a closed loop.
    pub tapered: bool,
    /// Whether the centre line is a closed loop.
    pub closed: bool,
}

/// The power stroke of a stroke of full `width` along `curve` with
/// `profile` (see [`crate::Stroke::profile`]) and `brush`'s ends: the
/// half-width sampled along the centre and thinned (Douglas–Peucker on the
/// width over path time) to the knots whose eased interpolation stays
/// within the outline's own tolerance of it. `None` for a curve of no
/// length (which has no outline either).
pub fn power_stroke(
    curve: &BezPath,
    width: f64,
    profile: &[f32],
    closed: bool,
    brush: &Brush,
) -> Option<PowerStroke> {
    let centre = Centre::new(curve)?;
    let segments = centre.cubics.len();
    let half_width = centre.half_width(width, profile, closed, brush);
    let tapered = centre.tapers(width, closed, brush);
    let n = segments as f64;
    let at = |t: f64| (t, half_width(t / n));
    // The sevenths, and the profile's own corners moved off Inkscape's
    // split points.
    let mut times: Vec<f64> = (0..segments)
        .flat_map(|k| (1..SEVENTHS).map(move |j| k as f64 + j as f64 / SEVENTHS as f64))
        .collect();
    if profile.len() > 2 {
        let last = (profile.len() - 1) as f64;
        times.extend((1..profile.len() - 1).map(|i| off_split(i as f64 / last * n, n)));
    }
    times.sort_by(f64::total_cmp);
    times.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
    let mut samples = vec![at(0.0)];
    samples.extend(times.into_iter().map(at));
    samples.push(at(n));
    // Within the outline's own tolerance, with a fifth to spare for what
    // lies between samples.
    let tolerance = 0.8 * outline_tolerance(width);
    let mut keep = vec![false; samples.len()];
    keep[0] = true;
    keep[samples.len() - 1] = true;
    thin(&samples, 0, samples.len() - 1, tolerance, &mut keep);
    let mut knots: Vec<(f64, f64)> = samples
        .iter()
        .zip(&keep)
        .filter(|(_, k)| **k)
        .map(|(s, _)| *s)
        .collect();
    if tapered && knots.len() > 2 {
        // The end knots hold zero width, which the zerowidth caps give.
        knots.remove(0);
        knots.pop();
    } else if tapered {
        // Too thin for any knot to matter: one at the widest sample.
        let widest = samples
            .iter()
            .copied()
            .fold(samples[1], |a, b| if b.1 > a.1 { b } else { a });
        knots = vec![widest];
    } else {
        let last = knots.len() - 1;
        knots[0] = at(END_INSET);
        knots[last] = at(n - END_INSET);
    }
    let mut centre_path = BezPath::new();
    centre_path.move_to(centre.cubics[0].p0);
    for c in &centre.cubics {
        centre_path.curve_to(c.p1, c.p2, c.p3);
    }
    if closed {
        centre_path.close_path();
    }
    Some(PowerStroke {
        centre: centre_path,
        knots,
        tapered,
        closed,
    })
}

/// The fraction of the way from one knot's width to the next at fraction
/// `x` of the path time between them: 3x² − 2x³. This is Inkscape's
/// `CubicBezierJohan` interpolator with β = 1/3, a cubic Bézier through the
/// two knots with level tangents, whose abscissa is then linear. Unlike
/// the `Linear` interpolator (whose offset throws on many real strokes in
/// Inkscape 1.2) it never overshoots the knots, so widths stay positive.
pub fn ease(x: f64) -> f64 {
    x * x * (3.0 - 2.0 * x)
}

/// Path time `t` (of `n` segments), moved by a 49th off any eighth of a
/// segment (see [`SEVENTHS`]), inwards.
fn off_split(t: f64, n: f64) -> f64 {
    let eighths = t * 8.0;
    if (eighths - eighths.round()).abs() > 1e-3 {
        return t;
    }
    if t + 1.0 / 49.0 < n {
        t + 1.0 / 49.0
    } else {
        t - 1.0 / 49.0
    }
}

/// Douglas–Peucker on a function: marks in `keep` the samples between `a`
/// and `b` (both kept) that the eased interpolation from `a` to `b` misses
/// by more than `tolerance` in value, recursively.
fn thin(samples: &[(f64, f64)], a: usize, b: usize, tolerance: f64, keep: &mut [bool]) {
    if b <= a + 1 {
        return;
    }
    let ((ta, wa), (tb, wb)) = (samples[a], samples[b]);
    let (worst, miss) = (a + 1..b)
        .map(|i| {
            let (t, w) = samples[i];
            let eased = wa + (wb - wa) * ease((t - ta) / (tb - ta));
            (i, (w - eased).abs())
        })
        .fold((a, 0.0), |best, x| if x.1 > best.1 { x } else { best });
    if miss > tolerance {
        keep[worst] = true;
        thin(samples, a, worst, tolerance, keep);
        thin(samples, worst, b, tolerance, keep);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn straight(len: f64, segments: usize) -> BezPath {
        let mut p = BezPath::new();
        p.move_to((0.0, 0.0));
        for k in 0..segments {
            let (a, b) = (k as f64 * len, (k + 1) as f64 * len);
            p.curve_to((a + len / 3.0, 0.0), (a + 2.0 * len / 3.0, 0.0), (b, 0.0));
        }
        p
    }

    fn interpolate(knots: &[(f64, f64)], t: f64) -> f64 {
        let k = knots
            .partition_point(|&(kt, _)| kt <= t)
            .clamp(1, knots.len() - 1);
        let ((t0, w0), (t1, w1)) = (knots[k - 1], knots[k]);
        w0 + (w1 - w0) * ease(((t - t0) / (t1 - t0)).clamp(0.0, 1.0))
    }

    #[test]
    fn a_round_ended_stroke_of_constant_width_needs_two_knots_of_half_its_width() {
        let brush = Brush {
            taper: 0.0,
            ..Brush::default()
        };
        let p = power_stroke(&straight(30.0, 3), 6.0, &[], false, &brush).unwrap();
        assert!(!p.tapered);
        assert_eq!(p.knots, vec![(END_INSET, 3.0), (3.0 - END_INSET, 3.0)]);
        assert_eq!(p.centre.segments().count(), 3);
    }

    #[test]
    fn knots_follow_the_taper_and_profile_within_the_outline_tolerance() {
        let curve = straight(40.0, 4);
        let profile = [0.2, 1.0, 0.5, 1.0, 0.3];
        let brush = Brush::default();
        let width = 8.0;
        let p = power_stroke(&curve, width, &profile, false, &brush).unwrap();
        assert!(p.tapered);
        let centre = Centre::new(&curve).unwrap();
        let exact = centre.half_width(width, &profile, false, &brush);
        // With the zero-width ends the caps add back.
        let mut knots = vec![(0.0, 0.0)];
        knots.extend(&p.knots);
        knots.push((4.0, 0.0));
        let worst = (0..=400)
            .map(|i| {
                let t = i as f64 / 100.0;
                (interpolate(&knots, t) - exact(t / 4.0)).abs()
            })
            .fold(0.0, f64::max);
        assert!(
            worst <= outline_tolerance(width) + 1e-9,
            "worst miss {worst}"
        );
        // Far fewer knots than samples, but more than a constant needs.
        assert!(p.knots.len() >= 3 && p.knots.len() < 20, "{:?}", p.knots);
        assert!(p.knots.windows(2).all(|w| w[0].0 < w[1].0));
        // No knot where Inkscape splits the centre itself (see SEVENTHS).
        for (t, _) in &p.knots {
            let f = t.fract();
            assert!(((f * 8.0) - (f * 8.0).round()).abs() > 0.05, "{t}");
        }
    }

    #[test]
    fn a_closed_loop_keeps_its_width_all_round_and_a_point_has_no_power_stroke() {
        let mut ring = BezPath::new();
        ring.move_to((10.0, 0.0));
        ring.curve_to((10.0, 5.5), (5.5, 10.0), (0.0, 10.0));
        ring.curve_to((-5.5, 10.0), (-10.0, 5.5), (-10.0, 0.0));
        ring.curve_to((-10.0, -5.5), (-5.5, -10.0), (0.0, -10.0));
        ring.curve_to((5.5, -10.0), (10.0, -5.5), (10.0, 0.0));
        ring.close_path();
        let p = power_stroke(&ring, 4.0, &[], true, &Brush::default()).unwrap();
        assert!(p.closed && !p.tapered);
        assert_eq!(p.knots, vec![(END_INSET, 2.0), (4.0 - END_INSET, 2.0)]);
        let mut dot = BezPath::new();
        dot.move_to((1.0, 1.0));
        dot.line_to((1.0, 1.0));
        assert!(power_stroke(&dot, 4.0, &[], false, &Brush::default()).is_none());
    }
}
