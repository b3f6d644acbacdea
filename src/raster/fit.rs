//! Per-pixel weighted total-least-squares line fit in a disk of radius h
//! (image paper §4.1, eqs. (1)–(2)).

use super::gradient::Gradient;
use super::simd::max_zero;

/// γ: the short radius of the anisotropic kernel K'_i is γ times the
/// weighted mean distance of the points to the fitted line (§4.1).
pub const GAMMA: f32 = std::f32::consts::SQRT_2;

/// The smallest short radius, in pixels. A sharp edge's points lie within
/// half a pixel of the line, which would make an ellipse thinner than the
/// pixel grid can sample; the clamp keeps every K'_i at least one pixel wide.
pub const MIN_SHORT_RADIUS: f32 = 1.0;

/// The pixel offsets of a disk of radius h, as one span of x per row (used
/// where row-wise access is what counts, as in the guidance fits).
#[derive(Clone, Debug)]
pub struct Disk {
    /// Radius h in pixels.
    pub radius: f32,
    /// (dy, dx_min, dx_max) per row, every (dx, dy) with dx² + dy² ≤ h².
    pub rows: Vec<(i32, i32, i32)>,
}

impl Disk {
    /// The disk of radius `h`.
    pub fn new(h: f32) -> Disk {
        let r = h.floor() as i32;
        let rows = (-r..=r)
            .map(|dy| {
                let half = ((h * h - (dy * dy) as f32).max(0.0)).sqrt().floor() as i32;
                (dy, -half, half)
            })
            .collect();
        Disk { radius: h, rows }
    }
}

/// The neighbour offsets of the two kernels of the two-level processing
/// (§4.3), nearest first, so that the small disk's offsets are a prefix of
/// the large disk's and one pass over the large disk fits both.
#[derive(Clone, Debug)]
pub struct Kernels {
    /// h_d, the small kernel radius.
    pub small_radius: f32,
    /// h_b, the large kernel radius.
    pub large_radius: f32,
    /// How many offsets (the first ones) lie in the small disk.
    pub(super) small_count: usize,
    /// Offsets (dx, dy) with dx² + dy² ≤ h_b², by distance, then dy, then dx.
    pub(super) dx: Vec<f32>,
    pub(super) dy: Vec<f32>,
    /// The moment terms [1, dx, dy, dx·dx, dx·dy, dy·dy] of each offset.
    pub(super) terms: Vec<[f32; 6]>,
    /// Integer offsets and the row-major index offset dy·width + dx.
    pub(super) ix: Vec<i32>,
    pub(super) iy: Vec<i32>,
    index: Vec<isize>,
    /// floor(h_b): pixels at least this far from every border need no
    /// bounds checks.
    reach: i32,
    width: usize,
}

impl Kernels {
    /// The kernels of radii `small` ≤ `large` for images `width` pixels wide.
    pub fn new(small: f32, large: f32, width: usize) -> Kernels {
        let small = small.min(large);
        let r = large.floor() as i32;
        let mut offsets: Vec<(i32, i32, i32)> = (-r..=r)
            .flat_map(|dy| (-r..=r).map(move |dx| (dx * dx + dy * dy, dy, dx)))
            .filter(|&(d2, _, _)| d2 as f32 <= large * large)
            .collect();
        offsets.sort_unstable();
        let small_count = offsets
            .iter()
            .filter(|o| o.0 as f32 <= small * small)
            .count();
        let f = |v: i32| v as f32;
        Kernels {
            small_radius: small,
            large_radius: large,
            small_count,
            dx: offsets.iter().map(|o| f(o.2)).collect(),
            dy: offsets.iter().map(|o| f(o.1)).collect(),
            terms: offsets
                .iter()
                .map(|o| {
                    [
                        1.0,
                        f(o.2),
                        f(o.1),
                        f(o.2 * o.2),
                        f(o.2 * o.1),
                        f(o.1 * o.1),
                    ]
                })
                .collect(),
            ix: offsets.iter().map(|o| o.2).collect(),
            iy: offsets.iter().map(|o| o.1).collect(),
            index: offsets
                .iter()
                .map(|o| o.1 as isize * width as isize + o.2 as isize)
                .collect(),
            reach: r,
            width,
        }
    }

    /// Number of offsets in the large disk.
    pub fn len(&self) -> usize {
        self.dx.len()
    }

    /// Whether the kernels hold no offsets (never: the centre is one).
    pub fn is_empty(&self) -> bool {
        self.dx.is_empty()
    }

    /// floor(h_b): how far from a pixel its kernels read.
    pub(super) fn reach_pixels(&self) -> usize {
        self.reach as usize
    }

    /// Number of offsets in the small disk.
    pub fn small_len(&self) -> usize {
        self.small_count
    }

    /// The offsets (dx, dy) of the large disk in order, nearest first (the
    /// small disk's are the first [`Kernels::small_len`]).
    pub fn offsets(&self) -> impl Iterator<Item = [i32; 2]> + '_ {
        self.ix.iter().zip(&self.iy).map(|(&x, &y)| [x, y])
    }
}

/// The fitted line e_i of one pixel and the ellipse K'_i built on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineFit {
    /// Fitting error E(p_i, h) of eq. (1), in [0, 1].
    pub error: f32,
    /// Unit normal n_i of the line.
    pub normal: [f32; 2],
    /// Centre c_i of K'_i relative to the pixel: the weighted mean position,
    /// which lies on the total-least-squares line.
    pub centre: [f32; 2],
    /// Short radius of K'_i: γ × weighted mean distance to the line, clamped
    /// to [MIN_SHORT_RADIUS, h].
    pub short_radius: f32,
}

/// Reusable per-thread storage for the weights of one pixel's kernel.
#[derive(Default)]
pub struct FitScratch {
    /// Weight of each offset of the large disk, in [`Kernels`] order.
    weights: Vec<f32>,
}

/// Adds the weighted moment terms Σw, Σw·dx, Σw·dy, Σw·dx², Σw·dx·dy, Σw·dy²
/// of `weights` (with their `terms`) to `m`.
#[inline(always)]
fn add_moments(m: &mut [f32; 6], weights: &[f32], terms: &[[f32; 6]]) {
    for (&w, t) in weights.iter().zip(terms) {
        for (mk, tk) in m.iter_mut().zip(t) {
            *mk += w * tk;
        }
    }
}

/// Fits the line of pixel (x, y) in the disks of radius h_d and h_b at once,
/// weighting each neighbour p_j by eq. (2):
/// w_i(p_j) = ĝ_j · max(g_i·g_j / (|g_i||g_j|), 0).
/// Each result is `None` where every weight is zero (no gradient at p_i, or
/// none alike around it).
pub fn fit_two(
    grad: &Gradient,
    x: usize,
    y: usize,
    kernels: &Kernels,
    scratch: &mut FitScratch,
) -> (Option<LineFit>, Option<LineFit>) {
    debug_assert_eq!(kernels.width, grad.width);
    let i0 = y * grad.width + x;
    let ui = grad.dir[i0];
    if ui == [0.0, 0.0] {
        return (None, None);
    }
    let n = kernels.len();
    scratch.weights.resize(n, 0.0);
    let weights = &mut scratch.weights[..n];
    let (xi, yi) = (x as i32, y as i32);
    let r = kernels.reach;
    let interior = xi >= r && yi >= r && xi + r < grad.width as i32 && yi + r < grad.height as i32;
    let weight = |j: usize| {
        let uj = grad.dir[j];
        grad.mag[j] * (ui[0] * uj[0] + ui[1] * uj[1]).max(0.0) // eq. (2)
    };
    if interior {
        for (w, &off) in weights.iter_mut().zip(&kernels.index) {
            *w = weight((i0 as isize + off) as usize);
        }
    } else {
        let (wd, ht) = (grad.width as i32, grad.height as i32);
        for (k, w) in weights.iter_mut().enumerate() {
            let (xx, yy) = (xi + kernels.ix[k], yi + kernels.iy[k]);
            *w = if xx >= 0 && yy >= 0 && xx < wd && yy < ht {
                weight(yy as usize * grad.width + xx as usize)
            } else {
                0.0
            };
        }
    }
    let mut m = [0f32; 6];
    let ns = kernels.small_count;
    add_moments(&mut m, &weights[..ns], &kernels.terms[..ns]);
    let small = finish(&m, kernels.small_radius, &weights[..ns], kernels);
    add_moments(&mut m, &weights[ns..], &kernels.terms[ns..]);
    let large = finish(&m, kernels.large_radius, weights, kernels);
    (small, large)
}

/// Fits the line of pixel (x, y) over the disk of radius `h` alone.
pub fn fit_line(grad: &Gradient, x: usize, y: usize, h: f32) -> Option<LineFit> {
    let kernels = Kernels::new(h, h, grad.width);
    fit_two(grad, x, y, &kernels, &mut FitScratch::default()).1
}

/// Σ w·|n·(dx, dy) − offset|, in four independent lanes so that it vectorises.
#[inline(always)]
fn abs_distance_sum(w: &[f32], dx: &[f32], dy: &[f32], n: [f32; 2], offset: f32) -> f32 {
    let mut acc = [0f32; 4];
    let (cw, cx, cy) = (w.chunks_exact(4), dx.chunks_exact(4), dy.chunks_exact(4));
    let (rw, rx, ry) = (cw.remainder(), cx.remainder(), cy.remainder());
    for ((w4, x4), y4) in cw.zip(cx).zip(cy) {
        for l in 0..4 {
            acc[l] += w4[l] * (n[0] * x4[l] + n[1] * y4[l] - offset).abs();
        }
    }
    for ((w1, x1), y1) in rw.iter().zip(rx).zip(ry) {
        acc[0] += w1 * (n[0] * x1 + n[1] * y1 - offset).abs();
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// The total-least-squares line of a pixel's weighted moments, before the
/// distance sum that sets the short radius of K'_i.
#[derive(Clone, Copy, Debug)]
pub(super) struct Line {
    /// Fitting error E of eq. (1).
    pub error: f32,
    /// Unit normal n of the line.
    pub normal: [f32; 2],
    /// Weighted mean offset (the centre c_i).
    pub centre: [f32; 2],
    /// n · centre: the line is n · p = offset.
    pub offset: f32,
    /// Σ w.
    pub weight_sum: f32,
}

impl Line {
    /// The line through the weighted mean along the smallest principal
    /// axis of the moments `m`, and its error (eq. (1)); `None` where the
    /// weights sum to zero.
    #[inline(always)]
    pub(super) fn of_moments(m: &[f32; 6], radius: f32) -> Option<Line> {
        has_weights(m[0]).then(|| Line::of_moments_unchecked(m, radius))
    }

    /// [`Line::of_moments`] without the test of Σ w, and without a branch
    /// (every choice is a select), so that a loop of it over eight pixels
    /// vectorises ([`super::fit_block`]). Where Σ w ≤ ε the line means
    /// nothing, but it is computed without fault.
    #[inline(always)]
    pub(super) fn of_moments_unchecked(m: &[f32; 6], radius: f32) -> Line {
        let [s0, sx, sy, sxx, sxy, syy] = *m;
        let (mx, my) = (sx / s0, sy / s0);
        // max(·, 0) as a select: the same as f32::max here, where the
        // difference is never NaN nor −0.
        let cxx = max_zero(sxx / s0 - mx * mx);
        let cxy = sxy / s0 - mx * my;
        let cyy = max_zero(syy / s0 - my * my);
        let (lambda_min, n) = smallest_eigen(cxx, cxy, cyy);
        // eq. (1): E = (1/h²) Σ w (nᵀp + d)² / Σ w, which is the smallest
        // eigenvalue of the weighted covariance over h², as the total-least-
        // squares line passes through the weighted mean.
        let error = (lambda_min / (radius * radius)).clamp(0.0, 1.0);
        Line {
            error,
            normal: n,
            centre: [mx, my],
            offset: n[0] * mx + n[1] * my,
            weight_sum: s0,
        }
    }

    /// The fit, given `dist` = Σ w·|n·p − offset| over the kernel.
    #[inline(always)]
    pub(super) fn with_distance_sum(self, dist: f32, radius: f32) -> LineFit {
        LineFit {
            error: self.error,
            normal: self.normal,
            centre: self.centre,
            short_radius: short_radius(dist, self.weight_sum, radius),
        }
    }
}

/// Whether weights summing to `weight_sum` (Σ w, a sum of finite
/// products, never NaN) define a line.
#[inline(always)]
pub(super) fn has_weights(weight_sum: f32) -> bool {
    weight_sum > f32::EPSILON
}

/// The short radius of K'_i: γ × the weighted mean distance `dist` /
/// `weight_sum` of the kernel's points to the line, clamped to
/// [MIN_SHORT_RADIUS, `radius`].
#[inline(always)]
pub(super) fn short_radius(dist: f32, weight_sum: f32, radius: f32) -> f32 {
    (GAMMA * dist / weight_sum).clamp(MIN_SHORT_RADIUS, radius)
}

/// The line fit from the moments `m` and the weights of the first offsets
/// of `kernels`.
fn finish(m: &[f32; 6], radius: f32, weights: &[f32], kernels: &Kernels) -> Option<LineFit> {
    let line = Line::of_moments(m, radius)?;
    let dist = abs_distance_sum(
        weights,
        &kernels.dx[..weights.len()],
        &kernels.dy[..weights.len()],
        line.normal,
        line.offset,
    );
    Some(line.with_distance_sum(dist, radius))
}

/// The smaller eigenvalue of the symmetric 2×2 matrix [[a, b], [b, c]] and
/// its unit eigenvector. Every choice is a select of values computed either
/// way, so that [`Line::of_moments_unchecked`] vectorises over lanes.
#[inline(always)]
pub fn smallest_eigen(a: f32, b: f32, c: f32) -> (f32, [f32; 2]) {
    let half_tr = 0.5 * (a + c);
    let disc = (0.25 * (a - c) * (a - c) + b * b).sqrt();
    let lambda = half_tr - disc;
    // (b, λ − a) and (λ − c, b) both solve the system; take the longer.
    let v1 = [b, lambda - a];
    let v2 = [lambda - c, b];
    let (n1, n2) = (
        (v1[0] * v1[0] + v1[1] * v1[1]).sqrt(),
        (v2[0] * v2[0] + v2[1] * v2[1]).sqrt(),
    );
    let first = n1 >= n2;
    let longer = if first { n1 } else { n2 };
    let scale = if (a.abs() + c.abs()) > f32::MIN_POSITIVE {
        a.abs() + c.abs()
    } else {
        f32::MIN_POSITIVE
    };
    // Isotropic: every direction is an eigenvector.
    let isotropic = longer <= f32::EPSILON * scale;
    let v = if isotropic {
        if a <= c {
            [1.0, 0.0]
        } else {
            [0.0, 1.0]
        }
    } else if first {
        [v1[0] / n1, v1[1] / n1]
    } else {
        [v2[0] / n2, v2[1] / n2]
    };
    (lambda, v)
}

#[cfg(test)]
mod tests {
    use super::super::gradient::sobel;
    use super::*;

    #[test]
    fn disk_rows_hold_as_many_points_as_the_kernel() {
        let count: i32 = Disk::new(7.0).rows.iter().map(|r| r.2 - r.1 + 1).sum();
        assert_eq!(count as usize, Kernels::new(7.0, 7.0, 20).len());
    }

    #[test]
    fn kernels_hold_exactly_the_points_within_each_radius() {
        let k = Kernels::new(3.0, 7.0, 40);
        let brute = |h: i32| {
            (-h..=h)
                .flat_map(|y| (-h..=h).map(move |x| (x, y)))
                .filter(|(x, y)| x * x + y * y <= h * h)
                .count()
        };
        assert_eq!(k.small_len(), brute(3));
        assert_eq!(k.len(), brute(7));
        assert_eq!(k.index[0], 0, "the centre comes first");
    }

    #[test]
    fn eigen_of_axis_aligned_matrix() {
        let (l, v) = smallest_eigen(4.0, 0.0, 1.0);
        assert!((l - 1.0).abs() < 1e-6);
        assert!(v[0].abs() < 1e-6 && (v[1].abs() - 1.0).abs() < 1e-6);
        let (l, v) = smallest_eigen(2.0, 1.0, 2.0);
        assert!((l - 1.0).abs() < 1e-6);
        assert!((v[0] + v[1]).abs() < 1e-6);
    }

    #[test]
    fn straight_edge_fits_with_small_error_and_normal_across_it() {
        // A vertical step at x = 10: the fitted line is vertical (normal ±x),
        // its centre lies on the step, and E is far below 1.
        let (w, h) = (21, 21);
        let lum: Vec<f32> = (0..w * h)
            .map(|i| if i % w >= 10 { 1.0 } else { 0.0 })
            .collect();
        let g = sobel(&lum, w, h);
        let fit = fit_line(&g, 10, 10, 7.0).unwrap();
        assert!(fit.normal[0].abs() > 0.999, "{fit:?}");
        // The step lies between columns 9 and 10; the disk's columns there
        // hold 13 and 15 pixels, so the weighted mean sits just right of it.
        assert!((fit.centre[0] + 13.0 / 28.0).abs() < 1e-4, "{fit:?}");
        assert!(fit.error < 0.01, "{fit:?}");
        assert!(fit.short_radius >= MIN_SHORT_RADIUS && fit.short_radius <= 7.0);
    }

    #[test]
    fn corner_fits_worse_than_straight_edge() {
        let (w, h) = (21, 21);
        let straight: Vec<f32> = (0..w * h)
            .map(|i| if i % w >= 10 { 1.0 } else { 0.0 })
            .collect();
        let corner: Vec<f32> = (0..w * h)
            .map(|i| if i % w >= 10 && i / w >= 10 { 1.0 } else { 0.0 })
            .collect();
        let e_straight = fit_line(&sobel(&straight, w, h), 10, 10, 5.0)
            .unwrap()
            .error;
        let e_corner = fit_line(&sobel(&corner, w, h), 10, 10, 5.0).unwrap().error;
        assert!(e_corner > 2.0 * e_straight, "{e_corner} vs {e_straight}");
    }

    #[test]
    fn joint_fit_equals_separate_fits() {
        let (w, h) = (25, 25);
        let lum: Vec<f32> = (0..w * h)
            .map(|i| (((i % w) as f32 * 0.7).sin() * ((i / w) as f32 * 0.4).cos()) * 0.5 + 0.5)
            .collect();
        let g = sobel(&lum, w, h);
        let kernels = Kernels::new(3.0, 7.0, w);
        let mut scratch = FitScratch::default();
        for (x, y) in [(12, 12), (1, 2), (24, 20)] {
            let (a, b) = fit_two(&g, x, y, &kernels, &mut scratch);
            let (a1, b1) = (fit_line(&g, x, y, 3.0), fit_line(&g, x, y, 7.0));
            for (joint, alone) in [(a, a1), (b, b1)] {
                let (j, s) = (joint.unwrap(), alone.unwrap());
                assert!((j.error - s.error).abs() < 1e-5);
                assert!((j.short_radius - s.short_radius).abs() < 1e-4);
                assert!((j.centre[0] - s.centre[0]).abs() < 1e-4);
            }
        }
    }

    #[test]
    fn no_gradient_gives_no_fit() {
        let g = sobel(&[0.3; 25], 5, 5);
        assert!(fit_line(&g, 2, 2, 3.0).is_none());
    }
}
