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

/// Pixels a splat writes at a time: a splat covers its ellipse's bounding
/// box in whole blocks of this many pixels, so the inner loop has no scalar
/// tail (most boxes are 3–15 px wide).
pub const SPLAT_LANES: usize = 8;

/// A window of an accumulation buffer: `width` columns (the image's) and the
/// rows `y0 ..` of the image that it holds.
pub struct Accumulator<'a> {
    /// Row-major values, `stride` per row.
    pub values: &'a mut [f32],
    /// Image width.
    pub width: usize,
    /// Values per row: at least `width + SPLAT_LANES − 1`, so that a splat's
    /// last block never runs into the next row. The extra columns are
    /// scratch.
    pub stride: usize,
    /// First image row held.
    pub y0: i32,
    /// Number of rows held.
    pub rows: i32,
    /// Image height, to clip at the bottom edge.
    pub image_height: i32,
}

/// What bounds a splat's ellipse besides its centre: its half-extents in y
/// and x and 1/s², the square roots and the division of a splat. Made for
/// the eight fits of a block at once by [`Reach::of_lanes`] (one vector
/// root for eight).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reach {
    /// Half the height of the ellipse's bounding box.
    pub ey: f32,
    /// Half its width.
    pub ex: f32,
    /// 1/s², s the short radius.
    pub inv_s2: f32,
}

impl Reach {
    /// The reach of the ellipse of `fit` with long radius `h`.
    #[inline(always)]
    pub fn of(fit: &LineFit, h: f32) -> Reach {
        Reach::of_lanes([Some(fit)], h)[0]
    }

    /// [`Reach::of`] of N fits, lane by lane (each lane's bits those of its
    /// fit alone); a lane with no fit gets the reach of a unit circle's
    /// fit, which no splat uses.
    #[inline(always)]
    pub fn of_lanes<const N: usize>(fits: [Option<&LineFit>; N], h: f32) -> [Reach; N] {
        let (mut nx, mut ny, mut s) = ([1.0f32; N], [0.0f32; N], [1.0f32; N]);
        for (l, fit) in fits.iter().enumerate() {
            if let Some(f) = fit {
                (nx[l], ny[l], s[l]) = (f.normal[0], f.normal[1], f.short_radius);
            }
        }
        let (nx, ny, s) = (Lanes(nx), Lanes(ny), Lanes(s));
        // The tangent (−n_y, n_x).
        let (tx, ty) = (ny * Lanes::splat(-1.0), nx);
        let hh = Lanes::splat(h * h);
        let ey = (hh * ty * ty + s * s * ny * ny).sqrt();
        let ex = (hh * tx * tx + s * s * nx * nx).sqrt();
        let inv_s2 = Lanes::splat(1.0) / (s * s);
        std::array::from_fn(|l| Reach {
            ey: ey.0[l],
            ex: ex.0[l],
            inv_s2: inv_s2.0[l],
        })
    }
}

/// Adds `weight` · L_i(x, h) of eq. (3) to every pixel x inside K'_i of the
/// pixel (px, py):
/// L_i(x, h) = φ_i(x − c_i) · (h² − ((x − c_i)·n_i)²) / h².
/// The ellipse has the long radius h along the line and the short radius of
/// `fit` along n_i; pixel centres are sampled. `reach` is [`Reach::of`]
/// the fit (made for eight fits at once in the fields).
#[inline(always)]
pub fn splat(
    acc: &mut Accumulator,
    px: usize,
    py: usize,
    fit: &LineFit,
    h: f32,
    reach: &Reach,
    weight: f32,
) {
    let [nx, ny] = fit.normal;
    let (tx, ty) = (-ny, nx);
    let (cx, cy) = (px as f32 + fit.centre[0], py as f32 + fit.centre[1]);
    let Some(SplatBox { x0, y0, y1, blocks }) = SplatBox::of(acc, (cx, cy), reach) else {
        return;
    };
    let inv_h2 = 1.0 / (h * h);
    let inv_s2 = reach.inv_s2;
    let box_lanes = SplatLanes {
        top: y0,
        cy,
        ty,
        ny,
        dx0: x0 as f32 - cx,
        // Opaque to the optimiser: with the lane offsets known, it builds
        // each block's x offsets lane by lane (a dozen shuffles a block)
        // instead of one broadcast and one vector add.
        off: std::hint::black_box(Lanes(std::array::from_fn(|k| k as f32))),
        tx: Lanes::splat(tx),
        nx: Lanes::splat(nx),
        ih2: Lanes::splat(inv_h2),
        is2: Lanes::splat(inv_s2),
        weight: Lanes::splat(weight),
    };
    // The box's rows, cut from the buffer once: indexing each row on its
    // own cost as much as evaluating its one or two blocks.
    let span = SPLAT_LANES * blocks;
    let first = (y0 - acc.y0) as usize * acc.stride + x0 as usize;
    let last = first + (y1 - y0) as usize * acc.stride;
    let rows = &mut acc.values[first..last + span];
    // The box in strips of at most two blocks (a box of the default kernels
    // is never wider), each pixel still getting its one addition.
    let mut block = 0;
    while block < blocks {
        let strip = &mut rows[SPLAT_LANES * block..];
        if blocks - block >= 2 {
            splat_strip::<2>(strip, acc.stride, block, &box_lanes);
            block += 2;
        } else {
            splat_strip::<1>(strip, acc.stride, block, &box_lanes);
            block += 1;
        }
    }
}

/// The pixels a splat evaluates: its ellipse's bounding box, clipped to
/// the accumulator's rows and the image. Every row is evaluated over the
/// same whole number of eight-pixel blocks from its left edge, which keeps
/// the loop free of branches that depend on the row. Pixels of the box
/// outside the ellipse have r ≥ 1, where φ = 0: they add exactly 0.
struct SplatBox {
    /// Left column, top and bottom rows.
    x0: i32,
    y0: i32,
    y1: i32,
    /// Blocks of [`SPLAT_LANES`] pixels across.
    blocks: usize,
}

impl SplatBox {
    /// The box of the ellipse centred at (cx, cy) with half-extents
    /// `reach`; none when nothing of it is inside.
    #[inline(always)]
    fn of(acc: &Accumulator, (cx, cy): (f32, f32), reach: &Reach) -> Option<SplatBox> {
        let y0 = ceil_i32(cy - reach.ey).max(acc.y0).max(0);
        let y1 = floor_i32(cy + reach.ey)
            .min(acc.y0 + acc.rows - 1)
            .min(acc.image_height - 1);
        let x0 = ceil_i32(cx - reach.ex).max(0);
        let x1 = floor_i32(cx + reach.ex).min(acc.width as i32 - 1);
        let blocks = ((x1 - x0) as usize) / SPLAT_LANES + 1;
        (x0 <= x1 && y0 <= y1).then_some(SplatBox { x0, y0, y1, blocks })
    }
}

/// What every block of one splat's box reads.
struct SplatLanes {
    /// The box's top row.
    top: i32,
    /// The ellipse's centre's y, and the y of its tangent and its normal.
    cy: f32,
    ty: f32,
    ny: f32,
    /// The box's left column less the centre's x.
    dx0: f32,
    /// 0, 1, … : the lanes' columns within a block.
    off: Lanes<SPLAT_LANES>,
    /// The x of the tangent and of the normal.
    tx: Lanes<SPLAT_LANES>,
    nx: Lanes<SPLAT_LANES>,
    /// 1/h² and 1/s².
    ih2: Lanes<SPLAT_LANES>,
    is2: Lanes<SPLAT_LANES>,
    weight: Lanes<SPLAT_LANES>,
}

/// Adds one splat to `B` blocks of every row of `rows` (rows `stride`
/// apart, the first the box's top row), the blocks numbered from `block`
/// in the box. The x offsets of a block, and their products with the
/// tangent and the normal, are the same in every row, so they are made
/// once.
#[inline(always)]
fn splat_strip<const B: usize>(rows: &mut [f32], stride: usize, block: usize, l: &SplatLanes) {
    let dx: [Lanes<SPLAT_LANES>; B] =
        std::array::from_fn(|k| Lanes::splat(l.dx0 + (SPLAT_LANES * (block + k)) as f32) + l.off);
    let along: [Lanes<SPLAT_LANES>; B] = std::array::from_fn(|k| dx[k] * l.tx);
    let across: [Lanes<SPLAT_LANES>; B] = std::array::from_fn(|k| dx[k] * l.nx);
    for (y, row) in (l.top..).zip(rows.chunks_mut(stride)) {
        let dy = y as f32 - l.cy;
        let (uy, vy) = (Lanes::splat(dy * l.ty), Lanes::splat(dy * l.ny));
        let row = &mut row[..SPLAT_LANES * B];
        for k in 0..B {
            let values = &mut row[SPLAT_LANES * k..SPLAT_LANES * (k + 1)];
            let u = along[k] + uy;
            let v = across[k] + vy;
            let vv = v * v;
            let r2 = u * u * l.ih2 + vv * l.is2;
            let phi = r2.sqrt().map(phi);
            let add = l.weight * phi * (Lanes::splat(1.0) - vv * l.ih2); // eq. (3)
            (Lanes::<SPLAT_LANES>::load(values) + add).store(values);
        }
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
        splat(
            &mut acc,
            px,
            py,
            fit,
            radius,
            &Reach::of(fit, radius),
            weight,
        );
        move |x, y| buf[y * stride + x]
    }

    #[test]
    fn the_reach_of_eight_fits_at_once_is_each_fit_s_own() {
        // Normals round the circle (axis-aligned ones among them, whose
        // tangent has a zero coordinate), short radii from the clamp's 1 up
        // to h, and two lanes with no fit.
        let fits: Vec<Option<LineFit>> = (0..8)
            .map(|l| {
                let angle =
                    l as f32 * std::f32::consts::FRAC_PI_4 + if l % 3 == 0 { 0.0 } else { 0.1 };
                (l % 4 != 3).then(|| LineFit {
                    error: 0.2,
                    normal: [angle.cos(), angle.sin()],
                    centre: [0.1, -0.2],
                    short_radius: 1.0 + 0.77 * l as f32,
                })
            })
            .collect();
        for h in [3.0f32, 7.0, 5.5] {
            let lanes = Reach::of_lanes::<8>(std::array::from_fn(|l| fits[l].as_ref()), h);
            for (fit, reach) in fits.iter().zip(lanes) {
                if let Some(fit) = fit {
                    // What the scalar splat computed before the lanes.
                    let ([nx, ny], s) = (fit.normal, fit.short_radius);
                    let (tx, ty) = (-ny, nx);
                    let scalar = Reach {
                        ey: (h * h * ty * ty + s * s * ny * ny).sqrt(),
                        ex: (h * h * tx * tx + s * s * nx * nx).sqrt(),
                        inv_s2: 1.0 / (s * s),
                    };
                    assert_eq!(reach, scalar, "{fit:?} at h = {h}");
                    assert_eq!(Reach::of(fit, h), scalar, "{fit:?} at h = {h}");
                }
            }
        }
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
    fn splats_over_their_bounding_box_equal_eq_3_everywhere() {
        // h = 7 gives boxes of one or two blocks; h = 11 and 23, boxes of
        // up to six, drawn in strips of two blocks and of one. Each box is
        // drawn in the middle of the image and near its right edge, where
        // the last block runs past the last column.
        let mut widths = std::collections::BTreeSet::new();
        for radius in [7.0f32, 11.0, 23.0] {
            let (w, h) = (3 * radius as usize + 2, 3 * radius as usize + 2);
            for (k, angle) in [0.0f32, 0.4, 1.1, 2.0, 2.9].into_iter().enumerate() {
                let fit = LineFit {
                    error: 0.1,
                    normal: [angle.cos(), angle.sin()],
                    centre: [0.3 * k as f32 - 0.5, 0.25],
                    short_radius: 1.5 + 0.4 * k as f32 * radius / 7.0,
                };
                for (px, py) in [(w / 2, h / 2), (w - 6, h / 2)] {
                    widths.insert(box_blocks(w, px, &fit, radius));
                    let at = splat_alone((w, h), (px, py), &fit, radius, 0.5);
                    let mut inside = 0;
                    for y in 0..h {
                        for x in 0..w {
                            let (dx, dy) = (
                                x as f32 - px as f32 - fit.centre[0],
                                y as f32 - py as f32 - fit.centre[1],
                            );
                            let v = dx * fit.normal[0] + dy * fit.normal[1];
                            let u = -dx * fit.normal[1] + dy * fit.normal[0];
                            let r = ((u / radius).powi(2) + (v / fit.short_radius).powi(2)).sqrt();
                            let expected = 0.5 * phi(r) * (1.0 - v * v / (radius * radius));
                            let got = at(x, y);
                            assert!(
                                (got - expected).abs() < 1e-5,
                                "h {radius}, {angle} ({x},{y}): {got} vs {expected}"
                            );
                            inside += usize::from(expected > 0.0);
                        }
                    }
                    assert!(
                        inside as f32 > radius * fit.short_radius,
                        "h {radius}: {inside}"
                    );
                }
            }
        }
        // One strip, one of two, two and one, two and two, three of two.
        for blocks in [1, 2, 3, 4, 6] {
            assert!(
                widths.contains(&blocks),
                "no box of {blocks} blocks: {widths:?}"
            );
        }
    }

    /// Blocks of eight pixels across the box of a splat of pixel column
    /// `px` in a `w`-wide image, as [`splat`] counts them.
    fn box_blocks(w: usize, px: usize, fit: &LineFit, h: f32) -> usize {
        let mut values = vec![0.0; 3 * (w + SPLAT_LANES)];
        let acc = Accumulator {
            values: &mut values,
            width: w,
            stride: w + SPLAT_LANES,
            y0: 0,
            rows: 3,
            image_height: 3,
        };
        let centre = (px as f32 + fit.centre[0], 1.0);
        SplatBox::of(&acc, centre, &Reach::of(fit, h)).map_or(0, |b| b.blocks)
    }

    /// eq. (3) over the box as the splat first computed it: every row
    /// indexed on its own, every block's offsets made in the row, one pixel
    /// at a time. The splat must keep its bits.
    fn splat_row_by_row(acc: &mut Accumulator, (px, py): (usize, usize), fit: &LineFit, h: f32) {
        let [nx, ny] = fit.normal;
        let (tx, ty) = (-ny, nx);
        let (cx, cy) = (px as f32 + fit.centre[0], py as f32 + fit.centre[1]);
        let reach = Reach::of(fit, h);
        let Some(SplatBox { x0, y0, y1, blocks }) = SplatBox::of(acc, (cx, cy), &reach) else {
            return;
        };
        let (inv_h2, dx0) = (1.0 / (h * h), x0 as f32 - cx);
        for y in y0..=y1 {
            let dy = y as f32 - cy;
            let start = (y - acc.y0) as usize * acc.stride + x0 as usize;
            for block in 0..blocks {
                for k in 0..SPLAT_LANES {
                    let dx = (dx0 + (SPLAT_LANES * block) as f32) + k as f32;
                    let u = dx * tx + dy * ty;
                    let v = dx * nx + dy * ny;
                    let vv = v * v;
                    let r2 = u * u * inv_h2 + vv * reach.inv_s2;
                    let add = 0.5 * phi(r2.sqrt()) * (1.0 - vv * inv_h2);
                    acc.values[start + SPLAT_LANES * block + k] += add;
                }
            }
        }
    }

    #[test]
    fn splats_keep_the_bits_of_the_row_by_row_loop() {
        // Windows of a 61-row image whose splats run off the top and the
        // bottom of the window and of the image; boxes of one to six blocks.
        let (w, image_h) = (70usize, 61i32);
        for (y0, rows) in [(0, 61), (-20, 40), (25, 36)] {
            let stride = w + SPLAT_LANES;
            let (mut a, mut b) = (
                vec![0.0f32; rows as usize * stride],
                vec![0.0f32; rows as usize * stride],
            );
            let mut count = 0;
            for (k, angle) in (0..23).map(|k| (k, k as f32 * 0.29)) {
                for radius in [3.0f32, 7.0, 11.0, 23.0] {
                    let fit = LineFit {
                        error: 0.2,
                        normal: [angle.cos(), angle.sin()],
                        centre: [0.37 * (k % 5) as f32 - 0.8, 0.21 * (k % 7) as f32 - 0.6],
                        short_radius: 1.0 + (k % 4) as f32 * radius / 4.0,
                    };
                    let at = ((k * 13) % w, (k * 7) % image_h as usize);
                    let window = |values| Accumulator {
                        values,
                        width: w,
                        stride,
                        y0,
                        rows,
                        image_height: image_h,
                    };
                    let reach = Reach::of(&fit, radius);
                    splat(&mut window(&mut a), at.0, at.1, &fit, radius, &reach, 0.5);
                    splat_row_by_row(&mut window(&mut b), at, &fit, radius);
                    count += 1;
                }
            }
            assert_eq!(count, 92);
            assert!(a.iter().any(|&v| v > 0.0), "window {y0}");
            for (i, (x, y)) in a.iter().zip(&b).enumerate() {
                assert_eq!(x.to_bits(), y.to_bits(), "window {y0}, value {i}");
            }
        }
    }
}
