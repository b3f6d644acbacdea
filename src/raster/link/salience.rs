//! How much a traced stroke stands out: the number that T_h is compared
//! with, written as `data-salience`.

/// Length, in pixels, at which a stroke's salience reaches 1 − 1/e of its
/// mean likelihood: a short fragment counts for less than a long contour of
/// the same strength, because texture gives many short ridges and an
/// object's outline few long ones.
pub const SALIENCE_LENGTH: f32 = 20.0;

/// Salience of a stroke over `pixels`: its mean likelihood times
/// 1 − exp(−length / [`SALIENCE_LENGTH`]), with the length counted in
/// pixels. In [0, 1] like L, so that T_h means about the same for a stroke
/// as for a pixel.
pub fn salience(pixels: &[usize], likelihood: &[f32]) -> f32 {
    if pixels.is_empty() {
        return 0.0;
    }
    let mean = pixels.iter().map(|&i| likelihood[i]).sum::<f32>() / pixels.len() as f32;
    mean * (1.0 - (-(pixels.len() as f32) / SALIENCE_LENGTH).exp())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn salience_grows_with_strength_and_length() {
        let strong = vec![0.8; 100];
        let weak = vec![0.2; 100];
        let long: Vec<usize> = (0..60).collect();
        let short: Vec<usize> = (0..8).collect();
        assert!(salience(&long, &strong) > salience(&long, &weak));
        assert!(salience(&long, &strong) > salience(&short, &strong));
        assert!(salience(&long, &strong) < 0.8);
        assert_eq!(salience(&[], &strong), 0.0);
    }
}
