//! Box means in O(1): summed-area tables of image planes, the mean over
//! any axis-aligned square read from four entries. Salience's surround and
//! the side contrast of linking both average squares this way.

use rayon::prelude::*;

/// Summed-area tables of some image planes, for box means in O(1).
pub struct BoxMeans {
    width: usize,
    height: usize,
    tables: Vec<Vec<f64>>,
}

impl BoxMeans {
    /// The tables of `planes`, each `width` × `height`.
    pub fn new(planes: &[&[f32]], width: usize, height: usize) -> BoxMeans {
        let stride = width + 1;
        let tables = planes
            .par_iter()
            .map(|plane| {
                let mut table = vec![0.0f64; stride * (height + 1)];
                for y in 0..height {
                    let mut row = 0.0f64;
                    for x in 0..width {
                        row += f64::from(plane[y * width + x]);
                        table[(y + 1) * stride + x + 1] = table[y * stride + x + 1] + row;
                    }
                }
                table
            })
            .collect();
        BoxMeans {
            width,
            height,
            tables,
        }
    }

    /// Writes into `out` the mean of each plane over the square of
    /// half-size `r` (rounded) around the pixel nearest (x, y), clipped to
    /// the image; false (and `out` untouched) when nothing of the square is
    /// inside.
    pub fn mean(&self, x: f32, y: f32, r: f32, out: &mut [f64]) -> bool {
        let whole = |v: f32| v.round() as isize;
        self.mean_at(whole(x), whole(y), whole(r), out)
    }

    /// [`BoxMeans::mean`] about the pixel (x, y), with half-size `half`.
    pub fn mean_at(&self, x: isize, y: isize, half: isize, out: &mut [f64]) -> bool {
        let clip = |v: isize, n: usize| v.clamp(0, n as isize) as usize;
        let (x0, x1) = (clip(x - half, self.width), clip(x + half + 1, self.width));
        let (y0, y1) = (clip(y - half, self.height), clip(y + half + 1, self.height));
        if x1 <= x0 || y1 <= y0 {
            return false;
        }
        let stride = self.width + 1;
        let area = ((x1 - x0) * (y1 - y0)) as f64;
        for (o, t) in out.iter_mut().zip(&self.tables) {
            *o = (t[y1 * stride + x1] - t[y0 * stride + x1] - t[y1 * stride + x0]
                + t[y0 * stride + x0])
                / area;
        }
        true
    }
}
