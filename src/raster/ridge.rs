//! Ridge pixels of the global likelihood: local maxima of L across the line
//! direction (§4.2.1).

use super::simd;
use rayon::prelude::*;

/// The ridge pixels of a likelihood field and their directions.
#[derive(Clone, Debug)]
pub struct Ridges {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Whether each pixel is a ridge pixel.
    pub is_ridge: Vec<bool>,
    /// Unit normal across the ridge at each ridge pixel ((0, 0) elsewhere).
    pub normal: Vec<[f32; 2]>,
    /// Sub-pixel offset of the ridge crest along `normal`, in [−0.5, 0.5].
    pub offset: Vec<f32>,
}

/// Ridges weaker than this share of the strongest are not ridges at all: in
/// a photograph they are JPEG ringing and quantisation steps, which with
/// the paper's T_l = 0 would otherwise be traced as parts of real lines.
pub const RIDGE_NOISE_FLOOR: f32 = 0.02;

/// Finds ridge pixels of `l` with L > max(`low` (T_l), [`RIDGE_NOISE_FLOOR`]). The direction across the
/// ridge is the eigenvector of the most negative eigenvalue of L's Hessian
/// (central differences); a pixel is a ridge pixel where that eigenvalue is
/// negative and L there is at least L one pixel away on either side along
/// the normal (bilinear samples), strictly more on one side, so a crest that
/// falls between two pixels marks only one of them.
pub fn find_ridges(l: &[f32], width: usize, height: usize, low: f32) -> Ridges {
    let isa = simd::active();
    let mut ridges = Ridges {
        width,
        height,
        is_ridge: vec![false; width * height],
        normal: vec![[0.0, 0.0]; width * height],
        offset: vec![0.0; width * height],
    };
    let row = width.max(1);
    ridges
        .is_ridge
        .par_chunks_mut(row)
        .zip(ridges.normal.par_chunks_mut(row))
        .zip(ridges.offset.par_chunks_mut(row))
        .enumerate()
        .for_each(|(y, ((is_ridge, normal), offset))| {
            simd::run(
                isa,
                #[inline(always)]
                || {
                    for x in 0..is_ridge.len() {
                        if let Some((n, o)) = ridge_at(l, width, height, low, x, y) {
                            (is_ridge[x], normal[x], offset[x]) = (true, n, o);
                        }
                    }
                },
            )
        });
    ridges
}

/// The normal and sub-pixel offset of pixel (x, y) if it is a ridge pixel
/// (see [`find_ridges`]).
#[inline(always)]
fn ridge_at(
    l: &[f32],
    width: usize,
    height: usize,
    low: f32,
    x: usize,
    y: usize,
) -> Option<([f32; 2], f32)> {
    let v = l[y * width + x];
    if v <= low || v <= RIDGE_NOISE_FLOOR {
        return None;
    }
    let (lambda, n) = hessian_normal(l, width, height, x, y);
    if lambda >= 0.0 {
        return None;
    }
    let (ahead, behind) = along_normal(l, width, height, x, y, n);
    let is_max = v >= ahead && v >= behind && (v > ahead || v > behind);
    if !is_max {
        return None;
    }
    // Parabola through (−1, behind), (0, v), (1, ahead).
    let curv = ahead - 2.0 * v + behind;
    let offset = if curv < 0.0 {
        (0.5 * (behind - ahead) / curv).clamp(-0.5, 0.5)
    } else {
        0.0
    };
    Some((n, offset))
}

/// L at pixel (x, y), the border replicated.
#[inline(always)]
fn at(l: &[f32], width: usize, height: usize, x: isize, y: isize) -> f32 {
    let x = x.clamp(0, width as isize - 1) as usize;
    let y = y.clamp(0, height as isize - 1) as usize;
    l[y * width + x]
}

/// L sampled bilinearly at (x, y).
#[inline(always)]
fn sample(l: &[f32], width: usize, height: usize, x: f32, y: f32) -> f32 {
    let at = |x, y| at(l, width, height, x, y);
    let (fx, fy) = (x.floor(), y.floor());
    let (ax, ay) = (x - fx, y - fy);
    let (ix, iy) = (fx as isize, fy as isize);
    let top = at(ix, iy) * (1.0 - ax) + at(ix + 1, iy) * ax;
    let bottom = at(ix, iy + 1) * (1.0 - ax) + at(ix + 1, iy + 1) * ax;
    top * (1.0 - ay) + bottom * ay
}

/// L's Hessian at pixel (x, y) by central differences: its smallest (most
/// negative) eigenvalue and that eigenvector, the direction across a ridge.
#[inline(always)]
pub fn hessian_normal(
    l: &[f32],
    width: usize,
    height: usize,
    x: usize,
    y: usize,
) -> (f32, [f32; 2]) {
    let at = |x, y| at(l, width, height, x, y);
    let (x, y) = (x as isize, y as isize);
    let v = at(x, y);
    let lxx = at(x + 1, y) - 2.0 * v + at(x - 1, y);
    let lyy = at(x, y + 1) - 2.0 * v + at(x, y - 1);
    let lxy = 0.25 * (at(x + 1, y + 1) - at(x + 1, y - 1) - at(x - 1, y + 1) + at(x - 1, y - 1));
    super::fit::smallest_eigen(lxx, lxy, lyy)
}

/// L one pixel ahead of and behind pixel (x, y) along `n` (bilinear samples).
#[inline(always)]
pub fn along_normal(
    l: &[f32],
    width: usize,
    height: usize,
    x: usize,
    y: usize,
    n: [f32; 2],
) -> (f32, f32) {
    let (xf, yf) = (x as f32, y as f32);
    (
        sample(l, width, height, xf + n[0], yf + n[1]),
        sample(l, width, height, xf - n[0], yf - n[1]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ridge_of_a_gaussian_ridge_line_is_one_pixel_wide() {
        let (w, h) = (20, 20);
        // A ridge along y = 10.3: the crest lies between rows 10 and 11.
        let l: Vec<f32> = (0..w * h)
            .map(|i| {
                let d = (i / w) as f32 - 10.3;
                (-d * d / 4.0).exp()
            })
            .collect();
        let r = find_ridges(&l, w, h, 0.0);
        for x in 2..18 {
            let col: Vec<usize> = (0..h).filter(|&y| r.is_ridge[y * w + x]).collect();
            assert_eq!(col, vec![10], "column {x}");
            let i = 10 * w + x;
            assert!(r.normal[i][1].abs() > 0.99);
            // The crest is 0.3 px past row 10 along the normal.
            let along = r.offset[i] * r.normal[i][1];
            assert!((along - 0.3).abs() < 0.1, "{along}");
        }
    }

    #[test]
    fn flat_field_has_no_ridges() {
        let r = find_ridges(&[0.5; 64], 8, 8, 0.0);
        assert!(r.is_ridge.iter().all(|&b| !b));
    }
}
