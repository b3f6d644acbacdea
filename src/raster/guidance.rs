//! User guidance (image paper §6): the curves a user draws bend the gradient
//! before the fields are computed, so that lines connect, straighten or
//! appear on weak edges.
//!
//! Around every curve each pixel p_i gets a weight w_i with the same
//! Gaussian-like fall-off φ as the local likelihood of §4.1 (a uniform cubic
//! B-spline, 1 on the curve and 0 at the kernel radius), and a direction d_i,
//! the normal of the line fitted by total least squares to the guidance
//! pixels inside the kernel centred at p_i. Then
//!
//! - eq. (12): g_i = normalize(g_i (1 − w_i) + d_i w_i)
//! - eq. (13): ĝ_i = min(ĝ_i (1 + w_i), ĝ_max)
//!
//! Readings where the text is silent:
//! - "d_i … perpendicular line direction": d_i is the unit *normal* of the
//!   fitted line, i.e. the direction the gradient of an edge running along
//!   the guidance curve would have. That is what eq. (12) can blend with g_i.
//! - Its sign: a line has two normals. We take the one with d_i · g_i ≥ 0
//!   (the first normal, (−sin θ, cos θ) of the fitted angle θ, on a tie). The
//!   gradient's sign says which side of the edge is darker, and eq. (2)
//!   compares signed directions (max(cos, 0)): the other normal would make
//!   eq. (12) cancel g_i at w_i = ½ and flip the edge's polarity above it.
//! - ĝ_max is the largest ĝ of the input image, which is 1 after the
//!   normalisation in [`super::gradient`] (0 for a flat image).
//! - Pixels with ĝ_i = 0 stay at 0 by eq. (13), and keep the direction (0, 0)
//!   of [`Gradient`]'s contract: guidance strengthens and turns what the
//!   image has, it draws no line where the image is perfectly flat.
//! - The likelihood is normalised to [0, 1] by its minimum and maximum over
//!   the image (§8). A guide would move those extremes and so rescale every
//!   line in the picture, dropping lines far from it; the paper means
//!   guidance as a local change (§6, "local modification of lines"). So
//!   after a guided run L is renormalised by its extremes over the pixels
//!   outside every guidance kernel (w_i = 0), and clamped ([`renormalise`]):
//!   lines away from the guides keep their likelihood. Blurriness and
//!   feature scale are absolute (see [`super::fields`]) and need nothing.
//! - The kernel radius is `radius` (default h_b); its fitting disk is the
//!   same [`Disk`] the line fits of §4.1 use. Guidance pixels are the pixels
//!   a curve passes through (sampled every ½ px); the distance for w_i is
//!   measured to those samples, so within ¼ px of the exact curve.

use super::fields::Fields;
use super::fit::Disk;
use super::gradient::Gradient;
use super::likelihood::phi;
use kurbo::Point;
use rayon::prelude::*;

/// Spacing in pixels of the samples taken along each guidance curve.
pub const SAMPLE_SPACING: f64 = 0.5;

/// Per-pixel guidance: the weight w_i and the direction d_i of eqs. (12)–(13).
#[derive(Clone, Debug)]
pub struct GuidanceField {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// w_i in [0, 1], row-major; 0 outside every kernel.
    pub weight: Vec<f32>,
    /// d_i: the unit normal of the line fitted to the guidance pixels around
    /// p_i, with an arbitrary sign (fixed per pixel in [`apply`]); (0, 0)
    /// where w_i = 0.
    pub normal: Vec<[f32; 2]>,
}

/// The guidance field of `curves` (polylines in pixel coordinates, pixel
/// (i, j) covering [i, i+1]×[j, j+1]) over a `width`×`height` image, with
/// kernel radius `radius` in pixels. Non-finite points are skipped.
pub fn field(curves: &[Vec<Point>], width: usize, height: usize, radius: f32) -> GuidanceField {
    let n = width * height;
    let radius = radius.max(1.0);
    let samples = samples(curves, width, height, f64::from(radius));
    let mut mask = vec![false; n];
    let mut dist2 = vec![f32::INFINITY; n];
    let reach = radius.ceil() as i64;
    for p in &samples {
        let (sx, sy) = (p.x.floor() as i64, p.y.floor() as i64);
        if (0..width as i64).contains(&sx) && (0..height as i64).contains(&sy) {
            mask[sy as usize * width + sx as usize] = true;
        }
        let (x0, x1) = ((sx - reach).max(0), (sx + reach).min(width as i64 - 1));
        let (y0, y1) = ((sy - reach).max(0), (sy + reach).min(height as i64 - 1));
        for y in y0..=y1 {
            let dy = (y as f64 + 0.5 - p.y) as f32;
            let row = &mut dist2[y as usize * width..(y as usize + 1) * width];
            for x in x0..=x1 {
                let dx = (x as f64 + 0.5 - p.x) as f32;
                let d = dx * dx + dy * dy;
                let cell = &mut row[x as usize];
                if d < *cell {
                    *cell = d;
                }
            }
        }
    }
    let disk = Disk::new(radius);
    let mut weight = vec![0.0f32; n];
    let mut normal = vec![[0.0f32; 2]; n];
    weight
        .par_chunks_mut(width.max(1))
        .zip(normal.par_chunks_mut(width.max(1)))
        .enumerate()
        .for_each(|(y, (wrow, nrow))| {
            for x in 0..width {
                let d2 = dist2[y * width + x];
                if d2 >= radius * radius {
                    continue;
                }
                if let Some(nrm) = fitted_normal(&mask, width, height, x, y, &disk) {
                    wrow[x] = phi(d2.sqrt() / radius);
                    nrow[x] = nrm;
                }
            }
        });
    GuidanceField {
        width,
        height,
        weight,
        normal,
    }
}

/// Points every [`SAMPLE_SPACING`] px along each curve, clipped to within
/// `reach` of the image; non-finite points break a curve.
fn samples(curves: &[Vec<Point>], width: usize, height: usize, reach: f64) -> Vec<Point> {
    let rect = kurbo::Rect::new(-reach, -reach, width as f64 + reach, height as f64 + reach);
    let mut out = Vec::new();
    for curve in curves {
        let mut prev: Option<Point> = None;
        for &p in curve {
            if !(p.x.is_finite() && p.y.is_finite()) {
                prev = None;
                continue;
            }
            let a = prev.unwrap_or(p);
            prev = Some(p);
            let Some((a, b)) = clip(a, p, rect) else {
                continue;
            };
            let steps = (a.distance(b) / SAMPLE_SPACING).ceil().max(1.0) as usize;
            for k in 0..=steps {
                out.push(a.lerp(b, k as f64 / steps as f64));
            }
        }
    }
    out
}

/// The part of segment a–b inside `r` (Liang–Barsky), if any.
fn clip(a: Point, b: Point, r: kurbo::Rect) -> Option<(Point, Point)> {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.x - r.x0),
        (dx, r.x1 - a.x),
        (-dy, a.y - r.y0),
        (dy, r.y1 - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then(|| (a.lerp(b, t0), a.lerp(b, t1)))
}

/// The unit normal of the total-least-squares line through the centres of
/// the guidance pixels inside `disk` around (x, y); `None` with fewer than two.
fn fitted_normal(
    mask: &[bool],
    width: usize,
    height: usize,
    x: usize,
    y: usize,
    disk: &Disk,
) -> Option<[f32; 2]> {
    let (mut n, mut sx, mut sy, mut sxx, mut sxy, mut syy) = (0u32, 0f32, 0f32, 0f32, 0f32, 0f32);
    for &(dy, dx0, dx1) in &disk.rows {
        let yy = y as i32 + dy;
        if yy < 0 || yy >= height as i32 {
            continue;
        }
        let row = &mask[yy as usize * width..(yy as usize + 1) * width];
        let lo = (x as i32 + dx0).max(0);
        let hi = (x as i32 + dx1).min(width as i32 - 1);
        for xx in lo..=hi {
            if row[xx as usize] {
                let (fx, fy) = ((xx - x as i32) as f32, dy as f32);
                n += 1;
                sx += fx;
                sy += fy;
                sxx += fx * fx;
                sxy += fx * fy;
                syy += fy * fy;
            }
        }
    }
    if n < 2 {
        return None;
    }
    let inv = 1.0 / n as f32;
    let (mx, my) = (sx * inv, sy * inv);
    let cxx = sxx * inv - mx * mx;
    let cxy = sxy * inv - mx * my;
    let cyy = syy * inv - my * my;
    // The line's angle maximises the spread along it (TLS, as in eq. (1)).
    let theta = 0.5 * (2.0 * cxy).atan2(cxx - cyy);
    Some([-theta.sin(), theta.cos()])
}

/// Bends `gradient` by `field`: eq. (12) for the directions and eq. (13) for
/// the magnitudes, with d_i's sign chosen so that d_i · g_i ≥ 0.
pub fn apply(gradient: &mut Gradient, field: &GuidanceField) {
    assert_eq!(
        (gradient.width, gradient.height),
        (field.width, field.height)
    );
    let g_max = gradient.mag.iter().copied().fold(0.0f32, f32::max);
    gradient
        .dir
        .par_iter_mut()
        .zip(gradient.mag.par_iter_mut())
        .zip(field.weight.par_iter().zip(&field.normal))
        .for_each(|((g, mag), (&w, d))| {
            if w <= 0.0 || *mag <= 0.0 {
                return;
            }
            let dot = g[0] * d[0] + g[1] * d[1];
            let s = if dot < 0.0 { -1.0 } else { 1.0 };
            let v = [
                g[0] * (1.0 - w) + s * d[0] * w,
                g[1] * (1.0 - w) + s * d[1] * w,
            ]; // eq. (12)
            let len = v[0].hypot(v[1]);
            if len > 0.0 {
                *g = [v[0] / len, v[1] / len];
            }
            *mag = (*mag * (1.0 + w)).min(g_max); // eq. (13)
        });
}

/// Renormalises the likelihood of a guided run by its extremes over the
/// pixels outside every guidance kernel, and clamps it to [0, 1] (see the
/// module notes). Nothing changes when the kernels cover the whole image or
/// L is constant there.
pub fn renormalise(fields: &mut Fields, guide: &GuidanceField) {
    let outside: Vec<usize> = (0..guide.weight.len())
        .filter(|&i| guide.weight[i] == 0.0)
        .collect();
    if outside.is_empty() || outside.len() == guide.weight.len() {
        return;
    }
    let values = &mut fields.likelihood;
    let (lo, hi) = outside
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &i| {
            (lo.min(values[i]), hi.max(values[i]))
        });
    let span = hi - lo;
    if span.is_nan() || span <= 0.0 {
        return;
    }
    let inv = 1.0 / span;
    values
        .par_iter_mut()
        .for_each(|v| *v = ((*v - lo) * inv).clamp(0.0, 1.0));
}

/// Applies the guidance of `curves` to `gradient` with kernel `radius`.
pub fn guide_gradient(gradient: &mut Gradient, curves: &[Vec<Point>], radius: f32) {
    if curves.iter().all(|c| c.is_empty()) {
        return;
    }
    let f = field(curves, gradient.width, gradient.height, radius);
    apply(gradient, &f);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(a: (f64, f64), b: (f64, f64)) -> Vec<Point> {
        vec![Point::new(a.0, a.1), Point::new(b.0, b.1)]
    }

    #[test]
    fn weights_fall_off_from_the_curve_and_normals_are_perpendicular() {
        let f = field(&[line((0.0, 10.5), (40.0, 10.5))], 40, 21, 7.0);
        let at = |x: usize, y: usize| f.weight[y * 40 + x];
        assert!(at(20, 10) > 0.95, "{}", at(20, 10));
        assert!(at(20, 10) > at(20, 13) && at(20, 13) > at(20, 16));
        assert_eq!(at(20, 18), 0.0);
        assert_eq!(at(20, 2), 0.0);
        let d = f.normal[13 * 40 + 20];
        assert!(
            d[0].abs() < 1e-5 && (d[1].abs() - 1.0).abs() < 1e-5,
            "{d:?}"
        );
    }

    #[test]
    fn a_slanted_curve_gets_its_own_normal() {
        let a = 20f64.to_radians();
        let f = field(
            &[line((0.0, 5.0), (60.0 * a.cos(), 5.0 + 60.0 * a.sin()))],
            64,
            40,
            7.0,
        );
        let (x, y) = (28usize, (5.0 + 28.0 * a.tan()) as usize);
        let d = f.normal[y * 64 + x];
        let expected = [-(a.sin() as f32), a.cos() as f32];
        let cos = (d[0] * expected[0] + d[1] * expected[1]).abs();
        assert!(cos > 0.995, "{d:?} vs {expected:?}");
    }

    #[test]
    fn eqs_12_and_13_turn_and_strengthen_but_keep_polarity() {
        let (w, h) = (16, 16);
        let mut g = Gradient {
            width: w,
            height: h,
            dir: vec![[0.0, -1.0]; w * h],
            mag: vec![0.25; w * h],
        };
        g.mag[0] = 1.0;
        g.mag[1] = 0.0;
        g.dir[1] = [0.0, 0.0];
        let mut f = GuidanceField {
            width: w,
            height: h,
            weight: vec![0.0; w * h],
            normal: vec![[0.0, 0.0]; w * h],
        };
        for i in 0..4 {
            f.weight[i] = 1.0;
            f.normal[i] = [0.6, 0.8]; // opposite side of g's half-plane
        }
        f.weight[2] = 0.5;
        apply(&mut g, &f);
        assert_eq!(g.mag[0], 1.0, "capped at ĝ_max");
        assert_eq!((g.mag[1], g.dir[1]), (0.0, [0.0, 0.0]), "flat stays flat");
        assert!((g.dir[3][0] + 0.6).abs() < 1e-6 && (g.dir[3][1] + 0.8).abs() < 1e-6);
        assert!((g.mag[3] - 0.5).abs() < 1e-6);
        assert!((g.mag[2] - 0.375).abs() < 1e-6);
        assert!(
            g.dir[2][1] < -0.9,
            "half way between g and −d: {:?}",
            g.dir[2]
        );
        assert_eq!(g.mag[5], 0.25, "no weight, no change");
    }

    #[test]
    fn bad_points_and_far_curves_are_harmless() {
        let curves = vec![
            vec![Point::new(f64::NAN, 1.0), Point::new(2.0, 2.0)],
            line((-1e12, 5.0), (1e12, 5.0)),
            line((500.0, 500.0), (600.0, 500.0)),
        ];
        let f = field(&curves, 10, 10, 3.0);
        assert!(f
            .weight
            .iter()
            .all(|w| w.is_finite() && (0.0..=1.0).contains(w)));
        assert!(f.weight[5 * 10 + 5] > 0.5);
    }
}
