//! Per-vertex curvature w_i (§3.1 "Curvature Estimation"), used to find
//! convex and concave vertices (cap and pit edges) and as the line weight of
//! §3.3.
//!
//! The paper names two estimators without formulas. Both are given here one
//! sign convention, w > 0 where the surface bends away from its outward
//! normal (convex) and w < 0 where it bends toward it, and both are scaled by
//! the bounding radius R of the mesh so that thresholds are unitless (a
//! sphere of radius R has w = 1 everywhere).

use super::halfedge::{cross, dot, sub, HalfEdgeMesh};
use super::load::TriMesh;
use rayon::prelude::*;

/// Which estimator gives w_i.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Estimator {
    /// Turk's approximate maximum curvature (the paper's ref. 27, "m1").
    ///
    /// For vertex v with unit normal N and neighbours w_j, the circle through
    /// w_j tangent to the surface at v has curvature
    /// κ_j = 2 (w_j − v)·N / |w_j − v|², positive when w_j lies above the
    /// tangent plane (the surface bends toward N). Turk's maximum curvature is
    /// κ_max = max_j κ_j, and w = −κ_max · R. So w > τ means that every
    /// direction bends away from the normal by more than τ (an elliptic,
    /// convex region: a cap), and w < −τ that some direction bends toward it
    /// by more than τ (a concave fold, including the concave direction of a
    /// saddle such as the inner ring of a torus: a pit).
    Turk,
    /// Mean curvature from the cotangent formula (the paper's ref. 28,
    /// "m2": "a method related to the calculation of mean curvature", with
    /// the operator of Meyer et al., ref. 29).
    ///
    /// K(v) = 1/(2A) · Σ_j (cot α_j + cot β_j)(v − w_j), with A one third of
    /// the area of the triangles around v, and α_j, β_j the angles opposite
    /// edge v w_j; w = ½ K(v)·N · R, the mean curvature. Convex where w > τ,
    /// concave where w < −τ. Note that the mean curvature of a torus of tube
    /// radius r and ring radius a is positive on its inner ring unless
    /// a < 2r, so on slim tori this estimator finds no pits.
    Nomura,
    /// Principal curvatures from per-vertex curvature tensors
    /// (Rusinkiewicz 2004, [`super::tensor`]): w = κ₂·R on elliptic convex
    /// regions, κ₁·R on elliptic concave ones and 0 elsewhere
    /// ([`super::tensor::elliptic_measure`]: the paper's footnote on
    /// elliptic regions), with max |κ|·R as the line weight.
    Tensor,
}

/// w_i for every vertex, scaled by `radius` (see [`Estimator`]).
pub fn vertex_curvature(
    mesh: &TriMesh,
    he: &HalfEdgeMesh,
    estimator: Estimator,
    radius: f32,
) -> Vec<f32> {
    match estimator {
        Estimator::Turk => turk(mesh, he, radius),
        Estimator::Nomura => nomura(mesh, he, radius),
        Estimator::Tensor => {
            super::tensor::elliptic_measure(&super::tensor::principal(mesh, he, 0), radius)
        }
    }
}

/// w = −max_j 2 (w_j − v)·N / |w_j − v|² · R.
fn turk(mesh: &TriMesh, he: &HalfEdgeMesh, radius: f32) -> Vec<f32> {
    (0..mesh.positions.len())
        .into_par_iter()
        .with_min_len(1024)
        .map(|v| {
            let p = mesh.positions[v];
            let n = he.vertex_normals[v];
            let mut kmax = f32::NEG_INFINITY;
            for &w in he.neighbours(v) {
                let d = sub(mesh.positions[w as usize], p);
                let l2 = dot(d, d);
                if l2 > 0.0 {
                    kmax = kmax.max(2.0 * dot(d, n) / l2);
                }
            }
            if kmax.is_finite() {
                -kmax * radius
            } else {
                0.0
            }
        })
        .collect()
}

/// w = ½ K(v)·N · R with the cotangent mean-curvature normal K.
fn nomura(mesh: &TriMesh, he: &HalfEdgeMesh, radius: f32) -> Vec<f32> {
    let nv = mesh.positions.len();
    let mut k = vec![[0f32; 3]; nv];
    let mut area = vec![0f32; nv];
    for t in &mesh.triangles {
        let p = t.map(|i| mesh.positions[i as usize]);
        let a = 0.5
            * dot(
                cross(sub(p[1], p[0]), sub(p[2], p[0])),
                cross(sub(p[1], p[0]), sub(p[2], p[0])),
            )
            .sqrt();
        for c in 0..3 {
            let (i, j) = ((c + 1) % 3, (c + 2) % 3);
            // cot of the angle at corner c, opposite edge i–j.
            let u = sub(p[i], p[c]);
            let w = sub(p[j], p[c]);
            let s = dot(cross(u, w), cross(u, w)).sqrt();
            let cot = if s > 0.0 { dot(u, w) / s } else { 0.0 };
            let d = sub(p[i], p[j]);
            let (vi, vj) = (t[i] as usize, t[j] as usize);
            for q in 0..3 {
                k[vi][q] += cot * d[q];
                k[vj][q] -= cot * d[q];
            }
            area[t[c] as usize] += a / 3.0;
        }
    }
    k.into_par_iter()
        .zip(area)
        .zip(&he.vertex_normals)
        .map(|((k, a), &n)| {
            if a > 0.0 {
                0.5 * dot(k, n) / (2.0 * a) * radius
            } else {
                0.0
            }
        })
        .collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A UV sphere of radius 1 (rings × segments quads, poles as fans).
    pub(crate) fn sphere(rings: usize, segs: usize) -> TriMesh {
        let mut positions = vec![[0.0, 1.0, 0.0]];
        for r in 1..rings {
            let th = std::f32::consts::PI * r as f32 / rings as f32;
            for s in 0..segs {
                let ph = std::f32::consts::TAU * s as f32 / segs as f32;
                positions.push([th.sin() * ph.cos(), th.cos(), -th.sin() * ph.sin()]);
            }
        }
        positions.push([0.0, -1.0, 0.0]);
        let id = |r: usize, s: usize| (1 + (r - 1) * segs + s % segs) as u32;
        let mut triangles = Vec::new();
        for s in 0..segs {
            triangles.push([0, id(1, s), id(1, s + 1)]);
        }
        for r in 1..rings - 1 {
            for s in 0..segs {
                triangles.push([id(r, s), id(r + 1, s), id(r + 1, s + 1)]);
                triangles.push([id(r, s), id(r + 1, s + 1), id(r, s + 1)]);
            }
        }
        let last = positions.len() as u32 - 1;
        for s in 0..segs {
            triangles.push([id(rings - 1, s + 1), id(rings - 1, s), last]);
        }
        TriMesh {
            positions,
            triangles,
            parts: Vec::new(),
        }
    }

    #[test]
    fn unit_sphere_is_convex_with_w_near_one_for_both() {
        let m = sphere(24, 48);
        let he = HalfEdgeMesh::build(&m);
        for est in [Estimator::Turk, Estimator::Nomura, Estimator::Tensor] {
            let w = vertex_curvature(&m, &he, est, 1.0);
            for (i, &x) in w.iter().enumerate() {
                assert!((0.5..1.5).contains(&x), "{est:?} vertex {i}: {x}");
            }
        }
    }

    #[test]
    fn scaling_the_radius_scales_w() {
        let m = sphere(8, 16);
        let he = HalfEdgeMesh::build(&m);
        let a = vertex_curvature(&m, &he, Estimator::Turk, 1.0);
        let b = vertex_curvature(&m, &he, Estimator::Turk, 3.0);
        assert!((b[5] / a[5] - 3.0).abs() < 1e-4);
    }

    #[test]
    fn inside_out_sphere_is_concave() {
        let mut m = sphere(12, 24);
        for t in &mut m.triangles {
            t.swap(1, 2);
        }
        let he = HalfEdgeMesh::build(&m);
        for est in [Estimator::Turk, Estimator::Nomura, Estimator::Tensor] {
            let w = vertex_curvature(&m, &he, est, 1.0);
            assert!(w.iter().all(|&x| x < -0.5), "{est:?}");
        }
    }
}
