//! Junctions closed: a centre line that ends just short of another line
//! (a T-junction's stem before its bar, two halves of an L that do not
//! quite meet) is carried onto it, so that the drawn lines enclose their
//! regions and a vector editor's paint bucket fills them.
//!
//! An open end is moved onto the nearest point of another curve when that
//! point lies within [`REACH`] and ahead of the end (within 80° of its
//! outward tangent; a line running beside the end's stroke is not a
//! junction). An end that runs on through another line and stops within
//! [`TAIL`] past it is first cut back onto that line. The end's last Bézier handle moves with it,
//! so the end keeps its direction and the curve stays within the reach of
//! where it was. Ends are handled in order, each against the curves as
//! they stand, so the result does not depend on the thread count.

use super::segment::{derivative_or_chord, polygon_length};
use kurbo::{BezPath, ParamCurve, ParamCurveNearest, PathEl, PathSeg, Point, Vec2};
use std::collections::HashMap;

/// How far, in canvas pixels, an end is carried to meet another line.
pub const REACH: f64 = 4.0;

/// The cosine of the widest angle between an end's outward tangent and the
/// direction to the point it is carried to (80°).
const AHEAD_COS: f64 = 0.17;

/// How far back from an end, in pixels, a crossing makes the rest an
/// overshoot to cut off.
const TAIL: f64 = 2.0 * REACH;

/// Samples along an end segment when looking for an overshoot.
const TAIL_SAMPLES: usize = 128;

/// The shortest chord, in pixels, an end segment keeps when cut back or
/// carried onto a line.
const MIN_KEPT: f64 = 2.0;

/// A tail point this near another line (px) touches it.
const TOUCH: f64 = 0.5;

/// Ends nearer to their target than this (px) are taken as on it already.
const ON_LINE: f64 = 1e-3;

/// Spacing of the points the candidate search samples, in pixels.
const SAMPLE_STEP: f64 = 2.0;

/// Carries every open end of `curves` that stops within [`REACH`] short of
/// another curve onto it. `closed[k]` says that curve `k` is a loop (it has
/// no ends; it is still a target).
pub fn close_junctions(curves: &mut [BezPath], closed: &[bool]) {
    // Each curve's segments, kept up to date as ends move (an end's
    // segment is replaced by one of the same kind, so indices hold).
    let mut segs: Vec<Vec<PathSeg>> = curves.iter().map(|c| c.segments().collect()).collect();
    let grid = Grid::new(&segs);
    for k in 0..curves.len() {
        if closed[k] || segs[k].is_empty() {
            continue;
        }
        for at_end in [false, true] {
            if trim_overshoot(curves, &segs, &grid, k, at_end) {
                segs[k] = curves[k].segments().collect();
            }
            let Some(end) = end_segment(&segs[k], at_end) else {
                continue;
            };
            let Some((point, outward)) = end_of(end, at_end) else {
                continue;
            };
            let Some(target) = nearest_ahead(&segs, &grid, k, point, outward) else {
                continue;
            };
            if chord(end) < MIN_KEPT.max((target - point).hypot()) {
                continue;
            }
            move_end(&mut curves[k], at_end, target);
            segs[k] = curves[k].segments().collect();
        }
    }
}

/// Cuts an end that runs on past another line back to where it meets
/// that line: the point of the end segment nearest another curve, among
/// the samples within [`TAIL`] of the end that come within [`TOUCH`] of
/// one, nearest the end. Then the end lies on the line (a T-junction's
/// stem stops on its bar instead of poking through).
fn trim_overshoot(
    curves: &mut [BezPath],
    segs: &[Vec<PathSeg>],
    grid: &Grid,
    k: usize,
    at_end: bool,
) -> bool {
    let Some(seg) = end_segment(&segs[k], at_end) else {
        return false;
    };
    let at = |i: usize| {
        let u = i as f64 / TAIL_SAMPLES as f64;
        if at_end {
            1.0 - u
        } else {
            u
        }
    };
    // Every segment the tail could touch, found once for all its samples.
    let candidates: Vec<(usize, usize)> = grid
        .segments_within(seg.eval(at(0)), TAIL + REACH)
        .into_iter()
        .filter(|&(other, _)| other != k)
        .collect();
    let mut previous = seg.eval(at(0));
    let mut travelled = 0.0;
    let mut best: Option<(f64, f64, Point)> = None;
    for i in 1..TAIL_SAMPLES {
        let t = at(i);
        let p = seg.eval(t);
        travelled += (p - previous).hypot();
        previous = p;
        if travelled > TAIL {
            break;
        }
        // Only a touch counts, so only segments within TOUCH are measured.
        match nearest_of(segs, &candidates, p, TOUCH) {
            Some((d, q)) if d < TOUCH && best.is_none_or(|b| d < b.0) => {
                best = Some((d, t, q));
            }
            Some((d, _)) if d < TOUCH => {}
            // The first touch, nearest the end, is the one kept.
            _ if best.is_some() => break,
            _ => {}
        }
    }
    let Some((_, t, q)) = best else {
        return false;
    };
    let kept = if at_end {
        seg.subsegment(0.0..t)
    } else {
        seg.subsegment(t..1.0)
    };
    // A cut leaving a sliver of the end segment would leave the end
    // without a direction: the overshoot stays.
    if chord(kept) < MIN_KEPT {
        return false;
    }
    let mut path = replace_end_segment(&curves[k], at_end, kept);
    move_end(&mut path, at_end, q);
    curves[k] = path;
    true
}

/// The nearest point of the `candidates` (curve, segment) within
/// `radius` of `p`, with its distance.
fn nearest_of(
    segs: &[Vec<PathSeg>],
    candidates: &[(usize, usize)],
    p: Point,
    radius: f64,
) -> Option<(f64, Point)> {
    let mut best: Option<(f64, Point)> = None;
    for &(other, s) in candidates {
        let seg = segs[other][s];
        if within_box(seg, p, radius) {
            let near = seg.nearest(p, 1e-9);
            let d = near.distance_sq.sqrt();
            if d <= radius && best.is_none_or(|b| d < b.0) {
                best = Some((d, seg.eval(near.t)));
            }
        }
    }
    best
}

/// `path` with its first (or last) segment replaced by `seg`, which starts
/// (ends) where the old one ended (started).
fn replace_end_segment(path: &BezPath, at_end: bool, seg: PathSeg) -> BezPath {
    let els = path.elements();
    let mut out = BezPath::new();
    let el = |s: PathSeg| match s {
        PathSeg::Line(l) => PathEl::LineTo(l.p1),
        PathSeg::Quad(q) => PathEl::QuadTo(q.p1, q.p2),
        PathSeg::Cubic(c) => PathEl::CurveTo(c.p1, c.p2, c.p3),
    };
    if at_end {
        let Some(last) = els.iter().rposition(|e| !matches!(e, PathEl::ClosePath)) else {
            return path.clone();
        };
        for &e in &els[..last] {
            out.push(e);
        }
        out.push(el(seg));
        for &e in &els[last + 1..] {
            out.push(e);
        }
    } else {
        out.move_to(seg.start());
        out.push(el(seg));
        for &e in els.iter().skip(2) {
            out.push(e);
        }
    }
    out
}

/// [`close_junctions`] over a drawing's strokes: the visible strokes'
/// ends meet the visible lines, the hidden strokes' the hidden lines.
pub fn close_stroke_junctions(strokes: &mut [crate::Stroke]) {
    for visible in [true, false] {
        let members: Vec<usize> = (0..strokes.len())
            .filter(|&k| strokes[k].visible == visible)
            .collect();
        let mut curves: Vec<BezPath> = members
            .iter()
            .map(|&k| std::mem::take(&mut strokes[k].curve))
            .collect();
        let closed: Vec<bool> = members.iter().map(|&k| strokes[k].closed).collect();
        close_junctions(&mut curves, &closed);
        for (&k, c) in members.iter().zip(curves) {
            strokes[k].curve = c;
        }
    }
}

/// The last (or first) of a curve's segments.
fn end_segment(segs: &[PathSeg], at_end: bool) -> Option<PathSeg> {
    if at_end {
        segs.last().copied()
    } else {
        segs.first().copied()
    }
}

/// The distance between a segment's end points.
fn chord(seg: PathSeg) -> f64 {
    (seg.end() - seg.start()).hypot()
}

/// The end of a curve that its end segment `seg` makes: its point and
/// outward unit tangent.
fn end_of(seg: PathSeg, at_end: bool) -> Option<(Point, Vec2)> {
    let (point, tangent) = if at_end {
        (seg.end(), derivative_or_chord(seg, 1.0))
    } else {
        (seg.start(), -derivative_or_chord(seg, 0.0))
    };
    let len = tangent.hypot();
    (len > 1e-12).then(|| (point, tangent / len))
}

/// The nearest point of a curve other than `own` within [`REACH`] of
/// `point` and ahead of it along `outward`.
fn nearest_ahead(
    segs: &[Vec<PathSeg>],
    grid: &Grid,
    own: usize,
    point: Point,
    outward: Vec2,
) -> Option<Point> {
    let mut best: Option<(f64, Point)> = None;
    for (other, s) in grid.segments_near(point) {
        let seg = segs[other][s];
        if other == own || !within_box(seg, point, REACH) {
            continue;
        }
        let near = seg.nearest(point, 1e-9);
        let distance = near.distance_sq.sqrt();
        if distance > REACH || best.is_some_and(|(d, _)| d <= distance) {
            continue;
        }
        let q = seg.eval(near.t);
        let to = q - point;
        if distance > ON_LINE && to.dot(outward) < AHEAD_COS * distance {
            continue;
        }
        best = Some((distance, q));
    }
    best.filter(|&(d, _)| d > ON_LINE).map(|(_, q)| q)
}

/// Moves one end of `path` to `target`, its neighbouring handle by the same
/// step.
fn move_end(path: &mut BezPath, at_end: bool, target: Point) {
    let els = path.elements_mut();
    if at_end {
        let Some(k) = els.iter().rposition(|e| !matches!(e, PathEl::ClosePath)) else {
            return;
        };
        els[k] = match els[k] {
            PathEl::LineTo(_) => PathEl::LineTo(target),
            PathEl::QuadTo(a, b) => PathEl::QuadTo(a + (target - b), target),
            PathEl::CurveTo(a, b, c) => PathEl::CurveTo(a, b + (target - c), target),
            other => other,
        };
    } else {
        let PathEl::MoveTo(start) = els[0] else {
            return;
        };
        let step = target - start;
        els[0] = PathEl::MoveTo(target);
        if let Some(next) = els.get_mut(1) {
            *next = match *next {
                PathEl::QuadTo(a, b) => PathEl::QuadTo(a + step, b),
                PathEl::CurveTo(a, b, c) => PathEl::CurveTo(a + step, b, c),
                other => other,
            };
        }
    }
}

/// Whether `p` lies within `r` of the box around a segment's control
/// points (which holds the segment): a cheap test before `nearest`.
fn within_box(seg: PathSeg, p: Point, r: f64) -> bool {
    let (mut lo, mut hi) = (seg.start(), seg.start());
    let mut grow = |q: Point| {
        lo = Point::new(lo.x.min(q.x), lo.y.min(q.y));
        hi = Point::new(hi.x.max(q.x), hi.y.max(q.y));
    };
    match seg {
        PathSeg::Line(l) => grow(l.p1),
        PathSeg::Quad(q) => {
            grow(q.p1);
            grow(q.p2);
        }
        PathSeg::Cubic(c) => {
            grow(c.p1);
            grow(c.p2);
            grow(c.p3);
        }
    }
    p.x >= lo.x - r && p.x <= hi.x + r && p.y >= lo.y - r && p.y <= hi.y + r
}

/// Which curves pass through each square cell of side [`REACH`], from
/// points sampled every [`SAMPLE_STEP`] along them: (curve, segment).
struct Grid {
    cells: HashMap<(i64, i64), Vec<(usize, usize)>>,
}

impl Grid {
    fn new(segs: &[Vec<PathSeg>]) -> Self {
        let mut cells: HashMap<(i64, i64), Vec<(usize, usize)>> = HashMap::new();
        for (k, c) in segs.iter().enumerate() {
            for (j, &seg) in c.iter().enumerate() {
                let chord = (seg.end() - seg.start()).hypot();
                let steps = ((chord.max(polygon_length(seg)) / SAMPLE_STEP).ceil() as usize)
                    .clamp(1, 100_000);
                for i in 0..=steps {
                    let p = seg.eval(i as f64 / steps as f64);
                    let cell = cell_of(p);
                    let list = cells.entry(cell).or_default();
                    if list.last() != Some(&(k, j)) {
                        list.push((k, j));
                    }
                }
            }
        }
        Grid { cells }
    }

    /// The segments with a sampled point in the 5×5 cells around `p`,
    /// each once, in increasing order: a segment within [`REACH`] of `p`
    /// now was within twice that when sampled (an end moves by at most
    /// [`REACH`]), so it is among them.
    fn segments_near(&self, p: Point) -> Vec<(usize, usize)> {
        self.segments_within(p, REACH)
    }

    /// The segments with a sampled point within `r` + [`REACH`] of `p` (and
    /// some a little farther), each once, in increasing order.
    fn segments_within(&self, p: Point, r: f64) -> Vec<(usize, usize)> {
        let (cx, cy) = cell_of(p);
        let span = (r / REACH).ceil() as i64 + 1;
        let mut found: Vec<(usize, usize)> = (-span..=span)
            .flat_map(|dy| (-span..=span).map(move |dx| (cx + dx, cy + dy)))
            .filter_map(|c| self.cells.get(&c))
            .flatten()
            .copied()
            .collect();
        found.sort_unstable();
        found.dedup();
        found
    }
}

fn cell_of(p: Point) -> (i64, i64) {
    ((p.x / REACH).floor() as i64, (p.y / REACH).floor() as i64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(a: (f64, f64), b: (f64, f64)) -> BezPath {
        let mut p = BezPath::new();
        p.move_to(a);
        p.curve_to(
            Point::new(a.0 + (b.0 - a.0) / 3.0, a.1 + (b.1 - a.1) / 3.0),
            Point::new(a.0 + 2.0 * (b.0 - a.0) / 3.0, a.1 + 2.0 * (b.1 - a.1) / 3.0),
            Point::from(b),
        );
        p
    }

    fn ends(p: &BezPath) -> (Point, Point) {
        (
            p.segments().next().unwrap().start(),
            p.segments().last().unwrap().end(),
        )
    }

    #[test]
    fn a_stem_stopping_short_of_its_bar_ends_on_it() {
        // The bar along y = 10; the stem comes down from y = 40 to 12.5.
        let mut curves = vec![
            line((0.0, 10.0), (60.0, 10.0)),
            line((30.0, 40.0), (30.2, 12.5)),
        ];
        close_junctions(&mut curves, &[false; 2]);
        let (_, stem_end) = ends(&curves[1]);
        assert!((stem_end.y - 10.0).abs() < 1e-6, "{stem_end:?}");
        assert!((stem_end.x - 30.2).abs() < 1e-6, "{stem_end:?}");
        // The bar's ends had nothing ahead of them: unchanged.
        assert_eq!(
            ends(&curves[0]),
            (Point::new(0.0, 10.0), Point::new(60.0, 10.0))
        );
        // The stem's other end is far from everything.
        assert_eq!(ends(&curves[1]).0, Point::new(30.0, 40.0));
    }

    #[test]
    fn a_stem_poking_through_its_bar_is_cut_back_onto_it() {
        // The stem comes down from y = 40 and runs on 3 px past the bar.
        let mut curves = vec![
            line((0.0, 10.0), (60.0, 10.0)),
            line((30.0, 40.0), (30.0, 7.0)),
        ];
        close_junctions(&mut curves, &[false; 2]);
        let (start, end) = ends(&curves[1]);
        assert_eq!(start, Point::new(30.0, 40.0));
        assert!((end - Point::new(30.0, 10.0)).hypot() < 1e-6, "{end:?}");
    }

    #[test]
    fn an_l_that_almost_meets_is_closed() {
        let mut curves = vec![
            line((0.0, 0.0), (30.0, 0.0)),
            line((32.5, 2.0), (32.5, 40.0)),
        ];
        close_junctions(&mut curves, &[false; 2]);
        let (_, a_end) = ends(&curves[0]);
        let (b_start, _) = ends(&curves[1]);
        assert!((a_end - b_start).hypot() < 1e-6, "{a_end:?} {b_start:?}");
    }

    #[test]
    fn lines_side_by_side_and_far_ends_are_left_alone() {
        // Parallel lines 2 px apart: the nearest point of the other lies
        // beside each end, not ahead of it.
        let a = line((0.0, 0.0), (40.0, 0.0));
        let b = line((5.0, 2.0), (35.0, 2.0));
        let far = line((0.0, 20.0), (10.0, 20.0));
        let mut curves = vec![a.clone(), b.clone(), far.clone()];
        close_junctions(&mut curves, &[false; 3]);
        assert_eq!(curves, vec![a, b, far]);
    }

    #[test]
    fn closed_curves_keep_their_ends() {
        let bar = line((0.0, 10.0), (60.0, 10.0));
        let stem = line((30.0, 40.0), (30.0, 12.0));
        let mut curves = vec![bar, stem.clone()];
        close_junctions(&mut curves, &[false, true]);
        assert_eq!(curves[1], stem);
    }
}
