//! The per-pixel fields of the image paper: fitting errors at two kernel
//! sizes, blurriness (eq. (6)), the composed likelihood (eqs. (7)–(9)) and
//! feature scale (eq. (10)). L is normalised to [0, 1] by its actual minimum
//! and maximum (§8); b and f are not: eqs. (6) and (10) already give values
//! in [0, 1] (the paper says so in §7), and an absolute b or f means the
//! same fitting errors in every photograph, where a min–max normalised one
//! lets the most extreme pixel of each picture decide what f_l, f_h, b_l
//! and b_h mean (docs/ARCHITECTURE.md, "Feature scale and blurriness").

use super::fit::Kernels;
use super::fit_block::{fit_block, BlockScratch, PaddedGradient, LANES};
use super::gradient::Gradient;
use super::likelihood::{splat, Accumulator, Reach, SPLAT_LANES};
use super::simd::{self, Isa};
use rayon::prelude::*;

/// β of eq. (6), which scales the small fitting errors into [0, 1].
pub const BETA: f32 = 3.5;

/// κ, the gain inside the arctan of eq. (10). The text takes
/// f'_i = arctan(E(p_i, h_b) − E(p_i, h_d)) and says f'_i lies in [−1, 1],
/// which arctan alone does not give; we read it as
/// f'_i = (2/π) · arctan(κ · (E_b − E_d)), which lands in (−1, 1) for any
/// difference. κ sets how large a difference counts as a small feature:
/// with κ = 5 and the default f_l = 0.4 (the paper's range is 0.4–0.5) a
/// stroke is omitted when its large kernel's error exceeds the small one's
/// by 0.065 on average, which the fine texture of a photograph does and a
/// curved object outline (a disk of radius 20 px, a face's jaw) does not;
/// f_h = 0.7 is reached where the large kernel fits 0.145 better. κ = 10
/// with f_l = 0.45 omitted about a third of the object outlines of BSDS500
/// photographs (BENCHMARKS.md).
pub const FEATURE_SCALE_GAIN: f32 = 5.0;

/// E(p_i, h) where no line can be fitted (ĝ_i = 0, or no neighbour with a
/// like direction): the largest error. Such pixels then count as fully
/// blurred (b = 1) and of neutral feature scale (f = 1/2), so that in an
/// image with flat areas the min–max normalisation of §8 is spanned by
/// real structure, as it is by noise in a photograph, and a crisp synthetic
/// edge is not mistaken for the blurriest thing in the picture.
pub const NO_LINE_ERROR: f32 = 1.0;

/// Rows of pixels per parallel work item. Fixed, so that summation order,
/// and hence every output bit, is the same for any number of threads.
const BAND_ROWS: usize = 16;

/// Kernel radii of the two-level processing (§4.3); the defaults are
/// [`super::options::ImageOptions`]'s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldParams {
    /// h_d, the small kernel radius (default 3).
    pub small_kernel: f32,
    /// h_b, the large kernel radius (default 7).
    pub large_kernel: f32,
}

/// The fields over an image, row-major, `width`×`height`.
#[derive(Clone, Debug)]
pub struct Fields {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Global likelihood L of eq. (9), normalised to [0, 1].
    pub likelihood: Vec<f32>,
    /// Blurriness b of eq. (6), clamped to [0, 1], not normalised.
    pub blurriness: Vec<f32>,
    /// Feature scale f of eq. (10), in (0, 1), not normalised.
    pub feature_scale: Vec<f32>,
    /// Fitting error E(p, h_d) of eq. (1); [`NO_LINE_ERROR`] where no line could be fitted.
    pub error_small: Vec<f32>,
    /// Fitting error E(p, h_b) of eq. (1); [`NO_LINE_ERROR`] where no line could be fitted.
    pub error_large: Vec<f32>,
}

/// eq. (6): b = β (E_d + w E_b) with w = E_d, clamped to [0, 1].
pub fn blurriness(e_small: f32, e_large: f32) -> f32 {
    (BETA * (e_small + e_small * e_large)).clamp(0.0, 1.0)
}

/// eq. (10): f = (1 − f')/2 with f' = (2/π) arctan(κ (E_b − E_d)); see
/// [`FEATURE_SCALE_GAIN`] for the reading of f'.
pub fn feature_scale(e_small: f32, e_large: f32) -> f32 {
    let f_prime = std::f32::consts::FRAC_2_PI * (FEATURE_SCALE_GAIN * (e_large - e_small)).atan();
    0.5 * (1.0 - f_prime)
}

/// Computes every field of `grad` with the two kernels of `params`.
///
/// Each pixel p_i is fitted at h_d and h_b; its local likelihoods are added to
/// L with the weights of eqs. (7)–(9):
/// L(x) = Σ_i ((1 − b_i) ĝ_i (1 − E_d) L_i(x, h_d) + b_i ĝ_i (1 − E_b) L_i(x, h_b)) / h_b².
/// Pixels with ĝ_i = 0 have no fitted line (every weight of eq. (2) is 0) and
/// add nothing; their E is [`NO_LINE_ERROR`].
pub fn compute_fields(grad: &Gradient, params: &FieldParams) -> Fields {
    compute_fields_on(simd::active(), grad, params)
}

/// [`compute_fields`] with the per-pixel loops compiled for `isa` (the same
/// fields on every instruction set; see [`simd`]).
pub fn compute_fields_on(isa: Isa, grad: &Gradient, params: &FieldParams) -> Fields {
    assemble_on(
        isa,
        &compute_bands_on(isa, grad, params, None),
        grad.width,
        grad.height,
    )
}

/// One band of [`BAND_ROWS`] rows' share of [`compute_fields`]: the splats
/// of its pixels (into its rows and a margin either side) and their fit
/// errors. A caller that keeps them can recompute only the bands a change
/// of the gradient reaches ([`bands_reading`]) and [`assemble`] the same
/// fields, bit for bit, since the bands are summed in the same order.
#[derive(Clone, Debug)]
pub struct Band {
    y0: i32,
    acc: Vec<f32>,
    rows: i32,
    e_small: Vec<f32>,
    e_large: Vec<f32>,
}

/// The bands of `grad`: each computed, or where `reuse` gives a band and
/// says it need not be recomputed, taken from it (the same gradient rows,
/// the same `params`).
pub fn compute_bands(
    grad: &Gradient,
    params: &FieldParams,
    reuse: Option<(&[Band], &[bool])>,
) -> Vec<Band> {
    compute_bands_on(simd::active(), grad, params, reuse)
}

/// [`compute_bands`] with the per-pixel loops compiled for `isa`.
pub fn compute_bands_on(
    isa: Isa,
    grad: &Gradient,
    params: &FieldParams,
    reuse: Option<(&[Band], &[bool])>,
) -> Vec<Band> {
    let (w, h) = (grad.width, grad.height);
    let kernels = Kernels::new(params.small_kernel, params.large_kernel, w);
    let offsets = PaddedGradient::offsets(w, &kernels);
    let bands: Vec<usize> = (0..h.div_ceil(BAND_ROWS)).collect();
    let setup = BandSetup {
        grad,
        radii: (params.small_kernel, params.large_kernel),
        kernels: &kernels,
        offsets: &offsets,
    };
    bands
        .par_iter()
        .map(|&band| {
            if let Some((old, redo)) = reuse {
                if let (Some(b), Some(false)) = (old.get(band), redo.get(band)) {
                    return b.clone();
                }
            }
            simd::run(
                isa,
                #[inline(always)]
                || compute_band(&setup, band),
            )
        })
        .collect()
}

/// What every band of one [`compute_bands_on`] reads.
struct BandSetup<'a> {
    grad: &'a Gradient,
    /// h_d and h_b.
    radii: (f32, f32),
    kernels: &'a Kernels,
    offsets: &'a [isize],
}

/// One band: the fits of its pixels, a block of [`LANES`] at a time, and
/// their splats in pixel order.
#[inline(always)]
fn compute_band(setup: &BandSetup, band: usize) -> Band {
    let BandSetup {
        grad,
        radii: (hd, hb),
        kernels,
        offsets,
    } = *setup;
    let (w, h) = (grad.width, grad.height);
    // A splat reaches at most |c_i| + h ≤ 2h rows from its pixel.
    let margin = (2.0 * hb).ceil() as i32 + 1;
    let inv_hb2 = 1.0 / (hb * hb);
    let stride = w + SPLAT_LANES;
    let by0 = band * BAND_ROWS;
    let by1 = (by0 + BAND_ROWS).min(h);
    let y0 = by0 as i32 - margin;
    let rows = (by1 - by0) as i32 + 2 * margin;
    let mut acc = zeroed_by_writing(rows as usize * stride);
    let mut e_small = vec![NO_LINE_ERROR; (by1 - by0) * w];
    let mut e_large = vec![NO_LINE_ERROR; (by1 - by0) * w];
    let mut scratch = BlockScratch::default();
    let padded = &PaddedGradient::new(grad, kernels, by0..by1);
    let mut accum = Accumulator {
        values: &mut acc,
        width: w,
        stride,
        y0,
        rows,
        image_height: h as i32,
    };
    for y in by0..by1 {
        for x0 in (0..w).step_by(LANES) {
            let row = &grad.mag[y * w + x0..y * w + (x0 + LANES).min(w)];
            if row.iter().all(|&g| g == 0.0) {
                continue;
            }
            let fits = fit_block(padded, kernels, offsets, (x0, y), &mut scratch);
            // The splats' square roots and divisions, eight lanes at once.
            let reach_d = Reach::of_lanes::<LANES>(std::array::from_fn(|l| fits[l].0.as_ref()), hd);
            let reach_b = Reach::of_lanes::<LANES>(std::array::from_fn(|l| fits[l].1.as_ref()), hb);
            let lanes = row.iter().zip(fits).zip(reach_d.iter().zip(&reach_b));
            for (x, ((&g, (fd, fb)), (rd, rb))) in (x0..).zip(lanes) {
                if g == 0.0 {
                    continue;
                }
                let ed = fd.map_or(NO_LINE_ERROR, |f| f.error);
                let eb = fb.map_or(NO_LINE_ERROR, |f| f.error);
                let local = (y - by0) * w + x;
                e_small[local] = ed;
                e_large[local] = eb;
                let b = blurriness(ed, eb);
                if let Some(fit) = fd {
                    let weight = (1.0 - b) * g * (1.0 - ed) * inv_hb2; // eqs. (7), (9)
                    if weight > 0.0 {
                        splat(&mut accum, x, y, &fit, hd, rd, weight);
                    }
                }
                if let Some(fit) = fb {
                    let weight = b * g * (1.0 - eb) * inv_hb2; // eqs. (8), (9)
                    if weight > 0.0 {
                        splat(&mut accum, x, y, &fit, hb, rb, weight);
                    }
                }
            }
        }
    }
    Band {
        y0,
        acc,
        rows,
        e_small,
        e_large,
    }
}

/// Which bands of a `height`-row image must be recomputed when the
/// gradient changed in the rows marked in `changed`: those with a pixel
/// whose fit reads such a row (within floor(h_b) rows; one more is taken).
pub fn bands_reading(changed: &[bool], height: usize, large_kernel: f32) -> Vec<bool> {
    let reach = large_kernel.ceil() as usize + 1;
    (0..height.div_ceil(BAND_ROWS))
        .map(|band| {
            let lo = (band * BAND_ROWS).saturating_sub(reach);
            let hi = ((band + 1) * BAND_ROWS + reach).min(height);
            changed[lo..hi].iter().any(|&c| c)
        })
        .collect()
}

/// The fields of a `width`×`height` image from its bands, summed in order.
pub fn assemble(results: &[Band], w: usize, h: usize) -> Fields {
    assemble_on(simd::active(), results, w, h)
}

/// [`assemble`] with its loops compiled for `isa`.
pub fn assemble_on(isa: Isa, results: &[Band], w: usize, h: usize) -> Fields {
    assert_eq!(
        results.len(),
        h.div_ceil(BAND_ROWS),
        "one band per {BAND_ROWS} rows"
    );
    let stride = w + SPLAT_LANES;
    let n = w * h;
    let (mut likelihood, mut error_small, mut error_large) =
        (vec![0.0f32; n], vec![0.0f32; n], vec![0.0f32; n]);
    let (mut blur, mut scale) = (vec![0.0f32; n], vec![0.0f32; n]);
    // Chunks of no pixels cannot be made; an empty image has no bands.
    let rows = (BAND_ROWS * w).max(1);
    // One band's rows of every field at a time, in parallel: each pixel's
    // L is still the sum of the bands' splats in band order, from 0.
    likelihood
        .par_chunks_mut(rows)
        .zip(error_small.par_chunks_mut(rows))
        .zip(error_large.par_chunks_mut(rows))
        .zip(blur.par_chunks_mut(rows))
        .zip(scale.par_chunks_mut(rows))
        .zip(results.par_iter().enumerate())
        .for_each(|(((((l, ed), eb), b), f), (k, own))| {
            simd::run(
                isa,
                #[inline(always)]
                || {
                    // Zeros written before the sums read them (see
                    // zeroed_by_writing).
                    l.fill(0.0);
                    for (r, dst) in l.chunks_exact_mut(w).enumerate() {
                        let y = (k * BAND_ROWS + r) as i32;
                        for band in results {
                            let at = y - band.y0;
                            if at < 0 || at >= band.rows {
                                continue;
                            }
                            let at = at as usize * stride;
                            for (d, s) in dst.iter_mut().zip(&band.acc[at..at + w]) {
                                *d += s;
                            }
                        }
                    }
                    ed.copy_from_slice(&own.e_small);
                    eb.copy_from_slice(&own.e_large);
                    let errors = ed.iter().zip(&*eb);
                    for ((b, f), (&d, &e)) in b.iter_mut().zip(f.iter_mut()).zip(errors) {
                        *b = blurriness(d, e);
                        *f = feature_scale(d, e);
                    }
                },
            )
        });
    normalise(&mut likelihood);
    Fields {
        width: w,
        height: h,
        likelihood,
        blurriness: blur,
        feature_scale: scale,
        error_small,
        error_large,
    }
}

/// `len` zeros written one by one into fresh memory (not `vec![0.0; len]`,
/// whose untouched pages read as the shared zero page): a sum added into
/// such a page reads it first, which maps the zero page, and then writes
/// it, which copies it and flushes the other cores' address translations
/// by interrupt. Written first, each page costs one fault and no
/// interrupt (at 2048², 4,000 interrupts fewer). The zero is opaque so
/// that the compiler cannot make the writes a zeroed allocation again.
fn zeroed_by_writing(len: usize) -> Vec<f32> {
    let mut values = Vec::with_capacity(len);
    values.resize(len, std::hint::black_box(0.0));
    values
}

/// Maps `values` onto [0, 1] by their actual minimum and maximum (§8); a
/// constant field becomes all zeros.
pub fn normalise(values: &mut [f32]) {
    let (lo, hi) = values
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
    let span = hi - lo;
    if span.is_nan() || span <= 0.0 {
        values.iter_mut().for_each(|v| *v = 0.0);
        return;
    }
    let inv = 1.0 / span;
    values.par_iter_mut().for_each(|v| *v = (*v - lo) * inv);
}

#[cfg(test)]
mod tests {
    use super::super::gradient::sobel;
    use super::*;

    #[test]
    fn an_image_with_no_pixels_has_empty_fields() {
        let params = FieldParams {
            small_kernel: 3.0,
            large_kernel: 7.0,
        };
        for (w, h) in [(0, 0), (0, 20), (20, 0)] {
            let f = compute_fields(&sobel(&[], w, h), &params);
            assert!(
                f.likelihood.is_empty() && f.feature_scale.is_empty(),
                "{w}×{h}"
            );
        }
    }

    #[test]
    fn blurriness_grows_with_error_and_is_clamped() {
        assert_eq!(blurriness(0.0, 0.5), 0.0);
        assert!(blurriness(0.05, 0.05) < blurriness(0.1, 0.05));
        assert_eq!(blurriness(0.5, 0.5), 1.0);
    }

    #[test]
    fn feature_scale_stays_in_range_and_ranks_small_below_large() {
        for &(ed, eb) in &[(0.0, 1.0), (1.0, 0.0), (0.2, 0.2), (0.03, 0.25)] {
            let f = feature_scale(ed, eb);
            assert!((0.0..=1.0).contains(&f), "{f}");
        }
        // Small features: the error grows with the kernel. Large: it shrinks.
        assert!(feature_scale(0.02, 0.12) < feature_scale(0.03, 0.01));
        assert!((feature_scale(0.1, 0.1) - 0.5).abs() < 1e-6);
    }

    #[test]
    fn normalise_spans_zero_to_one() {
        let mut v = vec![2.0, 4.0, 3.0];
        normalise(&mut v);
        assert_eq!(v, vec![0.0, 1.0, 0.5]);
        let mut flat = vec![7.0; 3];
        normalise(&mut flat);
        assert_eq!(flat, vec![0.0; 3]);
    }

    #[test]
    fn likelihood_peaks_on_an_edge() {
        let (w, h) = (40, 40);
        let lum: Vec<f32> = (0..w * h)
            .map(|i| if i % w >= 20 { 0.9 } else { 0.1 })
            .collect();
        let f = compute_fields(&sobel(&lum, w, h), &FieldParams::default());
        let row = 20 * w;
        let best = (0..w).max_by(|&a, &b| f.likelihood[row + a].total_cmp(&f.likelihood[row + b]));
        assert!(matches!(best, Some(19) | Some(20)), "{best:?}");
        assert_eq!(f.likelihood[row + 5], 0.0);
        assert!(f.likelihood.iter().all(|v| (0.0..=1.0).contains(v)));
    }

    #[test]
    fn blurriness_and_feature_scale_do_not_depend_on_the_rest_of_the_picture() {
        // A soft vertical edge on the left; the second picture adds a sharp,
        // high-contrast checkerboard far to the right. Min–max normalised
        // fields would rescale the edge's b and f; absolute ones keep them.
        let (w, h) = (120, 40);
        let soft = |x: usize| 0.3 + 0.2 * ((x as f32 - 20.0) / 3.0).tanh();
        let alone: Vec<f32> = (0..w * h).map(|i| soft(i % w)).collect();
        let busy: Vec<f32> = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                if x >= 80 {
                    if (x / 4 + y / 4) % 2 == 0 {
                        1.0
                    } else {
                        0.0
                    }
                } else {
                    soft(x)
                }
            })
            .collect();
        let a = compute_fields(&sobel(&alone, w, h), &FieldParams::default());
        let b = compute_fields(&sobel(&busy, w, h), &FieldParams::default());
        for y in 10..30 {
            for x in 16..25 {
                let i = y * w + x;
                assert!(
                    (a.blurriness[i] - b.blurriness[i]).abs() < 1e-4,
                    "b at {x},{y}"
                );
                assert!(
                    (a.feature_scale[i] - b.feature_scale[i]).abs() < 1e-4,
                    "f at {x},{y}"
                );
            }
        }
        // The soft edge is blurrier than the checkerboard's sharp edges.
        let edge = 20 * w + 20;
        let sharp = 20 * w + 84;
        assert!(b.blurriness[edge] > b.blurriness[sharp]);
    }

    #[test]
    fn result_does_not_depend_on_thread_count() {
        let (w, h) = (48, 70);
        let lum: Vec<f32> = (0..w * h)
            .map(|i| (((i % w) as f32 * 0.3).sin() + ((i / w) as f32 * 0.2).cos()) * 0.25 + 0.5)
            .collect();
        let g = sobel(&lum, w, h);
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let a = one.install(|| compute_fields(&g, &FieldParams::default()));
        let b = compute_fields(&g, &FieldParams::default());
        assert_eq!(a.likelihood, b.likelihood);
    }
}
