//! PNG output: marks tessellated with lyon and rasterised with the style's
//! stroke texture over its paper grain ([`super::raster`]); and, for
//! comparisons, any SVG rendered with resvg.

use super::plot::Plan;
use super::raster::{rasterise as paint, Layer, Paper};
use super::tessellate::{tessellate, Mesh};
use crate::style::{Mark, Style};
use crate::{Drawing, Error, Result};
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ImageEncoder, RgbaImage};
use rayon::prelude::*;
use resvg::tiny_skia;
use std::io::Cursor;

/// Largest PNG side in pixels.
pub const MAX_SIDE: f64 = 32768.0;

/// Renders `drawing` in the default style at `scale` output pixels per
/// canvas pixel and encodes it as PNG.
pub fn render(drawing: &Drawing, scale: f32) -> Result<Vec<u8>> {
    let style = Style::default();
    let marks = crate::style::resolve(drawing, &style, 96.0 / 25.4);
    render_marks(drawing, &style, &marks, None, f64::from(scale))
}

fn linear(c: [u8; 3]) -> [f32; 3] {
    c.map(|v| f32::from(v) / 255.0)
}

/// Renders resolved `marks` (or the pen paths of `plan`) at `scale` and
/// encodes the RGB image as PNG.
pub fn render_marks(
    drawing: &Drawing,
    style: &Style,
    marks: &[Vec<Mark>],
    plan: Option<&Plan>,
    scale: f64,
) -> Result<Vec<u8>> {
    let (w, h) = (
        (f64::from(drawing.width) * scale).round(),
        (f64::from(drawing.height) * scale).round(),
    );
    if !(scale > 0.0 && w >= 1.0 && h >= 1.0 && w <= MAX_SIDE && h <= MAX_SIDE) {
        return Err(Error::BadParameter(format!(
            "a PNG of {w}×{h} px is out of range (scale {scale}; at most {MAX_SIDE} px a side)"
        )));
    }
    let (w, h) = (w as usize, h as usize);
    // In the SVG's order: the visible marks (in plotter mode the pen
    // paths), then the hidden ones (in the style's hidden look: dashed,
    // thinner, lighter), which the SVG's `hidden` layer shows over them.
    let with_visibility = |visible: bool| {
        marks
            .iter()
            .flatten()
            .filter(move |m| drawing.strokes[m.stroke].visible == visible)
            .cloned()
    };
    let mut drawn: Vec<Mark> = match plan {
        Some(plan) => {
            let template = marks.iter().flatten().next();
            plan.pens
                .iter()
                .flat_map(|pen| pen.paths.iter().map(move |p| (pen, p)))
                .filter_map(|(pen, p)| template.map(|t| Plan::preview_mark(pen, p, t)))
                .collect()
        }
        None => with_visibility(true).collect(),
    };
    drawn.extend(with_visibility(false));
    let spec = &style.spec.texture;
    let textured = plan.is_none();
    let texture = style
        .stroke_texture
        .as_deref()
        .filter(|_| textured && spec.stroke_strength > 0.0);
    let outlines: Vec<Option<tiny_skia::Path>> = drawn
        .par_iter()
        .map(|m| skia_path(&super::svg::mark_outline(m), scale))
        .collect();
    // Triangles only carry the texture coordinates: without a texture no
    // mark needs them.
    let meshes: Vec<Option<Mesh>> = drawn
        .par_iter()
        .map(|m| texture.map(|_| tessellate(m, scale)))
        .collect();
    let mean_factor = super::raster::texture_factor(texture, spec.stroke_strength) as f32;
    let layers: Vec<Layer> = drawn
        .iter()
        .zip(&outlines)
        .zip(&meshes)
        .filter_map(|((m, outline), mesh)| {
            Some(Layer {
                outline: outline.as_ref()?,
                mesh: mesh.as_ref(),
                colour: linear(m.colour),
                opacity: m.opacity as f32,
                texture,
                strength: spec.stroke_strength as f32,
                repeat: (spec.stroke_repeat * m.width).max(1.0) as f32,
                offset: ((m.stroke as u64).wrapping_mul(0x9E37_79B9) % 1000) as f32 / 1000.0
                    + m.pass as f32 * 0.37,
                mean_factor,
            })
        })
        .collect();
    let paper = Paper {
        colour: linear(style.paper),
        grain: style.grain.as_deref().filter(|_| textured),
        strength: if textured {
            spec.grain_strength as f32
        } else {
            0.0
        },
        tile: (spec.grain_scale * scale) as f32,
    };
    let rgb = paint(w, h, &paper, &layers);
    encode_rgb(&rgb, w as u32, h as u32)
}

/// `path` (canvas pixels) as a tiny-skia path in output pixels at `scale`;
/// `None` when it is empty or not finite.
fn skia_path(path: &kurbo::BezPath, scale: f64) -> Option<tiny_skia::Path> {
    use kurbo::PathEl;
    let mut b =
        tiny_skia::PathBuilder::with_capacity(path.elements().len(), 3 * path.elements().len());
    let p = |q: kurbo::Point| ((q.x * scale) as f32, (q.y * scale) as f32);
    for el in path.elements() {
        match *el {
            PathEl::MoveTo(a) => {
                let (x, y) = p(a);
                b.move_to(x, y);
            }
            PathEl::LineTo(a) => {
                let (x, y) = p(a);
                b.line_to(x, y);
            }
            PathEl::QuadTo(a, c) => {
                let ((x1, y1), (x, y)) = (p(a), p(c));
                b.quad_to(x1, y1, x, y);
            }
            PathEl::CurveTo(a, c, d) => {
                let ((x1, y1), (x2, y2), (x, y)) = (p(a), p(c), p(d));
                b.cubic_to(x1, y1, x2, y2, x, y);
            }
            PathEl::ClosePath => b.close(),
        }
    }
    b.finish()
}

/// Encodes greyscale bytes as PNG (best compression: textures embedded in
/// an SVG are small and written once).
pub fn encode_grey(grey: &[u8], width: u32, height: u32) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    PngEncoder::new_with_quality(&mut out, CompressionType::Best, FilterType::Adaptive)
        .write_image(grey, width, height, image::ExtendedColorType::L8)
        .map_err(|e| Error::BadParameter(format!("cannot encode PNG: {e}")))?;
    Ok(out)
}

/// Encodes RGB bytes as PNG (fast compression, adaptive filters).
pub fn encode_rgb(rgb: &[u8], width: u32, height: u32) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    PngEncoder::new_with_quality(&mut out, CompressionType::Fast, FilterType::Adaptive)
        .write_image(rgb, width, height, image::ExtendedColorType::Rgb8)
        .map_err(|e| Error::BadParameter(format!("cannot encode PNG: {e}")))?;
    Ok(out)
}

/// Renders SVG text with resvg on white and encodes it as PNG (for
/// comparisons with other renderers).
pub fn render_svg(svg: &str, scale: f32) -> Result<Vec<u8>> {
    let pixmap = rasterise(svg, scale)?;
    let img = RgbaImage::from_raw(pixmap.width(), pixmap.height(), pixmap.data().to_vec())
        .ok_or_else(|| Error::BadParameter("render buffer has the wrong size".into()))?;
    let mut out = Vec::new();
    img.write_to(&mut Cursor::new(&mut out), image::ImageFormat::Png)
        .map_err(|e| Error::BadParameter(format!("cannot encode PNG: {e}")))?;
    Ok(out)
}

/// Rasterises SVG text on an opaque white background.
pub fn rasterise(svg: &str, scale: f32) -> Result<tiny_skia::Pixmap> {
    let tree = usvg::Tree::from_str(svg, &usvg::Options::default())
        .map_err(|e| Error::BadParameter(format!("cannot parse SVG: {e}")))?;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .ok_or_else(|| Error::BadParameter("cannot render an empty canvas".into()))?;
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| Error::BadParameter("render size is out of range".into()))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    Ok(pixmap)
}
