//! PNG output: the SVG rendered with resvg on a white page.

use crate::{Drawing, Error, Result};
use image::{ImageFormat, RgbaImage};
use resvg::tiny_skia;
use std::io::Cursor;

/// Renders `drawing` at `scale` pixels per canvas unit and encodes it as PNG.
pub fn render(drawing: &Drawing, scale: f32) -> Result<Vec<u8>> {
    let pixmap = rasterise(&super::svg::to_string(drawing), scale)?;
    let img = RgbaImage::from_raw(pixmap.width(), pixmap.height(), pixmap.data().to_vec())
        .ok_or_else(|| Error::BadParameter("render buffer has the wrong size".into()))?;
    let mut out = Vec::new();
    img.write_to(&mut Cursor::new(&mut out), ImageFormat::Png)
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
