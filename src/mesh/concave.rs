//! Concave silhouettes of a closed mesh (issue 12, item 7;
//! docs/ARCHITECTURE.md, "Open and non-manifold meshes").
//!
//! On a closed mesh (no boundary, no fan) seen from outside, a silhouette
//! edge whose dihedral is concave is hidden by the surface itself: the ray
//! to a point of the edge lies behind the plane of the back-facing
//! triangle, and near a concave edge that is inside the solid, so the ray
//! entered the solid nearer the eye (the smooth case: a contour is hidden
//! where its radial curvature is negative). The §3.5 depth test, with its
//! offset and 3×3 tolerance, lets short chains of such edges through
//! where the surface hiding them is within a sample or two, as pieces of
//! contour dangling off the visible outline.
//!
//! Such edges are not dropped one by one: a polygonal outline zig-zags,
//! and an isolated concave edge inside a visible chain lies within a pixel
//! of what is seen, while dropping it would break the chain in two, with
//! two Fig. 9 end gaps. Instead [`trim_hidden_ends`] cuts out the
//! stretches at an open chain's ends and those of [`MIN_STRETCH`] edges
//! or more.

use super::chain::Chain;
use super::halfedge::{cross, dot, sub, HalfEdgeMesh};
use super::load::TriMesh;
use crate::LineKind;

/// The silhouette edges of `kinds` (as sorted vertex pairs, in order)
/// whose dihedral is concave, on a closed mesh; none on an open one.
/// Concave means the second face bends toward the first one's normal,
/// (n₀ × n₁)·(v₁ − v₀) < 0 for an outward orientation with face 0 running
/// v₀ → v₁; the sign of the mesh's volume says which way it is oriented.
pub fn concave_silhouettes(
    mesh: &TriMesh,
    he: &HalfEdgeMesh,
    kinds: &[Option<LineKind>],
) -> Vec<[u32; 2]> {
    if he.edges.iter().any(|e| e.is_boundary()) {
        return Vec::new();
    }
    let p = |v: u32| mesh.positions[v as usize].map(f64::from);
    let volume: f64 = mesh
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(p);
            let bc = [
                b[1] * c[2] - b[2] * c[1],
                b[2] * c[0] - b[0] * c[2],
                b[0] * c[1] - b[1] * c[0],
            ];
            a[0] * bc[0] + a[1] * bc[1] + a[2] * bc[2]
        })
        .sum();
    if volume == 0.0 {
        return Vec::new();
    }
    let mut out: Vec<[u32; 2]> = he
        .edges
        .iter()
        .zip(kinds)
        .filter(|(_, &k)| k == Some(LineKind::Silhouette))
        .filter(|(e, _)| {
            let [f0, f1] = e.faces().map(|f| f as usize);
            let x = cross(he.face_normals[f0], he.face_normals[f1]);
            let (a, b) = (
                mesh.positions[e.v[0] as usize],
                mesh.positions[e.v[1] as usize],
            );
            f64::from(dot(x, sub(b, a))) * volume.signum() < 0.0
        })
        .map(|(e, _)| [e.v[0].min(e.v[1]), e.v[0].max(e.v[1])])
        .collect();
    out.sort_unstable();
    out
}

/// Concave stretches this many edges long or longer are cut out of a
/// chain; shorter ones inside it stay (a zig-zag of the outline).
pub const MIN_STRETCH: usize = 2;

/// `chains` with their hidden concave stretches cut out: those at an open
/// chain's end, and those of [`MIN_STRETCH`] edges or more anywhere; what
/// is left of a chain is one or more open chains. `concave` is sorted, as
/// [`concave_silhouettes`] gives it.
pub fn trim_hidden_ends(chains: Vec<Chain>, concave: &[[u32; 2]]) -> Vec<Chain> {
    if concave.is_empty() {
        return chains;
    }
    let is_concave = |a: u32, b: u32| concave.binary_search(&[a.min(b), a.max(b)]).is_ok();
    let mut out = Vec::with_capacity(chains.len());
    for c in chains {
        let v = &c.vertices;
        let n = v.len();
        let edges = if c.closed { n } else { n.saturating_sub(1) };
        let flag: Vec<bool> = (0..edges)
            .map(|i| is_concave(v[i], v[(i + 1) % n]))
            .collect();
        // Drop: concave stretches at an open end or of MIN_STRETCH edges.
        let mut drop = vec![false; edges];
        let mut i = 0;
        while i < edges {
            if !flag[i] {
                i += 1;
                continue;
            }
            let mut j = i;
            while j < edges && flag[j] {
                j += 1;
            }
            let at_end = !c.closed && (i == 0 || j == edges);
            if at_end || j - i >= MIN_STRETCH {
                drop[i..j].iter_mut().for_each(|d| *d = true);
            }
            i = j;
        }
        if c.closed && flag.iter().all(|&f| f) {
            continue;
        }
        if !drop.contains(&true) {
            out.push(c);
            continue;
        }
        // Walk the kept edges from just after a dropped one (loops) or
        // from the start, cutting at each dropped edge.
        let start = if c.closed {
            (drop.iter().position(|&d| d).unwrap_or(0) + 1) % edges
        } else {
            0
        };
        let mut piece: Vec<u32> = Vec::new();
        for k in 0..edges {
            let e = (start + k) % edges;
            if drop[e] {
                if piece.len() >= 2 {
                    out.push(Chain {
                        vertices: std::mem::take(&mut piece),
                        closed: false,
                    });
                }
                piece.clear();
                continue;
            }
            if piece.is_empty() {
                piece.push(v[e]);
            }
            piece.push(v[(e + 1) % n]);
        }
        if piece.len() >= 2 {
            out.push(Chain {
                vertices: piece,
                closed: false,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::camera::{Camera, View};
    use crate::mesh::features::{classify_edges, front_faces, FeatureParams};
    use crate::mesh::load::load_obj_bytes;
    use std::path::Path;

    /// An L-shaped prism, z from 0 to 1, seen from AZ 73.3°, EL −25.6°
    /// (the eye along (1, −0.5, 0.3)): at the inner corner x = y = 1 the
    /// face x = 1 (normal +x) faces the eye and the face y = 1 (normal
    /// +y) does not, so that concave edge is a silhouette, which the
    /// surface hides. Returns the concave silhouettes, with the mesh
    /// turned inside out when `inside_out`.
    fn l_prism(inside_out: bool) -> (Vec<[u32; 2]>, usize) {
        let l = [(1, 1), (1, 2), (0, 2), (0, 0), (2, 0), (2, 1)];
        let mut obj = String::new();
        for z in [0, 1] {
            for (x, y) in l {
                obj += &format!("v {x} {y} {z}\n");
            }
        }
        // Caps as fans from the reflex corner (1, 1), the bottom reversed;
        // L runs counter-clockwise, so side i → i + 1 faces out.
        obj += "f 7 8 9 10 11 12\nf 1 6 5 4 3 2\n";
        for i in 0..6 {
            let j = (i + 1) % 6;
            obj += &format!("f {} {} {} {}\n", i + 1, j + 1, j + 7, i + 7);
        }
        let (mut m, r) = load_obj_bytes(obj.as_bytes(), Path::new("l.obj")).unwrap();
        assert_eq!(r.reoriented, 0);
        if inside_out {
            for t in &mut m.triangles {
                *t = [t[0], t[2], t[1]];
            }
        }
        let he = HalfEdgeMesh::build(&m);
        let view = View {
            azimuth: 73.3,
            elevation: -25.6,
            ..View::default()
        };
        let cam = Camera::frame([1.0, 1.0, 0.5], 1.6, &view);
        let front = front_faces(&m, &he, &cam);
        let p = FeatureParams {
            crease: (45.0, 180.0),
            cap_threshold: 10.0,
            pit_threshold: 10.0,
        };
        let k = classify_edges(&he, &front, &vec![0.0; m.positions.len()], &p);
        let silhouettes = k
            .iter()
            .filter(|&&k| k == Some(LineKind::Silhouette))
            .count();
        (concave_silhouettes(&m, &he, &k), silhouettes)
    }

    #[test]
    fn the_inner_corner_of_an_l_prism_is_its_one_concave_silhouette() {
        // Vertices 0 and 6 are the inner corner (1, 1) at z = 0 and 1.
        let (c, n) = l_prism(false);
        assert_eq!(c, [[0, 6]]);
        assert!(n >= 5, "{n} silhouettes in all");
        // Inside out, the volume's sign keeps the answer.
        assert_eq!(l_prism(true).0, [[0, 6]]);
    }

    #[test]
    fn concave_ends_are_trimmed_and_wholly_concave_chains_dropped() {
        let open = |v: &[u32]| Chain {
            vertices: v.to_vec(),
            closed: false,
        };
        let concave = [[0, 1], [3, 4], [7, 8], [8, 9]];
        let chains = vec![
            open(&[0, 1, 2, 3, 4]),
            open(&[5, 3, 4, 6]),
            open(&[7, 8, 9]),
            Chain {
                vertices: vec![7, 8, 9],
                closed: true,
            },
        ];
        let t = trim_hidden_ends(chains, &concave);
        // 0–1 and 3–4 trimmed off the first chain's ends; inside the
        // second chain the single 3–4 stays.
        assert_eq!(t[0].vertices, [1, 2, 3]);
        assert_eq!(t[1].vertices, [5, 3, 4, 6]);
        // 7–8–9 is concave throughout; the loop keeps 9–7, now open.
        assert_eq!(t.len(), 3);
        assert_eq!(
            (t[2].vertices.as_slice(), t[2].closed),
            (&[9, 7][..], false)
        );
        // A stretch of two inside a chain is cut out.
        let t = trim_hidden_ends(vec![open(&[1, 2, 7, 8, 9, 10])], &concave);
        let v: Vec<&[u32]> = t.iter().map(|c| c.vertices.as_slice()).collect();
        assert_eq!(v, [&[1, 2, 7][..], &[9, 10][..]]);
    }
}
