//! The luminance and CIELAB planes of 8-bit RGB(A) images from lookup
//! tables: a sample has 256 values, so its [0, 1] value and its sRGB
//! linearisation are looked up, not computed per pixel. The tables are
//! made with the very conversions of the general path
//! ([`super::load::luminance`], [`super::colour::lab_planes`]), so the
//! planes are the same, bit for bit (a test checks it).

use super::colour::{lab_of_linear, srgb_linear};
use super::simd;
use image::{DynamicImage, Rgba, RgbaImage};
use rayon::prelude::*;
use std::sync::OnceLock;

/// What the general path makes of each 8-bit sample: its value in [0, 1]
/// (as `to_rgba32f` gives it) and that value linearised.
struct Tables {
    unit: [f32; 256],
    linear: [f32; 256],
}

fn tables() -> &'static Tables {
    static TABLES: OnceLock<Tables> = OnceLock::new();
    TABLES.get_or_init(|| {
        let ramp = RgbaImage::from_fn(256, 1, |x, _| Rgba([x as u8; 4]));
        let float = DynamicImage::ImageRgba8(ramp).to_rgba32f();
        let unit: [f32; 256] = std::array::from_fn(|v| float.as_raw()[4 * v]);
        Tables {
            unit,
            linear: unit.map(srgb_linear),
        }
    })
}

/// A luminance plane, and CIELAB planes where they were asked for.
pub type LuminanceAndLab = (Vec<f32>, Option<[Vec<f32>; 3]>);

/// Luminance and (where `colour`) CIELAB planes of an 8-bit RGB or RGBA
/// image; `None` for any other pixel format (the caller converts those).
pub fn planes(image: &DynamicImage, colour: bool) -> Option<LuminanceAndLab> {
    let (raw, channels): (&[u8], usize) = match image {
        DynamicImage::ImageRgb8(i) => (i.as_raw(), 3),
        DynamicImage::ImageRgba8(i) => (i.as_raw(), 4),
        _ => return None,
    };
    let t = tables();
    let n = raw.len() / channels;
    let mut luminance = vec![0.0f32; n];
    let mut lab = colour.then(|| [vec![0.0f32; n], vec![0.0f32; n], vec![0.0f32; n]]);
    // Luminance and (where `with_lab`) the linear colour of one pixel.
    let pixel = |p: &[u8], with_lab: bool| {
        let [r, g, b] = [p[0], p[1], p[2]].map(|v| t.unit[usize::from(v)]);
        let a = if channels == 4 {
            t.unit[usize::from(p[3])]
        } else {
            1.0
        };
        // As in super::load::luminance.
        let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
        let lum = (y * a + (1.0 - a)).clamp(0.0, 1.0);
        // As in super::colour::lab_planes: over white, then linearised; an
        // opaque sample is its own value over white.
        let linear = if !with_lab {
            [0.0; 3]
        } else if a == 1.0 {
            [p[0], p[1], p[2]].map(|v| t.linear[usize::from(v)])
        } else {
            [r, g, b].map(|c| srgb_linear((c * a + (1.0 - a)).clamp(0.0, 1.0)))
        };
        (lum, linear)
    };
    // Row by row, each row a plain loop compiled for the processor's vector
    // unit (simd::run), so that the conversions and cube roots vectorise.
    let isa = simd::active();
    let row = (image.width() as usize).max(1);
    let rows = raw.par_chunks(row * channels);
    match &mut lab {
        None => luminance.par_chunks_mut(row).zip(rows).for_each(|(l, p)| {
            for (l, p) in l.iter_mut().zip(p.chunks_exact(channels)) {
                *l = pixel(p, false).0;
            }
        }),
        Some([pl, pa, pb]) => luminance
            .par_chunks_mut(row)
            .zip(pl.par_chunks_mut(row))
            .zip(pa.par_chunks_mut(row))
            .zip(pb.par_chunks_mut(row))
            .zip(rows)
            .for_each(|((((l, ll), la), lb), p)| {
                simd::run(
                    isa,
                    #[inline(always)]
                    || {
                        let pixels = p.chunks_exact(channels);
                        let planes = l.iter_mut().zip(ll).zip(la).zip(lb);
                        for ((((l, ll), la), lb), p) in planes.zip(pixels) {
                            let (lum, linear) = pixel(p, true);
                            *l = lum;
                            [*ll, *la, *lb] = lab_of_linear(linear);
                        }
                    },
                );
            }),
    }
    Some((luminance, lab))
}

#[cfg(test)]
mod tests {
    use super::super::colour::lab_planes;
    use super::super::load::luminance;
    use super::*;
    use image::{Rgb, RgbImage};

    #[test]
    fn the_tables_give_the_planes_of_the_general_path_bit_for_bit() {
        // Every sample value, on opaque and translucent pixels.
        let rgb = RgbImage::from_fn(64, 12, |x, y| {
            let v = (x + 64 * (y % 4)) as u8;
            Rgb([v, v.wrapping_mul(7), 255 - v])
        });
        let rgba = RgbaImage::from_fn(64, 12, |x, y| {
            let v = (x + 64 * (y % 4)) as u8;
            Rgba([255 - v, v, v.wrapping_mul(3), if y < 6 { 255 } else { v }])
        });
        for image in [DynamicImage::ImageRgb8(rgb), DynamicImage::ImageRgba8(rgba)] {
            let (lum, lab) = planes(&image, true).expect("an 8-bit image");
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&lum), bits(&luminance(&image)));
            let want = lab_planes(&image);
            for (got, want) in lab.expect("colour planes").iter().zip(&want) {
                assert_eq!(bits(got), bits(want));
            }
        }
        assert!(planes(&DynamicImage::new_luma8(4, 4), true).is_none());
    }
}
