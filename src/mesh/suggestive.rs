//! Suggestive contours (DeCarlo, Finkelstein, Rusinkiewicz, Santella,
//! "Suggestive Contours for Conveying Shape", SIGGRAPH 2003, §3–4): the
//! points of front faces where the radial curvature κ_r is zero and its
//! derivative toward the viewer, D_w κ_r, is positive — the places that
//! would become contours from a nearby viewpoint. See docs/ARCHITECTURE.md,
//! "Mesh curvature".
//!
//! - v = (e − p)/|e − p| toward the eye (−f in the orthographic view), w its
//!   projection on the tangent plane, |w| = sin θ. The radial curvature is
//!   κ_r = II(ŵ, ŵ) (DeCarlo §3, eq. 2); at each vertex we evaluate
//!   f = II(w, w) = κ₁ (w·d₁)² + κ₂ (w·d₂)² = sin²θ κ_r from the
//!   [`super::tensor`] tensors. f has the zeros of κ_r and the sign of its
//!   derivative there, and fades to nothing where the surface is seen head
//!   on, where w and hence κ_r are ill-defined.
//! - On each front face f is interpolated linearly; where it changes sign
//!   the zero set is the segment between the two edge points at which the
//!   linear interpolation vanishes (DeCarlo §4, the object-space algorithm).
//! - D_w f is the face gradient of the interpolation along ŵ at the face
//!   centre: ∇f = Σ f_i (n × e_i) / 2A, e_i the edge opposite corner i.
//!   This is the finite-difference form of the derivative; DeCarlo et al.
//!   2004 give a closed form from the curvature derivative tensor, which
//!   agrees where the tensors vary linearly over a face.
//! - The strength s = R² D_w f is unitless; a segment is kept when
//!   s > t_d (`--suggestive-threshold`, DeCarlo's t_d; a percentile is
//!   taken over the positive s of the faces crossed by a zero, with the
//!   floor [`STRENGTH_FLOOR`]).
//!
//! The segments' end points are new chain vertices, numbered after the
//! mesh's vertices: point k is chain vertex `nv + k`.

use super::camera::Camera;
use super::halfedge::{cross, dot, normalize, sub, HalfEdgeMesh, NONE};
use super::tensor::Tensors;
use super::threshold::Threshold;
use super::trimesh::TriMesh;
use rayon::prelude::*;

/// The smallest t_d a percentile resolves to: s of a bounding-sphere-sized
/// bend (κ_r going from −1/R to 1/R over 2R would give s ≈ 1) damped by
/// its fade, so flat faces' noise never passes.
pub const STRENGTH_FLOOR: f32 = 0.5;

/// The zero-crossing points and segments of the suggestive contours.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Suggestive {
    /// Segments as pairs of chain vertices (`nv + k` for point k).
    pub segments: Vec<[u32; 2]>,
    /// Point positions on mesh edges.
    pub positions: Vec<[f32; 3]>,
    /// Unit normals at the points (interpolated vertex normals).
    pub normals: Vec<[f32; 3]>,
    /// The weight measure at the points (interpolated).
    pub weights: Vec<f32>,
    /// The mesh vertex each point lies next to (the edge's first end), for
    /// per-part layers.
    pub anchors: Vec<u32>,
    /// s / t_d at each point: the largest over the faces it bounds.
    pub strength: Vec<f32>,
    /// The resolved t_d.
    pub threshold: f32,
}

/// f = II(w, w) at every vertex (see the module comment).
pub fn radial_curvature(mesh: &TriMesh, he: &HalfEdgeMesh, t: &Tensors, cam: &Camera) -> Vec<f32> {
    mesh.positions
        .par_iter()
        .enumerate()
        .with_min_len(1024)
        .map(|(i, p)| {
            let v = to_eye(cam, *p);
            let n = he.vertex_normals[i];
            let w = sub(v, n.map(|c| c * dot(v, n)));
            let (a, b) = (dot(w, t.d1[i]), dot(w, t.d2[i]));
            t.k1[i] * a * a + t.k2[i] * b * b
        })
        .collect()
}

fn to_eye(cam: &Camera, p: [f32; 3]) -> [f32; 3] {
    if cam.ortho {
        cam.forward.map(|c| -c as f32)
    } else {
        normalize([0, 1, 2].map(|i| (cam.eye[i] - f64::from(p[i])) as f32))
    }
}

/// One front face crossed by the zero set: its two crossed half-edges
/// (half-edge 3t + k runs from corner k to corner k + 1) and s.
struct Crossed {
    halves: [u32; 2],
    s: f32,
}

/// The suggestive contours of `mesh` seen by `cam`, with `weight` the
/// per-vertex weight measure and `radius` R.
#[allow(clippy::too_many_arguments)]
pub fn find(
    mesh: &TriMesh,
    he: &HalfEdgeMesh,
    t: &Tensors,
    front: &[bool],
    cam: &Camera,
    weight: &[f32],
    threshold: Threshold,
    radius: f32,
) -> Suggestive {
    let f = radial_curvature(mesh, he, t, cam);
    let r2 = radius * radius;
    let crossed: Vec<Crossed> = mesh
        .triangles
        .par_iter()
        .enumerate()
        .with_min_len(2048)
        .filter_map(|(face, tri)| {
            if !front[face] {
                return None;
            }
            let fv = tri.map(|v| f[v as usize]);
            let pos = fv.map(|x| x >= 0.0);
            if pos[0] == pos[1] && pos[1] == pos[2] {
                return None;
            }
            let p = tri.map(|v| mesh.positions[v as usize]);
            let n2 = cross(sub(p[1], p[0]), sub(p[2], p[0]));
            let twice = dot(n2, n2).sqrt();
            if twice <= 0.0 || twice.is_nan() {
                return None;
            }
            let n = n2.map(|c| c / twice);
            // ∇f = Σ f_i (n × e_i) / 2A.
            let mut g = [0f32; 3];
            for i in 0..3 {
                let e = sub(p[(i + 2) % 3], p[(i + 1) % 3]);
                let r = cross(n, e);
                for (gc, rc) in g.iter_mut().zip(r) {
                    *gc += fv[i] * rc / twice;
                }
            }
            let c = [0, 1, 2].map(|k| (p[0][k] + p[1][k] + p[2][k]) / 3.0);
            let v = to_eye(cam, c);
            let w = normalize(sub(v, n.map(|x| x * dot(v, n))));
            let s = dot(g, w) * r2;
            if s <= 0.0 || s.is_nan() {
                return None;
            }
            let mut halves = [0u32; 2];
            let mut k = 0;
            for i in 0..3 {
                if pos[i] != pos[(i + 1) % 3] {
                    halves[k] = (3 * face + i) as u32;
                    k += 1;
                }
            }
            Some(Crossed { halves, s })
        })
        .collect();
    let td = threshold
        .resolve(crossed.iter().map(|c| c.s), STRENGTH_FLOOR)
        .max(0.0);
    build(mesh, he, &f, weight, &crossed, td)
}

/// The points and segments of the crossed faces with s > t_d.
fn build(
    mesh: &TriMesh,
    he: &HalfEdgeMesh,
    f: &[f32],
    weight: &[f32],
    crossed: &[Crossed],
    td: f32,
) -> Suggestive {
    let nv = mesh.positions.len() as u32;
    let mut edge_of = vec![NONE; mesh.triangles.len() * 3];
    for (k, e) in he.edges.iter().enumerate() {
        for h in e.half {
            if h != NONE {
                edge_of[h as usize] = k as u32;
            }
        }
    }
    let mut point_of = vec![NONE; he.edges.len()];
    let mut out = Suggestive {
        threshold: td,
        ..Suggestive::default()
    };
    for c in crossed.iter().filter(|c| c.s > td) {
        let ratio = if td > 0.0 { c.s / td } else { 1.0 };
        let ids = c.halves.map(|h| {
            let e = edge_of[h as usize] as usize;
            if point_of[e] == NONE {
                let [a, b] = he.edges[e].v.map(|v| v as usize);
                let (fa, fb) = (f[a], f[b]);
                let t = if fa != fb { fa / (fa - fb) } else { 0.5 }.clamp(0.0, 1.0);
                let lerp = |x: [f32; 3], y: [f32; 3]| [0, 1, 2].map(|i| x[i] + t * (y[i] - x[i]));
                point_of[e] = out.positions.len() as u32;
                out.positions
                    .push(lerp(mesh.positions[a], mesh.positions[b]));
                out.normals
                    .push(normalize(lerp(he.vertex_normals[a], he.vertex_normals[b])));
                out.weights.push(weight[a] + t * (weight[b] - weight[a]));
                out.anchors.push(a as u32);
                out.strength.push(ratio);
            }
            let k = point_of[e] as usize;
            out.strength[k] = out.strength[k].max(ratio);
            nv + k as u32
        });
        if ids[0] != ids[1] {
            out.segments.push(ids);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::camera::View;
    use crate::mesh::features::front_faces;
    use crate::mesh::tensor::{principal, tests::torus};

    /// The suggestive contours (t_d = 0) of a torus of ring radius 1 and
    /// tube radius 0.4 about Y, seen with `view`. Seen along the axis, w at
    /// tube angle v lies in the meridian plane, so κ_r = 1/r > 0 everywhere
    /// and there are none; seen at a slant the inner, saddle half has them.
    fn torus_contours(view: View) -> (TriMesh, Suggestive) {
        let m = torus(1.0, 0.4, 120, 48);
        let he = HalfEdgeMesh::build(&m);
        let t = principal(&m, &he, 0);
        let cam = Camera::frame([0.0; 3], 1.4, &view);
        let front = front_faces(&m, &he, &cam);
        let w = vec![1.0; m.positions.len()];
        let s = find(&m, &he, &t, &front, &cam, &w, Threshold::Value(0.0), 1.4);
        (m, s)
    }

    #[test]
    fn a_torus_seen_from_its_axis_has_none() {
        let view = View {
            azimuth: 0.0,
            elevation: 89.9,
            ortho: true,
            ..View::default()
        };
        let (_, s) = torus_contours(view);
        assert!(s.segments.len() < 5, "{} segments", s.segments.len());
    }

    #[test]
    fn a_torus_seen_at_a_slant_has_them_where_the_radial_curvature_vanishes() {
        // Orthographic, elevation 30°: view direction d = (0, sin 30°, cos 30°).
        // At a point of tube angle v and ring angle u, the meridian direction
        // m and the ring direction c carry κ_m = 1/r and κ_c = cos v/(a + r cos v);
        // κ_r = 0 where κ_m (w·m)² + κ_c (w·c)² = 0. Each point found must
        // satisfy it (checked with the exact frame), and lie on the saddle
        // (inner) half, where cos v < 0.
        let el = 30f32.to_radians();
        let view = View {
            azimuth: 0.0,
            elevation: 30.0,
            ortho: true,
            ..View::default()
        };
        let (_, s) = torus_contours(view);
        assert!(s.segments.len() > 40, "{} segments", s.segments.len());
        let d = [0.0, el.sin(), el.cos()];
        let (a, r) = (1.0f32, 0.4f32);
        let mut worst = 0f32;
        for p in &s.positions {
            let rho = (p[0] * p[0] + p[2] * p[2]).sqrt();
            let cv = ((rho - a) / r).clamp(-1.0, 1.0);
            let sv = p[1] / r;
            assert!(cv < 0.2, "a point on the outer, convex half: cos v = {cv}");
            let (cu, su) = (p[0] / rho, -p[2] / rho);
            let n = [cv * cu, sv, -cv * su];
            let m = [-sv * cu, cv, sv * su];
            let c = [-su, 0.0, -cu];
            let dn = dot(d, n);
            let w = [0, 1, 2].map(|i| d[i] - dn * n[i]);
            let (wm, wc) = (dot(w, m), dot(w, c));
            let kr = (wm * wm / r + wc * wc * cv / (a + r * cv)) / (wm * wm + wc * wc).max(1e-6);
            worst = worst.max(kr.abs() * r);
        }
        assert!(worst < 0.15, "|κ_r|·r up to {worst} at the found points");
    }

    #[test]
    fn the_threshold_removes_weak_segments() {
        let view = View {
            azimuth: 0.0,
            elevation: 30.0,
            ortho: true,
            ..View::default()
        };
        let (m, all) = torus_contours(view);
        let he = HalfEdgeMesh::build(&m);
        let t = principal(&m, &he, 0);
        let cam = Camera::frame([0.0; 3], 1.4, &view);
        let front = front_faces(&m, &he, &cam);
        let w = vec![1.0; m.positions.len()];
        let half = find(
            &m,
            &he,
            &t,
            &front,
            &cam,
            &w,
            Threshold::Percentile(50.0),
            1.4,
        );
        assert!(half.segments.len() < all.segments.len());
        assert!(half.segments.len() * 3 > all.segments.len());
        assert!(half.strength.iter().all(|&x| x >= 1.0));
    }
}
