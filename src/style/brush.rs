//! Brush outlines: a centre curve with a width profile becomes a filled
//! outline with tapered or round ends, fitted with few cubic Béziers.

use kurbo::{
    Arc, BezPath, CubicBez, ParamCurve, ParamCurveArclen, ParamCurveDeriv, PathSeg, Point, Vec2,
};

/// How a stroke's ends and width are shaped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Brush {
    /// Fraction of the stroke's length over which each end tapers to a
    /// point; 0 gives constant width with round caps.
    pub taper: f64,
    /// Largest taper length in multiples of the stroke width, so long
    /// strokes keep a body of full width.
    pub max_taper_widths: f64,
}

impl Default for Brush {
    fn default() -> Self {
        Brush {
            taper: 0.25,
            max_taper_widths: 8.0,
        }
    }
}

/// The centre line as cubic segments with cumulative arc lengths.
pub(super) struct Centre {
    /// The segments that have a length, lines and quadratics raised.
    pub(super) cubics: Vec<CubicBez>,
    starts: Vec<f64>,
    length: f64,
}

impl Centre {
    /// `curve`'s segments as cubics, dropping those of no length; `None`
    /// when nothing of any length is left.
    pub(super) fn new(curve: &BezPath) -> Option<Centre> {
        let cubics: Vec<CubicBez> = curve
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
            .filter(|c| (c.p3 - c.p0).hypot() > 1e-9 || (c.p1 - c.p0).hypot() > 1e-9)
            .collect();
        if cubics.is_empty() {
            return None;
        }
        let mut starts = Vec::with_capacity(cubics.len());
        let mut length = 0.0;
        for c in &cubics {
            starts.push(length);
            length += c.arclen(1e-3);
        }
        (length > 1e-6).then_some(Centre {
            cubics,
            starts,
            length,
        })
    }

    /// Segment index and local parameter of global parameter t ∈ [0, 1].
    fn locate(&self, t: f64) -> (usize, f64) {
        let n = self.cubics.len();
        let x = (t.clamp(0.0, 1.0) * n as f64).min(n as f64 - 1e-12);
        // x ≥ 0, so the cast's truncation is the floor (without the
        // library call `floor` is on baseline x86-64).
        let k = x as usize;
        (k.min(n - 1), x - k as f64)
    }

    /// Arc-length fraction at global parameter t (linear within a segment).
    fn fraction(&self, t: f64) -> f64 {
        let (k, tt) = self.locate(t);
        let end = self.starts.get(k + 1).copied().unwrap_or(self.length);
        (self.starts[k] + tt * (end - self.starts[k])) / self.length
    }

    /// The half-width at global parameter t ∈ [0, 1] of a stroke of full
    /// `width` along this centre: `profile` times the brush's taper, which
    /// eases each end of an open stroke to a point.
    pub(super) fn half_width<'a>(
        &'a self,
        width: f64,
        profile: &'a [f32],
        closed: bool,
        brush: &Brush,
    ) -> impl Fn(f64) -> f64 + 'a {
        let taper_len = if closed {
            0.0
        } else {
            (brush.taper * self.length).min(brush.max_taper_widths * width)
        };
        let taper_frac = taper_len / self.length;
        move |t: f64| {
            let mut hw = 0.5 * width * profile_at(profile, t);
            if taper_frac > 0.0 {
                let s = self.fraction(t);
                hw *= ease(s.min(1.0 - s) / taper_frac);
            }
            hw
        }
    }

    /// Whether a stroke along this centre tapers to points (else its open
    /// ends are round).
    pub(super) fn tapers(&self, width: f64, closed: bool, brush: &Brush) -> bool {
        !closed && (brush.taper * self.length).min(brush.max_taper_widths * width) > 0.0
    }
}

/// The taper's width factor at `x` taper lengths from a stroke's end.
fn ease(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    1.0 - (1.0 - x) * (1.0 - x)
}

/// `profile` (over `curve`'s parameter, see [`crate::Stroke::profile`])
/// with `brush`'s taper laid on at the ends `taper` names only, sampled
/// finely enough for the taper; drawn with a brush of no taper, the other
/// ends stay at full width with round caps (a mesh line cut by an
/// occlusion, issue 12, item 5). `None` when the curve has no length.
pub(super) fn taper_ends(
    curve: &BezPath,
    width: f64,
    profile: &[f32],
    brush: &Brush,
    taper: [bool; 2],
) -> Option<Vec<f32>> {
    let centre = Centre::new(curve)?;
    let taper_len = (brush.taper * centre.length).min(brush.max_taper_widths * width);
    let taper_frac = taper_len / centre.length;
    // Sixteen samples over the taper where it is shortest in parameter.
    let n = if taper_frac > 0.0 {
        (16.0 / taper_frac).ceil().clamp(2.0, 4096.0) as usize
    } else {
        2
    };
    let n = n.max(profile.len());
    Some(
        (0..n)
            .map(|i| {
                let t = i as f64 / (n - 1) as f64;
                let s = centre.fraction(t);
                let mut w = profile_at(profile, t);
                if taper_frac > 0.0 {
                    if taper[0] {
                        w *= ease(s / taper_frac);
                    }
                    if taper[1] {
                        w *= ease((1.0 - s) / taper_frac);
                    }
                }
                w as f32
            })
            .collect(),
    )
}

/// The unit normal (left of the direction of travel) of `c` at `t`.
fn normal_at(c: &CubicBez, t: f64) -> Vec2 {
    let mut d = c.deriv().eval(t).to_vec2();
    if d.hypot() < 1e-9 {
        // A zero derivative at an end (a control point on its end point):
        // the direction of the chord towards the other control point.
        d = if t < 0.5 { c.p2 - c.p0 } else { c.p3 - c.p1 };
    }
    if d.hypot() < 1e-12 {
        d = c.p3 - c.p0;
    }
    Vec2::new(-d.y, d.x) / d.hypot().max(1e-12)
}

/// A piece of the centre line that [`gentle_pieces`] keeps: the cubic, its
/// unit normals at its ends and the half-width at its parameters 0, 1/3,
/// 2/3 and 1, measured once and used by both sides of the outline.
struct Piece {
    cubic: CubicBez,
    normals: [Vec2; 2],
    half_widths: [f64; 4],
}

/// Splits `c` (global parameters t0..t1) until no piece turns by more than
/// ~15° and the half-width along each piece follows a cubic within
/// `tolerance`, so that moving its control points along the end normals
/// offsets it accurately.
fn gentle_pieces(
    c: CubicBez,
    half_width: &dyn Fn(f64) -> f64,
    tolerance: f64,
    (t0, t1): (f64, f64),
    depth: u32,
    out: &mut Vec<Piece>,
) {
    let (n0, n1) = (normal_at(&c, 0.0), normal_at(&c, 1.0));
    let nm = normal_at(&c, 0.5);
    let turn = n0.dot(nm).min(nm.dot(n1));
    let at = |f: f64| half_width(t0 + f * (t1 - t0));
    let (w0, w1, w2, w3) = (at(0.0), at(1.0 / 3.0), at(2.0 / 3.0), at(1.0));
    let width_error = (at(0.5) - (w0 + 3.0 * w1 + 3.0 * w2 + w3) / 8.0).abs();
    if depth >= 6 || (turn > 0.966 && width_error < tolerance) {
        out.push(Piece {
            cubic: c,
            normals: [n0, n1],
            half_widths: [w0, w1, w2, w3],
        });
        return;
    }
    let (a, b) = c.subdivide();
    let tm = 0.5 * (t0 + t1);
    gentle_pieces(a, half_width, tolerance, (t0, tm), depth + 1, out);
    gentle_pieces(b, half_width, tolerance, (tm, t1), depth + 1, out);
}

/// One side of a piece's offset: its control points moved along the
/// piece's end normals (times `side`, +1 left, −1 right) by the half-width
/// at their parameter.
fn offset(piece: &Piece, side: f64) -> [Point; 4] {
    let c = &piece.cubic;
    let (n0, n1) = (piece.normals[0] * side, piece.normals[1] * side);
    let [w0, w1, w2, w3] = piece.half_widths;
    [
        c.p0 + n0 * w0,
        c.p1 + n0 * w1,
        c.p2 + n1 * w2,
        c.p3 + n1 * w3,
    ]
}

/// Appends one side of the outline from its start: a move to the first
/// piece's offset start, then one cubic per piece (so the outline has as
/// few nodes as the centre line). Returns the side's end.
fn push_side(out: &mut BezPath, pieces: &[Piece], side: f64) -> Point {
    let mut end = Point::ZERO;
    for (i, piece) in pieces.iter().enumerate() {
        let [p0, p1, p2, p3] = offset(piece, side);
        if i == 0 {
            out.move_to(p0);
        }
        out.curve_to(p1, p2, p3);
        end = p3;
    }
    end
}

/// Appends one side of the outline backwards from its end, beginning with
/// `begin` (a move for a ring's inner loop, a line from the cap for an open
/// stroke); the same points as `BezPath::reverse_subpaths` of the side that
/// [`push_side`] writes, whose cubics start where the one before ends.
/// Returns the side's start.
fn push_side_reversed(
    out: &mut BezPath,
    pieces: &[Piece],
    side: f64,
    begin: fn(&mut BezPath, Point),
) -> Point {
    let Some(last) = pieces.last() else {
        return Point::ZERO;
    };
    // Each piece's offset once: the one before gives this cubic's start.
    let mut this = offset(last, side);
    begin(out, this[3]);
    for i in (0..pieces.len()).rev() {
        let before = (i > 0).then(|| offset(&pieces[i - 1], side));
        out.curve_to(this[2], this[1], before.map_or(this[0], |b| b[3]));
        if let Some(b) = before {
            this = b;
        }
    }
    this[0]
}

/// The filled outline of a stroke: `curve` with full width `width` scaled by
/// `profile` (see [`crate::Stroke::profile`]) and the brush's end shape.
/// Closed curves give a ring (outer and inner loops of opposite winding, so
/// the nonzero rule leaves the inside empty).
pub fn outline(
    curve: &BezPath,
    width: f64,
    profile: &[f32],
    closed: bool,
    brush: &Brush,
) -> BezPath {
    let Some(centre) = Centre::new(curve) else {
        return BezPath::new();
    };
    let half_width = centre.half_width(width, profile, closed, brush);
    let tapered = centre.tapers(width, closed, brush);
    let n = centre.cubics.len() as f64;
    let tolerance = outline_tolerance(width);
    // Most cubics of a centre line split into a few pieces.
    let mut pieces = Vec::with_capacity(4 * centre.cubics.len());
    for (k, c) in centre.cubics.iter().enumerate() {
        let range = (k as f64 / n, (k + 1) as f64 / n);
        gentle_pieces(*c, &half_width, tolerance, range, 0, &mut pieces);
    }
    // Two sides, their ends, and their caps.
    let mut out = BezPath::with_capacity(2 * pieces.len() + 16);
    let left_end = push_side(&mut out, &pieces, 1.0);
    if closed {
        out.close_path();
        push_side_reversed(&mut out, &pieces, -1.0, |o, p| o.move_to(p));
        out.close_path();
        return out;
    }
    let start = centre.cubics[0].p0;
    let end = centre.cubics[centre.cubics.len() - 1].p3;
    if !tapered {
        round_cap(&mut out, end, left_end, half_width(1.0));
    }
    let right_start = push_side_reversed(&mut out, &pieces, -1.0, |o, p| o.line_to(p));
    if !tapered {
        round_cap(&mut out, start, right_start, half_width(0.0));
    }
    out.close_path();
    out
}

/// How closely an outline of full `width` follows its half-width: a
/// twentieth of the width (plus 1/50 px), below what a reader sees at the
/// stroke's own scale, and half the nodes of a tenth of that.
pub(super) fn outline_tolerance(width: f64) -> f64 {
    0.05 * width + 0.02
}

/// A half circle of radius `r` around `centre`, from `from` onwards,
/// turning the same way as the outline (left side out, right side back).
fn round_cap(out: &mut BezPath, centre: Point, from: Point, r: f64) {
    if r <= 0.0 {
        return;
    }
    let start_angle = (from - centre).atan2();
    let arc = Arc::new(centre, (r, r), start_angle, -std::f64::consts::PI, 0.0);
    arc.to_cubic_beziers(0.05, |p1, p2, p| out.curve_to(p1, p2, p));
}

/// Linear interpolation of a width profile at global parameter t.
pub fn profile_at(profile: &[f32], t: f64) -> f64 {
    match profile.len() {
        0 => 1.0,
        1 => f64::from(profile[0]),
        n => {
            let x = t.clamp(0.0, 1.0) * (n - 1) as f64;
            // x ≥ 0 (or NaN, which casts to 0 either way): truncation is
            // the floor, without a library call.
            let k = (x as usize).min(n - 2);
            let a = x - k as f64;
            f64::from(profile[k]) * (1.0 - a) + f64::from(profile[k + 1]) * a
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use kurbo::Shape;

    fn straight(len: f64) -> BezPath {
        let mut p = BezPath::new();
        p.move_to((0.0, 0.0));
        p.curve_to((len / 3.0, 0.0), (2.0 * len / 3.0, 0.0), (len, 0.0));
        p
    }

    #[test]
    fn round_ended_outline_is_a_stadium() {
        let brush = Brush {
            taper: 0.0,
            ..Brush::default()
        };
        let out = outline(&straight(20.0), 4.0, &[], false, &brush);
        let area = out.area().abs();
        let expected = 20.0 * 4.0 + std::f64::consts::PI * 4.0;
        assert!((area - expected).abs() < 0.5, "{area} vs {expected}");
        let bbox = out.bounding_box();
        assert!(
            (bbox.x0 + 2.0).abs() < 0.1 && (bbox.x1 - 22.0).abs() < 0.1,
            "{bbox:?}"
        );
        assert!((bbox.height() - 4.0).abs() < 0.1);
    }

    #[test]
    fn tapered_outline_is_thinner_than_constant_and_ends_in_points() {
        let brush = Brush::default();
        let out = outline(&straight(40.0), 4.0, &[], false, &brush);
        let area = out.area().abs();
        assert!(area < 40.0 * 4.0 && area > 0.6 * 40.0 * 4.0, "{area}");
        let bbox = out.bounding_box();
        assert!(
            bbox.x0 > -1e-6 && bbox.x1 < 40.0 + 1e-6,
            "no caps beyond the ends"
        );
        let segments = out.segments().count();
        assert!(segments <= 16, "few nodes: {segments}");
    }

    #[test]
    fn profile_scales_width() {
        let brush = Brush {
            taper: 0.0,
            ..Brush::default()
        };
        let thin = outline(&straight(20.0), 4.0, &[0.5, 0.5], false, &brush)
            .area()
            .abs();
        let full = outline(&straight(20.0), 4.0, &[], false, &brush)
            .area()
            .abs();
        assert!(thin < 0.6 * full);
        assert_eq!(profile_at(&[0.0, 1.0], 0.25), 0.25);
    }

    #[test]
    fn closed_outline_is_a_ring() {
        let circle = kurbo::Circle::new((0.0, 0.0), 10.0).to_path(0.01);
        let ring = outline(&circle, 2.0, &[], true, &Brush::default());
        let area = ring.area().abs();
        let expected = std::f64::consts::PI * (11.0f64.powi(2) - 9.0f64.powi(2));
        assert!(
            (area - expected).abs() < 0.05 * expected,
            "{area} vs {expected}"
        );
    }
}
