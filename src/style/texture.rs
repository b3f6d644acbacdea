//! Raster textures: stroke textures mapped along a stroke (u = distance
//! along, v = side to side) and paper grain in page space. The built-in
//! ones are PNGs in `styles/textures/`, made by [`generate`] (run
//! `cargo run --release --example make_textures` to rewrite them).

use crate::{Error, Result};
use std::path::Path;
use std::sync::Arc;

/// A greyscale texture: 255 is full coverage (stroke) or a paper peak (grain).
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// Row-major texels.
    pub data: Vec<u8>,
}

/// The built-in textures, by name.
pub const BUILTIN: [&str; 5] = ["paper", "ink", "pastel", "crayon", "sumi"];

fn builtin_png(name: &str) -> Option<&'static [u8]> {
    Some(match name {
        "paper" => include_bytes!("../../styles/textures/paper.png"),
        "ink" => include_bytes!("../../styles/textures/ink.png"),
        "pastel" => include_bytes!("../../styles/textures/pastel.png"),
        "crayon" => include_bytes!("../../styles/textures/crayon.png"),
        "sumi" => include_bytes!("../../styles/textures/sumi.png"),
        _ => return None,
    })
}

impl Texture {
    /// Decodes a greyscale (or any) PNG.
    pub fn from_png(bytes: &[u8]) -> std::result::Result<Texture, String> {
        let mut reader =
            image::ImageReader::with_format(std::io::Cursor::new(bytes), image::ImageFormat::Png);
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(4096);
        limits.max_image_height = Some(4096);
        limits.max_alloc = Some(64 << 20);
        reader.limits(limits);
        let img = reader.decode().map_err(|e| e.to_string())?.to_luma8();
        Ok(Texture {
            width: img.width(),
            height: img.height(),
            data: img.into_raw(),
        })
    }

    /// The mean texel, 0..1.
    pub fn mean(&self) -> f64 {
        let sum: u64 = self.data.iter().map(|&v| u64::from(v)).sum();
        sum as f64 / (255.0 * self.data.len().max(1) as f64)
    }

    /// Bilinear sample at texel coordinates, wrapping in both directions.
    #[inline]
    pub fn sample(&self, x: f32, y: f32) -> f32 {
        let (w, h) = (self.width as i64, self.height as i64);
        let (fx, fy) = (x.floor(), y.floor());
        let (ax, ay) = (x - fx, y - fy);
        let x0 = (fx as i64).rem_euclid(w) as usize;
        let y0 = (fy as i64).rem_euclid(h) as usize;
        let x1 = (x0 + 1) % w as usize;
        let y1 = (y0 + 1) % h as usize;
        let w = w as usize;
        let t = |x: usize, y: usize| f32::from(self.data[y * w + x]);
        let top = t(x0, y0) + (t(x1, y0) - t(x0, y0)) * ax;
        let bottom = t(x0, y1) + (t(x1, y1) - t(x0, y1)) * ax;
        (top + (bottom - top) * ay) * (1.0 / 255.0)
    }
}

/// Loads a texture by built-in name, or as a PNG path relative to `base`
/// (the style file's folder). `none` gives no texture.
pub fn load(name: &str, base: Option<&Path>) -> Result<Option<Arc<Texture>>> {
    if name == "none" || name.is_empty() {
        return Ok(None);
    }
    if let Some(bytes) = builtin_png(name) {
        return Texture::from_png(bytes)
            .map(|t| Some(Arc::new(t)))
            .map_err(|e| Error::BadParameter(format!("texture {name}: {e}")));
    }
    let Some(base) = base else {
        return Err(Error::BadParameter(format!(
            "unknown texture `{name}` (built in: {})",
            BUILTIN.join(", ")
        )));
    };
    let path = base.join(name);
    let bytes = std::fs::read(&path).map_err(|e| Error::bad_input(&path, e))?;
    Texture::from_png(&bytes)
        .map(|t| Some(Arc::new(t)))
        .map_err(|e| Error::bad_input(&path, e))
}

/// A hash of integer lattice coordinates to 0..1 (deterministic everywhere).
fn hash(x: i64, y: i64, seed: u64) -> f32 {
    let mut h = (x as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (y as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
        ^ seed.wrapping_mul(0x1656_67B1_9E37_79F9);
    h ^= h >> 33;
    h = h.wrapping_mul(0xFF51_AFD7_ED55_8CCD);
    h ^= h >> 33;
    (h >> 40) as f32 / (1u64 << 24) as f32
}

/// Smooth value noise with periods `px`×`py` lattice cells (tiles seamlessly).
fn value_noise(x: f32, y: f32, px: i64, py: i64, seed: u64) -> f32 {
    let (fx, fy) = (x.floor(), y.floor());
    let (ax, ay) = (x - fx, y - fy);
    let s = |t: f32| t * t * (3.0 - 2.0 * t);
    let (sx, sy) = (s(ax), s(ay));
    let (ix, iy) = (fx as i64, fy as i64);
    let h = |i: i64, j: i64| hash(i.rem_euclid(px), j.rem_euclid(py), seed);
    let top = h(ix, iy) + (h(ix + 1, iy) - h(ix, iy)) * sx;
    let bottom = h(ix, iy + 1) + (h(ix + 1, iy + 1) - h(ix, iy + 1)) * sx;
    top + (bottom - top) * sy
}

/// Fractal noise over `octaves`, cells of `cells`×`cells_y` at the lowest one.
fn fbm(x: f32, y: f32, cells: (i64, i64), octaves: u32, seed: u64) -> f32 {
    let (mut sum, mut amp, mut norm, mut f) = (0.0, 1.0, 0.0, 1i64);
    for o in 0..octaves {
        let (px, py) = (cells.0 * f, cells.1 * f);
        sum += amp * value_noise(x * px as f32, y * py as f32, px, py, seed + u64::from(o));
        norm += amp;
        amp *= 0.5;
        f *= 2;
    }
    sum / norm
}

/// Generates a built-in texture procedurally. Stroke textures are 256×64
/// (along × across), paper grain is 256×256; all tile along u.
pub fn generate(name: &str) -> Option<Texture> {
    let (w, h) = if name == "paper" {
        (256, 256)
    } else {
        (256, 64)
    };
    let mut data = Vec::with_capacity((w * h) as usize);
    for j in 0..h {
        for i in 0..w {
            let u = (i as f32 + 0.5) / w as f32;
            let v = (j as f32 + 0.5) / h as f32;
            // Distance from the stroke's middle, 0 at the centre, 1 at the edge.
            let edge = (2.0 * v - 1.0).abs();
            let value = match name {
                "paper" => {
                    let fibres = fbm(u, v, (8, 32), 4, 11);
                    let tooth = fbm(u, v, (32, 32), 3, 12);
                    0.25 + 0.75 * (0.45 * fibres + 0.55 * tooth)
                }
                "ink" => {
                    let dry = fbm(u, v, (8, 16), 3, 21);
                    let rim = (1.0 - smooth(0.8, 1.0, edge) * (0.5 + dry)).clamp(0.0, 1.0);
                    0.85 + 0.15 * rim
                }
                "pastel" => {
                    let streaks = fbm(u, v, (2, 24), 4, 31);
                    let chalk = fbm(u, v, (32, 8), 2, 32);
                    let body = (1.3 * streaks + 0.4 * chalk - 0.25).clamp(0.0, 1.0);
                    body * (1.0 - smooth(0.6, 1.0, edge + 0.3 * (chalk - 0.5)))
                }
                "crayon" => {
                    let wax = fbm(u, v, (16, 8), 3, 41);
                    let skips = smooth(0.35, 0.6, fbm(u, v, (4, 4), 3, 42));
                    let body = (wax * 1.4 - 0.1).clamp(0.0, 1.0) * (0.35 + 0.65 * skips);
                    body * (1.0 - smooth(0.75, 1.0, edge))
                }
                "sumi" => {
                    let bristles = fbm(u, v, (1, 20), 4, 51);
                    let dry = smooth(0.55, 0.95, u) * smooth(0.4, 0.7, bristles);
                    (1.0 - dry) * (1.0 - smooth(0.85, 1.0, edge))
                }
                _ => return None,
            };
            data.push((value.clamp(0.0, 1.0) * 255.0).round() as u8);
        }
    }
    Some(Texture {
        width: w,
        height: h,
        data,
    })
}

fn smooth(lo: f32, hi: f32, x: f32) -> f32 {
    let t = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Encodes a texture as a greyscale PNG.
pub fn to_png(t: &Texture) -> Vec<u8> {
    let mut out = Vec::new();
    if let Some(img) = image::GrayImage::from_raw(t.width, t.height, t.data.clone()) {
        let _ = img.write_to(&mut std::io::Cursor::new(&mut out), image::ImageFormat::Png);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn committed_textures_are_the_generated_ones() {
        for name in BUILTIN {
            let committed = load(name, None).unwrap().unwrap();
            let made = generate(name).unwrap();
            assert_eq!(*committed, made, "{name}: rerun the make_textures example");
        }
    }

    #[test]
    fn sampling_wraps_and_interpolates() {
        let t = Texture {
            width: 2,
            height: 1,
            data: vec![0, 255],
        };
        assert_eq!(t.sample(0.0, 0.0), 0.0);
        assert_eq!(t.sample(1.0, 0.0), 1.0);
        assert!((t.sample(0.5, 0.0) - 0.5).abs() < 1e-6);
        assert_eq!(t.sample(2.0, 5.0), 0.0);
        assert!(load("nonesuch", None).is_err());
    }
}
