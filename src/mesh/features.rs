//! Feature-edge classification (§3.1): silhouette, boundary, crease, cap
//! and pit edges.
//!
//! Every edge gets at most one type, tested in this order:
//! 1. **boundary**: one incident triangle;
//! 2. **silhouette**: one triangle faces the viewer and the other does not
//!    ([`Camera::faces_viewer`]); on a fan of [`HalfEdgeMesh::fans`] (a
//!    non-manifold edge, or two triangles whose orientation could not be
//!    made to agree), when all its triangles lie on one side of the edge
//!    as the eye sees it, so that the fan ends there against what lies
//!    behind (issue 12, item 7; docs/ARCHITECTURE.md, "Open and
//!    non-manifold meshes"). A fan is never a boundary, and is one edge:
//!    its first entry carries the type, the others none;
//! 3. **crease**: both triangles face the viewer and the angle
//!    θ = arccos(n₁·n₂) between their unit normals (0° for coplanar faces,
//!    90° on a cube, the paper's "angle between normal vectors") lies in
//!    `[min, max]`;
//! 4. **cap** / **pit**: both triangles face the viewer (the paper's
//!    "interior edges"), both end vertices are convex (w > τ_cap),
//!    resp. concave (w < −τ_pit), see [`super::curvature`].
//!
//! Two choices the paper leaves open: an edge whose θ lies in the crease
//! range is never a cap or pit, even when it faces away (its bend is a
//! crease, not a region); and an edge between coplanar triangles
//! (θ < 0.01°) is never a cap or pit, since the surface does not bend across
//! it (a planar quad's diagonal, a cube face's diagonal between two convex
//! corners). So a cube has creases only.

use super::camera::Camera;
use super::halfedge::{cross, dot, HalfEdgeMesh};
use super::load::TriMesh;
use crate::LineKind;
use rayon::prelude::*;

/// Thresholds of the classification.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FeatureParams {
    /// Crease angle range `[min, max]` in degrees, 0 ≤ min ≤ max ≤ 180.
    pub crease: (f64, f64),
    /// τ_cap: vertices with w > τ_cap are convex.
    pub cap_threshold: f32,
    /// τ_pit: vertices with w < −τ_pit are concave.
    pub pit_threshold: f32,
}

/// Whether each triangle faces the viewer.
pub fn front_faces(mesh: &TriMesh, he: &HalfEdgeMesh, camera: &Camera) -> Vec<bool> {
    mesh.triangles
        .par_iter()
        .zip(&he.face_normals)
        .map(|(t, &n)| camera.faces_viewer(mesh.positions[t[0] as usize], n))
        .collect()
}

/// The type of every edge of `he.edges`, or `None`.
pub fn classify_edges(
    he: &HalfEdgeMesh,
    front: &[bool],
    w: &[f32],
    p: &FeatureParams,
) -> Vec<Option<LineKind>> {
    let cos_min = p.crease.0.to_radians().cos() as f32;
    let cos_max = p.crease.1.to_radians().cos() as f32;
    // sin 0.01°: flatness is tested on |n₁ × n₂|, as cos θ rounds to 1 in f32.
    let sin_flat = 0.01f64.to_radians().sin() as f32;
    he.edges
        .par_iter()
        .enumerate()
        .with_min_len(4096)
        .map(|(k, e)| {
            if e.is_boundary() {
                return match he.fan_of(k) {
                    None => Some(LineKind::Boundary),
                    Some((first, n)) if first == k => fan_outline(he, front, first, n),
                    Some(_) => None,
                };
            }
            let [f0, f1] = e.faces().map(|f| f as usize);
            if front[f0] != front[f1] {
                return Some(LineKind::Silhouette);
            }
            // θ ∈ [min, max] ⇔ cos max ≤ cos θ ≤ cos min.
            let c = dot(he.face_normals[f0], he.face_normals[f1]).clamp(-1.0, 1.0);
            let in_crease_range = c <= cos_min && c >= cos_max;
            if !front[f0] || in_crease_range {
                return in_crease_range
                    .then_some(LineKind::Crease)
                    .filter(|_| front[f0]);
            }
            let x = cross(he.face_normals[f0], he.face_normals[f1]);
            if c > 0.0 && dot(x, x) < sin_flat * sin_flat {
                return None;
            }
            let (a, b) = (w[e.v[0] as usize], w[e.v[1] as usize]);
            if a > p.cap_threshold && b > p.cap_threshold {
                Some(LineKind::Cap)
            } else if a < -p.pit_threshold && b < -p.pit_threshold {
                Some(LineKind::Pit)
            } else {
                None
            }
        })
        .collect()
}

/// A fan's type: silhouette when every one of its triangles lies on the
/// same side of the edge as the eye sees it. Triangle t running the edge
/// from v₀ to v₁ lies on the side its facing says, the other way round
/// when it runs from v₁ to v₀ (for two triangles of one orientation this
/// is "one faces the viewer and the other does not").
fn fan_outline(he: &HalfEdgeMesh, front: &[bool], first: usize, n: usize) -> Option<LineKind> {
    let v0 = he.edges[first].v[0];
    let side = |e: &super::halfedge::Edge| front[(e.half[0] / 3) as usize] == (e.v[0] == v0);
    let s0 = side(&he.edges[first]);
    he.edges[first + 1..first + n]
        .iter()
        .all(|e| side(e) == s0)
        .then_some(LineKind::Silhouette)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::camera::View;
    use crate::mesh::load::load_obj_bytes;
    use std::path::Path;

    const CUBE: &str = "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\n\
        v -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n\
        f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n\
        f 4 8 7\nf 4 7 3\nf 1 5 8\nf 1 8 4\nf 2 3 7\nf 2 7 6\n";

    fn kinds_of(view: View, crease: (f64, f64)) -> Vec<Option<LineKind>> {
        let (m, _) = load_obj_bytes(CUBE.as_bytes(), Path::new("cube.obj")).unwrap();
        let he = HalfEdgeMesh::build(&m);
        let cam = Camera::frame([0.0; 3], 3f64.sqrt(), &view);
        let front = front_faces(&m, &he, &cam);
        let w = vec![1.0; m.positions.len()];
        let p = FeatureParams {
            crease,
            cap_threshold: 0.5,
            pit_threshold: 0.5,
        };
        classify_edges(&he, &front, &w, &p)
    }

    fn count(k: &[Option<LineKind>], kind: LineKind) -> usize {
        k.iter().filter(|&&x| x == Some(kind)).count()
    }

    #[test]
    fn cube_along_a_diagonal_has_six_silhouettes_three_creases_no_caps() {
        let v = View {
            azimuth: 45.0,
            elevation: 35.264_389_682_754_654,
            ..View::default()
        };
        let k = kinds_of(v, (45.0, 180.0));
        assert_eq!(k.len(), 18);
        assert_eq!(count(&k, LineKind::Silhouette), 6);
        assert_eq!(count(&k, LineKind::Crease), 3);
        assert_eq!(
            count(&k, LineKind::Cap),
            0,
            "all corners convex, yet no caps"
        );
        assert_eq!(count(&k, LineKind::Boundary), 0);
    }

    #[test]
    fn crease_range_excludes_right_angles_when_asked() {
        let v = View {
            azimuth: 45.0,
            elevation: 35.26,
            ..View::default()
        };
        let k = kinds_of(v, (100.0, 180.0));
        assert_eq!(count(&k, LineKind::Crease), 0);
    }

    /// Three half-planes on the edge x = y = 0 (along z), at angles
    /// `angles` (degrees) around it, each one triangle, seen from +z far
    /// away: the fan's type.
    fn fan_kind(angles: &[f64], eye_angle: f64) -> Vec<Option<LineKind>> {
        let mut obj = String::from("v 0 0 -1\nv 0 0 1\n");
        let mut faces = String::new();
        for (i, a) in angles.iter().enumerate() {
            let (c, s) = (a.to_radians().cos(), a.to_radians().sin());
            obj += &format!("v {c} {s} 0\n");
            // Alternate the corner order: orientation must not matter.
            faces += &if i % 2 == 0 {
                format!("f 1 2 {}\n", i + 3)
            } else {
                format!("f 2 1 {}\n", i + 3)
            };
        }
        obj += &faces;
        let (m, _) = load_obj_bytes(obj.as_bytes(), Path::new("fan.obj")).unwrap();
        let he = HalfEdgeMesh::build(&m);
        assert_eq!(he.fans.len(), 1);
        let view = View {
            azimuth: 0.0,
            elevation: 0.0,
            ortho: true,
            ..View::default()
        };
        // The eye looks along the plane at `eye_angle` (in the xy plane,
        // orthographic) so the fan's sides are left and right of it.
        let (c, s) = (eye_angle.to_radians().cos(), eye_angle.to_radians().sin());
        let cam = Camera::look_at([10.0 * c, 10.0 * s, 0.0], [0.0; 3], &view, 1.0);
        let front = front_faces(&m, &he, &cam);
        let p = FeatureParams {
            crease: (45.0, 180.0),
            cap_threshold: 1.0,
            pit_threshold: 1.0,
        };
        let k = classify_edges(&he, &front, &vec![0.0; m.positions.len()], &p);
        let (first, n) = (he.fans[0].0 as usize, he.fans[0].1 as usize);
        k[first..first + n].to_vec()
    }

    #[test]
    fn a_fan_is_an_outline_only_when_its_triangles_lie_on_one_side() {
        // Pages at 0°, 30°, 60°, seen from 300° (looking along 120°): all
        // on one side of the edge.
        let k = fan_kind(&[0.0, 30.0, 60.0], 300.0);
        assert_eq!(k, [Some(LineKind::Silhouette), None, None]);
        // Seen from 200° (looking along 20°), the first page lies on the
        // other side: no line.
        assert_eq!(fan_kind(&[0.0, 30.0, 60.0], 200.0), [None, None, None]);
        // A plane (0°, 180°) with a fin at 90°, seen from above the plane
        // (at 45°): the plane goes on to both sides, so no line.
        let k = fan_kind(&[0.0, 180.0, 90.0], 45.0);
        assert_eq!(k, [None, None, None]);
        // Never a boundary, whatever the view.
        for eye in [0.0, 45.0, 100.0, 200.0, 300.0] {
            let k = fan_kind(&[0.0, 30.0, 60.0], eye);
            assert!(!k.contains(&Some(LineKind::Boundary)), "{eye}: {k:?}");
        }
    }
}
