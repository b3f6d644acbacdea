//! The two line fits of [`super::fit::fit_two`] (eqs. (1)–(2)) for
//! [`LANES`] neighbouring pixels of a row at once: each step over the
//! kernel's offsets is one vector operation across the pixels, on values
//! read from contiguous memory (docs/ARCHITECTURE.md, "CPU speed").
//!
//! Every pixel's sums are taken in the same order and with the same
//! operations as [`super::fit::fit_two`]'s, so the fits are the same, bit
//! for bit (a test below checks it).

use super::fit::{has_weights, short_radius, Kernels, Line, LineFit};
use super::gradient::Gradient;
use super::simd::{F32x8, Lanes};

/// Pixels fitted at once: eight f32 lanes fill an AVX2 register (two SSE2
/// registers on the baseline build).
pub const LANES: usize = 8;

/// The gradient of some rows of the image as separate planes (magnitude,
/// direction x, direction y), with a frame of zero gradient around them,
/// so that a kernel near the border reads zero weights instead of testing
/// bounds: a neighbour outside the image has weight 0 in
/// [`super::fit::fit_two`] too. The direction is zero wherever the
/// magnitude is (which changes no weight of eq. (2): the magnitude
/// multiplies it). One band of the fields makes its own, so that the planes
/// never exist for the whole image at once.
pub struct PaddedGradient {
    /// Padded row length.
    stride: usize,
    /// Frame width on the left, and the rows kept above the first row.
    pad: usize,
    /// The first image row fitted from these planes.
    first_row: usize,
    mag: Vec<f32>,
    dir_x: Vec<f32>,
    dir_y: Vec<f32>,
}

impl PaddedGradient {
    /// The planes of `grad` that the fits of rows `rows` read, framed wide
    /// enough for `kernels`.
    pub fn new(grad: &Gradient, kernels: &Kernels, rows: std::ops::Range<usize>) -> PaddedGradient {
        let pad = kernels.reach_pixels();
        let stride = Self::stride(grad.width, kernels);
        let count = rows.len() + 2 * pad;
        let mut mag = vec![0.0f32; stride * count];
        let mut dir_x = vec![0.0f32; stride * count];
        let mut dir_y = vec![0.0f32; stride * count];
        let first = rows.start.saturating_sub(pad);
        let last = (rows.end + pad).min(grad.height);
        for y in first..last {
            let src = y * grad.width;
            let dst = (y + pad - rows.start) * stride + pad;
            for x in 0..grad.width {
                let (g, d) = (grad.mag[src + x], grad.dir[src + x]);
                if g != 0.0 {
                    mag[dst + x] = g;
                    dir_x[dst + x] = d[0];
                    dir_y[dst + x] = d[1];
                }
            }
        }
        PaddedGradient {
            stride,
            pad,
            first_row: rows.start,
            mag,
            dir_x,
            dir_y,
        }
    }

    /// The index of image pixel (x, y) in the padded planes.
    fn index(&self, x: usize, y: usize) -> usize {
        (y + self.pad - self.first_row) * self.stride + x + self.pad
    }

    /// The padded row length for an image `width` pixels wide: the frame
    /// on both sides, and on the right the lanes of a last block that run
    /// past the image's width.
    fn stride(width: usize, kernels: &Kernels) -> usize {
        width + 2 * kernels.reach_pixels() + LANES
    }

    /// The kernel's offsets as index offsets in the padded planes of an
    /// image `width` pixels wide (the same for every band).
    pub fn offsets(width: usize, kernels: &Kernels) -> Vec<isize> {
        let stride = Self::stride(width, kernels) as isize;
        kernels
            .offsets()
            .map(|[dx, dy]| dy as isize * stride + dx as isize)
            .collect()
    }

    /// The eight values of `plane` from index `at`.
    #[inline(always)]
    fn lanes(plane: &[f32], at: usize) -> F32x8 {
        F32x8::load(&plane[at..])
    }
}

/// Reusable storage for the weights of one block: one lane vector per
/// offset of the large kernel.
#[derive(Default)]
pub struct BlockScratch {
    weights: Vec<F32x8>,
}

/// The fits at h_d and h_b of one pixel.
pub type PixelFits = (Option<LineFit>, Option<LineFit>);

/// Fits the pixels (x0 .. x0 + LANES, y) of `grad` at both kernel sizes;
/// lanes past the image's right edge, and pixels with no gradient, get no
/// fits. `offsets` are [`PaddedGradient::offsets`] of `kernels`.
#[inline(always)]
pub fn fit_block(
    grad: &PaddedGradient,
    kernels: &Kernels,
    offsets: &[isize],
    (x0, y): (usize, usize),
    scratch: &mut BlockScratch,
) -> [PixelFits; LANES] {
    let centre = grad.index(x0, y);
    // u_i, the unit gradient of each pixel: (0, 0) where it has none (and
    // past the edge), which makes every weight of its kernel zero.
    let u = (
        PaddedGradient::lanes(&grad.dir_x, centre),
        PaddedGradient::lanes(&grad.dir_y, centre),
    );
    let n = kernels.len();
    let ns = kernels.small_count;
    scratch.weights.resize(n, F32x8::splat(0.0));
    let weights = &mut scratch.weights[..n];
    let mut m = [F32x8::splat(0.0); 6];
    let (ws, wl) = weights.split_at_mut(ns);
    let (os, ol) = offsets[..n].split_at(ns);
    let (ts, tl) = kernels.terms[..n].split_at(ns);
    accumulate(grad, centre, u, (os, ts, ws), &mut m);
    // The small fits are finished before the large kernel's sums begin:
    // their lines held in registers across that loop left it too few for
    // its own sums, which then went through memory at every offset.
    let small = lines(&m, kernels.small_radius);
    let small_dist = distance_sums(&small, ws, kernels);
    let small = small.fits(small_dist, kernels.small_radius);
    accumulate(grad, centre, u, (ol, tl, wl), &mut m);
    let large = lines(&m, kernels.large_radius);
    let large_dist = distance_sums(&large, weights, kernels);
    let large = large.fits(large_dist, kernels.large_radius);
    let mut fits = [(None, None); LANES];
    for (l, fit) in fits.iter_mut().enumerate() {
        *fit = (small[l], large[l]);
    }
    fits
}

/// Adds to the moments `m` the weighted terms of each offset in `offsets`
/// (index offsets from `centre`, their moment `terms`), with the weights of
/// eq. (2) for the unit gradients `u`, and keeps the weights.
#[inline(always)]
fn accumulate(
    grad: &PaddedGradient,
    centre: usize,
    (ux, uy): (F32x8, F32x8),
    (offsets, terms, weights): (&[isize], &[[f32; 6]], &mut [F32x8]),
    m: &mut [F32x8; 6],
) {
    // The kernel's square around the block in each plane, and every offset
    // clamped into it (a no-op: the frame holds the whole kernel), so that
    // the compiler sees each load in bounds and checks only the windows.
    let reach = grad.pad * grad.stride + grad.pad;
    let span = 2 * reach;
    let first = centre - reach;
    let window = first..first + span + LANES;
    let (mag, dir_x, dir_y) = (
        &grad.mag[window.clone()],
        &grad.dir_x[window.clone()],
        &grad.dir_y[window],
    );
    // The sums in a local copy: summed through `m` itself, half of them
    // were read from and written back to memory at every offset.
    let mut sums = *m;
    for ((&off, t), wk) in offsets.iter().zip(terms).zip(weights) {
        let at = reach.wrapping_add_signed(off).min(span);
        let gm = PaddedGradient::lanes(mag, at);
        let gx = PaddedGradient::lanes(dir_x, at);
        let gy = PaddedGradient::lanes(dir_y, at);
        let w = gm * (ux * gx + uy * gy).max_zero(); // eq. (2)
        *wk = w;
        for (mq, &tq) in sums.iter_mut().zip(t) {
            *mq = *mq + w * F32x8::splat(tq);
        }
    }
    // Handed back opaquely: when the optimiser followed the sums into the
    // lane-by-lane reads of `lines`, it split this loop into 128-bit halves.
    *m = std::hint::black_box(sums);
}

/// The lines of [`LANES`] pixels, one lane each, kept apart by quantity
/// so that what follows them vectorises too.
struct LaneLines {
    /// Whether the lane has a line (its weights do not sum to zero).
    valid: [bool; LANES],
    error: F32x8,
    /// The unit normal; 0 in a lane with no line.
    normal: [F32x8; 2],
    centre: [F32x8; 2],
    /// n · centre; 0 in a lane with no line.
    offset: F32x8,
    weight_sum: F32x8,
}

impl LaneLines {
    /// The fits of the lanes that have a line, given their distance sums
    /// (the lane-wise [`Line::with_distance_sum`]).
    #[inline(always)]
    fn fits(&self, dist: F32x8, radius: f32) -> [Option<LineFit>; LANES] {
        let mut short = [0.0f32; LANES];
        for (l, r) in short.iter_mut().enumerate() {
            *r = short_radius(dist.0[l], self.weight_sum.0[l], radius);
        }
        let mut fits = [None; LANES];
        for (l, fit) in fits.iter_mut().enumerate() {
            if self.valid[l] {
                *fit = Some(LineFit {
                    error: self.error.0[l],
                    normal: [self.normal[0].0[l], self.normal[1].0[l]],
                    centre: [self.centre[0].0[l], self.centre[1].0[l]],
                    short_radius: short[l],
                });
            }
        }
        fits
    }
}

/// Each lane's line from its moments: [`Line::of_moments`], computed for
/// every lane at once (it has no branch, so the lane loop vectorises).
#[inline(always)]
fn lines(m: &[F32x8; 6], radius: f32) -> LaneLines {
    let mut parts = [[0.0f32; LANES]; 6];
    let mut valid = [false; LANES];
    for l in 0..LANES {
        let line = Line::of_moments_unchecked(&std::array::from_fn(|q| m[q].0[l]), radius);
        valid[l] = has_weights(m[0].0[l]);
        let keep = |v: f32| if valid[l] { v } else { 0.0 };
        let values = [
            line.error,
            keep(line.normal[0]),
            keep(line.normal[1]),
            line.centre[0],
            line.centre[1],
            keep(line.offset),
        ];
        for (part, v) in parts.iter_mut().zip(values) {
            part[l] = v;
        }
    }
    let [error, nx, ny, mx, my, offset] = parts.map(Lanes);
    LaneLines {
        valid,
        error,
        normal: [nx, ny],
        centre: [mx, my],
        offset,
        weight_sum: m[0],
    }
}

/// Σ w·|n·p − offset| of each lane over the first `weights.len()` offsets,
/// in the four partial sums (offset k into sum k mod 4, the tail into the
/// first) that [`super::fit`]'s scalar distance sum uses.
#[inline(always)]
fn distance_sums(lines: &LaneLines, weights: &[F32x8], kernels: &Kernels) -> F32x8 {
    let ([nx, ny], offset) = (lines.normal, lines.offset);
    // The offsets cut to the weights' length once, so that the reads below
    // need no bounds checks of their own.
    let (dx, dy) = (&kernels.dx[..weights.len()], &kernels.dy[..weights.len()]);
    let term = |w: F32x8, k: usize| {
        let (dx, dy) = (F32x8::splat(dx[k]), F32x8::splat(dy[k]));
        w * (nx * dx + ny * dy - offset).abs()
    };
    let mut acc = [F32x8::splat(0.0); 4];
    let full = weights.len() / 4 * 4;
    for (k, w4) in weights[..full].chunks_exact(4).enumerate() {
        for (q, &w) in w4.iter().enumerate() {
            acc[q] = acc[q] + term(w, 4 * k + q);
        }
    }
    for (k, &w) in weights.iter().enumerate().skip(full) {
        acc[0] = acc[0] + term(w, k);
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

#[cfg(test)]
mod tests {
    use super::super::fit::{fit_two, FitScratch};
    use super::super::gradient::sobel;
    use super::*;

    #[test]
    fn block_fits_equal_single_pixel_fits_bit_for_bit() {
        // A textured picture with flat patches (no gradient) and a width
        // that leaves a partial last block.
        let (w, h) = (77, 29);
        let lum: Vec<f32> = (0..w * h)
            .map(|i| {
                let (x, y) = ((i % w) as f32, (i / w) as f32);
                if x < 5.0 && y < 6.0 {
                    0.5
                } else {
                    ((x * 0.7).sin() * (y * 0.4).cos()) * 0.5 + 0.5 + 0.01 * x
                }
            })
            .collect();
        let g = sobel(&lum, w, h);
        let kernels = Kernels::new(3.0, 7.0, w);
        // Two bands of planes, as the fields make them.
        let bands = [
            PaddedGradient::new(&g, &kernels, 0..h / 2),
            PaddedGradient::new(&g, &kernels, h / 2..h),
        ];
        let offsets = PaddedGradient::offsets(w, &kernels);
        let mut scratch = BlockScratch::default();
        let mut single = FitScratch::default();
        let mut fitted = 0;
        for y in 0..h {
            for x0 in (0..w).step_by(LANES) {
                let padded = &bands[usize::from(y >= h / 2)];
                let fits = fit_block(padded, &kernels, &offsets, (x0, y), &mut scratch);
                for (l, got) in fits.iter().enumerate() {
                    let x = x0 + l;
                    if x >= w {
                        assert_eq!(*got, (None, None));
                        continue;
                    }
                    let want = if g.mag[y * w + x] == 0.0 {
                        (None, None)
                    } else {
                        fit_two(&g, x, y, &kernels, &mut single)
                    };
                    assert_eq!(*got, want, "pixel {x},{y}");
                    fitted += usize::from(want.1.is_some());
                }
            }
        }
        assert!(fitted > w * h / 2, "{fitted} pixels fitted");
    }
}
