//! Local likelihood functions L_i (eq. (3)) splatted over the anisotropic
//! kernel K'_i, for accumulation into the global likelihood (eqs. (4), (9)).

use super::fit::LineFit;
use super::simd::{max_zero, Lanes};

/// The uniform cubic B-spline basis function, support [−2, 2], peak 2/3.
pub fn cubic_bspline(t: f32) -> f32 {
    let t = t.abs();
    if t < 1.0 {
        2.0 / 3.0 - t * t + 0.5 * t * t * t
    } else if t < 2.0 {
        let u = 2.0 - t;
        u * u * u / 6.0
    } else {
        0.0
    }
}

/// φ_i: the kernel over the ellipse K'_i, 1 at its centre, falling along a
/// uniform cubic B-spline to 0 on its boundary. `r` is the elliptical radius
/// (1 on the boundary); the spline's support [0, 2) is mapped onto [0, 1).
/// Written branch-free, B(t) = ((2 − t)₊³ − 4 (1 − t)₊³) / 6, so that the
/// splat loop vectorises.
#[inline(always)]
pub fn phi(r: f32) -> f32 {
    let t = 2.0 * r;
    let a = max_zero(2.0 - t);
    let b = max_zero(1.0 - t);
    0.25 * (a * a * a - 4.0 * b * b * b)
}

/// ⌈x⌉ without a libm call (baseline x86-64 has no rounding instruction).
#[inline(always)]
fn ceil_i32(x: f32) -> i32 {
    let i = x as i32;
    if (i as f32) < x {
        i + 1
    } else {
        i
    }
}

/// ⌊x⌋ without a libm call.
#[inline(always)]
fn floor_i32(x: f32) -> i32 {
    let i = x as i32;
    if (i as f32) > x {
        i - 1
    } else {
        i
    }
}

/// Pixels a splat writes at a time: spans are padded to a multiple of this
/// so the inner loop has no scalar tail (most spans are 3–15 px long).
pub const SPLAT_LANES: usize = 4;

/// A window of an accumulation buffer: `width` columns (the image's) and the
/// rows `y0 ..` of the image that it holds.
pub struct Accumulator<'a> {
    /// Row-major values, `stride` per row.
    pub values: &'a mut [f32],
    /// Image width.
    pub width: usize,
    /// Values per row: at least `width + SPLAT_LANES − 1`, so that a padded
    /// span never runs into the next row. The extra columns are scratch.
    pub stride: usize,
    /// First image row held.
    pub y0: i32,
    /// Number of rows held.
    pub rows: i32,
    /// Image height, to clip at the bottom edge.
    pub image_height: i32,
}

/// Adds `weight` · L_i(x, h) of eq. (3) to every pixel x inside K'_i of the
/// pixel (px, py):
/// L_i(x, h) = φ_i(x − c_i) · (h² − ((x − c_i)·n_i)²) / h².
/// The ellipse has the long radius h along the line and the short radius of
/// `fit` along n_i; pixel centres are sampled.
#[inline(always)]
pub fn splat(acc: &mut Accumulator, px: usize, py: usize, fit: &LineFit, h: f32, weight: f32) {
    let [nx, ny] = fit.normal;
    let (tx, ty) = (-ny, nx);
    let s = fit.short_radius;
    let cx = px as f32 + fit.centre[0];
    let cy = py as f32 + fit.centre[1];
    let ey = (h * h * ty * ty + s * s * ny * ny).sqrt();
    let y0 = ceil_i32(cy - ey).max(acc.y0).max(0);
    let y1 = floor_i32(cy + ey)
        .min(acc.y0 + acc.rows - 1)
        .min(acc.image_height - 1);
    let (inv_h2, inv_s2) = (1.0 / (h * h), 1.0 / (s * s));
    // r² = (u/h)² + (v/s)² = a·dx² + 2b·dx + c along a row; the row's pixels
    // inside the ellipse are those where that is below 1.
    let a = tx * tx * inv_h2 + nx * nx * inv_s2;
    let b_per_dy = tx * ty * inv_h2 + nx * ny * inv_s2;
    let c_per_dy2 = ty * ty * inv_h2 + ny * ny * inv_s2;
    let inv_a = 1.0 / a;
    let last_x = acc.width as i32 - 1;
    let mut y = y0;
    while y <= y1 {
        // The spans of eight rows at once: the square roots and roundings,
        // which would otherwise stand in each row's way, as vector work.
        let spans = RowSpans::of(y, cx, cy, (a, b_per_dy, c_per_dy2, inv_a));
        let rows = (y1 - y + 1).min(8) as usize;
        for k in 0..rows {
            let y = y + k as i32;
            if spans.disc[k] <= 0.0 {
                continue;
            }
            let x0 = spans.x0[k].max(0);
            let x1 = spans.x1[k].min(last_x);
            if x0 > x1 {
                continue;
            }
            let dy = spans.dy[k];
            row_splat(
                acc,
                (y, dy),
                (x0, x1),
                cx,
                (tx, ty, nx, ny),
                (inv_h2, inv_s2),
                weight,
            );
        }
        y += 8;
    }
}

/// For eight rows from `y`: dy = y − c_y, the discriminant of the row's
/// r² = 1 crossing, and the first and last pixel inside the ellipse.
struct RowSpans {
    dy: [f32; 8],
    disc: [f32; 8],
    x0: [i32; 8],
    x1: [i32; 8],
}

impl RowSpans {
    #[inline(always)]
    fn of(
        y: i32,
        cx: f32,
        cy: f32,
        (a, b_per_dy, c_per_dy2, inv_a): (f32, f32, f32, f32),
    ) -> RowSpans {
        let mut dy = [0.0f32; 8];
        for (k, d) in dy.iter_mut().enumerate() {
            *d = (y + k as i32) as f32 - cy;
        }
        let dyl = Lanes(dy);
        let b = Lanes::splat(b_per_dy) * dyl;
        let c = Lanes::splat(c_per_dy2) * dyl * dyl;
        let disc = b * b - Lanes::splat(a) * (c - Lanes::splat(1.0));
        // NaN where disc < 0: those rows are skipped.
        let root = disc.sqrt();
        let neg_b = b.map(|v| -v);
        let lo = Lanes::splat(cx) + (neg_b - root) * Lanes::splat(inv_a);
        let hi = Lanes::splat(cx) + (neg_b + root) * Lanes::splat(inv_a);
        let mut x0 = [0i32; 8];
        let mut x1 = [0i32; 8];
        for k in 0..8 {
            x0[k] = ceil_i32(lo.0[k]);
            x1[k] = floor_i32(hi.0[k]);
        }
        RowSpans {
            dy,
            disc: disc.0,
            x0,
            x1,
        }
    }
}

/// Adds the splat's values to the pixels x0 ..= x1 of row y (dy = y − c_y).
#[inline(always)]
fn row_splat(
    acc: &mut Accumulator,
    (y, dy): (i32, f32),
    (x0, x1): (i32, i32),
    cx: f32,
    (tx, ty, nx, ny): (f32, f32, f32, f32),
    (inv_h2, inv_s2): (f32, f32),
    weight: f32,
) {
    let row = (y - acc.y0) as usize * acc.stride;
    let len = (x1 - x0 + 1) as usize;
    let padded = len.div_ceil(SPLAT_LANES) * SPLAT_LANES;
    let start = row + x0 as usize;
    let out = &mut acc.values[start..start + padded];
    let (uy, vy) = (dy * ty, dy * ny);
    let dx = x0 as f32 - cx;
    // Every pixel of the span lies inside the ellipse, where φ ≥ 0; one
    // that rounding puts just outside gets φ = 0, and so do the padding
    // pixels past the span's end (r ≥ 1 there): they add exactly 0.
    let span = SpanTerms {
        weight,
        t: (tx, nx),
        at_x0: (uy, vy),
        inv: (inv_h2, inv_s2),
    };
    let (eights, fours) = out.split_at_mut(padded / 8 * 8);
    for (block, values) in eights.chunks_exact_mut(8).enumerate() {
        // Lanes 0–3 and 4–7 are two blocks of SPLAT_LANES: each lane's
        // offset is taken as (dx + 4·block) + k, as it always was.
        let (b0, b1) = (
            dx + (2 * block * SPLAT_LANES) as f32,
            dx + ((2 * block + 1) * SPLAT_LANES) as f32,
        );
        let off = Lanes([b0, b0, b0, b0, b1, b1, b1, b1])
            + Lanes([0.0, 1.0, 2.0, 3.0, 0.0, 1.0, 2.0, 3.0]);
        (Lanes::<8>::load(values) + span.add(off)).store(values);
    }
    if !fours.is_empty() {
        let b = dx + ((padded / 8 * 2) * SPLAT_LANES) as f32;
        let off = Lanes::splat(b) + Lanes([0.0, 1.0, 2.0, 3.0]);
        (Lanes::<4>::load(fours) + span.add(off)).store(fours);
    }
}

/// What a splat adds along one row of its ellipse.
struct SpanTerms {
    weight: f32,
    /// (t_x, n_x): how u and v grow with x.
    t: (f32, f32),
    /// (u, v) at x offset 0 of the row.
    at_x0: (f32, f32),
    /// (1/h², 1/s²).
    inv: (f32, f32),
}

impl SpanTerms {
    /// weight · L_i of eq. (3) at the x offsets `dx` (relative to c_i).
    #[inline(always)]
    fn add<const N: usize>(&self, dx: Lanes<N>) -> Lanes<N> {
        let (tx, nx) = (Lanes::splat(self.t.0), Lanes::splat(self.t.1));
        let u = dx * tx + Lanes::splat(self.at_x0.0);
        let v = dx * nx + Lanes::splat(self.at_x0.1);
        let (inv_h2, inv_s2) = (Lanes::splat(self.inv.0), Lanes::splat(self.inv.1));
        let r2 = u * u * inv_h2 + v * v * inv_s2;
        let phi = r2.sqrt().map(phi);
        Lanes::splat(self.weight) * phi * (Lanes::splat(1.0) - v * v * inv_h2) // eq. (3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernel_peaks_at_centre_and_vanishes_on_boundary() {
        assert!((phi(0.0) - 1.0).abs() < 1e-6);
        assert!(phi(0.5) < phi(0.25));
        assert_eq!(phi(1.0), 0.0);
        assert_eq!(phi(1.5), 0.0);
        // Branch-free φ agrees with the piecewise basis.
        for k in 0..100 {
            let r = k as f32 / 80.0;
            assert!((phi(r) - 1.5 * cubic_bspline(2.0 * r)).abs() < 1e-6, "{r}");
        }
        // The B-spline basis is a partition of unity.
        let sum: f32 = (-3..=3).map(|k| cubic_bspline(0.3 + k as f32)).sum();
        assert!((sum - 1.0).abs() < 1e-6);
    }

    /// The values of one splat of pixel (px, py) into an empty w×h image:
    /// a closure giving the value at (x, y).
    fn splat_alone(
        (w, h): (usize, usize),
        (px, py): (usize, usize),
        fit: &LineFit,
        radius: f32,
        weight: f32,
    ) -> impl Fn(usize, usize) -> f32 {
        let stride = w + SPLAT_LANES;
        let mut buf = vec![0.0; stride * h];
        let mut acc = Accumulator {
            values: &mut buf,
            width: w,
            stride,
            y0: 0,
            rows: h as i32,
            image_height: h as i32,
        };
        splat(&mut acc, px, py, fit, radius, weight);
        move |x, y| buf[y * stride + x]
    }

    #[test]
    fn splat_is_elongated_along_the_line() {
        // Normal along x: the line runs vertically through (15, 15).
        let fit = LineFit {
            error: 0.0,
            normal: [1.0, 0.0],
            centre: [0.0, 0.0],
            short_radius: 2.0,
        };
        let at = splat_alone((31, 31), (15, 15), &fit, 7.0, 1.0);
        assert!((at(15, 15) - 1.0).abs() < 1e-6);
        assert!(at(15, 20) > 0.0, "reaches 5 px along the line");
        assert_eq!(at(17, 15), 0.0, "stops at the short radius across it");
        assert!(at(15, 18) > at(16, 15));
    }

    #[test]
    fn padded_spans_equal_eq_3_everywhere() {
        let (w, h) = (23usize, 23usize);
        for (k, angle) in [0.0f32, 0.4, 1.1, 2.0, 2.9].into_iter().enumerate() {
            let fit = LineFit {
                error: 0.1,
                normal: [angle.cos(), angle.sin()],
                centre: [0.3 * k as f32 - 0.5, 0.25],
                short_radius: 1.5 + 0.4 * k as f32,
            };
            // Near the right edge, so padding runs past the last column.
            let (px, py) = (17, 11);
            let at = splat_alone((w, h), (px, py), &fit, 7.0, 0.5);
            for y in 0..h {
                for x in 0..w {
                    let (dx, dy) = (
                        x as f32 - px as f32 - fit.centre[0],
                        y as f32 - py as f32 - fit.centre[1],
                    );
                    let v = dx * fit.normal[0] + dy * fit.normal[1];
                    let u = -dx * fit.normal[1] + dy * fit.normal[0];
                    let r = ((u / 7.0).powi(2) + (v / fit.short_radius).powi(2)).sqrt();
                    let expected = 0.5 * phi(r) * (1.0 - v * v / 49.0);
                    let got = at(x, y);
                    assert!(
                        (got - expected).abs() < 1e-5,
                        "{angle} ({x},{y}): {got} vs {expected}"
                    );
                }
            }
        }
    }
}
