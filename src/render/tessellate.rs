//! Marks into textured triangles with lyon: each piece's centre line is
//! flattened with its width (profile × taper) as a per-vertex attribute and
//! stroked with `StrokeOptions::with_variable_line_width` (clipped miter
//! joins: the flattened points turn little, and round joins would overlap
//! at every point and darken the edges in stripes); every vertex
//! keeps its distance along the stroke (`advancement`) and its side as
//! texture coordinates.

use crate::style::pathops::flatten;
use crate::style::{brush::profile_at, Mark};
use lyon_tessellation::math::point;
use lyon_tessellation::path::Path;
use lyon_tessellation::{
    BuffersBuilder, LineCap, LineJoin, Side, StrokeOptions, StrokeTessellator, StrokeVertex,
    VertexBuffers,
};

/// A triangle vertex in output pixels with texture coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vertex {
    /// Output pixel x.
    pub x: f32,
    /// Output pixel y.
    pub y: f32,
    /// Distance along the stroke in canvas pixels.
    pub along: f32,
    /// Side: 0 on the left edge, 1 on the right.
    pub side: f32,
}

/// The triangles of one mark in output pixels.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Triangles as vertex indices, three per triangle.
    pub indices: Vec<u32>,
}

impl Mesh {
    /// The bounding box (x0, y0, x1, y1) in output pixels.
    pub fn bounds(&self) -> Option<(f32, f32, f32, f32)> {
        let first = self.vertices.first()?;
        Some(
            self.vertices
                .iter()
                .fold((first.x, first.y, first.x, first.y), |(a, b, c, d), v| {
                    (a.min(v.x), b.min(v.y), c.max(v.x), d.max(v.y))
                }),
        )
    }
}

/// The widest stroke tessellated, in output pixels: lyon works in f32, and
/// its joins of wider (or non-finite) strokes are NaN. Such a mark is left
/// out of the raster (no style or option can ask for one: style widths stop
/// at 1000 in their unit).
const MAX_WIDTH_PX: f64 = 1.0e6;

/// Tessellates `mark` at `scale` output pixels per canvas pixel.
pub fn tessellate(mark: &Mark, scale: f64) -> Mesh {
    let mesh = tessellate_joined(mark, scale, LineJoin::MiterClip);
    if within_reach(mark, scale, &mesh) {
        return mesh;
    }
    // Clipped miters on a short, sharply turning centre line (a speck many
    // times narrower than it is wide) can throw a spike across the page;
    // round joins cannot.
    tessellate_joined(mark, scale, LineJoin::Round)
}

/// True when every vertex of `mesh` lies within the mark's widest reach of
/// its centre line's bounding box.
fn within_reach(mark: &Mark, scale: f64, mesh: &Mesh) -> bool {
    use kurbo::Shape;
    let Some((x0, y0, x1, y1)) = mesh.bounds() else {
        return true;
    };
    let widest = mark.profile.iter().fold(1.0f32, |a, &b| a.max(b));
    let reach = (mark.width * f64::from(widest) + 1.0) * scale;
    let b = mark.centre.bounding_box();
    let b = kurbo::Rect::new(b.x0 * scale, b.y0 * scale, b.x1 * scale, b.y1 * scale)
        .inflate(reach, reach);
    let inside = |x: f32, y: f32| b.contains(kurbo::Point::new(f64::from(x), f64::from(y)));
    inside(x0, y0) && inside(x1, y1)
}

/// [`tessellate`] with the given line join.
fn tessellate_joined(mark: &Mark, scale: f64, join: LineJoin) -> Mesh {
    let mut buffers: VertexBuffers<Vertex, u32> = VertexBuffers::new();
    let mut tess = StrokeTessellator::new();
    let options = StrokeOptions::default()
        .with_variable_line_width(0)
        .with_line_join(join)
        .with_miter_limit(2.0)
        .with_line_cap(LineCap::Round)
        .with_tolerance(0.15);
    let s = scale as f32;
    for piece in &mark.pieces {
        let Some(path) = piece_path(mark, piece, scale) else {
            continue;
        };
        let mut out = BuffersBuilder::new(&mut buffers, |v: StrokeVertex| {
            let p = v.position();
            Vertex {
                x: p.x,
                y: p.y,
                along: v.advancement() / s,
                side: match v.side() {
                    Side::Positive => 1.0,
                    Side::Negative => 0.0,
                },
            }
        });
        // A piece lyon cannot stroke (degenerate input) is left out.
        let _ = tess.tessellate_path(&path, &options, &mut out);
    }
    Mesh {
        vertices: buffers.vertices,
        indices: buffers.indices,
    }
}

/// A lyon path in output pixels with the width at each flattened point.
fn piece_path(mark: &Mark, piece: &kurbo::BezPath, scale: f64) -> Option<Path> {
    // About two output pixels between points, at least a point per canvas pixel.
    let pts = flatten(piece, (2.0 / scale).min(1.0));
    let width = mark.width * scale;
    if pts.len() < 2 || !width.is_finite() || width > MAX_WIDTH_PX {
        return None;
    }
    let mut along = Vec::with_capacity(pts.len());
    let mut total = 0.0;
    for (i, (p, _)) in pts.iter().enumerate() {
        if i > 0 {
            total += p.distance(pts[i - 1].0);
        }
        along.push(total);
    }
    if total < 1e-6 {
        return None;
    }
    let solid = mark.pieces.len() == 1;
    let taper_len = if mark.closed || mark.brush.taper <= 0.0 {
        0.0
    } else {
        (mark.brush.taper * total).min(mark.brush.max_taper_widths * mark.width)
    };
    let mut b = Path::builder_with_attributes(1);
    let mut last: Option<kurbo::Point> = None;
    let mut begun = false;
    for (i, ((p, u), s)) in pts.iter().zip(&along).enumerate() {
        // Repeated points give lyon no direction: skip them (but keep the end).
        if last.is_some_and(|q| q.distance(*p) * scale < 1e-3) && i + 1 < pts.len() {
            continue;
        }
        last = Some(*p);
        let mut w = mark.width * scale;
        if solid {
            w *= profile_at(&mark.profile, *u);
        }
        if taper_len > 0.0 {
            let x = (s.min(total - s) / taper_len).clamp(0.0, 1.0);
            w *= 1.0 - (1.0 - x) * (1.0 - x);
        }
        let at = point((p.x * scale) as f32, (p.y * scale) as f32);
        // A hair of width at the tips: lyon's offsets need a direction.
        let w = [w.max(0.05) as f32];
        if !begun {
            b.begin(at, &w);
            begun = true;
        } else {
            b.line_to(at, &w);
        }
    }
    b.end(mark.closed && solid);
    Some(b.build())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::style::Brush;
    use kurbo::BezPath;

    fn mark(width: f64, taper: f64) -> Mark {
        let mut c = BezPath::new();
        c.move_to((0.0, 5.0));
        c.curve_to((10.0, 5.0), (20.0, 5.0), (30.0, 5.0));
        Mark {
            stroke: 0,
            pass: 0,
            colour: [0; 3],
            opacity: 1.0,
            width,
            profile: vec![],
            centre: c.clone(),
            pieces: vec![c],
            closed: false,
            brush: Brush {
                taper,
                max_taper_widths: 8.0,
            },
        }
    }

    #[test]
    fn strips_cover_the_stroke_with_texture_coordinates() {
        let m = tessellate(&mark(4.0, 0.0), 2.0);
        assert!(m.indices.len() >= 6 && m.indices.len().is_multiple_of(3));
        let (x0, y0, x1, y1) = m.bounds().unwrap();
        assert!(
            (y0 - 6.0).abs() < 0.1 && (y1 - 14.0).abs() < 0.1,
            "{y0} {y1}"
        );
        assert!(x0 < 0.5 && x1 > 59.5);
        let far = m.vertices.iter().map(|v| v.along).fold(0.0, f32::max);
        assert!((far - 30.0).abs() < 2.5, "advancement in canvas px: {far}");
        assert!(m.vertices.iter().any(|v| v.side == 0.0));
        assert!(m.vertices.iter().any(|v| v.side == 1.0));
    }

    #[test]
    fn a_speck_wider_than_long_throws_no_spike() {
        // A stroke of the bunny drawn in pastel: 1 px of centre line that
        // doubles back, 7.8 px wide. Clipped miters sent a spike 300 px up.
        let mut c = BezPath::new();
        c.move_to((351.34, 701.12));
        c.curve_to((351.18, 700.57), (350.89, 701.61), (351.06, 701.99));
        let mut m = mark(7.8, 0.35);
        m.centre = c.clone();
        m.pieces = vec![c];
        let (x0, y0, x1, y1) = tessellate(&m, 1.0).bounds().unwrap();
        assert!(
            x0 > 340.0 && y0 > 690.0 && x1 < 362.0 && y1 < 712.0,
            "{x0} {y0} {x1} {y1}"
        );
    }

    #[test]
    fn a_stroke_too_wide_for_f32_joins_is_left_out() {
        assert!(tessellate(&mark(3.0e30, 0.0), 1.0).vertices.is_empty());
        assert!(tessellate(&mark(f64::NAN, 0.0), 1.0).vertices.is_empty());
        assert!(!tessellate(&mark(4.0, 0.0), 1.0).vertices.is_empty());
    }

    #[test]
    fn tapered_ends_come_to_a_point() {
        let m = tessellate(&mark(4.0, 0.25), 1.0);
        let (_, y0, _, y1) = m.bounds().unwrap();
        assert!(y1 - y0 <= 4.01);
        let near_end = m
            .vertices
            .iter()
            .filter(|v| v.x < 0.5)
            .map(|v| (v.y - 5.0).abs())
            .fold(0.0, f32::max);
        assert!(near_end < 0.5, "{near_end}");
    }
}
