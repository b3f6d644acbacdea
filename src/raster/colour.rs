//! A colour gradient: the multi-channel structure tensor of the image in
//! CIELAB, so that boundaries between regions of like brightness but unlike
//! colour (an orange tiger on green grass) have a gradient too.
//!
//! The image paper works on luminance alone (§4.1). Here every channel c of
//! (L*, a*, b*) (each divided by 100, so L* spans [0, 1] like luminance) gets
//! a Sobel gradient ∇c; the tensor S = Σ_c ∇c ∇cᵀ has a largest eigenvalue
//! λ₁ and eigenvector v. The gradient is √λ₁ · v: on a grey image it is the
//! luminance gradient (in L*), and across a colour edge it is as strong as
//! the colour difference. v is defined only up to sign; it is oriented to
//! point up the channel that changes most along it, so that neighbouring
//! pixels of one edge agree, as eq. (2) needs.

use super::eight_bit;
use super::gradient::{from_rows, norm, plane_rows, sobel, sobel_row, Gradient};
use super::load::luminance;
use image::DynamicImage;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// What the gradient is taken of.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GradientKind {
    /// The CIELAB structure tensor (see the module).
    #[default]
    Colour,
    /// Rec. 709 luminance, as in the paper (§4.1).
    Luminance,
}

impl std::str::FromStr for GradientKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "colour" | "color" => Ok(GradientKind::Colour),
            "luminance" => Ok(GradientKind::Luminance),
            _ => Err(format!("unknown gradient {s:?} (colour, luminance)")),
        }
    }
}

impl GradientKind {
    /// The option value naming this kind.
    pub fn name(self) -> &'static str {
        match self {
            GradientKind::Colour => "colour",
            GradientKind::Luminance => "luminance",
        }
    }
}

/// The image planes the pipeline starts from: luminance always (guidance
/// and debugging use it), CIELAB where the gradient can be a colour one.
#[derive(Clone, Debug)]
pub struct Planes {
    /// Luminance in [0, 1].
    pub luminance: Vec<f32>,
    /// L*, a*, b* divided by 100.
    pub lab: Option<[Vec<f32>; 3]>,
    /// Which gradient to take: colour needs `lab`.
    pub gradient: GradientKind,
}

impl Planes {
    /// The planes of `image` that `kind` needs.
    pub fn of(image: &DynamicImage, kind: GradientKind) -> Planes {
        let colour = kind == GradientKind::Colour;
        if let Some((luminance, lab)) = eight_bit::planes(image, colour) {
            return Planes {
                luminance,
                lab,
                gradient: kind,
            };
        }
        Planes {
            luminance: luminance(image),
            lab: colour.then(|| lab_planes(image)),
            gradient: kind,
        }
    }

    /// The CIELAB planes if the gradient is a colour one.
    pub fn colour(&self) -> Option<&[Vec<f32>; 3]> {
        self.lab
            .as_ref()
            .filter(|_| self.gradient == GradientKind::Colour)
    }

    /// The gradient of these planes on the CPU: the colour gradient where
    /// [`Planes::colour`] gives planes, else the luminance's Sobel gradient.
    pub fn gradient(&self, width: usize, height: usize) -> Gradient {
        match self.colour() {
            Some(lab) => colour_gradient(lab, width, height),
            None => sobel(&self.luminance, width, height),
        }
    }
}

impl From<Vec<f32>> for Planes {
    fn from(luminance: Vec<f32>) -> Planes {
        Planes {
            luminance,
            lab: None,
            gradient: GradientKind::Luminance,
        }
    }
}

/// CIELAB planes of an image, each channel divided by 100, alpha composited
/// over white; `[L*, a*, b*]` per pixel, row-major.
pub fn lab_planes(image: &DynamicImage) -> [Vec<f32>; 3] {
    let rgba = image.to_rgba32f();
    let lab: Vec<[f32; 3]> = rgba
        .as_raw()
        .par_chunks(4)
        .map(|p| {
            let a = p[3];
            let over_white = |c: f32| (c * a + (1.0 - a)).clamp(0.0, 1.0);
            srgb_to_lab([over_white(p[0]), over_white(p[1]), over_white(p[2])])
        })
        .collect();
    let plane = |k: usize| lab.iter().map(|v| v[k]).collect::<Vec<f32>>();
    [plane(0), plane(1), plane(2)]
}

/// An sRGB colour (encoded, in [0, 1]) in CIELAB (D65 white), divided by 100.
pub fn srgb_to_lab(rgb: [f32; 3]) -> [f32; 3] {
    lab_of_linear(rgb.map(srgb_linear))
}

/// An encoded sRGB value in [0, 1], linearised.
pub fn srgb_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// ∛t for a positive, finite `t`: a first guess from t's bits (its
/// exponent divided by three, within 3.3 %), then two steps of Halley's
/// iteration in f64, rounded once to f32. On CIELAB's range of t, (216/24389,
/// 1.01], this is the correctly rounded cube root, bit for bit what glibc's
/// `cbrtf` gives there (checked on all 57.7 million f32 values of the range;
/// a test below checks a sample). It is the same on every platform, has no
/// library call or branch, and so vectorises: the CIELAB planes take half
/// the time of `f32::cbrt` (BENCHMARKS.md, "CPU speed").
#[inline(always)]
pub fn cube_root(t: f32) -> f32 {
    let x = f64::from(t);
    let mut y = f64::from(f32::from_bits(t.to_bits() / 3 + 0x2A51_2CE3));
    for _ in 0..2 {
        let y3 = y * y * y;
        y *= (y3 + 2.0 * x) / (2.0 * y3 + x);
    }
    y as f32
}

/// A linear sRGB colour in CIELAB (D65 white), divided by 100.
#[inline(always)]
pub fn lab_of_linear([r, g, b]: [f32; 3]) -> [f32; 3] {
    // sRGB primaries to XYZ, relative to the D65 white.
    let x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
    let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    let z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
    let f = |t: f32| {
        const E: f32 = 216.0 / 24389.0;
        const K: f32 = 24389.0 / 27.0;
        if t > E {
            cube_root(t)
        } else {
            (K * t + 16.0) / 116.0
        }
    };
    let (fx, fy, fz) = (f(x), f(y), f(z));
    [
        (116.0 * fy - 16.0) / 100.0,
        5.0 * (fx - fy),
        2.0 * (fy - fz),
    ]
}

/// The colour gradient of three planes (see the module), magnitudes
/// normalised by their maximum like [`super::gradient::sobel`].
pub fn colour_gradient(planes: &[Vec<f32>; 3], width: usize, height: usize) -> Gradient {
    for p in planes {
        assert_eq!(p.len(), width * height);
    }
    // Each row: the three channels' Sobel rows, then their tensor gradient.
    from_rows(
        width,
        height,
        || [(); 3].map(|_| vec![[0.0f32; 2]; width]),
        #[inline(always)]
        |y, channels, raw| {
            for (plane, out) in planes.iter().zip(channels.iter_mut()) {
                sobel_row(plane_rows(plane, width, height, y), out);
            }
            for (x, r) in raw.iter_mut().enumerate() {
                *r = tensor_gradient(&[channels[0][x], channels[1][x], channels[2][x]]);
            }
        },
    )
}

/// √λ₁ · v of the structure tensor of the channel gradients `g`, with v
/// pointing up the channel that changes most along it.
#[inline(always)]
pub fn tensor_gradient(g: &[[f32; 2]; 3]) -> [f32; 2] {
    let (mut sxx, mut sxy, mut syy) = (0.0f32, 0.0f32, 0.0f32);
    for c in g {
        sxx += c[0] * c[0];
        sxy += c[0] * c[1];
        syy += c[1] * c[1];
    }
    let half_trace = 0.5 * (sxx + syy);
    let root = (0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy).sqrt();
    let lambda = half_trace + root;
    if lambda <= 0.0 {
        return [0.0, 0.0];
    }
    // Eigenvector of λ₁: (λ₁ − syy, sxy) or (sxy, λ₁ − sxx), whichever is longer.
    let (a, b) = ([lambda - syy, sxy], [sxy, lambda - sxx]);
    let (na, nb) = (norm(a[0], a[1]), norm(b[0], b[1]));
    let (v, len) = if na >= nb { (a, na) } else { (b, nb) };
    if len == 0.0 {
        return [0.0, 0.0];
    }
    let v = [v[0] / len, v[1] / len];
    // The channel that changes most along v (the last of equals, as
    // `Iterator::max_by` takes it).
    let mut main = 0.0f32;
    for (k, c) in g.iter().enumerate() {
        let along = c[0] * v[0] + c[1] * v[1];
        if k == 0 || along.abs() >= main.abs() {
            main = along;
        }
    }
    let m = lambda.sqrt() * if main < 0.0 { -1.0 } else { 1.0 };
    [v[0] * m, v[1] * m]
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{Rgb, RgbImage};

    #[test]
    fn cube_roots_are_correctly_rounded_on_cielabs_range() {
        // Every 29th f32 of (216/24389, 1.01], against f64's cube root
        // rounded to f32 (and so, on this range, against glibc's cbrtf).
        let low = (216.0f32 / 24389.0).to_bits() + 1;
        let high = 1.01f32.to_bits();
        let mut checked = 0;
        for bits in (low..=high).step_by(29) {
            let t = f32::from_bits(bits);
            let want = f64::from(t).cbrt() as f32;
            assert_eq!(cube_root(t), want, "∛{t}");
            checked += 1;
        }
        assert!(checked > 1_900_000, "{checked}");
        // Outside that range it stays close.
        for t in [1e-30f32, 1e-3, 7.5, 1e20] {
            let err = (f64::from(cube_root(t)) / f64::from(t).cbrt() - 1.0).abs();
            assert!(err < 1e-6, "∛{t}: relative error {err}");
        }
    }

    #[test]
    fn white_and_black_are_the_ends_of_lightness() {
        let w = srgb_to_lab([1.0, 1.0, 1.0]);
        let k = srgb_to_lab([0.0, 0.0, 0.0]);
        assert!((w[0] - 1.0).abs() < 1e-3 && w[1].abs() < 1e-3 && w[2].abs() < 1e-3);
        assert!(k[0].abs() < 1e-4);
    }

    #[test]
    fn an_edge_between_two_colours_of_equal_luminance_has_a_gradient() {
        // Two colours of (nearly) equal Rec. 709 luminance, left and right.
        let (red, green) = ([200u8, 60, 60], [40u8, 112, 40]);
        let img = RgbImage::from_fn(16, 8, |x, _| Rgb(if x < 8 { red } else { green }));
        let img = DynamicImage::ImageRgb8(img);
        let lum = super::super::load::luminance(&img);
        assert!((lum[0] - lum[15]).abs() < 0.02, "{} {}", lum[0], lum[15]);
        let g = colour_gradient(&lab_planes(&img), 16, 8);
        let edge = 4 * 16 + 8;
        assert!(
            (g.mag[edge] - 1.0).abs() < 1e-6,
            "the edge is the strongest"
        );
        assert!(
            g.dir[edge][0].abs() > 0.99,
            "across the edge: {:?}",
            g.dir[edge]
        );
        assert_eq!(g.mag[4 * 16 + 2], 0.0, "flat inside a region");
    }

    #[test]
    fn on_a_grey_image_the_direction_is_the_luminance_gradients() {
        let img = RgbImage::from_fn(12, 12, |x, y| {
            let v = (10 * x + 5 * y) as u8;
            Rgb([v, v, v])
        });
        let img = DynamicImage::ImageRgb8(img);
        let lum = super::super::load::luminance(&img);
        let a = super::super::gradient::sobel(&lum, 12, 12);
        let b = colour_gradient(&lab_planes(&img), 12, 12);
        let i = 6 * 12 + 6;
        let dot = a.dir[i][0] * b.dir[i][0] + a.dir[i][1] * b.dir[i][1];
        assert!(dot > 0.99, "{:?} {:?}", a.dir[i], b.dir[i]);
    }
}
