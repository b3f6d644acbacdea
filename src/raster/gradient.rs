//! Image gradients: the vector g (as a unit direction) and the magnitude ĝ
//! normalised to [0, 1] that eqs. (1)–(4) and (12)–(13) use.

use super::simd;
use rayon::prelude::*;

/// The gradient of a luminance image, row-major.
#[derive(Clone, Debug)]
pub struct Gradient {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Unit gradient direction g/|g| at each pixel; (0, 0) where |g| = 0.
    pub dir: Vec<[f32; 2]>,
    /// Gradient magnitude ĝ divided by its maximum over the image, in [0, 1].
    pub mag: Vec<f32>,
}

/// √(x² + y²), taken in f64 and rounded once to f32: what glibc's `hypotf`
/// computes for finite values (the same bits on 50 million random pairs),
/// but the same on every platform and without a library call, so that it
/// vectorises.
#[inline(always)]
pub fn norm(x: f32, y: f32) -> f32 {
    let (x, y) = (f64::from(x), f64::from(y));
    (x * x + y * y).sqrt() as f32
}

/// Sobel gradient of `lum` (`width`×`height`, row-major), with the border
/// replicated. A flat image has ĝ = 0 everywhere.
pub fn sobel(lum: &[f32], width: usize, height: usize) -> Gradient {
    assert_eq!(lum.len(), width * height);
    from_rows(
        width,
        height,
        || (),
        #[inline(always)]
        |y, _, raw| sobel_row(plane_rows(lum, width, height, y), raw),
    )
}

/// Rows y − 1, y and y + 1 of a `width`×`height` plane, the border
/// replicated.
pub fn plane_rows(plane: &[f32], width: usize, height: usize, y: usize) -> [&[f32]; 3] {
    let clamp = |y: isize| y.clamp(0, height as isize - 1) as usize * width;
    let y = y as isize;
    [
        &plane[clamp(y - 1)..][..width],
        &plane[clamp(y)..][..width],
        &plane[clamp(y + 1)..][..width],
    ]
}

/// A gradient made row by row: `raw_row(y, scratch, out)` writes row y's
/// raw gradient vectors into `out` (with `scratch` from `scratch()`, one per
/// worker), and each row is split into unit directions and norms at once;
/// the norms become magnitudes divided by their maximum, so that no image
/// of raw vectors (or of each channel's) is ever made.
pub fn from_rows<S>(
    width: usize,
    height: usize,
    scratch: impl Fn() -> S + Sync + Send,
    raw_row: impl Fn(usize, &mut S, &mut [[f32; 2]]) + Sync + Send,
) -> Gradient {
    let isa = simd::active();
    let n = width * height;
    let mut dir = vec![[0.0f32; 2]; n];
    let mut mag = vec![0.0f32; n];
    let row = width.max(1);
    dir.par_chunks_mut(row)
        .zip(mag.par_chunks_mut(row))
        .enumerate()
        .for_each_init(
            || (scratch(), vec![[0.0f32; 2]; width]),
            |(s, raw), (y, (dir_row, norm_row))| {
                simd::run(
                    isa,
                    #[inline(always)]
                    || {
                        raw_row(y, s, raw);
                        for ((d, m), g) in dir_row.iter_mut().zip(norm_row).zip(raw.iter()) {
                            let n = norm(g[0], g[1]);
                            *m = n;
                            *d = unit(*g, n);
                        }
                    },
                );
            },
        );
    let max = mag.par_iter().copied().reduce(|| 0.0f32, f32::max);
    let scale = if max > 0.0 { 1.0 / max } else { 0.0 };
    mag.par_iter_mut().for_each(|m| *m *= scale);
    Gradient {
        width,
        height,
        dir,
        mag,
    }
}

/// `g` divided by its norm `n`; (0, 0) where `n` is 0.
#[inline(always)]
fn unit(g: [f32; 2], n: f32) -> [f32; 2] {
    if n > 0.0 {
        [g[0] / n, g[1] / n]
    } else {
        [0.0, 0.0]
    }
}

/// One row of raw Sobel vectors (divided by 8) from the rows above, at and
/// below it (the border replicated).
#[inline(always)]
pub(super) fn sobel_row(rows: [&[f32]; 3], out: &mut [[f32; 2]]) {
    let width = out.len();
    let last = width - 1;
    if width < 3 {
        for (x, o) in out.iter_mut().enumerate() {
            *o = sobel_at(rows, x.saturating_sub(1), x, (x + 1).min(last));
        }
        return;
    }
    out[0] = sobel_at(rows, 0, 0, 1);
    out[last] = sobel_at(rows, last - 1, last, last);
    // The interior, with no clamping: a loop the compiler vectorises.
    let [u, m, d] = rows.map(|r| &r[..width]);
    for x in 1..last {
        let gx = (u[x + 1] + 2.0 * m[x + 1] + d[x + 1]) - (u[x - 1] + 2.0 * m[x - 1] + d[x - 1]);
        let gy = (d[x - 1] + 2.0 * d[x] + d[x + 1]) - (u[x - 1] + 2.0 * u[x] + u[x + 1]);
        out[x] = [gx / 8.0, gy / 8.0];
    }
}

/// The Sobel vector at column `x` of a row, with columns `l` and `r`
/// beside it (the border replicated).
#[inline(always)]
fn sobel_at([up, mid, down]: [&[f32]; 3], l: usize, x: usize, r: usize) -> [f32; 2] {
    let gx = (up[r] + 2.0 * mid[r] + down[r]) - (up[l] + 2.0 * mid[l] + down[l]);
    let gy = (down[l] + 2.0 * down[x] + down[r]) - (up[l] + 2.0 * up[x] + up[r]);
    [gx / 8.0, gy / 8.0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertical_step_has_horizontal_gradient_of_full_strength() {
        let (w, h) = (8, 6);
        let lum: Vec<f32> = (0..w * h)
            .map(|i| if i % w >= 4 { 1.0 } else { 0.0 })
            .collect();
        let g = sobel(&lum, w, h);
        let i = 2 * w + 4;
        assert!((g.mag[i] - 1.0).abs() < 1e-6);
        assert!((g.dir[i][0] - 1.0).abs() < 1e-6 && g.dir[i][1].abs() < 1e-6);
        assert_eq!(g.mag[2 * w], 0.0);
        assert!(g.mag.iter().all(|&m| (0.0..=1.0).contains(&m)));
    }

    #[test]
    fn norm_is_hypot() {
        assert_eq!(norm(3.0, 4.0), 5.0);
        assert_eq!(norm(0.0, -2.5), 2.5);
        let mut v = 0.37f32;
        for _ in 0..1000 {
            let (x, y) = (v.sin() * 3.0, (v * 1.7).cos());
            let (a, b) = (norm(x, y), x.hypot(y));
            assert!(
                (a.to_bits() as i64 - b.to_bits() as i64).abs() <= 1,
                "{x} {y}"
            );
            v += 0.731;
        }
    }

    #[test]
    fn a_one_and_two_pixel_wide_image_has_the_clamped_gradient() {
        // Columns replicate at the border: a 2-wide image of a vertical
        // step has gx = (4·1 − 4·0)/8 = 0.5 before normalisation, on both
        // columns, and every magnitude is then 1.
        let g = sobel(&[0.0, 1.0, 0.0, 1.0, 0.0, 1.0], 2, 3);
        assert!(g.mag.iter().all(|&m| (m - 1.0).abs() < 1e-6), "{:?}", g.mag);
        let one = sobel(&[0.0, 1.0, 2.0], 1, 3);
        assert!(
            one.dir.iter().all(|d| d[0] == 0.0 && d[1] > 0.99),
            "{:?}",
            one.dir
        );
    }

    #[test]
    fn flat_image_has_no_gradient() {
        let g = sobel(&[0.5; 12], 4, 3);
        assert!(g.mag.iter().all(|&m| m == 0.0));
        assert!(g.dir.iter().all(|d| d == &[0.0, 0.0]));
    }
}
