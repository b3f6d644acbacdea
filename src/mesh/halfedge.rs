//! Edge adjacency (§3: "a half-edge data structure is then constructed to
//! maintain edge adjacency information").
//!
//! The structure is the implicit half-edge form for triangle meshes: half-edge
//! `h = 3·t + k` runs from corner `k` of triangle `t` to corner `k + 1 (mod 3)`,
//! so `next` and `face` are arithmetic and only `twin` is stored. Open
//! boundaries have no twin. An edge shared by more than two triangles
//! (non-manifold), or by two triangles that run it in the same direction
//! (inconsistent orientation, left only on a non-orientable surface once
//! [`super::orient`] has turned what it can), is a **fan**: each of its
//! half-edges becomes an edge without a twin, the fan's entries lie
//! together in `edges`, and [`HalfEdgeMesh::fans`] lists them, so that the
//! feature classification can judge the fan as one edge
//! ([`super::features`]) and the curvature estimators see no twin across
//! it.

use super::load::TriMesh;
use rayon::prelude::*;

/// No twin: the half-edge lies on a boundary.
pub const NONE: u32 = u32::MAX;

/// One undirected edge with its one or two half-edges.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edge {
    /// Its end vertices, in the direction of `half[0]`.
    pub v: [u32; 2],
    /// Its half-edges; `half[1]` is [`NONE`] on a boundary.
    pub half: [u32; 2],
}

impl Edge {
    /// The triangles on either side (`NONE` for a missing one).
    pub fn faces(&self) -> [u32; 2] {
        [
            self.half[0] / 3,
            if self.half[1] == NONE {
                NONE
            } else {
                self.half[1] / 3
            },
        ]
    }

    /// True when only one triangle touches the edge.
    pub fn is_boundary(&self) -> bool {
        self.half[1] == NONE
    }
}

/// Adjacency of a [`TriMesh`], plus face and vertex normals.
#[derive(Clone, Debug)]
pub struct HalfEdgeMesh {
    /// `twin[h]`: the opposite half-edge, or [`NONE`].
    pub twin: Vec<u32>,
    /// Every undirected edge, ordered by (smaller vertex, larger vertex, half-edge).
    pub edges: Vec<Edge>,
    /// Unit face normals (right-handed from the OBJ corner order).
    pub face_normals: Vec<[f32; 3]>,
    /// Unit vertex normals: the area-weighted mean of the incident face normals.
    pub vertex_normals: Vec<[f32; 3]>,
    /// Vertex → neighbours, compressed: neighbours of `v` are
    /// `ring[ring_start[v]..ring_start[v + 1]]`.
    pub ring_start: Vec<u32>,
    /// See `ring_start`.
    pub ring: Vec<u32>,
    /// Vertex pairs shared by more than two triangles (split into boundaries).
    pub non_manifold: usize,
    /// Vertex pairs whose two triangles disagree on orientation (split too).
    pub inconsistent: usize,
    /// The fans: (first entry in `edges`, number of entries), in order.
    pub fans: Vec<(u32, u32)>,
}

/// Cross product.
pub(crate) fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `a − b`.
pub(crate) fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Dot product.
pub(crate) fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a / |a|`, or zero for the zero vector.
pub(crate) fn normalize(a: [f32; 3]) -> [f32; 3] {
    let l = dot(a, a).sqrt();
    if l > 0.0 {
        [a[0] / l, a[1] / l, a[2] / l]
    } else {
        [0.0; 3]
    }
}

impl HalfEdgeMesh {
    /// Builds the adjacency in O(n): half-edges are bucketed by their smaller
    /// vertex (a counting sort), and each small bucket is grouped by the
    /// larger vertex.
    pub fn build(mesh: &TriMesh) -> HalfEdgeMesh {
        let nv = mesh.positions.len();
        let tris = &mesh.triangles;
        let nh = tris.len() * 3;
        let ends = |h: usize| half_edge_ends(tris, h);
        let (start, bucket) = half_edges_by_min_vertex(nv, tris);
        // Group each bucket by max vertex; buckets are independent.
        let groups: Vec<Grouped> = (0..nv)
            .into_par_iter()
            .with_min_len(4096)
            .fold(Grouped::default, |mut acc, v| {
                by_max_vertex(
                    tris,
                    &bucket[start[v] as usize..start[v + 1] as usize],
                    &mut acc.scratch,
                );
                let b = std::mem::take(&mut acc.scratch);
                for pair in b.chunk_by(|x, y| x.0 == y.0) {
                    acc.group(pair, ends);
                }
                acc.scratch = b;
                acc
            })
            .collect();
        let mut twin = vec![NONE; nh];
        let ne: usize = groups.iter().map(|g| g.edges.len()).sum();
        let mut edges = Vec::with_capacity(ne);
        let (mut non_manifold, mut inconsistent) = (0, 0);
        let mut fans = Vec::new();
        for g in groups {
            let base = edges.len() as u32;
            fans.extend(g.fans.iter().map(|&(first, n)| (first + base, n)));
            for e in &g.edges {
                if e.half[1] != NONE {
                    twin[e.half[0] as usize] = e.half[1];
                    twin[e.half[1] as usize] = e.half[0];
                }
            }
            edges.extend(g.edges);
            non_manifold += g.non_manifold;
            inconsistent += g.inconsistent;
        }
        let raw: Vec<[f32; 3]> = tris
            .par_iter()
            .map(|t| {
                let p = |i: u32| mesh.positions[i as usize];
                cross(sub(p(t[1]), p(t[0])), sub(p(t[2]), p(t[0])))
            })
            .collect();
        let face_normals = raw.par_iter().map(|&n| normalize(n)).collect();
        let mut acc = vec![[0f32; 3]; nv];
        for (t, n) in tris.iter().zip(&raw) {
            for &v in t {
                let a = &mut acc[v as usize];
                a[0] += n[0];
                a[1] += n[1];
                a[2] += n[2];
            }
        }
        let vertex_normals = acc.into_par_iter().map(normalize).collect();
        let (ring_start, ring) = one_rings(nv, &edges);
        HalfEdgeMesh {
            twin,
            edges,
            face_normals,
            vertex_normals,
            ring_start,
            ring,
            non_manifold,
            inconsistent,
            fans,
        }
    }

    /// The fan (first entry, number of entries) that edge `e` belongs to.
    pub fn fan_of(&self, e: usize) -> Option<(usize, usize)> {
        let k = self.fans.partition_point(|&(first, _)| first as usize <= e);
        let (first, n) = *self.fans.get(k.checked_sub(1)?)?;
        let (first, n) = (first as usize, n as usize);
        (e < first + n).then_some((first, n))
    }

    /// The neighbours of vertex `v`.
    pub fn neighbours(&self, v: usize) -> &[u32] {
        &self.ring[self.ring_start[v] as usize..self.ring_start[v + 1] as usize]
    }
}

/// Edges found in a run of buckets, and what was split.
#[derive(Default)]
struct Grouped {
    edges: Vec<Edge>,
    non_manifold: usize,
    inconsistent: usize,
    /// (first entry in `edges`, number of entries) of each fan.
    fans: Vec<(u32, u32)>,
    /// (larger vertex, half-edge) of the bucket being grouped.
    scratch: Vec<(u32, u32)>,
}

impl Grouped {
    /// One vertex pair's half-edges `g` (each beside the pair's larger
    /// vertex): a manifold edge when there are two running opposite ways, a
    /// boundary for one, else a fan of one edge without a twin per
    /// half-edge.
    fn group(&mut self, g: &[(u32, u32)], ends: impl Fn(usize) -> (u32, u32)) {
        let (a0, c0) = ends(g[0].1 as usize);
        if g.len() == 2 && ends(g[1].1 as usize).0 != a0 {
            self.edges.push(Edge {
                v: [a0, c0],
                half: [g[0].1, g[1].1],
            });
            return;
        }
        if g.len() > 2 {
            self.non_manifold += 1;
        } else if g.len() == 2 {
            self.inconsistent += 1;
        }
        if g.len() >= 2 {
            self.fans.push((self.edges.len() as u32, g.len() as u32));
        }
        for &(_, h) in g {
            let (a, c) = ends(h as usize);
            self.edges.push(Edge {
                v: [a, c],
                half: [h, NONE],
            });
        }
    }
}

/// The vertices half-edge `h` runs between: corner `h % 3` of triangle
/// `h / 3` to the next corner.
pub(super) fn half_edge_ends(triangles: &[[u32; 3]], h: usize) -> (u32, u32) {
    let t = triangles[h / 3];
    (t[h % 3], t[(h + 1) % 3])
}

/// The half-edges of one min-vertex `bucket` into `out` as (larger vertex,
/// half-edge), sorted: each vertex pair's half-edges are then one run
/// (`chunk_by` on the first), in half-edge order. The key is made once,
/// not at every comparison. Shared by [`HalfEdgeMesh::build`] and
/// [`super::orient`].
pub(super) fn by_max_vertex(triangles: &[[u32; 3]], bucket: &[u32], out: &mut Vec<(u32, u32)>) {
    out.clear();
    out.extend(bucket.iter().map(|&h| {
        let (a, c) = half_edge_ends(triangles, h as usize);
        (a.max(c), h)
    }));
    out.sort_unstable();
}

/// The half-edges of `triangles` bucketed by their smaller vertex, in O(n)
/// (a counting sort): `bucket[start[v]..start[v + 1]]` holds those of
/// vertex v, in increasing order.
pub(super) fn half_edges_by_min_vertex(nv: usize, triangles: &[[u32; 3]]) -> (Vec<u32>, Vec<u32>) {
    let nh = triangles.len() * 3;
    // Half-edge h = 3t + k runs from corner k of triangle t to the next:
    // walking the triangles in order visits h in order, with no division.
    let mins = |t: &[u32; 3]| [t[0].min(t[1]), t[1].min(t[2]), t[2].min(t[0])];
    let mut start = vec![0u32; nv + 1];
    for t in triangles {
        for m in mins(t) {
            start[m as usize + 1] += 1;
        }
    }
    for v in 0..nv {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut bucket = vec![0u32; nh];
    for (h, m) in triangles.iter().flat_map(mins).enumerate() {
        let m = m as usize;
        bucket[fill[m] as usize] = h as u32;
        fill[m] += 1;
    }
    (start, bucket)
}

/// Vertex → neighbour lists from the edge list (parallel edges of a split
/// non-manifold edge appear once per edge).
fn one_rings(nv: usize, edges: &[Edge]) -> (Vec<u32>, Vec<u32>) {
    let mut start = vec![0u32; nv + 1];
    for e in edges {
        start[e.v[0] as usize + 1] += 1;
        start[e.v[1] as usize + 1] += 1;
    }
    for v in 0..nv {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut ring = vec![0u32; start[nv] as usize];
    for e in edges {
        for (a, b) in [(e.v[0], e.v[1]), (e.v[1], e.v[0])] {
            ring[fill[a as usize] as usize] = b;
            fill[a as usize] += 1;
        }
    }
    (start, ring)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mesh(tris: &[[u32; 3]], nv: usize) -> TriMesh {
        TriMesh {
            positions: (0..nv)
                .map(|i| {
                    let a = i as f32;
                    [a.cos(), a.sin(), 0.1 * a * a]
                })
                .collect(),
            triangles: tris.to_vec(),
            parts: Vec::new(),
        }
    }

    #[test]
    fn tetrahedron_is_closed_and_twins_are_symmetric() {
        let m = mesh(&[[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]], 4);
        let he = HalfEdgeMesh::build(&m);
        assert_eq!(he.edges.len(), 6);
        assert!(he.edges.iter().all(|e| !e.is_boundary()));
        for (h, &t) in he.twin.iter().enumerate() {
            assert_eq!(he.twin[t as usize] as usize, h);
        }
        assert_eq!(he.neighbours(0).len(), 3);
        assert_eq!((he.non_manifold, he.inconsistent), (0, 0));
    }

    #[test]
    fn open_fan_has_boundary_edges() {
        let m = mesh(&[[0, 1, 2], [0, 2, 3]], 4);
        let he = HalfEdgeMesh::build(&m);
        assert_eq!(he.edges.len(), 5);
        assert_eq!(he.edges.iter().filter(|e| e.is_boundary()).count(), 4);
    }

    #[test]
    fn three_faces_on_one_edge_become_three_boundaries() {
        let m = mesh(&[[0, 1, 2], [1, 0, 3], [0, 1, 4]], 5);
        let he = HalfEdgeMesh::build(&m);
        assert_eq!(he.non_manifold, 1);
        let on01 = he
            .edges
            .iter()
            .filter(|e| e.v[0].min(e.v[1]) == 0 && e.v[0].max(e.v[1]) == 1)
            .collect::<Vec<_>>();
        assert_eq!(on01.len(), 3);
        assert!(on01.iter().all(|e| e.is_boundary()));
        // The three entries are one fan, which each of them finds.
        assert_eq!(he.fans.len(), 1);
        let first = he.fans[0].0 as usize;
        let v = he.edges[first].v;
        assert_eq!((v[0].min(v[1]), v[0].max(v[1])), (0, 1));
        for k in 0..3 {
            assert_eq!(he.fan_of(first + k), Some((first, 3)));
        }
        assert_eq!(he.fan_of(first + 3), None);
        assert!(first == 0 || he.fan_of(first - 1).is_none());
    }

    #[test]
    fn flipped_neighbour_is_counted_and_split() {
        let m = mesh(&[[0, 1, 2], [0, 1, 3]], 4);
        let he = HalfEdgeMesh::build(&m);
        assert_eq!(he.inconsistent, 1);
        assert!(he.edges.iter().all(|e| e.is_boundary()));
        assert_eq!(he.fans.len(), 1);
        assert_eq!(he.fans[0].1, 2);
    }
}
