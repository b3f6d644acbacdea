//! Box means in O(1): summed-area tables of image planes, the mean over
//! any axis-aligned square read from four entries. Salience's surround and
//! the side contrast of linking both average squares this way.

use rayon::prelude::*;

/// Summed-area tables of some image planes, for box means in O(1).
pub struct BoxMeans {
    width: usize,
    height: usize,
    /// Entries per row of each table: [`table_stride`] of the width.
    stride: usize,
    tables: Vec<Vec<f64>>,
}

/// Entries per row of the table of a `width`-pixel-wide plane: width + 1,
/// rounded up to the length of an odd number of 64-byte cache lines. Rows
/// that far apart fall on every cache set in turn; at the length of an
/// even number (a width of 512: 4,104 bytes) they fell on a few sets, and
/// the rows of one square's corners evicted one another.
fn table_stride(width: usize) -> usize {
    const PER_LINE: usize = 64 / std::mem::size_of::<f64>();
    let lines = (width + 1).div_ceil(PER_LINE);
    (lines | 1) * PER_LINE
}

impl BoxMeans {
    /// The tables of `planes`, each `width` × `height`.
    pub fn new(planes: &[&[f32]], width: usize, height: usize) -> BoxMeans {
        let tables = planes
            .par_iter()
            .map(|plane| table(width, height, |i| plane[i]))
            .collect();
        BoxMeans {
            width,
            height,
            stride: table_stride(width),
            tables,
        }
    }

    /// The table of one plane whose value at pixel i is `value(i)`, for a
    /// plane that need not be made first (the same sums as
    /// [`BoxMeans::new`] of that plane).
    pub fn of_values(width: usize, height: usize, value: impl Fn(usize) -> f32) -> BoxMeans {
        BoxMeans::of_values_in(Vec::new(), width, height, value)
    }

    /// [`BoxMeans::of_values`], the table made in the memory of `spare`
    /// (a table given back by [`BoxMeans::into_table`]): one image-sized
    /// table made after another in fresh memory faults every page of it
    /// in again.
    pub fn of_values_in(
        spare: Vec<f64>,
        width: usize,
        height: usize,
        value: impl Fn(usize) -> f32,
    ) -> BoxMeans {
        BoxMeans {
            width,
            height,
            stride: table_stride(width),
            tables: vec![table_in(spare, width, height, value)],
        }
    }

    /// The memory of the first table, for [`BoxMeans::of_values_in`].
    pub fn into_table(self) -> Vec<f64> {
        self.tables.into_iter().next().unwrap_or_default()
    }

    /// Writes into `out` the mean of each plane over the square of
    /// half-size `half` around the pixel (x, y), clipped to the image;
    /// false (and `out` untouched) when nothing of the square is inside.
    #[inline]
    pub fn mean_at(&self, x: isize, y: isize, half: isize, out: &mut [f64]) -> bool {
        let clip = |v: isize, n: usize| v.clamp(0, n as isize) as usize;
        let (x0, x1) = (clip(x - half, self.width), clip(x + half + 1, self.width));
        let (y0, y1) = (clip(y - half, self.height), clip(y + half + 1, self.height));
        if x1 <= x0 || y1 <= y0 {
            return false;
        }
        let stride = self.stride;
        let area = ((x1 - x0) * (y1 - y0)) as f64;
        for (o, t) in out.iter_mut().zip(&self.tables) {
            *o = (t[y1 * stride + x1] - t[y0 * stride + x1] - t[y1 * stride + x0]
                + t[y0 * stride + x0])
                / area;
        }
        true
    }
}

/// The summed-area table of the plane `value` (row-major, `width` ×
/// `height`): entry (x, y) of the (width + 1) × (height + 1) table, rows
/// [`table_stride`] apart, is the sum over the pixels left of x and above
/// y, in f64.
fn table(width: usize, height: usize, value: impl Fn(usize) -> f32) -> Vec<f64> {
    table_in(Vec::new(), width, height, value)
}

/// [`table`], made in the memory of `table`.
fn table_in(
    mut table: Vec<f64>,
    width: usize,
    height: usize,
    value: impl Fn(usize) -> f32,
) -> Vec<f64> {
    let stride = table_stride(width);
    table.clear();
    table.resize(stride * (height + 1), 0.0);
    for y in 0..height {
        let mut row = 0.0f64;
        for x in 0..width {
            row += f64::from(value(y * width + x));
            table[(y + 1) * stride + x + 1] = table[y * stride + x + 1] + row;
        }
    }
    table
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_means_are_the_means_of_the_clipped_square() {
        // 5 × 4 plane, value x + 10 y.
        let plane: Vec<f32> = (0..20).map(|i| (i % 5 + 10 * (i / 5)) as f32).collect();
        let means = BoxMeans::new(&[&plane], 5, 4);
        let mut out = [0.0f64];
        // The 3 × 3 square about (2, 1): mean x 2, mean y 1.
        assert!(means.mean_at(2, 1, 1, &mut out));
        assert_eq!(out[0], 12.0);
        // About the corner (0, 0), clipped to the 2 × 2 pixels inside.
        assert!(means.mean_at(0, 0, 1, &mut out));
        assert_eq!(out[0], 0.5 + 10.0 * 0.5);
        // Wholly outside: no mean, `out` untouched.
        assert!(!means.mean_at(-5, -5, 1, &mut out));
        assert_eq!(out[0], 5.5);
    }

    #[test]
    fn box_means_equal_brute_force_means_at_padded_widths() {
        // Widths whose rows are padded by one entry, by seven and by nine.
        for (w, h) in [(7usize, 4usize), (8, 5), (16, 3), (63, 4)] {
            let plane: Vec<f32> = (0..w * h).map(|i| ((i * 37) % 101) as f32 * 0.01).collect();
            let means = BoxMeans::new(&[&plane], w, h);
            for (x, y, half) in [(0isize, 0isize, 1isize), (3, 2, 2), (w as isize - 1, 1, 3)] {
                let mut got = [0.0f64];
                assert!(means.mean_at(x, y, half, &mut got));
                let (mut sum, mut n) = (0.0f64, 0.0f64);
                for yy in (y - half).max(0)..=(y + half).min(h as isize - 1) {
                    for xx in (x - half).max(0)..=(x + half).min(w as isize - 1) {
                        sum += f64::from(plane[yy as usize * w + xx as usize]);
                        n += 1.0;
                    }
                }
                assert!((got[0] - sum / n).abs() < 1e-12, "{w}×{h} at {x},{y}");
            }
        }
    }

    #[test]
    fn table_rows_are_an_odd_number_of_cache_lines_and_hold_a_row() {
        for width in [1, 5, 7, 8, 481, 511, 512, 1024, 4000] {
            let stride = table_stride(width);
            assert!(stride > width, "{width}");
            assert_eq!(stride * 8 % 64, 0, "{width}");
            assert_eq!(stride * 8 / 64 % 2, 1, "{width}");
            assert!(stride <= width + 1 + 15, "{width}");
        }
    }

    #[test]
    fn a_plane_given_by_values_has_the_table_of_the_plane_made_first() {
        let plane: Vec<f32> = (0..35).map(|i| ((i * 7) % 11) as f32 * 0.1).collect();
        let made = BoxMeans::new(&[&plane], 7, 5);
        let given = BoxMeans::of_values(7, 5, |i| plane[i]);
        assert_eq!(made.tables, given.tables);
        // In the memory of another table, larger and of other values.
        let other = BoxMeans::of_values(9, 6, |i| i as f32).into_table();
        let reused = BoxMeans::of_values_in(other, 7, 5, |i| plane[i]);
        assert_eq!(made.tables, reused.tables);
    }
}
