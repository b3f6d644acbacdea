//! Per-pixel weighted total-least-squares line fit in a disk of radius h
//! (image paper §4.1, eqs. (1)–(2)).

use super::gradient::Gradient;

/// γ: the short radius of the anisotropic kernel K'_i is γ times the
/// weighted mean distance of the points to the fitted line (§4.1).
pub const GAMMA: f32 = std::f32::consts::SQRT_2;

/// The smallest short radius, in pixels. A sharp edge's points lie within
/// half a pixel of the line, which would make an ellipse thinner than the
/// pixel grid can sample; the clamp keeps every K'_i at least one pixel wide.
pub const MIN_SHORT_RADIUS: f32 = 1.0;

/// The pixel offsets of a disk of radius h, as one span of x per row.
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
    /// Weights of the large disk's pixels, row after row.
    weights: Vec<f32>,
    /// Per row: (start in `weights`, dx of its first pixel, dy, small-disk
    /// span as offsets within the row, empty when lo > hi).
    rows: Vec<(usize, f32, f32, usize, usize)>,
}

/// Σw, Σw·x and Σw·x² over a row of weights whose first x is `x0`, in four
/// independent lanes so that the compiler can vectorise it.
#[inline(always)]
fn row_sums(w: &[f32], x0: f32) -> [f32; 3] {
    let mut acc = [[0f32; 4]; 3];
    let chunks = w.chunks_exact(4);
    let rest = chunks.remainder();
    let mut base = x0;
    for ch in chunks {
        for l in 0..4 {
            let fx = base + l as f32;
            acc[0][l] += ch[l];
            acc[1][l] += ch[l] * fx;
            acc[2][l] += ch[l] * fx * fx;
        }
        base += 4.0;
    }
    for (l, &wl) in rest.iter().enumerate() {
        let fx = base + l as f32;
        acc[0][l] += wl;
        acc[1][l] += wl * fx;
        acc[2][l] += wl * fx * fx;
    }
    acc.map(|a| (a[0] + a[1]) + (a[2] + a[3]))
}

/// Σ w·|n·(x, y) − offset| over a row of weights whose first x is `x0`.
#[inline(always)]
fn row_abs_distance(w: &[f32], x0: f32, y: f32, n: [f32; 2], offset: f32) -> f32 {
    let mut acc = [0f32; 4];
    let ry = n[1] * y - offset;
    let chunks = w.chunks_exact(4);
    let rest = chunks.remainder();
    let mut base = x0;
    for ch in chunks {
        for l in 0..4 {
            acc[l] += ch[l] * (n[0] * (base + l as f32) + ry).abs();
        }
        base += 4.0;
    }
    for (l, &wl) in rest.iter().enumerate() {
        acc[l] += wl * (n[0] * (base + l as f32) + ry).abs();
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// Fits the line of pixel (x, y) in the disks of radius h_d and h_b at once
/// (`small` must not be larger than `large`), weighting each neighbour p_j
/// by eq. (2): w_i(p_j) = ĝ_j · max(g_i·g_j / (|g_i||g_j|), 0). Each result
/// is `None` where every weight is zero (no gradient at p_i, or none alike
/// around it).
pub fn fit_two(
    grad: &Gradient,
    x: usize,
    y: usize,
    small: &Disk,
    large: &Disk,
    scratch: &mut FitScratch,
) -> (Option<LineFit>, Option<LineFit>) {
    let (w, h) = (grad.width as i32, grad.height as i32);
    let ui = grad.dir[y * grad.width + x];
    if ui == [0.0, 0.0] {
        return (None, None);
    }
    let (xi, yi) = (x as i32, y as i32);
    let small_r = small.radius.floor() as i32;
    let (mut ms, mut ml) = ([0f32; 6], [0f32; 6]);
    scratch.weights.clear();
    scratch.rows.clear();
    for &(dy, dx0, dx1) in &large.rows {
        let yy = yi + dy;
        if yy < 0 || yy >= h {
            continue;
        }
        let lo = (xi + dx0).max(0);
        let hi = (xi + dx1).min(w - 1);
        if lo > hi {
            continue;
        }
        let base = yy as usize * grad.width;
        let dirs = &grad.dir[base + lo as usize..=base + hi as usize];
        let mags = &grad.mag[base + lo as usize..=base + hi as usize];
        let start = scratch.weights.len();
        scratch.weights.extend(
            dirs.iter()
                .zip(mags)
                .map(|(uj, &gj)| gj * (ui[0] * uj[0] + ui[1] * uj[1]).max(0.0)), // eq. (2)
        );
        let row = &scratch.weights[start..];
        let (fx0, fy) = ((lo - xi) as f32, dy as f32);
        let add = |m: &mut [f32; 6], [s0, s1, s2]: [f32; 3]| {
            m[0] += s0;
            m[1] += s1;
            m[2] += fy * s0;
            m[3] += s2;
            m[4] += fy * s1;
            m[5] += fy * fy * s0;
        };
        add(&mut ml, row_sums(row, fx0));
        // The small disk's span in this row, as offsets within the row.
        let (mut s_lo, mut s_hi) = (1, 0);
        if dy.abs() <= small_r {
            let (_, sdx0, sdx1) = small.rows[(dy + small_r) as usize];
            let a = ((xi + sdx0).max(lo) - lo) as usize;
            let b = (xi + sdx1).min(hi) - lo;
            if b >= a as i32 {
                (s_lo, s_hi) = (a, b as usize);
                add(&mut ms, row_sums(&row[s_lo..=s_hi], fx0 + s_lo as f32));
            }
        }
        scratch.rows.push((start, fx0, fy, s_lo, s_hi));
    }
    let fs = finish(&ms, small.radius, scratch, true);
    let fl = finish(&ml, large.radius, scratch, false);
    (fs, fl)
}

/// Fits the line of pixel (x, y) over one `disk` (see [`fit_two`]).
pub fn fit_line(grad: &Gradient, x: usize, y: usize, disk: &Disk) -> Option<LineFit> {
    fit_two(grad, x, y, disk, disk, &mut FitScratch::default()).1
}

/// The line through the weighted mean along the smallest principal axis,
/// its error (eq. (1)) and the short radius of K'_i, from the moments and
/// the weights kept in `scratch` (the small disk's spans if `small`).
fn finish(m: &[f32; 6], radius: f32, scratch: &FitScratch, small: bool) -> Option<LineFit> {
    let [s0, sx, sy, sxx, sxy, syy] = *m;
    if s0 <= f32::EPSILON {
        return None;
    }
    let (mx, my) = (sx / s0, sy / s0);
    let cxx = (sxx / s0 - mx * mx).max(0.0);
    let cxy = sxy / s0 - mx * my;
    let cyy = (syy / s0 - my * my).max(0.0);
    let (lambda_min, n) = smallest_eigen(cxx, cxy, cyy);
    // eq. (1): E = (1/h²) Σ w (nᵀp + d)² / Σ w, which is the smallest
    // eigenvalue of the weighted covariance over h², as the total-least-
    // squares line passes through the weighted mean.
    let error = (lambda_min / (radius * radius)).clamp(0.0, 1.0);
    let offset = n[0] * mx + n[1] * my;
    let mut dist = 0.0f32;
    for (k, &(start, fx0, fy, s_lo, s_hi)) in scratch.rows.iter().enumerate() {
        let end = scratch
            .rows
            .get(k + 1)
            .map_or(scratch.weights.len(), |r| r.0);
        let row = &scratch.weights[start..end];
        if small {
            if s_lo <= s_hi {
                dist += row_abs_distance(&row[s_lo..=s_hi], fx0 + s_lo as f32, fy, n, offset);
            }
        } else {
            dist += row_abs_distance(row, fx0, fy, n, offset);
        }
    }
    Some(LineFit {
        error,
        normal: n,
        centre: [mx, my],
        short_radius: (GAMMA * dist / s0).clamp(MIN_SHORT_RADIUS, radius),
    })
}

/// The smaller eigenvalue of the symmetric 2×2 matrix [[a, b], [b, c]] and
/// its unit eigenvector.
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
    let v = if n1 >= n2 {
        [v1[0] / n1, v1[1] / n1]
    } else {
        [v2[0] / n2, v2[1] / n2]
    };
    if n1.max(n2) <= f32::EPSILON * (a.abs() + c.abs()).max(f32::MIN_POSITIVE) {
        // Isotropic: every direction is an eigenvector.
        return (lambda, if a <= c { [1.0, 0.0] } else { [0.0, 1.0] });
    }
    (lambda, v)
}

#[cfg(test)]
mod tests {
    use super::super::gradient::sobel;
    use super::*;

    #[test]
    fn disk_contains_exactly_the_points_within_h() {
        let d = Disk::new(3.0);
        let count: i32 = d.rows.iter().map(|r| r.2 - r.1 + 1).sum();
        let brute = (-3..=3)
            .flat_map(|y| (-3..=3).map(move |x| (x, y)))
            .filter(|(x, y)| x * x + y * y <= 9)
            .count();
        assert_eq!(count as usize, brute);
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
        let fit = fit_line(&g, 10, 10, &Disk::new(7.0)).unwrap();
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
        let d = Disk::new(5.0);
        let e_straight = fit_line(&sobel(&straight, w, h), 10, 10, &d).unwrap().error;
        let e_corner = fit_line(&sobel(&corner, w, h), 10, 10, &d).unwrap().error;
        assert!(e_corner > 2.0 * e_straight, "{e_corner} vs {e_straight}");
    }

    #[test]
    fn joint_fit_equals_separate_fits() {
        let (w, h) = (25, 25);
        let lum: Vec<f32> = (0..w * h)
            .map(|i| (((i % w) as f32 * 0.7).sin() * ((i / w) as f32 * 0.4).cos()) * 0.5 + 0.5)
            .collect();
        let g = sobel(&lum, w, h);
        let (small, large) = (Disk::new(3.0), Disk::new(7.0));
        let mut scratch = FitScratch::default();
        for (x, y) in [(12, 12), (1, 2), (24, 20)] {
            let (a, b) = fit_two(&g, x, y, &small, &large, &mut scratch);
            let (a1, b1) = (fit_line(&g, x, y, &small), fit_line(&g, x, y, &large));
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
        assert!(fit_line(&g, 2, 2, &Disk::new(3.0)).is_none());
    }
}
