//! Reading an input image safely: format sniffing, size limits, and the
//! bytes to embed in the SVG `source` layer.

use crate::{Error, Result, SourceImage};
use image::{DynamicImage, ImageFormat, ImageReader};
use std::io::Cursor;
use std::path::Path;

/// Limits on untrusted images, checked before any pixel is decoded; the
/// defaults are [`super::options::ImageOptions`]'s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageLimits {
    /// Largest width or height in pixels (default 16384).
    pub max_side: u32,
    /// Largest pixel count (default 100 megapixels).
    pub max_pixels: u64,
}

/// A decoded input image and the bytes to embed for it.
pub struct LoadedImage {
    /// The decoded pixels.
    pub image: DynamicImage,
    /// What the SVG `source` layer embeds: the original PNG/JPEG bytes, or a
    /// PNG re-encoding of other formats.
    pub source: SourceImage,
}

/// Reads and decodes `path`, refusing anything over `limits`. Every failure is
/// an [`Error::BadInput`] naming the file and the cause.
pub fn load_image(path: &Path, limits: &ImageLimits) -> Result<LoadedImage> {
    let bytes = std::fs::read(path).map_err(|e| Error::unreadable(path, &e))?;
    decode_image(path, bytes, limits)
}

/// Decodes an encoded image already in memory; `path` names it in errors.
pub fn decode_image(path: &Path, bytes: Vec<u8>, limits: &ImageLimits) -> Result<LoadedImage> {
    if bytes.is_empty() {
        return Err(Error::bad_input(path, "empty file"));
    }
    let bad = |cause: String| Error::bad_input(path, cause);
    let format = image::guess_format(&bytes)
        .map_err(|_| bad("not an image (unrecognised format)".into()))?;
    // The header is read with no size limit (it allocates nothing), so that
    // an oversized image is refused below with its real size.
    let mut header_limits = image::Limits::default();
    header_limits.max_image_width = None;
    header_limits.max_image_height = None;
    let mut reader = ImageReader::with_format(Cursor::new(&bytes), format);
    reader.limits(header_limits);
    let mut decode_limits = image::Limits::default();
    decode_limits.max_image_width = Some(limits.max_side);
    decode_limits.max_image_height = Some(limits.max_side);
    // Enough for the pixel budget at 16 bits × 4 channels, and no more.
    decode_limits.max_alloc = Some(limits.max_pixels.saturating_mul(8).max(1 << 20));
    let (w, h) = reader
        .into_dimensions()
        .map_err(|e| bad(format!("cannot read {format:?} header: {e}")))?;
    check_size(path, w, h, limits)?;
    let mut reader = ImageReader::with_format(Cursor::new(&bytes), format);
    reader.limits(decode_limits);
    let image = reader
        .decode()
        .map_err(|e| bad(format!("cannot decode {format:?}: {e}")))?;
    let source = match format {
        ImageFormat::Png => SourceImage::Encoded {
            mime: "image/png",
            bytes,
        },
        ImageFormat::Jpeg if !is_cmyk_jpeg(&bytes) => SourceImage::Encoded {
            mime: "image/jpeg",
            bytes,
        },
        _ => SourceImage::Encoded {
            mime: "image/png",
            bytes: encode_png(&image)?,
        },
    };
    Ok(LoadedImage { image, source })
}

fn check_size(path: &Path, w: u32, h: u32, limits: &ImageLimits) -> Result<()> {
    if w == 0 || h == 0 {
        return Err(Error::bad_input(
            path,
            format!("image has no pixels ({w}x{h})"),
        ));
    }
    if w > limits.max_side || h > limits.max_side {
        return Err(Error::bad_input(
            path,
            format!(
                "image is {w}x{h}, over the limit of {} px a side",
                limits.max_side
            ),
        ));
    }
    if u64::from(w) * u64::from(h) > limits.max_pixels {
        return Err(Error::bad_input(
            path,
            format!(
                "image is {w}x{h} = {} pixels, over the limit of {} (see --max-pixels)",
                u64::from(w) * u64::from(h),
                limits.max_pixels
            ),
        ));
    }
    Ok(())
}

/// PNG bytes of `image` (8 bits a channel), for embedding.
pub fn encode_png(image: &DynamicImage) -> Result<Vec<u8>> {
    let rgba = DynamicImage::ImageRgba8(image.to_rgba8());
    let mut out = Vec::new();
    rgba.write_to(&mut Cursor::new(&mut out), ImageFormat::Png)
        .map_err(|e| Error::BadParameter(format!("cannot encode PNG: {e}")))?;
    Ok(out)
}

/// True for a JPEG whose frame has four components (CMYK or YCCK), which
/// browsers and resvg do not all show; those are embedded re-encoded.
fn is_cmyk_jpeg(bytes: &[u8]) -> bool {
    let mut i = 2;
    while i + 9 < bytes.len() {
        if bytes[i] != 0xFF {
            return false;
        }
        let marker = bytes[i + 1];
        let len = usize::from(bytes[i + 2]) << 8 | usize::from(bytes[i + 3]);
        if (0xC0..=0xCF).contains(&marker) && ![0xC4, 0xC8, 0xCC].contains(&marker) {
            return bytes[i + 9] == 4;
        }
        i += 2 + len;
    }
    false
}

/// Luminance in [0, 1] of every pixel, row-major: Rec. 709 weights on the
/// encoded values, with any alpha composited over white.
pub fn luminance(image: &DynamicImage) -> Vec<f32> {
    let rgba = image.to_rgba32f();
    rgba.pixels()
        .map(|p| {
            let [r, g, b, a] = p.0;
            let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
            (y * a + (1.0 - a)).clamp(0.0, 1.0)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{Rgba, RgbaImage};

    fn png_bytes(img: DynamicImage) -> Vec<u8> {
        let mut out = Vec::new();
        img.write_to(&mut Cursor::new(&mut out), ImageFormat::Png)
            .unwrap();
        out
    }

    #[test]
    fn transparent_pixels_become_white() {
        let img = RgbaImage::from_fn(2, 1, |x, _| {
            if x == 0 {
                Rgba([0, 0, 0, 0])
            } else {
                Rgba([0, 0, 0, 255])
            }
        });
        let lum = luminance(&DynamicImage::ImageRgba8(img));
        assert!((lum[0] - 1.0).abs() < 1e-6);
        assert!(lum[1].abs() < 1e-6);
    }

    #[test]
    fn oversized_images_are_refused_before_decoding() {
        let img = DynamicImage::new_luma8(300, 200);
        let limits = ImageLimits {
            max_side: 16384,
            max_pixels: 50_000,
        };
        let err = decode_image(Path::new("big.png"), png_bytes(img), &limits)
            .err()
            .unwrap();
        let text = err.to_string();
        assert!(text.starts_with("big.png: "), "{text}");
        assert!(text.contains("60000 pixels"), "{text}");
    }

    #[test]
    fn empty_and_garbage_files_are_bad_input() {
        let limits = ImageLimits::default();
        let empty = decode_image(Path::new("e.png"), vec![], &limits)
            .err()
            .unwrap();
        assert!(empty.is_bad_input() && empty.to_string().contains("empty"));
        let junk = decode_image(Path::new("j.png"), b"hello world".to_vec(), &limits)
            .err()
            .unwrap();
        assert!(junk.to_string().contains("not an image"));
        let mut truncated = png_bytes(DynamicImage::new_rgb8(64, 64));
        truncated.truncate(truncated.len() / 2);
        let cut = decode_image(Path::new("t.png"), truncated, &limits)
            .err()
            .unwrap();
        assert!(cut.is_bad_input(), "{cut}");
    }

    #[test]
    fn png_sources_are_embedded_as_they_are() {
        let bytes = png_bytes(DynamicImage::new_luma16(4, 4));
        let loaded =
            decode_image(Path::new("a.png"), bytes.clone(), &ImageLimits::default()).unwrap();
        match loaded.source {
            SourceImage::Encoded { mime, bytes: b } => {
                assert_eq!(mime, "image/png");
                assert_eq!(b, bytes);
            }
            other => panic!("not embedded: {other:?}"),
        }
    }
}
