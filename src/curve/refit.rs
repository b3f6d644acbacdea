//! The fewest cubic Béziers for a centre line: the Catmull-Rom or B-spline
//! curve a pipeline made (one cubic per sample or control point) is fitted
//! again within a tolerance of itself ([`IMAGE_TOLERANCE`], [`MESH_TOLERANCE`]), so that a stroke an illustrator
//! opens has a node where the line needs one, not one every few pixels.
//! The fit keeps G1 continuity where the source has it and keeps a corner
//! (a join whose tangents differ) a corner.
//!
//! The fit (`curve/fit_cubic.rs`) is least squares on points sampled about
//! every pixel along the source, with the source's own tangents at the
//! ends of each fitted piece, split where the error is largest until every
//! sample lies within the tolerance. kurbo's `fit_to_bezpath` was tried
//! first: on some real ridge curves it spent minutes in arc-length
//! inversions, and a drawing must not hang on its input.
//!
//! A stroke's width profile is indexed by the curve parameter (uniform over
//! its segments, [`crate::Stroke::profile`]), so a refit moves it along:
//! each new sample takes the old profile's value at the same fraction of
//! the arc length.

use super::fit_cubic::{fit_section, Sample};
use super::segment::{derivative_or_chord, polygon_length};
use kurbo::{BezPath, ParamCurve, PathEl, PathSeg, Point, Vec2};

/// How far, in canvas pixels, a refitted image centre line may lie from
/// the smoothed curve the pipeline produced: a sixth of the BSDS matching
/// distance. At 0.5 px the photographs' lines kept 4.9 cubics per 100 px,
/// at 0.75 px 3.9, at 1 px 3.4 (docs/ARCHITECTURE.md, "Centre lines").
pub const IMAGE_TOLERANCE: f64 = 0.75;

/// The same for a mesh's B-spline, which already lies on the projected
/// contour: half a pixel, so that the drawn silhouette stays within the
/// Z-buffer's precision of the exact one.
pub const MESH_TOLERANCE: f64 = 0.1;

/// The tangent of the smallest angle between two segments' tangents that
/// is a corner, not a smooth join (about 1°): Catmull-Rom and B-spline
/// joins of order ≥ 3 are C1, so only real corners exceed it.
const CORNER_TAN: f64 = 0.017;

/// Spacing of the samples the fit is made to, at most, in pixels.
const SAMPLE_STEP: f64 = 1.0;

/// `path` as few cubic Béziers within `accuracy` of it, each subpath on
/// its own, corners kept.
pub fn fewest_cubics(path: &BezPath, accuracy: f64) -> BezPath {
    let mut out = BezPath::new();
    // The current run of segments without a corner, fitted as one piece.
    let mut section: Vec<PathSeg> = Vec::new();
    let flush = |section: &mut Vec<PathSeg>, out: &mut BezPath| {
        if !section.is_empty() {
            fit_section(&samples(section), accuracy, out);
            section.clear();
        }
    };
    let mut last_end: Option<Point> = None;
    let mut last_tangent: Option<Vec2> = None;
    for &el in path.elements() {
        match el {
            PathEl::MoveTo(p) => {
                flush(&mut section, &mut out);
                out.move_to(p);
                last_end = Some(p);
                last_tangent = None;
            }
            PathEl::ClosePath => {
                flush(&mut section, &mut out);
                out.close_path();
                last_tangent = None;
            }
            _ => {
                let Some(seg) = last_end.and_then(|start| segment(start, el)) else {
                    continue;
                };
                last_end = Some(seg.end());
                if polygon_length(seg) < 1e-12 {
                    continue;
                }
                let (t0, t1) = end_tangents(seg);
                let corner = last_tangent.is_some_and(|prev| {
                    prev.dot(t0) <= 0.0 || prev.cross(t0).abs() > prev.dot(t0) * CORNER_TAN
                });
                if corner {
                    flush(&mut section, &mut out);
                }
                last_tangent = Some(t1);
                section.push(seg);
            }
        }
    }
    flush(&mut section, &mut out);
    out
}

/// The segment that `el` draws from `start`.
fn segment(start: Point, el: PathEl) -> Option<PathSeg> {
    Some(match el {
        PathEl::LineTo(p) => PathSeg::Line(kurbo::Line::new(start, p)),
        PathEl::QuadTo(a, p) => PathSeg::Quad(kurbo::QuadBez::new(start, a, p)),
        PathEl::CurveTo(a, b, p) => PathSeg::Cubic(kurbo::CubicBez::new(start, a, b, p)),
        _ => return None,
    })
}

/// The unit tangents at a segment's start and end (its chord where a
/// handle sits on its end point).
fn end_tangents(seg: PathSeg) -> (Vec2, Vec2) {
    (
        unit(derivative_or_chord(seg, 0.0)),
        unit(derivative_or_chord(seg, 1.0)),
    )
}

/// `v` as a unit vector (along x where it has no length).
fn unit(v: Vec2) -> Vec2 {
    let len = v.hypot();
    if len > 0.0 {
        v / len
    } else {
        Vec2::new(1.0, 0.0)
    }
}

/// Points about [`SAMPLE_STEP`] apart along a corner-free run of segments,
/// each with the unit tangent of the source there; the first is the run's
/// start, the last its end.
fn samples(section: &[PathSeg]) -> Vec<Sample> {
    let mut out = Vec::new();
    for (k, &seg) in section.iter().enumerate() {
        let steps = ((polygon_length(seg) / SAMPLE_STEP).ceil() as usize).clamp(1, 4096);
        let first = if k == 0 { 0 } else { 1 };
        for i in first..=steps {
            let t = i as f64 / steps as f64;
            out.push(Sample {
                point: seg.eval(t),
                tangent: unit(derivative_or_chord(seg, t)),
            });
        }
    }
    out
}

/// `path` refitted as [`fewest_cubics`] within `tolerance`, with
/// `profile` (relative widths at uniform curve parameters; empty for a
/// constant width) moved onto the new curve's parameter. Keeps the source
/// where the fit would have more segments than it (a polyline of a few
/// long lines, say) or comes out empty.
pub fn refit(path: &BezPath, profile: &[f32], tolerance: f64) -> (BezPath, Vec<f32>) {
    let fitted = fewest_cubics(path, tolerance);
    let old = segments(path);
    let new = segments(&fitted);
    if new.is_empty() || new.len() >= old.len() {
        return (path.clone(), profile.to_vec());
    }
    if profile.len() < 2 {
        return (fitted, profile.to_vec());
    }
    let (old_arc, new_arc) = (ArcTable::new(&old), ArcTable::new(&new));
    let last = (profile.len() - 1) as f64;
    let moved = (0..profile.len())
        .map(|k| {
            let fraction = new_arc.fraction_at(k as f64 / last);
            value_at(profile, old_arc.parameter_at(fraction))
        })
        .collect();
    (fitted, moved)
}

/// The path's segments, in order, over all subpaths.
fn segments(path: &BezPath) -> Vec<PathSeg> {
    path.segments().collect()
}

/// Chords per segment of an [`ArcTable`]: a cubic's arc length from 8
/// chords is within 0.1 % of the true one for the gentle segments of a
/// centre line, far finer than a width profile needs.
const CHORDS: usize = 8;

/// The arc length along a path at [`CHORDS`] even steps of each segment's
/// parameter, so that the curve parameter (uniform over segments) and the
/// fraction of the length convert into each other by interpolation.
struct ArcTable {
    /// Cumulative chord length at curve parameter i / (segments · CHORDS).
    lengths: Vec<f64>,
}

impl ArcTable {
    fn new(segs: &[PathSeg]) -> Self {
        let mut lengths = vec![0.0];
        let mut sum = 0.0;
        for seg in segs {
            let mut previous = seg.start();
            for j in 1..=CHORDS {
                let p = seg.eval(j as f64 / CHORDS as f64);
                sum += (p - previous).hypot();
                previous = p;
                lengths.push(sum);
            }
        }
        ArcTable { lengths }
    }

    fn total(&self) -> f64 {
        self.lengths.last().copied().unwrap_or(0.0)
    }

    /// The fraction of the length before curve parameter `u` ∈ [0, 1]
    /// (`u` itself for a path of no length).
    fn fraction_at(&self, u: f64) -> f64 {
        let total = self.total();
        if total <= 0.0 {
            return u.clamp(0.0, 1.0);
        }
        let x = u.clamp(0.0, 1.0) * (self.lengths.len() - 1) as f64;
        let i = (x as usize).min(self.lengths.len() - 2);
        let t = x - i as f64;
        (self.lengths[i] + (self.lengths[i + 1] - self.lengths[i]) * t) / total
    }

    /// The curve parameter where the fraction `f` of the length is reached.
    fn parameter_at(&self, f: f64) -> f64 {
        let total = self.total();
        let steps = (self.lengths.len() - 1) as f64;
        if total <= 0.0 {
            return f.clamp(0.0, 1.0);
        }
        let s = f.clamp(0.0, 1.0) * total;
        let i = self
            .lengths
            .partition_point(|&l| l < s)
            .clamp(1, self.lengths.len() - 1);
        let (a, b) = (self.lengths[i - 1], self.lengths[i]);
        let t = if b > a { (s - a) / (b - a) } else { 0.0 };
        ((i - 1) as f64 + t) / steps
    }
}

/// The profile's value at parameter `u` ∈ [0, 1], linear between samples.
fn value_at(profile: &[f32], u: f64) -> f32 {
    let x = u.clamp(0.0, 1.0) * (profile.len() - 1) as f64;
    let k = (x as usize).min(profile.len() - 2);
    let t = (x - k as f64) as f32;
    profile[k] + (profile[k + 1] - profile[k]) * t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::catmull_rom;
    use kurbo::{ParamCurveNearest, Point};

    /// The largest distance from points sampled on `a` to the curve `b`.
    fn distance_from(a: &BezPath, b: &BezPath) -> f64 {
        let targets: Vec<PathSeg> = b.segments().collect();
        a.segments()
            .flat_map(|s| (0..=16).map(move |i| s.eval(f64::from(i) / 16.0)))
            .map(|p| {
                targets
                    .iter()
                    .map(|t| t.nearest(p, 1e-6).distance_sq.sqrt())
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    }

    fn arc_points(radius: f64, count: usize, jitter: f64) -> Vec<Point> {
        (0..count)
            .map(|i| {
                let a = i as f64 * 0.05;
                // A fixed, sub-pixel wobble like that of ridge points.
                let r = radius + jitter * ((i * 7 % 5) as f64 - 2.0) / 2.0;
                Point::new(100.0 + r * a.cos(), 100.0 + r * a.sin())
            })
            .collect()
    }

    #[test]
    fn a_smooth_arc_takes_few_cubics_within_the_tolerance() {
        // 60 samples on a quarter-and-more arc of radius 60 px: 59 cubics.
        let source = catmull_rom(&arc_points(60.0, 60, 0.0), false);
        let (fitted, _) = refit(&source, &[], IMAGE_TOLERANCE);
        let n = fitted.segments().count();
        assert!(n <= 4, "{n} cubics for a 177 px arc");
        assert!(distance_from(&fitted, &source) <= IMAGE_TOLERANCE + 0.05);
        assert!(distance_from(&source, &fitted) <= IMAGE_TOLERANCE + 0.05);
        assert_eq!(
            fitted.segments().next().unwrap().start(),
            source.segments().next().unwrap().start()
        );
    }

    #[test]
    fn a_wobbly_line_stays_within_the_tolerance() {
        let source = catmull_rom(&arc_points(80.0, 50, 0.3), false);
        let (fitted, _) = refit(&source, &[], IMAGE_TOLERANCE);
        assert!(fitted.segments().count() < source.segments().count() / 3);
        assert!(distance_from(&fitted, &source) <= IMAGE_TOLERANCE + 0.05);
    }

    #[test]
    fn a_corner_stays_a_corner() {
        // Two straight runs of polyline meeting at a right angle.
        let mut source = BezPath::new();
        source.move_to((0.0, 0.0));
        for i in 1..=20 {
            source.line_to((f64::from(i) * 2.0, 0.0));
        }
        for i in 1..=20 {
            source.line_to((40.0, f64::from(i) * 2.0));
        }
        let (fitted, _) = refit(&source, &[], IMAGE_TOLERANCE);
        let corner = Point::new(40.0, 0.0);
        let has_node = fitted.segments().any(|s| (s.end() - corner).hypot() < 1e-9);
        assert!(has_node, "{fitted:?}");
        assert!(fitted.segments().count() <= 2 + 2);
    }

    #[test]
    fn a_closed_loop_stays_closed() {
        let pts: Vec<Point> = (0..40)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / 40.0;
                Point::new(50.0 + 30.0 * a.cos(), 50.0 + 30.0 * a.sin())
            })
            .collect();
        let source = catmull_rom(&pts, true);
        let (fitted, _) = refit(&source, &[], IMAGE_TOLERANCE);
        assert!(matches!(
            fitted.elements().last(),
            Some(kurbo::PathEl::ClosePath)
        ));
        assert!(fitted.segments().count() <= 6);
        assert!(distance_from(&fitted, &source) <= IMAGE_TOLERANCE + 0.05);
    }

    #[test]
    fn the_profile_moves_with_the_arc_length() {
        let source = catmull_rom(&arc_points(60.0, 60, 0.0), false);
        // Thin at the start, full from the middle on, by arc length.
        let profile: Vec<f32> = (0..=118).map(|k| (k as f32 / 59.0).min(1.0)).collect();
        let (fitted, moved) = refit(&source, &profile, IMAGE_TOLERANCE);
        assert!(fitted.segments().count() < source.segments().count());
        assert_eq!(moved.len(), profile.len());
        let arc = ArcTable::new(&segments(&fitted));
        for (k, &v) in moved.iter().enumerate() {
            let u = k as f64 / 118.0;
            // On an arc sampled evenly, arc length is proportional to the
            // old parameter, so the value is 2 × the length fraction, capped.
            let fraction = arc.fraction_at(u);
            let expected = (2.0 * fraction).min(1.0) as f32;
            assert!((v - expected).abs() < 0.02, "{k}: {v} vs {expected}");
        }
    }
}
