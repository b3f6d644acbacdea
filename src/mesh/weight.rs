//! Line weight (§3.3): width from the curvature measure w_i, never below
//! the minimum ε.
//!
//! The paper extrudes each chain vertex to v + |w_i|·N_i and renders the
//! ribbon. Here the width is given in screen space instead (so a line keeps
//! its weight whatever its angle to the viewer, and silhouettes, whose
//! normals lie in the image plane, are not foreshortened to nothing):
//! relative weight r_i = clamp(|w_i| / w_ref, ε, 1), stroke width at r = 1
//! = `weight_scale` px. w_ref is the 90th percentile of |w| over every
//! point of every drawn run, so that one drawing's weights span the brush's
//! range whatever the mesh's noise; it is written to the provenance.

/// The reference curvature: the 90th percentile of `weights` (1 if empty
/// or zero).
pub fn reference(weights: &[f32]) -> f32 {
    let mut w: Vec<f32> = weights.iter().copied().filter(|x| x.is_finite()).collect();
    if w.is_empty() {
        return 1.0;
    }
    let k = ((w.len() - 1) as f64 * 0.9).round() as usize;
    let (_, r, _) = w.select_nth_unstable_by(k, f32::total_cmp);
    if *r > 0.0 {
        *r
    } else {
        1.0
    }
}

/// r_i = clamp(|w_i| / w_ref, ε, 1).
pub fn relative(w: f32, w_ref: f32, min_weight: f64) -> f64 {
    (f64::from(w.abs()) / f64::from(w_ref)).clamp(min_weight.min(1.0), 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_is_the_ninetieth_percentile() {
        let w: Vec<f32> = (1..=11).map(|i| i as f32).collect();
        assert_eq!(reference(&w), 10.0);
        assert_eq!(reference(&[]), 1.0);
        assert_eq!(reference(&[0.0, 0.0]), 1.0);
    }

    #[test]
    fn relative_weight_is_clamped_to_epsilon_and_one() {
        assert_eq!(relative(0.0, 2.0, 0.25), 0.25);
        assert_eq!(relative(-1.0, 2.0, 0.25), 0.5);
        assert_eq!(relative(9.0, 2.0, 0.25), 1.0);
    }
}
