//! Strokes fitted on whole chains, then cut where visibility changes
//! (issue 12, item 5; §3.4 with §3.5): the B-spline of order m is fitted to
//! every vertex of a chain, and each visible run takes the piece of that one
//! curve over its own stretch of the chain. So an occlusion cuts the curve
//! where the occluder's edge crosses it, without a second pair of Fig. 9
//! end gaps; a run shorter than m vertices keeps its piece of the curve;
//! and the gaps appear only at the chain's real ends.
//!
//! Parameters: for a uniform B-spline of order m with unit knot spacing,
//! control point i (chain vertex i) has the Greville abscissa i + m/2, and
//! span j covers knots [m − 1 + j, m + j]; so chain parameter u (vertex
//! index plus fraction, as [`super::visibility::Run::span`]) is curve
//! parameter s = u − (m − 2)/2, in spans (clamped to the curve on an open
//! chain, wrapped on a closed one).
//!
//! Each piece knows which of its ends are cuts ([`Piece::cut_ends`]), and
//! styles taper only the others. A closed chain is a closed curve unless
//! `--enclosure-gap` asks for Fig. 9's enclosure ([`pieces`]).

use kurbo::{BezPath, ParamCurve, PathSeg};

/// A stretch of a chain to draw as one stroke.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    /// Chain parameters of its ends (vertex index plus fraction).
    pub span: (f64, f64),
    /// Which ends (start, end) are cuts (an occlusion, the canvas edge)
    /// rather than the chain's own ends: styles leave them untapered.
    pub cut_ends: [bool; 2],
    /// The whole closed chain as a closed curve.
    pub closed: bool,
}

/// The pieces of a run with chain parameters `span` on a chain of `n`
/// vertices. An open chain's ends are at 0 and n − 1; a closed chain has
/// none, and a run over all of it (`whole`) is one closed curve, unless
/// `gap` asks for the enclosure of Fig. 9: then the chain is drawn as the
/// open B-spline of its n + 1 vertices v₀ … v_{n−1}, v₀, whose real ends
/// meet at v₀ (parameters 0 and n) with the Fig. 9 gap between them, and a
/// run across v₀ becomes two pieces that end there.
pub fn pieces(span: (f64, f64), whole: bool, n: usize, closed: bool, gap: bool) -> Vec<Piece> {
    let piece = |a: f64, b: f64, cut_ends: [bool; 2]| Piece {
        span: (a, b),
        cut_ends,
        closed: false,
    };
    let (a, b) = span;
    let nf = n as f64;
    if !closed {
        let last = n.saturating_sub(1) as f64;
        return vec![piece(a, b, [a > 0.0, b < last])];
    }
    if !gap {
        return vec![if whole {
            Piece {
                span: (0.0, nf),
                cut_ends: [false; 2],
                closed: true,
            }
        } else {
            piece(a, b, [true; 2])
        }];
    }
    if whole {
        return vec![piece(0.0, nf, [false; 2])];
    }
    let parts = if a < 0.0 {
        vec![(a + nf, nf), (0.0, b)]
    } else if b > nf {
        vec![(a, nf), (0.0, b - nf)]
    } else {
        vec![(a, b)]
    };
    parts
        .into_iter()
        .filter(|(a, b)| b - a > 1e-9)
        .map(|(a, b)| piece(a, b, [a != 0.0, b != nf]))
        .collect()
}

/// A chain's whole B-spline, as its segments, ready to be cut.
pub struct WholeCurve {
    segs: Vec<PathSeg>,
    /// Segments per span (2 for m = 5, 6).
    pieces: usize,
    /// Spans of the curve.
    pub spans: usize,
    /// Wraps around.
    pub closed: bool,
    /// (m − 2)/2: chain parameter minus curve parameter.
    shift: f64,
}

impl WholeCurve {
    /// The curve `path` of order `order` with `spans` spans.
    pub fn new(path: &BezPath, order: usize, spans: usize, closed: bool) -> WholeCurve {
        let m = order.max(2);
        let pieces = if m <= 4 { 1 } else { 2 };
        WholeCurve {
            segs: path.segments().take(spans * pieces).collect(),
            pieces,
            spans,
            closed,
            shift: (m as f64 - 2.0) / 2.0,
        }
    }

    /// Curve parameter (in spans) of chain parameter `u`, clamped to the
    /// curve when it is open.
    pub fn param(&self, u: f64) -> f64 {
        let s = u - self.shift;
        if self.closed {
            s
        } else {
            s.clamp(0.0, self.spans as f64)
        }
    }

    /// The piece of the curve between chain parameters `a < b`, and the
    /// curve parameters (in spans) at the ends of each of its segments;
    /// `None` when the piece is empty (a run inside an end gap).
    pub fn cut(&self, a: f64, b: f64) -> Option<(BezPath, Vec<(f64, f64)>)> {
        let total = self.segs.len();
        if total == 0 {
            return None;
        }
        let p = self.pieces as f64;
        let (g0, g1) = (self.param(a) * p, self.param(b) * p);
        if g1 - g0 < 1e-9 {
            return None;
        }
        let mut path = BezPath::new();
        let mut ranges = Vec::new();
        let mut k = g0.floor();
        while k < g1 {
            let idx = (k as i64).rem_euclid(total as i64) as usize;
            let (t0, t1) = ((g0 - k).max(0.0), (g1 - k).min(1.0));
            if t1 - t0 > 1e-12 {
                let seg = self.segs[idx].subsegment(t0..t1);
                if path.elements().is_empty() {
                    path.move_to(seg.start());
                }
                match seg {
                    PathSeg::Line(l) => path.line_to(l.p1),
                    PathSeg::Quad(q) => path.quad_to(q.p1, q.p2),
                    PathSeg::Cubic(c) => path.curve_to(c.p1, c.p2, c.p3),
                }
                ranges.push(((k + t0) / p, (k + t1) / p));
            }
            k += 1.0;
        }
        (!ranges.is_empty()).then_some((path, ranges))
    }
}

/// The value at curve parameter `s` (spans) of a profile sampled by
/// [`crate::curve::bspline::uniform_bspline_values`] with 2 samples a span.
pub fn profile_at(values: &[f64], spans: usize, closed: bool, s: f64) -> f64 {
    if values.is_empty() {
        return 1.0;
    }
    let s = if closed {
        s.rem_euclid(spans as f64)
    } else {
        s.clamp(0.0, spans as f64)
    };
    let x = s * 2.0;
    let k = (x.floor() as usize).min(values.len() - 1);
    let next = (k + 1).min(values.len() - 1);
    let f = x - k as f64;
    values[k] * (1.0 - f) + values[next] * f
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::bspline::{span_count, uniform_bspline};
    use kurbo::Point;

    fn line(n: usize) -> Vec<Point> {
        (0..n).map(|i| Point::new(10.0 * i as f64, 0.0)).collect()
    }

    #[test]
    fn a_cut_inside_a_chain_starts_and_ends_where_the_run_does() {
        // Order 4 on a straight chain: curve point at s is x = 10 (s + 1).
        let pts = line(10);
        let spans = span_count(10, 4, false);
        let w = WholeCurve::new(&uniform_bspline(&pts, 4), 4, spans, false);
        let (piece, ranges) = w.cut(3.25, 5.5).unwrap();
        let segs: Vec<_> = piece.segments().collect();
        assert!(
            (segs[0].start().x - 32.5).abs() < 1e-9,
            "{:?}",
            segs[0].start()
        );
        assert!((segs.last().unwrap().end().x - 55.0).abs() < 1e-9);
        assert_eq!(ranges.first().unwrap().0, 2.25);
        assert_eq!(ranges.last().unwrap().1, 4.5);
        // A run of two vertices (fewer than m) still gets its piece.
        assert!(w.cut(6.0, 7.0).is_some());
        // The chain's ends keep the Fig. 9 gap: the curve starts at vertex 1.
        let (first, _) = w.cut(0.0, 2.0).unwrap();
        assert!((first.segments().next().unwrap().start().x - 10.0).abs() < 1e-9);
        assert!(w.cut(0.0, 0.5).is_none(), "a run inside the end gap");
    }

    #[test]
    fn profiles_interpolate_between_half_span_samples() {
        let v = [0.0, 1.0, 2.0, 3.0, 4.0];
        assert_eq!(profile_at(&v, 2, false, 0.75), 1.5);
        assert_eq!(profile_at(&v, 2, false, 9.0), 4.0);
        assert_eq!(profile_at(&v, 2, true, 2.25), 0.5);
    }

    #[test]
    fn pieces_know_their_cut_ends_and_the_enclosure_gap_splits_at_the_first_vertex() {
        // Open chain of 10 vertices: ends at 0 and 9 are real.
        assert_eq!(
            pieces((0.0, 4.5), false, 10, false, false)[0].cut_ends,
            [false, true]
        );
        assert_eq!(
            pieces((2.0, 9.0), false, 10, false, false)[0].cut_ends,
            [true, false]
        );
        // Closed chain seen whole: a closed curve, or with the gap one open
        // piece from v0 round to v0 with two real ends.
        let c = pieces((0.0, 8.0), true, 8, true, false);
        assert!(c.len() == 1 && c[0].closed);
        let g = pieces((0.0, 8.0), true, 8, true, true);
        assert_eq!(
            g,
            [Piece {
                span: (0.0, 8.0),
                cut_ends: [false, false],
                closed: false
            }]
        );
        // A run across v0 of a closed chain: one piece cut at both ends, or
        // with the gap two pieces that end (really) at v0.
        let r = pieces((-1.5, 2.25), false, 8, true, false);
        assert_eq!(r.len(), 1);
        assert_eq!(r[0].cut_ends, [true, true]);
        let r = pieces((-1.5, 2.25), false, 8, true, true);
        assert_eq!(r.len(), 2);
        assert_eq!((r[0].span, r[0].cut_ends), ((6.5, 8.0), [true, false]));
        assert_eq!((r[1].span, r[1].cut_ends), ((0.0, 2.25), [false, true]));
        let r = pieces((6.0, 9.0), false, 8, true, true);
        assert_eq!(r[1].span, (0.0, 1.0));
        // A run away from v0 is cut at both ends either way.
        assert_eq!(
            pieces((2.0, 5.0), false, 8, true, true)[0].cut_ends,
            [true, true]
        );
    }
}
