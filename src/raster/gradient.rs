//! Image gradients: the vector g (as a unit direction) and the magnitude ĝ
//! normalised to [0, 1] that eqs. (1)–(4) and (12)–(13) use.

use rayon::prelude::*;

/// The gradient of a luminance image, row-major.
#[derive(Clone, Debug)]
pub struct Gradient {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Unit gradient direction g/|g| at each pixel; (0, 0) where |g| = 0.
    pub dir: Vec<[f32; 2]>,
    /// Gradient magnitude ĝ divided by its maximum over the image, in [0, 1].
    pub mag: Vec<f32>,
}

/// Sobel gradient of `lum` (`width`×`height`, row-major), with the border
/// replicated. A flat image has ĝ = 0 everywhere.
pub fn sobel(lum: &[f32], width: usize, height: usize) -> Gradient {
    from_vectors(&sobel_vector(lum, width, height), width, height)
}

/// The raw Sobel gradient vectors (divided by 8) of one plane, with the
/// border replicated.
pub fn sobel_vector(lum: &[f32], width: usize, height: usize) -> Vec<[f32; 2]> {
    assert_eq!(lum.len(), width * height);
    let at = |x: isize, y: isize| {
        let x = x.clamp(0, width as isize - 1) as usize;
        let y = y.clamp(0, height as isize - 1) as usize;
        lum[y * width + x]
    };
    let mut raw = vec![[0.0f32; 2]; width * height];
    raw.par_chunks_mut(width.max(1))
        .enumerate()
        .for_each(|(y, row)| {
            let y = y as isize;
            for (x, g) in row.iter_mut().enumerate() {
                let x = x as isize;
                let gx = (at(x + 1, y - 1) + 2.0 * at(x + 1, y) + at(x + 1, y + 1))
                    - (at(x - 1, y - 1) + 2.0 * at(x - 1, y) + at(x - 1, y + 1));
                let gy = (at(x - 1, y + 1) + 2.0 * at(x, y + 1) + at(x + 1, y + 1))
                    - (at(x - 1, y - 1) + 2.0 * at(x, y - 1) + at(x + 1, y - 1));
                *g = [gx / 8.0, gy / 8.0];
            }
        });
    raw
}

/// Splits raw gradient vectors into unit directions and magnitudes
/// normalised by their maximum.
pub fn from_vectors(raw: &[[f32; 2]], width: usize, height: usize) -> Gradient {
    let norms: Vec<f32> = raw.par_iter().map(|g| g[0].hypot(g[1])).collect();
    let max = norms.iter().copied().fold(0.0f32, f32::max);
    let scale = if max > 0.0 { 1.0 / max } else { 0.0 };
    let dir = raw
        .par_iter()
        .zip(&norms)
        .map(|(g, &n)| {
            if n > 0.0 {
                [g[0] / n, g[1] / n]
            } else {
                [0.0, 0.0]
            }
        })
        .collect();
    let mag = norms.par_iter().map(|&n| n * scale).collect();
    Gradient {
        width,
        height,
        dir,
        mag,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertical_step_has_horizontal_gradient_of_full_strength() {
        let (w, h) = (8, 6);
        let lum: Vec<f32> = (0..w * h)
            .map(|i| if i % w >= 4 { 1.0 } else { 0.0 })
            .collect();
        let g = sobel(&lum, w, h);
        let i = 2 * w + 4;
        assert!((g.mag[i] - 1.0).abs() < 1e-6);
        assert!((g.dir[i][0] - 1.0).abs() < 1e-6 && g.dir[i][1].abs() < 1e-6);
        assert_eq!(g.mag[2 * w], 0.0);
        assert!(g.mag.iter().all(|&m| (0.0..=1.0).contains(&m)));
    }

    #[test]
    fn flat_image_has_no_gradient() {
        let g = sobel(&[0.5; 12], 4, 3);
        assert!(g.mag.iter().all(|&m| m == 0.0));
        assert!(g.dir.iter().all(|d| d == &[0.0, 0.0]));
    }
}
