//! How a drawing's centre lines read as vector art, measured as the
//! strokes' figures are defined in docs/ARCHITECTURE.md ("Centre lines"):
//! nodes per length, turning, ends that stop just short of another line,
//! short strokes. `fewlines image --stats` and `fewlines mesh --stats`
//! print them; tests read the same numbers.
//!
//! Each visible stroke's centre line is sampled with 16 points per Bézier
//! segment; its length is that polyline's. Turning is Σ|Δθ| between
//! successive 3 px chords of the polyline resampled every 3 px, per 100 px
//! of those chords. An open stroke's end (a stroke whose ends lie 1 px or
//! more apart) is *open* when the nearest point of another stroke's line,
//! resampled every 0.5 px, lies farther than 0.75 px and within 4 px.

use crate::Drawing;
use kurbo::{BezPath, ParamCurve, Point};
use std::collections::HashMap;

/// The figures of one drawing's visible centre lines.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LineStats {
    /// Visible strokes.
    pub strokes: usize,
    /// Bézier segments (lines, quadratics, cubics) per 100 px of line.
    pub segments_per_100px: f64,
    /// Degrees of turning per 100 px (3 px chords).
    pub turning_per_100px: f64,
    /// Share of open strokes' ends that stop 0.75–4 px short of another line.
    pub open_junction_share: f64,
    /// Share of strokes shorter than 20 px.
    pub share_under_20px: f64,
    /// Share of strokes shorter than 12 px.
    pub share_under_12px: f64,
    /// Median stroke length in px.
    pub median_length: f64,
    /// Total length of the lines in px.
    pub total_length: f64,
}

/// Samples per Bézier segment.
const PER_SEGMENT: usize = 16;
/// Chord of the turning measure, px.
const TURN_STEP: f64 = 3.0;
/// Spacing of the points ends are measured against, px.
const NEAR_STEP: f64 = 0.5;
/// An end this near another line (px) meets it.
const MEETS: f64 = 0.75;
/// An end farther than this (px) from every other line is a free end.
const SHORT_OF: f64 = 4.0;

/// The figures of `drawing`'s visible strokes.
pub fn line_stats(drawing: &Drawing) -> LineStats {
    let curves: Vec<&BezPath> = drawing
        .strokes
        .iter()
        .filter(|s| s.visible)
        .map(|s| &s.curve)
        .collect();
    of_curves(&curves)
}

/// The figures of a set of centre lines.
pub fn of_curves(curves: &[&BezPath]) -> LineStats {
    let mut segments = 0usize;
    let mut lengths = Vec::with_capacity(curves.len());
    let (mut turning, mut turn_length) = (0.0, 0.0);
    // Per stroke: its points every 0.5 px, over all its subpaths.
    let mut near_points: Vec<Vec<Point>> = Vec::with_capacity(curves.len());
    for c in curves {
        segments += c.segments().count();
        let mut length = 0.0;
        let mut points = Vec::new();
        for line in polylines(c) {
            length += polyline_length(&line);
            let chords = resample(&line, TURN_STEP);
            for w in chords.windows(3) {
                let a = (w[1] - w[0]).atan2();
                let b = (w[2] - w[1]).atan2();
                turning += wrap(b - a).abs();
            }
            turn_length += TURN_STEP * chords.len().saturating_sub(1) as f64;
            points.extend(resample(&line, NEAR_STEP));
        }
        lengths.push(length);
        near_points.push(points);
    }
    let (ends, open) = open_ends(&near_points);
    let total: f64 = lengths.iter().sum();
    let n = lengths.len().max(1) as f64;
    let share = |limit: f64| lengths.iter().filter(|&&l| l < limit).count() as f64 / n;
    LineStats {
        strokes: lengths.len(),
        segments_per_100px: 100.0 * segments as f64 / total.max(1e-9),
        turning_per_100px: turning.to_degrees() * 100.0 / turn_length.max(1e-9),
        open_junction_share: open as f64 / ends.max(1) as f64,
        share_under_20px: share(20.0),
        share_under_12px: share(12.0),
        median_length: median(&mut lengths),
        total_length: total,
    }
}

/// An angle wrapped into [−π, π).
fn wrap(a: f64) -> f64 {
    use std::f64::consts::PI;
    (a + PI).rem_euclid(2.0 * PI) - PI
}

/// Each subpath as a polyline of 16 points per segment after its start.
fn polylines(path: &BezPath) -> Vec<Vec<Point>> {
    let mut out: Vec<Vec<Point>> = Vec::new();
    let mut last_end: Option<Point> = None;
    for seg in path.segments() {
        if last_end != Some(seg.start()) || out.is_empty() {
            out.push(vec![seg.start()]);
        }
        let line = out.last_mut().expect("a polyline was started");
        line.extend((1..=PER_SEGMENT).map(|k| seg.eval(k as f64 / PER_SEGMENT as f64)));
        last_end = Some(seg.end());
    }
    out
}

fn polyline_length(line: &[Point]) -> f64 {
    line.windows(2).map(|w| (w[1] - w[0]).hypot()).sum()
}

/// Points `step` apart along a polyline, from its first point (the
/// remainder shorter than `step` is dropped).
fn resample(line: &[Point], step: f64) -> Vec<Point> {
    let Some(&first) = line.first() else {
        return Vec::new();
    };
    let mut out = vec![first];
    let mut carried = 0.0;
    for w in line.windows(2) {
        let (mut a, b) = (w[0], w[1]);
        let mut seg = (b - a).hypot();
        while carried + seg >= step && seg > 0.0 {
            let t = (step - carried) / seg;
            a = a.lerp(b, t);
            out.push(a);
            seg = (b - a).hypot();
            carried = 0.0;
        }
        carried += seg;
    }
    out
}

/// Counts the ends of open strokes and those that stop short of another
/// stroke's points.
fn open_ends(strokes: &[Vec<Point>]) -> (usize, usize) {
    let cell = |p: Point| {
        (
            (p.x / SHORT_OF).floor() as i64,
            (p.y / SHORT_OF).floor() as i64,
        )
    };
    let mut grid: HashMap<(i64, i64), Vec<(usize, Point)>> = HashMap::new();
    for (k, pts) in strokes.iter().enumerate() {
        for &p in pts {
            grid.entry(cell(p)).or_default().push((k, p));
        }
    }
    let (mut ends, mut open) = (0, 0);
    for (k, pts) in strokes.iter().enumerate() {
        let (Some(&first), Some(&last)) = (pts.first(), pts.last()) else {
            continue;
        };
        if pts.len() < 2 || (first - last).hypot() < 1.0 {
            continue;
        }
        for end in [first, last] {
            ends += 1;
            let (cx, cy) = cell(end);
            let nearest = (-1..=1)
                .flat_map(|dy| (-1..=1).map(move |dx| (cx + dx, cy + dy)))
                .filter_map(|c| grid.get(&c))
                .flatten()
                .filter(|(owner, _)| *owner != k)
                .map(|(_, p)| (*p - end).hypot())
                .filter(|&d| d <= SHORT_OF)
                .fold(f64::INFINITY, f64::min);
            if nearest.is_finite() && nearest > MEETS {
                open += 1;
            }
        }
    }
    (ends, open)
}

fn median(values: &mut [f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(r: f64) -> BezPath {
        kurbo::Shape::to_path(&kurbo::Circle::new((100.0, 100.0), r), 1e-4)
    }

    #[test]
    fn a_circle_turns_360_degrees_over_its_circumference() {
        // 2πr = 314 px for r = 50: 360° / 3.14 = 115° per 100 px.
        let c = circle(50.0);
        let s = of_curves(&[&c]);
        assert!((s.turning_per_100px - 114.6).abs() < 3.0, "{s:?}");
        assert!((s.total_length - 314.16).abs() < 0.5, "{s:?}");
        assert_eq!(s.open_junction_share, 0.0);
        assert_eq!(s.strokes, 1);
    }

    #[test]
    fn a_stem_short_of_its_bar_is_an_open_end_and_one_on_it_is_not() {
        let line = |a: (f64, f64), b: (f64, f64)| {
            let mut p = BezPath::new();
            p.move_to(a);
            p.line_to(b);
            p
        };
        let bar = line((0.0, 10.0), (60.0, 10.0));
        let short = line((30.0, 40.0), (30.0, 12.0));
        let on = line((30.0, 40.0), (30.0, 10.0));
        // Four ends: the bar's two are free, the stem's far end is free.
        let s = of_curves(&[&bar, &short]);
        assert_eq!(s.open_junction_share, 0.25, "{s:?}");
        let s = of_curves(&[&bar, &on]);
        assert_eq!(s.open_junction_share, 0.0, "{s:?}");
        // Straight lines: one segment each over 90 px, no turning.
        assert!((s.segments_per_100px - 200.0 / 90.0).abs() < 1e-9);
        assert!(s.turning_per_100px < 1e-9);
        assert_eq!(s.median_length, 45.0);
    }

    #[test]
    fn short_strokes_are_counted() {
        let mut tiny = BezPath::new();
        tiny.move_to((0.0, 0.0));
        tiny.line_to((10.0, 0.0));
        let mut mid = BezPath::new();
        mid.move_to((0.0, 50.0));
        mid.line_to((15.0, 50.0));
        let long = circle(20.0);
        let s = of_curves(&[&tiny, &mid, &long]);
        assert!((s.share_under_12px - 1.0 / 3.0).abs() < 1e-9);
        assert!((s.share_under_20px - 2.0 / 3.0).abs() < 1e-9);
    }
}
