//! The Z-buffer of §3.5, computed on the CPU: every triangle rasterised at
//! `scale`× the output resolution (supersampling), keeping per sample the
//! nearest depth z (camera z, along the optical axis) and the triangle id.
//!
//! Sample (i, j) of the supersampled grid sits at screen point
//! ((i + ½)/s, (j + ½)/s). Depth is interpolated perspective-correctly
//! (1/z is linear in screen space; in the orthographic view z itself is).
//! Bands of rows are rasterised in parallel; each band owns its rows, so
//! the result does not depend on the number of threads.
//!
//! While a band is rasterised, a sample is one u64 in a small scratch band:
//! a depth key in the high half and triangle + 1 in the low half. The key is
//! the bits of 1/z (perspective) or of u32::MAX − the bits of z
//! (orthographic): for positive floats the bits grow with the value, so a
//! larger key is nearer (ties go to the later triangle), one compare does
//! the depth test, no division is needed per sample, and 0 means empty.
//! When the band is done, its keys go to the kept 32-bit depth buffer (the
//! stretches that hold a triangle; the rest stays zero, untouched) and
//! its triangles straight into the flat-shaded `source` image (each output
//! pixel the mean grey of its s×s samples), so no full-size triangle buffer
//! is ever allocated.

use crate::rounding::{ceil_f32, ceil_index, floor_f32, floor_f64, floor_index};
use rayon::prelude::*;

/// Barycentric slack: triangles grow by this much so that float rounding
/// never leaves an uncovered sample on an edge two triangles share.
const EPS: f32 = 1e-5;

/// Output rows per parallel band.
const BAND_ROWS: usize = 16;

/// Samples of the kept buffer written or skipped together: a 4 kB page of
/// keys.
const KEY_STRETCH: usize = 1024;

/// Nearest depth per sample.
#[derive(Clone, Debug)]
pub struct DepthBuffer {
    /// Samples per row (`width × scale`).
    pub width: usize,
    /// Rows (`height × scale`).
    pub height: usize,
    /// Samples per output pixel along each axis.
    pub scale: u32,
    /// Keys hold z (orthographic) rather than 1/z.
    pub ortho: bool,
    /// Depth key per sample (see the module docs), 0 where empty.
    pub keys: Vec<u32>,
}

/// The packed sample for triangle `t` at interpolated value `v` > 0: 1/z in
/// perspective (larger is nearer), z in orthographic views (smaller is).
#[inline]
fn pack(v: f32, ortho: bool, t: u32) -> u64 {
    let key = if ortho {
        u32::MAX - v.to_bits()
    } else {
        v.to_bits()
    };
    (u64::from(key) << 32) | u64::from(t + 1)
}

/// A vertex on screen: x, y in output pixels and depth z; NaN x when the
/// vertex is behind the eye (its triangles are skipped).
pub type ScreenVertex = [f32; 3];

impl DepthBuffer {
    /// Rasterises `triangles` over `verts` onto a `width`×`height` canvas
    /// supersampled `scale`×. Returns the buffer and the grey image
    /// (`width × height`, row-major) in which each triangle t has the grey
    /// `greys[t]` and the background is white. `scale` is 1 to 4.
    pub fn render(
        verts: &[ScreenVertex],
        triangles: &[[u32; 3]],
        width: u32,
        height: u32,
        scale: u32,
        ortho: bool,
        greys: &[u8],
    ) -> (DepthBuffer, Vec<u8>) {
        assert!((1..=4).contains(&scale), "supersampling {scale}: 1 to 4");
        let s = scale as f32;
        let (w, h) = ((width * scale) as usize, (height * scale) as usize);
        let band_h = BAND_ROWS * scale as usize;
        let nb = h.div_ceil(band_h);
        // Bin triangles by band (counting sort: deterministic, O(n)).
        let rows = |t: &[u32; 3]| -> Option<(usize, usize)> {
            let p = t.map(|i| verts[i as usize]);
            if p.iter().any(|v| v[0].is_nan()) {
                return None;
            }
            let ylo = p[0][1].min(p[1][1]).min(p[2][1]) * s - 0.5;
            let yhi = p[0][1].max(p[1][1]).max(p[2][1]) * s - 0.5;
            let xlo = p[0][0].min(p[1][0]).min(p[2][0]) * s - 0.5;
            let xhi = p[0][0].max(p[1][0]).max(p[2][0]) * s - 0.5;
            if yhi < 0.0 || xhi < 0.0 || ylo > (h - 1) as f32 || xlo > (w - 1) as f32 {
                return None;
            }
            let a = ceil_f32(ylo).max(0.0) as usize;
            let b = (floor_f32(yhi).min((h - 1) as f32)) as usize;
            (a <= b).then_some((a / band_h, b / band_h))
        };
        let spans: Vec<Option<(usize, usize)>> = triangles.par_iter().map(rows).collect();
        let mut start = vec![0u32; nb + 1];
        for &(a, b) in spans.iter().flatten() {
            for band in a..=b {
                start[band + 1] += 1;
            }
        }
        for b in 0..nb {
            start[b + 1] += start[b];
        }
        let mut fill = start.clone();
        let mut bins = vec![0u32; start[nb] as usize];
        for (t, span) in spans.iter().enumerate() {
            if let Some((a, b)) = *span {
                for band in a..=b {
                    bins[fill[band] as usize] = t as u32;
                    fill[band] += 1;
                }
            }
        }
        let mut keys = vec![0u32; w * h];
        let mut image = vec![255u8; width as usize * height as usize];
        let sc = scale as usize;
        // The grey of each sample's low half: white where empty (0), else
        // the grey of triangle t at t + 1.
        let shade: Vec<u8> = std::iter::once(255).chain(greys.iter().copied()).collect();
        keys.par_chunks_mut(band_h * w)
            .zip(image.par_chunks_mut(BAND_ROWS * width as usize))
            .enumerate()
            .for_each_init(Vec::new, |scratch: &mut Vec<u64>, (b, (out, img))| {
                let y0 = b * band_h;
                let y1 = (y0 + band_h).min(h);
                scratch.clear();
                scratch.resize((y1 - y0) * w, 0);
                for &t in &bins[start[b] as usize..start[b + 1] as usize] {
                    let p = triangles[t as usize].map(|i| verts[i as usize]);
                    raster_triangle(&p, s, w, y0, y1, ortho, t, scratch);
                }
                // Only stretches that hold a triangle are written: the
                // buffer starts zeroed (empty) and its untouched pages cost
                // nothing, where the background is most of the canvas.
                for (o, k) in out.chunks_mut(KEY_STRETCH).zip(scratch.chunks(KEY_STRETCH)) {
                    if k.iter().any(|&k| k != 0) {
                        for (o, &k) in o.iter_mut().zip(k) {
                            *o = (k >> 32) as u32;
                        }
                    }
                }
                match sc {
                    1 => downsample::<1>(scratch, w, img, width as usize, &shade),
                    2 => downsample::<2>(scratch, w, img, width as usize, &shade),
                    3 => downsample::<3>(scratch, w, img, width as usize, &shade),
                    _ => downsample::<4>(scratch, w, img, width as usize, &shade),
                }
            });
        let zb = DepthBuffer {
            width: w,
            height: h,
            scale,
            ortho,
            keys,
        };
        (zb, image)
    }

    /// Key at sample (i, j); 0 (farthest) where empty or outside the grid.
    fn key(&self, i: isize, j: isize) -> u32 {
        if i < 0 || j < 0 || i as usize >= self.width || j as usize >= self.height {
            0
        } else {
            self.keys[j as usize * self.width + i as usize]
        }
    }

    /// The key of depth z.
    fn key_of(&self, z: f32) -> u32 {
        if self.ortho {
            u32::MAX - z.to_bits()
        } else {
            (1.0 / z).to_bits()
        }
    }

    /// Depth at sample (i, j); infinity where empty or outside the grid.
    pub fn at(&self, i: isize, j: isize) -> f32 {
        match self.key(i, j) {
            0 => f32::INFINITY,
            k if self.ortho => f32::from_bits(u32::MAX - k),
            k => 1.0 / f32::from_bits(k),
        }
    }

    /// Whether depth `z` at screen point (x, y) (output px) is in front of
    /// the farthest of the 3×3 samples around it, with a relative tolerance
    /// of 10⁻⁵ (the depth test of [`super::visibility`]).
    pub fn visible(&self, x: f64, y: f64, z: f64) -> bool {
        let s = f64::from(self.scale);
        let (i, j) = (floor_f64(x * s) as isize, floor_f64(y * s) as isize);
        let mut far = u32::MAX;
        for dj in -1..=1 {
            for di in -1..=1 {
                far = far.min(self.key(i + di, j + dj));
            }
        }
        far == 0 || self.key_of((z * (1.0 - 1e-5)) as f32) >= far
    }
}

/// Each pixel of `img` (rows of `width`) as the rounded mean of the
/// `shade` of its S×S samples in `band` (rows of `w` samples). S is a
/// constant so that the mean's division is by a constant.
fn downsample<const S: usize>(band: &[u64], w: usize, img: &mut [u8], width: usize, shade: &[u8]) {
    let n = (S * S) as u32;
    for (row, rows) in img.chunks_mut(width).zip(band.chunks(S * w)) {
        for (x, px) in row.iter_mut().enumerate() {
            let mut sum = 0u32;
            for dy in 0..S {
                for &k in &rows[dy * w + x * S..][..S] {
                    sum += u32::from(shade[k as u32 as usize]);
                }
            }
            *px = ((sum + n / 2) / n) as u8;
        }
    }
}

/// Scan-converts one triangle into rows `y0..y1` of a band. Barycentric
/// coordinates and the interpolated depth key step incrementally along a row.
fn raster_triangle(
    p: &[[f32; 3]; 3],
    s: f32,
    w: usize,
    y0: usize,
    y1: usize,
    ortho: bool,
    id: u32,
    band: &mut [u64],
) {
    let q = p.map(|v| [v[0] * s, v[1] * s]);
    let area =
        (q[1][0] - q[0][0]) * (q[2][1] - q[0][1]) - (q[2][0] - q[0][0]) * (q[1][1] - q[0][1]);
    if area == 0.0 || !area.is_finite() {
        return;
    }
    let inv = 1.0 / area;
    let xlo = q[0][0].min(q[1][0]).min(q[2][0]) - 0.5;
    let xhi = q[0][0].max(q[1][0]).max(q[2][0]) - 0.5;
    let ylo = q[0][1].min(q[1][1]).min(q[2][1]) - 0.5;
    let yhi = q[0][1].max(q[1][1]).max(q[2][1]) - 0.5;
    let i0 = ceil_f32(xlo).max(0.0);
    let i1 = floor_f32(xhi).min((w - 1) as f32);
    let j0 = ceil_f32(ylo).max(y0 as f32);
    let j1 = floor_f32(yhi).min((y1 - 1) as f32);
    if i1 < i0 || j1 < j0 {
        return;
    }
    let (i0, i1, j0, j1) = (i0 as usize, i1 as usize, j0 as usize, j1 as usize);
    // b_k(x, y) = a_k·x + c_k·y + d_k: the barycentric coordinate of corner k,
    // from the edge opposite it; b_2 = 1 − b_0 − b_1.
    let coef = |a: [f32; 2], b: [f32; 2]| {
        let (ax, ay) = ((a[1] - b[1]) * inv, (b[0] - a[0]) * inv);
        (ax, ay, -(ax * a[0] + ay * a[1]))
    };
    let e0 = coef(q[1], q[2]);
    let e1 = coef(q[2], q[0]);
    let e2 = (-e0.0 - e1.0, -e0.1 - e1.1, 1.0 - e0.2 - e1.2);
    // Interpolated key quantity: 1/z (perspective, nearer = larger) or z.
    let val = p.map(|v| if ortho { v[2] } else { 1.0 / v[2] });
    let (dv0, dv1) = (val[0] - val[2], val[1] - val[2]);
    for j in j0..=j1 {
        let y = j as f32 + 0.5;
        // The samples of this row where every b_k ≥ −EPS: an interval of x.
        let (mut xl, mut xr) = (i0 as f32 + 0.5, i1 as f32 + 0.5);
        // (A NaN bound, from an overflowing coefficient, fails both
        // comparisons and is ignored, as `f32::max` and `min` ignore it.)
        for e in [e0, e1, e2] {
            let r = e.1 * y + e.2 + EPS;
            if e.0 > 0.0 {
                let c = -r / e.0;
                if c > xl {
                    xl = c;
                }
            } else if e.0 < 0.0 {
                let c = -r / e.0;
                if c < xr {
                    xr = c;
                }
            } else if r < 0.0 {
                xr = f32::NEG_INFINITY;
            }
        }
        if xr < xl {
            continue;
        }
        // 0.5 ≤ xl ≤ xr ≤ w − 0.5 here, so both ends are whole samples
        // ceil(xl − ½) and floor(xr − ½) in 0..w.
        let (a, b) = (ceil_index(xl - 0.5), floor_index(xr - 0.5));
        if b < a {
            continue;
        }
        let x = a as f32 + 0.5;
        let b0 = e0.0 * x + e0.1 * y + e0.2;
        let b1 = e1.0 * x + e1.1 * y + e1.2;
        let mut v = val[2] + b0 * dv0 + b1 * dv1;
        let dv = e0.0 * dv0 + e1.0 * dv1;
        for k in &mut band[(j - y0) * w + a..=(j - y0) * w + b] {
            if v > 0.0 {
                *k = (*k).max(pack(v, ortho, id));
            }
            v += dv;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearer_triangle_wins_and_coverage_matches_area() {
        // Two overlapping screen triangles; the second is nearer.
        let verts = vec![
            [0.0, 0.0, 5.0],
            [8.0, 0.0, 5.0],
            [0.0, 8.0, 5.0],
            [0.0, 0.0, 2.0],
            [4.0, 0.0, 2.0],
            [0.0, 4.0, 2.0],
        ];
        let tris = vec![[0, 1, 2], [3, 5, 4]];
        let (zb, img) = DepthBuffer::render(&verts, &tris, 8, 8, 2, false, &[100, 200]);
        assert!((zb.at(0, 0) - 2.0).abs() < 1e-5);
        assert!((zb.at(6, 6) - 5.0).abs() < 1e-5);
        let covered = zb.keys.iter().filter(|&&k| k != 0).count();
        // Area in samples: 16·16/2 = 128 (± the diagonal).
        assert!((covered as i32 - 128).abs() < 16, "{covered}");
        assert_eq!(zb.at(15, 15), f32::INFINITY);
        // Output pixel (0, 0) is all near triangle, (7, 7) background.
        assert_eq!(img[0], 200);
        assert_eq!(img[63], 255);
        let near = img.iter().filter(|&&g| g == 200).count();
        assert!((near as i32 - 8).abs() < 4, "{near}");
        assert!(zb.visible(1.0, 1.0, 1.9) && !zb.visible(1.0, 1.0, 2.1));
        assert!(zb.visible(7.5, 7.5, 100.0));
    }

    #[test]
    fn every_covered_sample_is_kept_where_most_of_the_canvas_is_empty() {
        // A wide canvas (many stretches of keys a band) with two small
        // triangles far apart in one band: what they cover is kept, the
        // background between them stays empty.
        let verts = vec![
            [3.0, 2.0, 4.0],
            [40.0, 2.0, 4.0],
            [3.0, 14.0, 4.0],
            [700.0, 5.0, 3.0],
            [760.0, 9.0, 3.0],
            [720.0, 13.0, 3.0],
        ];
        let tris = vec![[0, 1, 2], [3, 5, 4]];
        let (zb, _) = DepthBuffer::render(&verts, &tris, 800, 40, 2, true, &[100, 200]);
        assert!(
            zb.width * 16 > 8 * KEY_STRETCH,
            "a band spans many stretches"
        );
        // Barycentric coordinates of a sample's centre in each triangle.
        let inside = |t: &[u32; 3], x: f32, y: f32| {
            let [a, b, c] = t.map(|i| verts[i as usize]);
            let area = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
            let l1 = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / area;
            let l2 = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / area;
            l1.min(l2).min(1.0 - l1 - l2)
        };
        let (mut kept, mut empty) = (0, 0);
        for j in 0..zb.height {
            for i in 0..zb.width {
                let (x, y) = ((i as f32 + 0.5) / 2.0, (j as f32 + 0.5) / 2.0);
                let margin = tris.iter().map(|t| inside(t, x, y)).fold(-1.0f32, f32::max);
                let depth = zb.at(i as isize, j as isize);
                if margin > 0.01 {
                    assert!(depth.is_finite(), "sample {i},{j} inside, not kept");
                    kept += 1;
                } else if margin < -0.01 {
                    assert_eq!(depth, f32::INFINITY, "sample {i},{j} outside");
                    empty += 1;
                }
            }
        }
        assert!(
            kept > 1000 && empty > 50 * kept,
            "{kept} kept, {empty} empty"
        );
    }

    #[test]
    fn perspective_depth_is_interpolated_through_inverse_z() {
        let verts = vec![[0.0, 0.0, 1.0], [16.0, 0.0, 3.0], [0.0, 16.0, 1.0]];
        let (zb, _) = DepthBuffer::render(&verts, &[[0, 1, 2]], 16, 16, 2, false, &[0]);
        // Halfway across in screen space 1/z is halfway: z = 1/((1 + 1/3)/2) = 1.5.
        let z = zb.at(15, 0).max(zb.at(16, 0));
        assert!((z - 1.5).abs() < 0.1, "{z}");
    }

    #[test]
    fn bands_do_not_depend_on_thread_count() {
        let verts: Vec<[f32; 3]> = (0..300)
            .map(|i| {
                let a = i as f32 * 0.7;
                [
                    50.0 + 45.0 * a.cos(),
                    50.0 + 45.0 * (1.3 * a).sin(),
                    1.0 + (i % 7) as f32,
                ]
            })
            .collect();
        let tris: Vec<[u32; 3]> = (0..298).map(|i| [i, i + 1, i + 2]).collect();
        let g: Vec<u8> = (0..298).map(|i| i as u8).collect();
        let a = DepthBuffer::render(&verts, &tris, 100, 100, 2, false, &g);
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let b = pool.install(|| DepthBuffer::render(&verts, &tris, 100, 100, 2, false, &g));
        assert_eq!(a.0.keys, b.0.keys);
        assert_eq!(a.1, b.1);
    }
}
