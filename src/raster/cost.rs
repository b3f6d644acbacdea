//! The linking cost of eq. (5), shared by gap bridging (§4.2.1) and stroke
//! extraction (§4.2.2).

/// eq. (5): c_ij = l_ij² · δ_ij · max(|n_i·s_ij|, |n_j·s_ij|).
///
/// The printed text runs two definitions together ("δ_ij = 1 − |n_i·n_j|/2 ·
/// l_ij is the distance between p_i and p_j"). We read it as
/// δ_ij = 1 − |n_i·n_j| / 2 and l_ij = |p_j − p_i|, which matches the text's
/// summary: the cost is low when the distance is short, when the normals are
/// alike (δ → 1/2), and when the step runs along the line, orthogonal to the
/// normals (|n·s| → 0).
pub fn link_cost(pi: [f32; 2], ni: [f32; 2], pj: [f32; 2], nj: [f32; 2]) -> f32 {
    let (dx, dy) = (pj[0] - pi[0], pj[1] - pi[1]);
    let l2 = dx * dx + dy * dy;
    if l2 == 0.0 {
        return 0.0;
    }
    let l = l2.sqrt();
    let s = [dx / l, dy / l];
    let delta = 1.0 - 0.5 * (ni[0] * nj[0] + ni[1] * nj[1]).abs();
    let across = (ni[0] * s[0] + ni[1] * s[1])
        .abs()
        .max((nj[0] * s[0] + nj[1] * s[1]).abs());
    l2 * delta * across
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn collinear_neighbours_cost_less_than_perpendicular_ones() {
        let n = [0.0, 1.0]; // a horizontal line
        let along = link_cost([0.0, 0.0], n, [1.0, 0.0], n);
        let across = link_cost([0.0, 0.0], n, [0.0, 1.0], n);
        let diagonal = link_cost([0.0, 0.0], n, [1.0, 1.0], n);
        assert!(
            along < across && along < diagonal,
            "{along} {diagonal} {across}"
        );
        assert!((across - 0.5).abs() < 1e-6, "l² = 1, δ = 1/2, |n·s| = 1");
    }

    #[test]
    fn unlike_normals_and_distance_raise_the_cost() {
        let p = [0.0, 0.0];
        let q = [2.0, 1.0];
        let alike = link_cost(p, [0.0, 1.0], q, [0.0, 1.0]);
        let unlike = link_cost(p, [0.0, 1.0], q, [1.0, 0.0]);
        assert!(unlike > alike);
        let far = link_cost(p, [0.0, 1.0], [4.0, 2.0], [0.0, 1.0]);
        assert!((far - 4.0 * alike).abs() < 1e-5, "quadratic in distance");
    }
}
