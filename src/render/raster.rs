//! A small software rasteriser for textured triangles: coverage
//! anti-aliasing from the signed distances of each pixel centre to the
//! triangle's edges (shared edges of a strip add up to full coverage), the
//! stroke texture sampled at the interpolated (distance along, side), and
//! the paper grain in page space. Bands of rows run in parallel; within a
//! band marks composite in drawing order, so the result is deterministic.

use super::tessellate::Mesh;
use crate::style::Texture;
use rayon::prelude::*;

/// Rows per parallel band.
const BAND: usize = 32;

/// The page under the strokes.
#[derive(Clone, Copy, Debug)]
pub struct Paper<'a> {
    /// Paper colour, linear 0..1 per channel (of the sRGB bytes).
    pub colour: [f32; 3],
    /// Grain texture, tiled over the page.
    pub grain: Option<&'a Texture>,
    /// How much the grain removes from strokes in its valleys.
    pub strength: f32,
    /// Output pixels per grain tile.
    pub tile: f32,
}

/// One mark ready to rasterise.
#[derive(Clone, Copy, Debug)]
pub struct Layer<'a> {
    /// Its triangles in output pixels.
    pub mesh: &'a Mesh,
    /// Colour 0..1.
    pub colour: [f32; 3],
    /// Opacity 0..1.
    pub opacity: f32,
    /// Stroke texture.
    pub texture: Option<&'a Texture>,
    /// How much the texture modulates coverage.
    pub strength: f32,
    /// Canvas pixels along the stroke per texture repeat.
    pub repeat: f32,
    /// Offset along the texture, so strokes do not all start alike.
    pub offset: f32,
}

fn grain_at(paper: &Paper, x: f32, y: f32) -> f32 {
    match paper.grain {
        Some(g) => g.sample(
            x / paper.tile * g.width as f32,
            y / paper.tile * g.height as f32,
        ),
        None => 1.0,
    }
}

/// Rasterises `layers` in order over `paper` into `width`×`height` RGB bytes.
pub fn rasterise(width: usize, height: usize, paper: &Paper, layers: &[Layer]) -> Vec<u8> {
    let bounds: Vec<Option<(f32, f32, f32, f32)>> =
        layers.iter().map(|l| l.mesh.bounds()).collect();
    let mut out = vec![0u8; width * height * 3];
    out.par_chunks_mut(BAND * width * 3)
        .enumerate()
        .for_each(|(band, bytes)| {
            let y0 = band * BAND;
            let rows = bytes.len() / (width * 3);
            let mut rgb = vec![0f32; rows * width * 3];
            for r in 0..rows {
                for x in 0..width {
                    let g = grain_at(paper, x as f32 + 0.5, (y0 + r) as f32 + 0.5);
                    let shade = 1.0 - 0.15 * paper.strength * (1.0 - g);
                    let i = (r * width + x) * 3;
                    for c in 0..3 {
                        rgb[i + c] = paper.colour[c] * shade;
                    }
                }
            }
            let mut acc: Vec<f32> = Vec::new();
            for (layer, b) in layers.iter().zip(&bounds) {
                let Some((bx0, by0, bx1, by1)) = *b else {
                    continue;
                };
                let cx0 = (bx0 - 1.0).floor().max(0.0) as usize;
                let cx1 = ((bx1 + 1.0).ceil().max(0.0) as usize).min(width);
                let cy0 = ((by0 - 1.0).floor().max(0.0) as usize).max(y0);
                let cy1 = ((by1 + 1.0).ceil().max(0.0) as usize).min(y0 + rows);
                if cx0 >= cx1 || cy0 >= cy1 || layer.opacity <= 0.0 {
                    continue;
                }
                let bw = cx1 - cx0;
                acc.clear();
                acc.resize(bw * (cy1 - cy0), 0.0);
                let clip = Clip {
                    x0: cx0,
                    x1: cx1,
                    y0: cy0,
                    y1: cy1,
                };
                for tri in layer.mesh.indices.chunks_exact(3) {
                    triangle(layer, tri, &clip, &mut acc);
                }
                for y in cy0..cy1 {
                    for x in cx0..cx1 {
                        let a = acc[(y - cy0) * bw + (x - cx0)];
                        if a <= 0.0 {
                            continue;
                        }
                        let g = grain_at(paper, x as f32 + 0.5, y as f32 + 0.5);
                        let keep = 1.0 - paper.strength * (1.0 - g);
                        let alpha = a.min(1.0) * layer.opacity * keep;
                        let i = ((y - y0) * width + x) * 3;
                        for c in 0..3 {
                            rgb[i + c] += (layer.colour[c] - rgb[i + c]) * alpha;
                        }
                    }
                }
            }
            for (o, v) in bytes.iter_mut().zip(&rgb) {
                *o = (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
            }
        });
    out
}

/// The pixel rectangle a band draws into.
struct Clip {
    x0: usize,
    x1: usize,
    y0: usize,
    y1: usize,
}

/// Adds one triangle's textured coverage into `acc` (the clip rectangle).
fn triangle(layer: &Layer, tri: &[u32], clip: &Clip, acc: &mut [f32]) {
    let v = &layer.mesh.vertices;
    let (Some(a), Some(b), Some(c)) = (
        v.get(tri[0] as usize),
        v.get(tri[1] as usize),
        v.get(tri[2] as usize),
    ) else {
        return;
    };
    let area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
    // NaN is refused too: it would otherwise fill the bounding box.
    if area.is_nan()
        || area.abs() < 1e-6
        || [a, b, c]
            .iter()
            .any(|v| !(v.x.is_finite() && v.y.is_finite()))
    {
        return;
    }
    let sign = area.signum();
    // A pixel gets at most the triangle's area and its smallest height, so
    // specks (caps of tapered ends) and slivers (strokes under a pixel
    // wide) add up to their true coverage instead of a dot per triangle.
    let longest = [(a, b), (b, c), (c, a)]
        .iter()
        .map(|(p, q)| (q.x - p.x).hypot(q.y - p.y))
        .fold(0.0, f32::max);
    let limit = (0.5 * area.abs())
        .min(area.abs() / longest.max(1e-12))
        .min(1.0);
    // Edge i is opposite vertex i: (point, direction, 1/length).
    let edges = [(b, c), (c, a), (a, b)].map(|(p, q)| {
        let (dx, dy) = (q.x - p.x, q.y - p.y);
        let inv = sign / (dx * dx + dy * dy).sqrt().max(1e-12);
        (p.x, p.y, dx, dy, inv)
    });
    let xmin = a.x.min(b.x).min(c.x) - 0.5;
    let xmax = a.x.max(b.x).max(c.x) + 0.5;
    let ymin = a.y.min(b.y).min(c.y) - 0.5;
    let ymax = a.y.max(b.y).max(c.y) + 0.5;
    let px0 = (xmin.floor().max(clip.x0 as f32) as usize).max(clip.x0);
    let px1 = ((xmax.ceil().max(0.0)) as usize).min(clip.x1);
    let py0 = (ymin.floor().max(clip.y0 as f32) as usize).max(clip.y0);
    let py1 = ((ymax.ceil().max(0.0)) as usize).min(clip.y1);
    let bw = clip.x1 - clip.x0;
    let tex = layer.texture;
    for y in py0..py1 {
        let fy = y as f32 + 0.5;
        for x in px0..px1 {
            let fx = x as f32 + 0.5;
            let mut cov = 1.0f32;
            let mut d = [0f32; 3];
            for (k, &(ex, ey, dx, dy, inv)) in edges.iter().enumerate() {
                d[k] = (dx * (fy - ey) - dy * (fx - ex)) * inv;
                cov *= (0.5 + d[k]).clamp(0.0, 1.0);
                if cov <= 0.0 {
                    break;
                }
            }
            if cov.is_nan() || cov <= 0.0 {
                continue;
            }
            if let Some(t) = tex {
                // Barycentric weights from the distances, clamped inside.
                let h = [d[0].max(0.0), d[1].max(0.0), d[2].max(0.0)];
                let lens = [edges[0].4.abs(), edges[1].4.abs(), edges[2].4.abs()];
                let w = [h[0] / lens[0], h[1] / lens[1], h[2] / lens[2]];
                let sum = (w[0] + w[1] + w[2]).max(1e-12);
                let along = (w[0] * a.along + w[1] * b.along + w[2] * c.along) / sum;
                let side = (w[0] * a.side + w[1] * b.side + w[2] * c.side) / sum;
                let u = (along / layer.repeat + layer.offset) * t.width as f32;
                let s = t.sample(u, side * (t.height as f32 - 1.0));
                cov *= 1.0 - layer.strength * (1.0 - s);
            }
            let i = (y - clip.y0) * bw + (x - clip.x0);
            acc[i] = (acc[i] + cov.min(limit)).min(1.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::tessellate::Vertex;

    fn square(x0: f32, y0: f32, x1: f32, y1: f32) -> Mesh {
        let v = |x, y| Vertex {
            x,
            y,
            along: 0.0,
            side: 0.0,
        };
        Mesh {
            vertices: vec![v(x0, y0), v(x1, y0), v(x1, y1), v(x0, y1)],
            indices: vec![0, 1, 2, 0, 2, 3],
        }
    }

    fn paint(mesh: &Mesh) -> Vec<u8> {
        let paper = Paper {
            colour: [1.0; 3],
            grain: None,
            strength: 0.0,
            tile: 64.0,
        };
        let layer = Layer {
            mesh,
            colour: [0.0; 3],
            opacity: 1.0,
            texture: None,
            strength: 0.0,
            repeat: 10.0,
            offset: 0.0,
        };
        rasterise(8, 40, &paper, &[layer])
    }

    #[test]
    fn shared_edges_leave_no_seam_and_edges_are_antialiased() {
        let img = paint(&square(2.0, 2.0, 6.0, 38.5));
        let px = |x: usize, y: usize| img[(y * 8 + x) * 3];
        for y in 2..38 {
            for x in 2..6 {
                assert_eq!(px(x, y), 0, "inside ({x}, {y})");
            }
        }
        assert_eq!(px(1, 10), 255);
        assert_eq!(px(7, 10), 255);
        assert!(
            (px(3, 38) as i32 - 128).abs() <= 2,
            "half-covered row: {}",
            px(3, 38)
        );
    }
}
