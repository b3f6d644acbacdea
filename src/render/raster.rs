//! A small software rasteriser for styled marks. Each mark's coverage is
//! its filled outline — the very path the SVG and PDF hold — anti-aliased
//! by tiny-skia, the rasteriser resvg draws SVGs with, so the preview's
//! geometry is the vector file's. The stroke texture, sampled at the
//! (distance along, side) that the mark's lyon triangles interpolate,
//! scales that coverage; the paper grain shades the page and thins the
//! strokes in its valleys. Bands of rows run in parallel; within a band
//! marks composite in drawing order, so the result is deterministic.

use super::tessellate::Mesh;
use crate::style::Texture;
use rayon::prelude::*;
use resvg::tiny_skia;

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

/// How much of the paper colour the grain's valleys take away, per unit of
/// grain strength (the SVG's and PDF's paper layer use the same).
pub const PAPER_SHADE: f32 = 0.15;

/// One mark ready to rasterise.
#[derive(Clone, Copy, Debug)]
pub struct Layer<'a> {
    /// Its filled outline in output pixels (nonzero rule).
    pub outline: &'a tiny_skia::Path,
    /// Its triangles in output pixels, carrying the texture coordinates;
    /// needed only with a texture.
    pub mesh: Option<&'a Mesh>,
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
    /// The texture's mean factor on coverage ([`texture_factor`]), used
    /// where no triangle says where in the texture a pixel lies (the
    /// outline's anti-aliased rim).
    pub mean_factor: f32,
}

/// The mean factor a stroke texture applied at `strength` puts on
/// coverage: 1 − strength · (1 − mean texel). The SVG and PDF give each
/// mark this factor in its opacity.
pub fn texture_factor(texture: Option<&Texture>, strength: f64) -> f64 {
    texture.map_or(1.0, |t| 1.0 - strength * (1.0 - t.mean()))
}

/// The grain at output pixel centre (x, y): texel centres sit on pixel
/// centres when a tile is as many pixels as the texture has texels, as
/// they do in an SVG `<image>`.
fn grain_at(paper: &Paper, x: f32, y: f32) -> f32 {
    match paper.grain {
        Some(g) => g.sample(
            x / paper.tile * g.width as f32 - 0.5,
            y / paper.tile * g.height as f32 - 0.5,
        ),
        None => 1.0,
    }
}

/// The pixel rectangle `bounds` (x0, y0, x1, y1 in output pixels) touches
/// within a `width`-wide band of rows `y0..y1`, or `None`.
fn touched(bounds: tiny_skia::Rect, width: usize, band: (usize, usize)) -> Option<Clip> {
    let x0 = (bounds.left() - 1.0).floor().max(0.0) as usize;
    let x1 = ((bounds.right() + 1.0).ceil().max(0.0) as usize).min(width);
    let y0 = ((bounds.top() - 1.0).floor().max(0.0) as usize).max(band.0);
    let y1 = ((bounds.bottom() + 1.0).ceil().max(0.0) as usize).min(band.1);
    (x0 < x1 && y0 < y1).then_some(Clip { x0, x1, y0, y1 })
}

/// Rasterises `layers` in order over `paper` into `width`×`height` RGB bytes.
pub fn rasterise(width: usize, height: usize, paper: &Paper, layers: &[Layer]) -> Vec<u8> {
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
                    let shade = 1.0 - PAPER_SHADE * paper.strength * (1.0 - g);
                    let i = (r * width + x) * 3;
                    for c in 0..3 {
                        rgb[i + c] = paper.colour[c] * shade;
                    }
                }
            }
            let mut textured: Vec<f32> = Vec::new();
            let mut plain: Vec<f32> = Vec::new();
            for layer in layers {
                let Some(clip) = touched(layer.outline.bounds(), width, (y0, y0 + rows)) else {
                    continue;
                };
                if layer.opacity <= 0.0 {
                    continue;
                }
                let (bw, bh) = (clip.x1 - clip.x0, clip.y1 - clip.y0);
                let Some(mut mask) = tiny_skia::Mask::new(bw as u32, bh as u32) else {
                    continue;
                };
                mask.fill_path(
                    layer.outline,
                    tiny_skia::FillRule::Winding,
                    true,
                    tiny_skia::Transform::from_translate(-(clip.x0 as f32), -(clip.y0 as f32)),
                );
                let texture = layer.texture.zip(layer.mesh);
                if let Some((_, mesh)) = texture {
                    textured.clear();
                    textured.resize(bw * bh, 0.0);
                    plain.clear();
                    plain.resize(bw * bh, 0.0);
                    for tri in mesh.indices.chunks_exact(3) {
                        triangle(layer, mesh, tri, &clip, &mut textured, &mut plain);
                    }
                }
                let rim = layer.mean_factor;
                for y in clip.y0..clip.y1 {
                    for x in clip.x0..clip.x1 {
                        let j = (y - clip.y0) * bw + (x - clip.x0);
                        let cov = f32::from(mask.data()[j]) / 255.0;
                        if cov <= 0.0 {
                            continue;
                        }
                        let factor = match texture {
                            Some(_) if plain[j] > 1e-3 => (textured[j] / plain[j]).min(1.0),
                            Some(_) => rim,
                            None => 1.0,
                        };
                        let g = grain_at(paper, x as f32 + 0.5, y as f32 + 0.5);
                        let keep = 1.0 - paper.strength * (1.0 - g);
                        let alpha = cov * factor * layer.opacity * keep;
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

/// Adds one triangle's coverage into `plain` and its coverage scaled by
/// the stroke texture into `textured` (both over the clip rectangle); their
/// ratio is the texture's factor at each pixel.
fn triangle(
    layer: &Layer,
    mesh: &Mesh,
    tri: &[u32],
    clip: &Clip,
    textured: &mut [f32],
    plain: &mut [f32],
) {
    let v = &mesh.vertices;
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
            let bare = cov;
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
            textured[i] += cov.min(limit);
            plain[i] += bare.min(limit);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::tessellate::Vertex;

    fn square_outline(x0: f32, y0: f32, x1: f32, y1: f32) -> tiny_skia::Path {
        tiny_skia::PathBuilder::from_rect(tiny_skia::Rect::from_ltrb(x0, y0, x1, y1).unwrap())
    }

    fn square_mesh(x0: f32, y0: f32, x1: f32, y1: f32) -> Mesh {
        let v = |x, y, side| Vertex {
            x,
            y,
            along: x,
            side,
        };
        Mesh {
            vertices: vec![
                v(x0, y0, 0.0),
                v(x1, y0, 0.0),
                v(x1, y1, 1.0),
                v(x0, y1, 1.0),
            ],
            indices: vec![0, 1, 2, 0, 2, 3],
        }
    }

    fn paint(outline: &tiny_skia::Path, mesh: Option<&Mesh>, texture: Option<&Texture>) -> Vec<u8> {
        let paper = Paper {
            colour: [1.0; 3],
            grain: None,
            strength: 0.0,
            tile: 64.0,
        };
        let layer = Layer {
            outline,
            mesh,
            colour: [0.0; 3],
            opacity: 1.0,
            texture,
            strength: 1.0,
            repeat: 10.0,
            offset: 0.0,
            mean_factor: texture_factor(texture, 1.0) as f32,
        };
        rasterise(8, 40, &paper, &[layer])
    }

    #[test]
    fn coverage_is_the_outline_antialiased() {
        let img = paint(&square_outline(2.0, 2.0, 6.0, 38.5), None, None);
        let px = |x: usize, y: usize| img[(y * 8 + x) * 3];
        for y in 2..38 {
            for x in 2..6 {
                assert_eq!(px(x, y), 0, "inside ({x}, {y})");
            }
        }
        assert_eq!(px(1, 10), 255);
        assert_eq!(px(7, 10), 255);
        assert!(
            (px(3, 38) as i32 - 128).abs() <= 3,
            "half-covered row: {}",
            px(3, 38)
        );
    }

    #[test]
    fn the_stroke_texture_scales_coverage_by_side() {
        // Top half of the texture (side 0) is empty, the bottom half full:
        // at full strength the mark's left side stays paper, its right side ink.
        let mut data = vec![0u8; 8 * 8];
        data[32..].fill(255);
        let texture = Texture {
            width: 8,
            height: 8,
            data,
        };
        let (outline, mesh) = (
            square_outline(0.0, 0.0, 8.0, 40.0),
            square_mesh(0.0, 0.0, 8.0, 40.0),
        );
        let img = paint(&outline, Some(&mesh), Some(&texture));
        let px = |x: usize, y: usize| img[(y * 8 + x) * 3];
        assert!(px(4, 5) > 200, "side 0.13: {}", px(4, 5));
        assert!(px(4, 35) < 50, "side 0.88: {}", px(4, 35));
        let flat = paint(&outline, None, None);
        assert_eq!(flat[(5 * 8 + 4) * 3], 0, "untextured, all ink");
    }
}
