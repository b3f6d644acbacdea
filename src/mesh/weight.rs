//! Line weight (§3.3): width from the curvature measure w_i, never below
//! the minimum ε.
//!
//! The paper extrudes each chain vertex to v + |w_i|·N_i and renders the
//! ribbon (`--weight ribbon`). The default gives the width in screen space
//! instead (`--weight screen`), so a line keeps its weight whatever its
//! angle to the viewer: relative weight r_i = clamp(|w_i| / w_ref, ε, 1),
//! stroke width at r = 1 = `weight_scale` px. w_ref is the 90th percentile
//! of |w| over every point of every drawn run, so that one drawing's
//! weights span the brush's range whatever the mesh's noise; it is written
//! to the provenance.
//!
//! The ribbon's width on screen is the projection of its extrusion
//! |w_i|·N_i: to first order in the extrusion, |w_i| times the part of N_i
//! square to the line of sight, times k/z (the perspective scale at the
//! point's depth). Normalised like the screen weight, r_i = clamp(|w_i| /
//! w_ref · f_i, ε, 1) with f_i = |N_⊥|·z_c/z ([`super::visibility::Run`]):
//! silhouettes, whose normals lie in the image plane, keep their width;
//! creases and caps seen face on thin to ε, as in the paper's figures.

/// The reference curvature: the 90th percentile of `weights` (1 if empty
/// or zero).
pub fn reference(weights: &[f32]) -> f32 {
    let mut w: Vec<f32> = weights.iter().copied().filter(|x| x.is_finite()).collect();
    super::threshold::percentile(&mut w, 90.0)
        .filter(|&r| r > 0.0)
        .unwrap_or(1.0)
}

/// How the width follows the curvature (`--weight`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WeightMode {
    /// r = clamp(|w| / w_ref, ε, 1), whatever the line's angle to the view.
    Screen,
    /// The paper's ribbon v + |w|N as the camera sees it (§3.3).
    Ribbon,
}

/// The ribbon's relative width: clamp(|w| / w_ref · facing, ε, 1).
pub fn ribbon(w: f32, facing: f32, w_ref: f32, min_weight: f64) -> f64 {
    (f64::from(w.abs()) / f64::from(w_ref) * f64::from(facing)).clamp(min_weight.min(1.0), 1.0)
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
    fn a_ribbon_seen_edge_on_thins_to_epsilon_and_square_on_keeps_its_weight() {
        assert_eq!(ribbon(1.0, 1.0, 2.0, 0.25), 0.5);
        assert_eq!(ribbon(1.0, 0.0, 2.0, 0.25), 0.25);
        assert_eq!(ribbon(-4.0, 0.75, 2.0, 0.25), 1.0);
        assert_eq!(ribbon(1.0, 0.6, 1.0, 0.25), f64::from(0.6f32));
    }

    #[test]
    fn relative_weight_is_clamped_to_epsilon_and_one() {
        assert_eq!(relative(0.0, 2.0, 0.25), 0.25);
        assert_eq!(relative(-1.0, 2.0, 0.25), 0.5);
        assert_eq!(relative(9.0, 2.0, 0.25), 1.0);
    }
}
