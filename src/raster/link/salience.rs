//! How much a traced stroke stands out: the number that T_h is compared
//! with, written as `data-salience`.
//!
//! A stroke is salient when it is strong, long, and stronger than the ridges
//! around it. The last part is surround suppression: in the texture of a
//! photograph (grass, foliage, fur, water) every pixel has ridges nearby of
//! about the same likelihood, while an object's outline stands alone. The
//! surround of a pixel is the mean likelihood of the ridge pixels in the
//! square of radius [`SURROUND_RADIUS`]·h_b around it (non-ridge pixels
//! count as 0), and a stroke's salience is
//!
//! S = G · max(0, mean L − W · mean surround) · (1 − exp(−length / λ)) · mean σ
//!
//! with W = [`SURROUND_WEIGHT`], λ = [`SALIENCE_LENGTH`],
//! G = [`SALIENCE_GAIN`] and σ the side factor of each pixel, how much the
//! picture differs on the stroke's two sides ([`super::sides`]; 1 when no
//! factors are given). The surround includes the stroke itself; a lone
//! straight contour covers 2r + 1 of the (2r + 1)² pixels of its square, so
//! its own share costs it W/(2r + 1) ≈ 14 % of its likelihood, the same
//! for every lone contour. On the first 25 BSDS500 validation photographs
//! this measure ranks strokes better than mean L times length alone (ODS
//! 0.591 against 0.553 with the same strokes; BENCHMARKS.md).

use super::super::box_means::BoxMeans;
use super::super::ridge::Ridges;
use rayon::prelude::*;

/// Length, in pixels, at which a stroke's length factor reaches 1 − 1/e: a
/// short fragment counts for less than a long contour of the same strength,
/// because texture gives many short ridges and an object's outline few
/// long ones.
pub const SALIENCE_LENGTH: f32 = 60.0;

/// W: how much of the surround's mean likelihood is taken off a stroke's.
pub const SURROUND_WEIGHT: f32 = 3.0;

/// Radius of the surround square, in units of h_b (1.5 h_b: 10 px at the
/// default h_b = 7, a little wider than the large kernel's reach, so that a
/// contour's own blur does not count as its surround while a texture's
/// neighbouring ridges do).
pub const SURROUND_RADIUS: f32 = 1.5;

/// G: scales salience so that the default T_h = 0.1 sits near the best
/// trade between drawing too much and too little on photographs, and the
/// level-of-detail range 0.04…0.30 spans dense to sparse drawings.
pub const SALIENCE_GAIN: f32 = 2.0;

/// The surround of every pixel: the mean likelihood of the ridge pixels in
/// the square of radius ⌊[`SURROUND_RADIUS`] · `large_kernel`⌋ around it,
/// the square clipped at the image's border (and the mean taken over the
/// pixels inside). One summed-area table: linear in the number of pixels.
pub fn surround(ridges: &Ridges, likelihood: &[f32], large_kernel: f32) -> Vec<f32> {
    let (w, h) = (ridges.width, ridges.height);
    let r = (SURROUND_RADIUS * large_kernel).floor().max(1.0);
    // L on the ridge pixels, 0 elsewhere, summed without making the plane.
    let on_ridges = |i: usize| {
        if ridges.is_ridge[i] {
            likelihood[i]
        } else {
            0.0
        }
    };
    let means = BoxMeans::of_values(w, h, on_ridges);
    (0..w * h)
        .into_par_iter()
        .map(|i| {
            let mut mean = [0.0f64];
            means.mean_at((i % w) as isize, (i / w) as isize, r as isize, &mut mean);
            mean[0] as f32
        })
        .collect()
}

/// Salience of a stroke over `pixels` (see the module): its mean likelihood
/// less [`SURROUND_WEIGHT`] times its mean surround, times its length
/// factor, times [`SALIENCE_GAIN`]. 0 for an empty stroke or one no
/// stronger than its surround.
pub fn salience(
    pixels: &[usize],
    likelihood: &[f32],
    surround: &[f32],
    sides: Option<&[f32]>,
) -> f32 {
    if pixels.is_empty() {
        return 0.0;
    }
    let n = pixels.len() as f32;
    let mean = pixels.iter().map(|&i| likelihood[i]).sum::<f32>() / n;
    let around = pixels.iter().map(|&i| surround[i]).sum::<f32>() / n;
    let contrast = (mean - SURROUND_WEIGHT * around).max(0.0);
    let side = sides.map_or(1.0, |f| pixels.iter().map(|&i| f[i]).sum::<f32>() / n);
    SALIENCE_GAIN * contrast * (1.0 - (-n / SALIENCE_LENGTH).exp()) * side
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ridges(w: usize, h: usize, on: &[usize]) -> Ridges {
        let mut is_ridge = vec![false; w * h];
        for &i in on {
            is_ridge[i] = true;
        }
        Ridges {
            width: w,
            height: h,
            is_ridge,
            normal: vec![[0.0, 0.0]; w * h],
            offset: vec![0.0; w * h],
        }
    }

    #[test]
    fn salience_grows_with_strength_and_length() {
        let strong = vec![0.8; 100];
        let weak = vec![0.2; 100];
        let quiet = vec![0.0; 100];
        let long: Vec<usize> = (0..60).collect();
        let short: Vec<usize> = (0..8).collect();
        assert!(salience(&long, &strong, &quiet, None) > salience(&long, &weak, &quiet, None));
        assert!(salience(&long, &strong, &quiet, None) > salience(&short, &strong, &quiet, None));
        assert!(salience(&long, &strong, &quiet, None) < SALIENCE_GAIN * 0.8);
        assert_eq!(salience(&[], &strong, &quiet, None), 0.0);
    }

    #[test]
    fn a_busy_surround_lowers_salience() {
        let l = vec![0.5; 100];
        let line: Vec<usize> = (0..60).collect();
        let quiet = vec![0.0; 100];
        let busy = vec![0.1; 100];
        let texture = vec![0.2; 100];
        let alone = salience(&line, &l, &quiet, None);
        assert!(salience(&line, &l, &busy, None) < alone);
        assert_eq!(salience(&line, &l, &texture, None), 0.0);
    }

    #[test]
    fn side_factors_scale_salience_by_their_mean_over_the_stroke() {
        let l = vec![0.5; 100];
        let quiet = vec![0.0; 100];
        let line: Vec<usize> = (0..60).collect();
        let plain = salience(&line, &l, &quiet, None);
        let even = vec![1.0; 100];
        assert_eq!(salience(&line, &l, &quiet, Some(&even)), plain);
        // Half the stroke at factor 2, half at 0: a mean of 1.
        let halves: Vec<f32> = (0..100).map(|i| if i < 30 { 2.0 } else { 0.0 }).collect();
        assert!((salience(&line, &l, &quiet, Some(&halves)) - plain).abs() < 1e-6);
        let texture = vec![0.25; 100];
        assert!((salience(&line, &l, &quiet, Some(&texture)) - 0.25 * plain).abs() < 1e-6);
    }

    #[test]
    fn surround_is_the_mean_ridge_likelihood_in_the_square() {
        // 41×41, h_b = 2 → radius 3: a square of 7×7 = 49 pixels.
        let (w, h) = (41, 41);
        let centre = 20 * w + 20;
        let r = ridges(w, h, &[centre, centre + 1]);
        let mut l = vec![0.9; w * h];
        l[centre] = 0.49;
        l[centre + 1] = 0.49;
        let s = surround(&r, &l, 2.0);
        // Only ridge pixels count: the 0.9 elsewhere is not in the mean.
        assert!((s[centre] - 0.98 / 49.0).abs() < 1e-6);
        // 4 px right of the centre, the square still holds centre + 1 only.
        assert!((s[centre + 4] - 0.49 / 49.0).abs() < 1e-6);
        assert_eq!(s[centre + 5], 0.0);
        // At the corner the square is clipped to 4×4 pixels.
        assert_eq!(s[0], 0.0);
    }
}
