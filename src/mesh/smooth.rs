//! Smoothing per-vertex values over the surface at a scale σ relative to
//! R (`--smooth`), so that thresholds see the shape rather than a scan's
//! noise or a triangulation's irregularity (issue 12; rtsc smooths its
//! curvatures the same way before drawing).
//!
//! One step replaces each value by the mean over the vertex and its
//! one-ring, weighted by vertex area: x'_v = Σ_{j ∈ {v} ∪ N(v)} A_j x_j /
//! Σ A_j (a Jacobi step, so the result does not depend on vertex order or
//! thread count). Repeated steps approach a Gaussian whose variance grows
//! by about ⅜ h̄² per step along each axis (a random walk that stays put one
//! time in seven and moves about h̄, the mean edge length), hence
//! [`steps_for`].

use super::halfedge::HalfEdgeMesh;
use super::trimesh::TriMesh;
use rayon::prelude::*;

/// The most steps [`steps_for`] asks for (a σ of about 7 mean edges):
/// coarser smoothing would cost more than the rest of the pipeline.
pub const MAX_STEPS: usize = 128;

/// Steps of [`diffuse`] that smooth at scale `sigma` (model units) on a mesh
/// of mean edge length `mean_edge`: n = round((8/3)(σ/h̄)²), at most
/// [`MAX_STEPS`] (so 0 when σ is well under an edge: a coarse mesh is
/// left as it is).
pub fn steps_for(sigma: f64, mean_edge: f64) -> usize {
    if !(sigma > 0.0 && mean_edge > 0.0) {
        return 0;
    }
    let n = (8.0 / 3.0 * (sigma / mean_edge).powi(2)).round();
    (n as usize).min(MAX_STEPS)
}

/// The mean length of the edges of `he`.
pub fn mean_edge_length(mesh: &TriMesh, he: &HalfEdgeMesh) -> f64 {
    if he.edges.is_empty() {
        return 0.0;
    }
    let total: f64 = he
        .edges
        .par_iter()
        .with_min_len(4096)
        .map(|e| {
            let [a, b] = e.v.map(|v| mesh.positions[v as usize]);
            let d = [0, 1, 2].map(|i| f64::from(a[i] - b[i]));
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
        })
        .sum();
    total / he.edges.len() as f64
}

/// `steps` area-weighted one-ring averaging steps of `values`.
pub fn diffuse<const N: usize>(
    values: &[[f32; N]],
    area: &[f32],
    he: &HalfEdgeMesh,
    steps: usize,
) -> Vec<[f32; N]> {
    let mut cur = values.to_vec();
    if steps == 0 {
        return cur;
    }
    let weight: Vec<f32> = area.iter().map(|a| a.max(0.0)).collect();
    // Two buffers taken in turn: a fresh one each step would be a fresh
    // mapping (over malloc's threshold), its pages faulted in again.
    let mut next = cur.clone();
    for _ in 0..steps {
        next.par_iter_mut()
            .with_min_len(1024)
            .enumerate()
            .for_each(|(v, out)| {
                let mut sum = [0f32; N];
                let mut wsum = 0f32;
                let mut add = |j: usize| {
                    let a = weight[j];
                    for (s, x) in sum.iter_mut().zip(&cur[j]) {
                        *s += a * x;
                    }
                    wsum += a;
                };
                add(v);
                for &j in he.neighbours(v) {
                    add(j as usize);
                }
                *out = if wsum > 0.0 {
                    sum.map(|s| s / wsum)
                } else {
                    cur[v]
                };
            });
        std::mem::swap(&mut cur, &mut next);
    }
    cur
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_grow_with_the_square_of_sigma_and_are_capped() {
        assert_eq!(steps_for(0.0, 1.0), 0);
        assert_eq!(steps_for(0.2, 1.0), 0, "under an edge: none");
        assert_eq!(steps_for(1.0, 1.0), 3);
        assert_eq!(steps_for(2.0, 1.0), 11);
        assert_eq!(steps_for(100.0, 1.0), MAX_STEPS);
    }

    #[test]
    fn diffusion_spreads_a_spike_to_its_neighbours() {
        let m = crate::mesh::curvature::tests::sphere(12, 24);
        let he = HalfEdgeMesh::build(&m);
        let area = vec![1.0; m.positions.len()];
        let mut x = vec![[0f32]; m.positions.len()];
        x[100] = [1.0];
        let y = diffuse(&x, &area, &he, 4);
        assert!(y[100][0] < 0.5 && y[100][0] > 0.0);
        let near = he.neighbours(100)[0] as usize;
        assert!(y[near][0] > 0.0);
        assert_eq!(diffuse(&x, &area, &he, 0), x);
    }
}
