//! Per-vertex curvature tensors: principal curvatures κ₁ ≥ κ₂ and their
//! directions, after Rusinkiewicz, "Estimating Curvatures and Their
//! Derivatives on Triangle Meshes" (3DPVT 2004), §3–4. They are the
//! `--curvature tensor` estimator and the radial curvature of suggestive
//! contours ([`super::suggestive`]). See docs/ARCHITECTURE.md, "Mesh
//! curvature".
//!
//! 1. Every vertex p gets a frame (u_p, v_p, N_p): N_p the vertex normal,
//!    u_p ⊥ N_p chosen from the coordinate axis least aligned with N_p.
//! 2. Every face gets the second fundamental form II_f = [[e, f], [f, g]] in
//!    its own frame (u_f along its first edge, v_f = n_f × u_f) by least
//!    squares on its three edges (Rusinkiewicz eq. 4): for edge e_i and the
//!    difference Δn_i of the vertex normals at its ends,
//!    II_f (e_i·u_f, e_i·v_f)ᵀ = (Δn_i·u_f, Δn_i·v_f)ᵀ — six equations in
//!    e, f, g, solved through the normal equations.
//! 3. II_f is re-expressed in each corner's vertex frame, rotated so that
//!    its normal meets n_f (§4, eq. 5: II(u, v) = uᵀ II_f v), and averaged
//!    with the corner's mixed Voronoi area (Meyer et al. 2003: the Voronoi
//!    region of the corner in a non-obtuse triangle; half the triangle at
//!    an obtuse corner, a quarter at the other two).
//! 4. The 2×2 tensor's eigenvalues are κ₁ ≥ κ₂, its eigenvectors d₁, d₂.
//!
//! The sign follows [`super::curvature`]: with outward normals Δn points
//! along the edge on a convex surface, so a sphere of radius r has
//! κ₁ = κ₂ = +1/r. Optional smoothing ([`super::smooth`]) acts on the
//! tensor embedded in 3D, Σ κ_i d_i d_iᵀ, projected back on each vertex's
//! tangent plane.

use super::halfedge::HalfEdgeMesh;
use super::smooth;
use super::trimesh::TriMesh;
use super::vec3::{cross, dot, scale, sub, unit_or_zero, V3};
use rayon::prelude::*;

/// Principal curvatures and directions of every vertex.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tensors {
    /// κ₁, the larger principal curvature, in 1/model units.
    pub k1: Vec<f32>,
    /// κ₂ ≤ κ₁.
    pub k2: Vec<f32>,
    /// Unit principal direction of κ₁ (tangent to the surface).
    pub d1: Vec<[f32; 3]>,
    /// Unit principal direction of κ₂, N × d₁.
    pub d2: Vec<[f32; 3]>,
    /// Mixed Voronoi area of each vertex (the weights of step 3).
    pub area: Vec<f32>,
}

/// The frame (u, v, n) of a vertex with unit normal `n` (step 1).
fn vertex_frame(n: V3) -> (V3, V3) {
    let a = n.map(f64::abs);
    let axis = if a[0] <= a[1] && a[0] <= a[2] {
        [1.0, 0.0, 0.0]
    } else if a[1] <= a[2] {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let u = unit_or_zero(cross(axis, n));
    (u, cross(n, u))
}

/// Rotates the frame (u, v) about u × v so that its normal becomes
/// `new_n` (Rusinkiewicz §4: the smallest rotation taking one normal to
/// the other).
fn rotate_frame(u: V3, v: V3, new_n: V3) -> (V3, V3) {
    let old_n = cross(u, v);
    let c = dot(old_n, new_n);
    if c <= -1.0 + 1e-12 {
        return (scale(-1.0, u), scale(-1.0, v));
    }
    let perp = sub(new_n, scale(c, old_n));
    let dperp = scale(1.0 / (1.0 + c), [0, 1, 2].map(|i| old_n[i] + new_n[i]));
    (
        sub(u, scale(dot(perp, u), dperp)),
        sub(v, scale(dot(perp, v), dperp)),
    )
}

/// II_f = (e, f, g) of one face by least squares (step 2), in the frame
/// (u_f, v_f); `None` for a degenerate face.
fn face_tensor(p: [V3; 3], n: [V3; 3], uf: V3, vf: V3) -> Option<[f64; 3]> {
    let (mut m00, mut m01, mut m11, mut m22) = (0.0, 0.0, 0.0, 0.0);
    let mut b = [0.0; 3];
    for i in 0..3 {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let e = sub(p[k], p[j]);
        let dn = sub(n[k], n[j]);
        let (eu, ev) = (dot(e, uf), dot(e, vf));
        let (nu, nv) = (dot(dn, uf), dot(dn, vf));
        m00 += eu * eu;
        m01 += eu * ev;
        m11 += eu * eu + ev * ev;
        m22 += ev * ev;
        b[0] += eu * nu;
        b[1] += ev * nu + eu * nv;
        b[2] += ev * nv;
    }
    // [[m00, m01, 0], [m01, m11, m01], [0, m01, m22]] x = b, by Cramer.
    let m12 = m01;
    let det = m00 * (m11 * m22 - m12 * m12) - m01 * m01 * m22;
    let scale = (m00 + m11 + m22).powi(3);
    if det.abs() <= 1e-12 * scale || det.is_nan() {
        return None;
    }
    let x0 = (b[0] * (m11 * m22 - m12 * m12) - m01 * (b[1] * m22 - m12 * b[2])) / det;
    let x1 = (m00 * (b[1] * m22 - m12 * b[2]) - b[0] * (m01 * m22)) / det;
    let x2 = (m00 * (m11 * b[2] - b[1] * m12) - m01 * m01 * b[2] + b[0] * m01 * m12) / det;
    Some([x0, x1, x2])
}

/// Mixed Voronoi areas of the three corners (Meyer et al. 2003, Fig. 4).
fn corner_areas(p: [V3; 3]) -> [f64; 3] {
    let twice = dot(
        cross(sub(p[1], p[0]), sub(p[2], p[0])),
        cross(sub(p[1], p[0]), sub(p[2], p[0])),
    )
    .sqrt();
    let area = 0.5 * twice;
    let mut cot = [0.0; 3];
    for (i, c) in cot.iter_mut().enumerate() {
        let a = sub(p[(i + 1) % 3], p[i]);
        let b = sub(p[(i + 2) % 3], p[i]);
        let dt = dot(a, b);
        if dt < 0.0 {
            let mut w = [0.25 * area; 3];
            w[i] = 0.5 * area;
            return w;
        }
        *c = if twice > 0.0 { dt / twice } else { 0.0 };
    }
    // Corner i: ⅛ (|p_i p_j|² cot ∠k + |p_i p_k|² cot ∠j).
    [0, 1, 2].map(|i| {
        let (j, k) = ((i + 1) % 3, (i + 2) % 3);
        let lij = dot(sub(p[j], p[i]), sub(p[j], p[i]));
        let lik = dot(sub(p[k], p[i]), sub(p[k], p[i]));
        0.125 * (lij * cot[k] + lik * cot[j])
    })
}

/// The mixed Voronoi area of every vertex (the sum of its corner areas).
pub fn vertex_areas(mesh: &TriMesh) -> Vec<f32> {
    let mut area = vec![0f64; mesh.positions.len()];
    for t in &mesh.triangles {
        let w = corner_areas(t.map(|v| mesh.positions[v as usize].map(f64::from)));
        for (c, &v) in t.iter().enumerate() {
            area[v as usize] += w[c];
        }
    }
    area.into_iter().map(|a| a as f32).collect()
}

/// The tensor of every vertex in its own frame `frames`, (II_uu, II_uv,
/// II_vv), and the vertex areas (steps 2–3). Faces are fitted in parallel;
/// their corners are summed in face order, so the result does not depend on
/// the thread count.
fn vertex_tensors(mesh: &TriMesh, frames: &[(V3, V3, V3)]) -> (Vec<[f64; 3]>, Vec<f64>) {
    let nv = mesh.positions.len();
    let corners: Vec<Option<[[f64; 4]; 3]>> = mesh
        .triangles
        .par_iter()
        .with_min_len(1024)
        .map(|t| {
            let p = t.map(|v| mesh.positions[v as usize].map(f64::from));
            let n = t.map(|v| frames[v as usize].2);
            let nf = unit_or_zero(cross(sub(p[1], p[0]), sub(p[2], p[0])));
            let uf = unit_or_zero(sub(p[1], p[0]));
            if dot(nf, nf) == 0.0 || dot(uf, uf) == 0.0 {
                return None;
            }
            let vf = cross(nf, uf);
            let [e, f, g] = face_tensor(p, n, uf, vf)?;
            let w = corner_areas(p);
            Some([0, 1, 2].map(|c| {
                let (u0, v0, _) = frames[t[c] as usize];
                let (up, vp) = rotate_frame(u0, v0, nf);
                let (u1, v1) = (dot(up, uf), dot(up, vf));
                let (u2, v2) = (dot(vp, uf), dot(vp, vf));
                [
                    w[c] * (e * u1 * u1 + 2.0 * f * u1 * v1 + g * v1 * v1),
                    w[c] * (e * u1 * u2 + f * (u1 * v2 + u2 * v1) + g * v1 * v2),
                    w[c] * (e * u2 * u2 + 2.0 * f * u2 * v2 + g * v2 * v2),
                    w[c],
                ]
            }))
        })
        .collect();
    let mut acc = vec![[0f64; 3]; nv];
    let mut weight = vec![0f64; nv];
    for (t, c) in mesh.triangles.iter().zip(&corners) {
        let Some(c) = c else { continue };
        for k in 0..3 {
            let v = t[k] as usize;
            for i in 0..3 {
                acc[v][i] += c[k][i];
            }
            weight[v] += c[k][3];
        }
    }
    for (a, &w) in acc.iter_mut().zip(&weight) {
        if w > 0.0 {
            *a = a.map(|x| x / w);
        }
    }
    (acc, weight)
}

/// Principal curvatures and directions of every vertex, the tensor first
/// smoothed with `smoothing` iterations of [`smooth::diffuse`] (0: none).
pub fn principal(mesh: &TriMesh, he: &HalfEdgeMesh, smoothing: usize) -> Tensors {
    let frames: Vec<(V3, V3, V3)> = he
        .vertex_normals
        .par_iter()
        .with_min_len(4096)
        .map(|n| {
            let n = n.map(f64::from);
            let (u, v) = vertex_frame(n);
            (u, v, n)
        })
        .collect();
    let (mut t, area) = vertex_tensors(mesh, &frames);
    let area32: Vec<f32> = area.iter().map(|&a| a as f32).collect();
    if smoothing > 0 {
        // Σ κ_i d_i d_iᵀ as (xx, xy, xz, yy, yz, zz).
        let embedded: Vec<[f32; 6]> = t
            .par_iter()
            .zip(&frames)
            .map(|(&[a, b, c], &(u, v, _))| {
                let m = |i: usize, j: usize| {
                    a * u[i] * u[j] + b * (u[i] * v[j] + v[i] * u[j]) + c * v[i] * v[j]
                };
                [m(0, 0), m(0, 1), m(0, 2), m(1, 1), m(1, 2), m(2, 2)].map(|x| x as f32)
            })
            .collect();
        let smoothed = smooth::diffuse(&embedded, &area32, he, smoothing);
        t = smoothed
            .par_iter()
            .zip(&frames)
            .map(|(m, &(u, v, _))| {
                let m = m.map(f64::from);
                let q = |a: V3, b: V3| {
                    let ma = [
                        m[0] * a[0] + m[1] * a[1] + m[2] * a[2],
                        m[1] * a[0] + m[3] * a[1] + m[4] * a[2],
                        m[2] * a[0] + m[4] * a[1] + m[5] * a[2],
                    ];
                    dot(ma, b)
                };
                [q(u, u), q(u, v), q(v, v)]
            })
            .collect();
    }
    let eig: Vec<(f32, f32, [f32; 3], [f32; 3])> = t
        .par_iter()
        .zip(&frames)
        .map(|(&[a, b, c], &(u, v, _))| {
            let h = 0.5 * (a + c);
            let d = (0.25 * (a - c) * (a - c) + b * b).sqrt();
            let th = 0.5 * (2.0 * b).atan2(a - c);
            let (s, co) = th.sin_cos();
            let d1 = [0, 1, 2].map(|i| (co * u[i] + s * v[i]) as f32);
            let d2 = [0, 1, 2].map(|i| (-s * u[i] + co * v[i]) as f32);
            ((h + d) as f32, (h - d) as f32, d1, d2)
        })
        .collect();
    Tensors {
        k1: eig.iter().map(|e| e.0).collect(),
        k2: eig.iter().map(|e| e.1).collect(),
        d1: eig.iter().map(|e| e.2).collect(),
        d2: eig.iter().map(|e| e.3).collect(),
        area: area32,
    }
}

/// The cap/pit measure w of `--curvature tensor` (units of 1/R): κ₂·R
/// where both principal curvatures are positive (an elliptic convex
/// region, the paper's cap, §3.1 footnote), κ₁·R where both are negative
/// (elliptic concave, a pit), 0 on saddles, cylinders and planes — so a
/// machined part's fillets and flat faces give no caps or pits.
pub fn elliptic_measure(t: &Tensors, radius: f32) -> Vec<f32> {
    t.k1.iter()
        .zip(&t.k2)
        .map(|(&k1, &k2)| {
            if k2 > 0.0 {
                k2 * radius
            } else if k1 < 0.0 {
                k1 * radius
            } else {
                0.0
            }
        })
        .collect()
}

/// The line-weight measure of `--curvature tensor`: the principal
/// curvature of larger magnitude, max(|κ₁|, |κ₂|)·R, so tubes and limbs,
/// curved across, get weight though they are no caps.
pub fn weight_measure(t: &Tensors, radius: f32) -> Vec<f32> {
    t.k1.iter()
        .zip(&t.k2)
        .map(|(&k1, &k2)| k1.abs().max(k2.abs()) * radius)
        .collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use std::f32::consts::TAU;

    /// A grid of `nu` × `nv` vertices wrapped in u (and in v when
    /// `wrap_v`), at `f(u, v)` for u, v ∈ [0, 1); quads split alternately.
    pub(crate) fn grid(
        nu: usize,
        nv: usize,
        wrap_v: bool,
        f: impl Fn(f32, f32) -> [f32; 3],
    ) -> TriMesh {
        let rows = if wrap_v { nv } else { nv + 1 };
        let mut positions = Vec::new();
        for j in 0..rows {
            for i in 0..nu {
                positions.push(f(i as f32 / nu as f32, j as f32 / nv as f32));
            }
        }
        let id = |i: usize, j: usize| ((j % rows) * nu + i % nu) as u32;
        let mut triangles = Vec::new();
        for j in 0..nv {
            for i in 0..nu {
                let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
                if (i + j) % 2 == 0 {
                    triangles.push([a, b, c]);
                    triangles.push([a, c, d]);
                } else {
                    triangles.push([a, b, d]);
                    triangles.push([b, c, d]);
                }
            }
        }
        TriMesh {
            positions,
            triangles,
            parts: Vec::new(),
        }
    }

    /// Torus of ring radius `a`, tube radius `r`: u around the axis (Y),
    /// v around the tube, outward normals.
    pub(crate) fn torus(a: f32, r: f32, nu: usize, nv: usize) -> TriMesh {
        grid(nu, nv, true, |u, v| {
            let (su, cu) = (TAU * u).sin_cos();
            let (sv, cv) = (TAU * v).sin_cos();
            let rho = a + r * cv;
            [rho * cu, r * sv, -rho * su]
        })
    }

    fn sphere() -> TriMesh {
        crate::mesh::curvature::tests::sphere(40, 80)
    }

    #[test]
    fn sphere_has_both_curvatures_one_over_r() {
        let mut m = sphere();
        let r = 2.5;
        for p in &mut m.positions {
            *p = p.map(|x| x * r);
        }
        let he = HalfEdgeMesh::build(&m);
        let t = principal(&m, &he, 0);
        for v in 0..m.positions.len() {
            // The UV sphere's poles are fans of 80 slivers whose area-weighted
            // vertex normals are off by more; away from them 1 %.
            let tol = if m.positions[v][1].abs() < 0.95 * r {
                0.01
            } else {
                0.2
            };
            for k in [t.k1[v], t.k2[v]] {
                assert!((k * r - 1.0).abs() < tol, "vertex {v}: κ·r = {}", k * r);
            }
        }
    }

    #[test]
    fn cylinder_has_curvatures_one_over_r_and_zero_with_the_right_directions() {
        let r = 0.5;
        // Open tube along Y, height 2, 64 around and 20 along.
        let m = grid(64, 20, false, |u, v| {
            let (s, c) = (TAU * u).sin_cos();
            [r * c, 2.0 * v - 1.0, -r * s]
        });
        let he = HalfEdgeMesh::build(&m);
        let t = principal(&m, &he, 0);
        // Interior rows only: the tube's open ends have one-sided fits.
        for j in 2..19 {
            for i in 0..64 {
                let v = j * 64 + i;
                assert!((t.k1[v] * r - 1.0).abs() < 0.02, "κ₁·r = {}", t.k1[v] * r);
                assert!(t.k2[v].abs() * r < 0.02, "κ₂·r = {}", t.k2[v] * r);
                assert!(t.d2[v][1].abs() > 0.999, "d₂ runs along the axis");
                assert!(t.d1[v][1].abs() < 0.03, "d₁ runs around it");
            }
        }
    }

    #[test]
    fn torus_matches_the_closed_form_curvatures() {
        // κ around the tube = 1/r; along the ring = cos v / (a + r cos v).
        let (a, r) = (1.0f32, 0.4f32);
        let (nu, nv) = (160, 64);
        let m = torus(a, r, nu, nv);
        let he = HalfEdgeMesh::build(&m);
        let t = principal(&m, &he, 0);
        let mut worst = 0f32;
        for j in 0..nv {
            let cv = (TAU * j as f32 / nv as f32).cos();
            let ring = cv / (a + r * cv);
            let (want1, want2) = (1.0 / r, ring);
            for i in 0..nu {
                let v = j * nu + i;
                worst = worst
                    .max((t.k1[v] - want1).abs())
                    .max((t.k2[v] - want2).abs());
            }
        }
        assert!(worst < 0.03 / r, "largest error {worst}");
        // Gaussian curvature changes sign: inner ring saddle, outer elliptic.
        let w = elliptic_measure(&t, 1.0);
        assert!(
            w[0] > 0.5 && w[(nv / 2) * nu] == 0.0,
            "{} {}",
            w[0],
            w[(nv / 2) * nu]
        );
    }

    #[test]
    fn smoothing_removes_noise_but_keeps_the_sphere() {
        let mut m = sphere();
        let mut rng = crate::mesh::rng::SplitMix64::new(1);
        for p in &mut m.positions {
            let s = 1.0 + 0.004 * (rng.below(1000) as f32 / 500.0 - 1.0);
            *p = p.map(|x| x * s);
        }
        let he = HalfEdgeMesh::build(&m);
        // RMS error of κ₁ and κ₂ away from the poles.
        let spread = |t: &Tensors| {
            let e: Vec<f32> = (0..m.positions.len())
                .filter(|&v| m.positions[v][1].abs() < 0.9)
                .flat_map(|v| [t.k1[v] - 1.0, t.k2[v] - 1.0])
                .collect();
            (e.iter().map(|x| x * x).sum::<f32>() / e.len() as f32).sqrt()
        };
        let (raw, smooth) = (principal(&m, &he, 0), principal(&m, &he, 8));
        let (a, b) = (spread(&raw), spread(&smooth));
        assert!(b < 0.4 * a, "raw {a}, smoothed {b}");
        assert!(b < 0.1, "smoothed {b}");
    }
}
