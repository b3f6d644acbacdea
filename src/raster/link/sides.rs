//! Side contrast: how different the picture is on the two sides of a
//! ridge, a little way off it. An object's outline separates two regions
//! of different colour; a ridge inside a texture (grass, fur, foliage,
//! water) has the same texture on both sides, so its sides, each averaged
//! over a square of a few pixels, look alike. The image paper leaves "a
//! texture analysis procedure" for strongly textured backgrounds to future
//! work (§9); this is the simple one salience uses (docs/ARCHITECTURE.md,
//! "Salience").
//!
//! A thin line (a wire, a pencil line, a letter's stroke) has the same
//! colour on both sides but differs from both in the middle, so the
//! contrast of a ridge pixel is the larger of the edge term |A − B| and
//! the line term min(|C − A|, |C − B|), with A and B the side means and C
//! the mean of the 3×3 pixels on the ridge.

use super::super::box_means::BoxMeans;
use super::super::ridge::Ridges;
use rayon::prelude::*;

/// Half-size of the square averaged on each side, in units of h_d.
pub const SIDE_RADIUS: f32 = 2.0;

/// Gap between the ridge and the near edge of each side's square, in units
/// of h_d: with h_d = 3, the squares span 7.5–19.5 px from the ridge,
/// beyond the blur of the edge itself and wide enough to average a
/// texture's period.
pub const SIDE_GAP: f32 = 2.5;

/// C₀: the contrast (Euclidean distance in CIELAB / 100, so 0.15 is
/// ΔE = 15) at which a stroke's side factor is 1.
pub const SIDE_CONTRAST_SCALE: f32 = 0.15;

/// The largest side factor: a stroke of very high contrast counts at most
/// twice its likelihood-based salience.
pub const SIDE_FACTOR_CAP: f32 = 2.0;

/// Side of the square tiles in which ridge pixels are measured: a tile and
/// the reach of its squares (d + r ≈ 20 px at h_d = 3) span 56 × 56 table
/// entries, 25 kB.
const TILE: usize = 16;

/// The three squared distances a ridge pixel's contrast is made of, summed
/// over the planes one plane at a time: |A − B|², |C − A|², |C − B|².
#[derive(Clone, Copy, Default)]
struct Squares {
    edge: f64,
    line_a: f64,
    line_b: f64,
}

/// The side factor of every ridge pixel (0 elsewhere): its contrast (see
/// the module) over [`SIDE_CONTRAST_SCALE`], at most [`SIDE_FACTOR_CAP`].
/// `planes` are the image's colour planes (CIELAB / 100, or luminance);
/// where `guided` (the guidance weight w_i of eq. (12)) is positive the
/// factor is the cap, so that a line the user asked for is never judged
/// texture. The planes' summed-area tables are made one at a time, in the
/// same memory, so that only one exists at once (8 bytes a pixel).
pub fn side_factors(
    ridges: &Ridges,
    planes: &[&[f32]],
    small_kernel: f32,
    guided: Option<&[f32]>,
) -> Vec<f32> {
    let (w, h) = (ridges.width, ridges.height);
    let r = (SIDE_RADIUS * small_kernel).max(1.0);
    let d = SIDE_GAP * small_kernel + r;
    // The ridge pixels whose contrast is measured, with the centres of
    // their two side squares (whole-pixel offsets, so that the squares are
    // symmetric). Taken in tiles of TILE × TILE pixels (rows of tiles in
    // parallel): the squares of one tile's pixels read a patch of a
    // summed-area table that stays in the first-level cache, where those
    // of a row of the image read a band of it forty rows high.
    let measured: Vec<(usize, [i32; 2])> = (0..h.div_ceil(TILE))
        .into_par_iter()
        .flat_map_iter(|band| {
            let rows = band * TILE..h.min((band + 1) * TILE);
            let mut found = Vec::new();
            for x0 in (0..w).step_by(TILE) {
                for y in rows.clone() {
                    for i in y * w + x0..y * w + w.min(x0 + TILE) {
                        if ridges.is_ridge[i] && !guided.is_some_and(|g| g[i] > 0.0) {
                            let [nx, ny] = ridges.normal[i];
                            found.push((i, [(d * nx).round() as i32, (d * ny).round() as i32]));
                        }
                    }
                }
            }
            found
        })
        .collect();
    // The squares' half-size in whole pixels (the nearest to r).
    let half = r.round() as isize;
    let mut squares = vec![Some(Squares::default()); measured.len()];
    let mut table = Vec::new();
    for plane in planes {
        let means = BoxMeans::of_values_in(table, w, h, |i| plane[i]);
        squares
            .par_iter_mut()
            .zip(&measured)
            .for_each(|(sq, &(i, [ox, oy]))| {
                let Some(s) = sq else {
                    return;
                };
                let (x, y) = ((i % w) as isize, (i / w) as isize);
                let (ox, oy) = (ox as isize, oy as isize);
                let (mut a, mut b, mut c) = ([0.0f64], [0.0f64], [0.0f64]);
                if !means.mean_at(x + ox, y + oy, half, &mut a)
                    || !means.mean_at(x - ox, y - oy, half, &mut b)
                    || !means.mean_at(x, y, 1, &mut c)
                {
                    *sq = None;
                    return;
                }
                let (a, b, c) = (a[0], b[0], c[0]);
                s.edge += (a - b) * (a - b);
                s.line_a += (c - a) * (c - a);
                s.line_b += (c - b) * (c - b);
            });
        table = means.into_table();
    }
    // Freed before the factors are made, which may take its memory.
    drop(table);
    let mut factors: Vec<f32> = (0..w * h)
        .into_par_iter()
        .map(|i| {
            if ridges.is_ridge[i] {
                SIDE_FACTOR_CAP // guided; the measured ones are set below
            } else {
                0.0
            }
        })
        .collect();
    for (&(i, _), sq) in measured.iter().zip(&squares) {
        factors[i] = match sq {
            None => 0.0,
            Some(s) => {
                let edge = s.edge.sqrt();
                let line = s.line_a.sqrt().min(s.line_b.sqrt());
                (edge.max(line) as f32 / SIDE_CONTRAST_SCALE).min(SIDE_FACTOR_CAP)
            }
        };
    }
    factors
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A ridge along the column x = 16 of a 32×32 image, normal (1, 0).
    fn column_ridge() -> Ridges {
        let (w, h) = (32, 32);
        let mut is_ridge = vec![false; w * h];
        let mut normal = vec![[0.0, 0.0]; w * h];
        for y in 0..h {
            is_ridge[y * w + 16] = true;
            normal[y * w + 16] = [1.0, 0.0];
        }
        Ridges {
            width: w,
            height: h,
            is_ridge,
            normal,
            offset: vec![0.0; w * h],
        }
    }

    fn factor_at_middle(plane: &[f32], guided: Option<&[f32]>) -> f32 {
        side_factors(&column_ridge(), &[plane], 1.0, guided)[16 * 32 + 16]
    }

    #[test]
    fn an_edge_between_two_regions_has_contrast_and_a_texture_has_none() {
        // A step from 0.2 to 0.5 at x = 16: contrast 0.3, factor 2 (capped).
        let step: Vec<f32> = (0..32 * 32)
            .map(|i| if i % 32 < 16 { 0.2 } else { 0.5 })
            .collect();
        assert_eq!(factor_at_middle(&step, None), SIDE_FACTOR_CAP);
        // A weak step, 0.06: factor 0.4.
        let weak: Vec<f32> = (0..32 * 32)
            .map(|i| if i % 32 < 16 { 0.2 } else { 0.26 })
            .collect();
        assert!((factor_at_middle(&weak, None) - 0.4).abs() < 1e-3);
        // Stripes of period 2 (contrast 0.6) with the ridge on one: the
        // sides alike, the middle's 3×3 mean near theirs.
        let stripes: Vec<f32> = (0..32 * 32)
            .map(|i| if i % 2 == 0 { 0.2 } else { 0.8 })
            .collect();
        assert!(factor_at_middle(&stripes, None) < 0.5);
        let flat = vec![0.4f32; 32 * 32];
        assert_eq!(factor_at_middle(&flat, None), 0.0);
        // Off the ridge there is no factor at all.
        assert_eq!(side_factors(&column_ridge(), &[&step], 1.0, None)[3], 0.0);
    }

    #[test]
    fn a_thin_line_counts_by_its_difference_from_both_sides() {
        // A dark line 3 px wide on a light ground: the sides agree, the
        // middle differs from both by 0.6.
        let line: Vec<f32> = (0..32 * 32)
            .map(|i| {
                if (15..=17).contains(&(i % 32)) {
                    0.2
                } else {
                    0.8
                }
            })
            .collect();
        assert_eq!(factor_at_middle(&line, None), SIDE_FACTOR_CAP);
    }

    #[test]
    fn guidance_lifts_the_factor_to_the_cap() {
        let flat = vec![0.4f32; 32 * 32];
        let guided = vec![0.5f32; 32 * 32];
        assert_eq!(factor_at_middle(&flat, Some(&guided)), SIDE_FACTOR_CAP);
    }
}
