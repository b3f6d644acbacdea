//! What every mesh reader produces before validation: positions, triangles
//! and the part each triangle belongs to, and the one place where they are
//! checked, welded and cleaned into a [`TriMesh`] (docs/ARCHITECTURE.md,
//! "Mesh input"). OBJ, STL, PLY and glTF all end here, so they are welded
//! and validated alike.

use super::trimesh::{LoadReport, Part, TriMesh};
use crate::{Error, Result};
use std::collections::HashMap;
use std::hash::Hash;
use std::path::Path;

/// Triangles as a reader found them, not yet welded or checked.
#[derive(Clone, Debug, Default)]
pub struct Soup {
    /// Vertex positions in file order.
    pub positions: Vec<[f32; 3]>,
    /// Triangles indexing `positions`, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
    /// The part of each triangle, an index into `part_names`.
    pub triangle_parts: Vec<u32>,
    /// The name of each part; an empty name is an unnamed part.
    pub part_names: Vec<String>,
}

impl Soup {
    /// Starts a new part called `name` (may be empty): the triangles pushed
    /// from now on belong to it. Returns its index.
    pub fn begin_part(&mut self, name: &str) -> u32 {
        self.part_names.push(name.to_string());
        (self.part_names.len() - 1) as u32
    }

    /// Appends a triangle to `part`.
    pub fn push(&mut self, t: [u32; 3], part: u32) {
        self.triangles.push(t);
        self.triangle_parts.push(part);
    }

    /// Appends the polygon `corners` to `part` as a fan from its first
    /// corner.
    pub fn push_polygon(&mut self, corners: &[u32], part: u32) {
        for k in 1..corners.len().saturating_sub(1) {
            self.push([corners[0], corners[k], corners[k + 1]], part);
        }
    }

    /// Checks, welds and cleans the soup, and orients each connected sheet
    /// consistently ([`super::orient`]). Every coordinate must be finite and
    /// every index in range (readers report those with their own context
    /// first; this is the last guard). Without `split_parts` all triangles
    /// form one mesh welded as a whole and no parts are kept; with it
    /// vertices are welded only within a part, triangles are grouped by part
    /// in order of first appearance, and unnamed or repeated part names are
    /// made unique (`part-3`, `bolt-2`).
    pub fn finish(self, split_parts: bool, path: &Path) -> Result<(TriMesh, LoadReport)> {
        let bad = |cause: String| Error::bad_input(path, cause);
        if let Some(i) = self
            .positions
            .iter()
            .position(|p| !p.iter().all(|c| c.is_finite()))
        {
            return Err(bad(format!(
                "vertex {} has a NaN or infinite coordinate",
                i + 1
            )));
        }
        let n = self.positions.len() as u32;
        if let Some(t) = self
            .triangles
            .iter()
            .position(|t| t.iter().any(|&v| v >= n))
        {
            return Err(bad(format!(
                "triangle {} indexes a vertex beyond the {n} there are",
                t + 1
            )));
        }
        if self.triangles.is_empty() {
            return Err(bad("no faces".into()));
        }
        let key = |p: &[f32; 3]| p.map(|c| if c == 0.0 { 0 } else { c.to_bits() });
        let (positions, remap, welded, order) = if split_parts {
            let mut vertex_part = vec![u32::MAX; self.positions.len()];
            for (t, &part) in self.triangles.iter().zip(&self.triangle_parts) {
                for &v in t {
                    vertex_part[v as usize] = part;
                }
            }
            let (p, r, w) = weld_by(&self.positions, |i, p| {
                let [x, y, z] = key(p);
                [vertex_part[i], x, y, z]
            });
            (
                p,
                r,
                w,
                part_order(&self.triangle_parts, self.part_names.len()),
            )
        } else {
            let (p, r, w) = weld_by(&self.positions, |_, p| key(p));
            (p, r, w, Vec::new())
        };
        let mut triangles = Vec::with_capacity(self.triangles.len());
        let mut degenerate = 0;
        let mut keep = |t: &[u32; 3], triangles: &mut Vec<[u32; 3]>| {
            let tri = t.map(|v| remap[v as usize]);
            if is_degenerate(&positions, tri) {
                degenerate += 1;
            } else {
                triangles.push(tri);
            }
        };
        let mut parts = Vec::new();
        if split_parts {
            let names = unique_names(&self.part_names, &order);
            for (part, name) in order.iter().zip(names) {
                let first = triangles.len();
                for (t, _) in self
                    .triangles
                    .iter()
                    .zip(&self.triangle_parts)
                    .filter(|(_, &p)| p == *part)
                {
                    keep(t, &mut triangles);
                }
                if triangles.len() > first {
                    parts.push(Part {
                        name,
                        triangles: first..triangles.len(),
                    });
                }
            }
        } else {
            for t in &self.triangles {
                keep(t, &mut triangles);
            }
        }
        if triangles.is_empty() {
            return Err(bad(format!(
                "all {degenerate} faces are degenerate (zero area)"
            )));
        }
        let reoriented = super::orient::orient(positions.len(), &mut triangles);
        Ok((
            TriMesh {
                positions,
                triangles,
                parts,
            },
            LoadReport {
                welded,
                degenerate,
                reoriented,
                ..LoadReport::default()
            },
        ))
    }
}

/// The parts that own triangles, in order of their first triangle.
fn part_order(triangle_parts: &[u32], count: usize) -> Vec<u32> {
    let mut seen = vec![false; count];
    let mut order = Vec::new();
    for &p in triangle_parts {
        if !std::mem::replace(&mut seen[p as usize], true) {
            order.push(p);
        }
    }
    order
}

/// The names of the parts in `order`: an unnamed part is `part-N` (N its
/// place in `order`, from 1), and a name already given gets `-2`, `-3`….
fn unique_names(names: &[String], order: &[u32]) -> Vec<String> {
    let mut taken = std::collections::HashSet::new();
    order
        .iter()
        .enumerate()
        .map(|(k, &p)| {
            let base = match names[p as usize].trim() {
                "" => format!("part-{}", k + 1),
                n => n.to_string(),
            };
            let mut name = base.clone();
            let mut n = 2;
            while !taken.insert(name.clone()) {
                name = format!("{base}-{n}");
                n += 1;
            }
            name
        })
        .collect()
}

/// Welds vertices at exactly the same position (−0 equals +0). Returns the
/// kept positions in order of first appearance, the old→new index map and
/// the number merged.
pub fn weld(positions: &[[f32; 3]]) -> (Vec<[f32; 3]>, Vec<u32>, usize) {
    weld_by(positions, |_, p| {
        p.map(|c| if c == 0.0 { 0 } else { c.to_bits() })
    })
}

/// [`weld`] with the key of vertex `i` at `p` of the caller's choosing.
fn weld_by<K: Hash + Eq>(
    positions: &[[f32; 3]],
    key: impl Fn(usize, &[f32; 3]) -> K,
) -> (Vec<[f32; 3]>, Vec<u32>, usize) {
    let mut first: HashMap<K, u32, FxBuild> =
        HashMap::with_capacity_and_hasher(positions.len(), FxBuild);
    let mut kept = Vec::with_capacity(positions.len());
    let mut remap = Vec::with_capacity(positions.len());
    for (i, p) in positions.iter().enumerate() {
        let next = kept.len() as u32;
        let id = *first.entry(key(i, p)).or_insert(next);
        if id == next {
            kept.push(*p);
        }
        remap.push(id);
    }
    let welded = positions.len() - kept.len();
    (kept, remap, welded)
}

/// A triangle is degenerate when two corners are the same vertex or its
/// area is exactly zero (computed in f64).
fn is_degenerate(pos: &[[f32; 3]], t: [u32; 3]) -> bool {
    if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
        return true;
    }
    let p = |i: u32| pos[i as usize].map(f64::from);
    let (a, b, c) = (p(t[0]), p(t[1]), p(t[2]));
    let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
    let n = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    n == [0.0; 3]
}

/// A multiplicative hash for the weld table (FxHash's constant); std's
/// SipHash is several times slower here and nothing adversarial is hashed.
#[derive(Clone, Copy, Default)]
struct FxBuild;

impl std::hash::BuildHasher for FxBuild {
    type Hasher = FxHasher;
    fn build_hasher(&self) -> FxHasher {
        FxHasher(0)
    }
}

/// The hasher state of [`FxBuild`].
struct FxHasher(u64);

impl std::hash::Hasher for FxHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for b in bytes {
            self.write_u64(u64::from(*b));
        }
    }
    fn write_u32(&mut self, n: u32) {
        self.write_u64(u64::from(n));
    }
    fn write_u64(&mut self, n: u64) {
        self.0 = (self.0.rotate_left(5) ^ n).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_usize(&mut self, n: usize) {
        self.write_u64(n as u64);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two unit squares in the plane z = 0 sharing the edge x = 1, as two
    /// parts, with their shared corners given twice.
    fn two_squares(name_a: &str, name_b: &str) -> Soup {
        let mut s = Soup::default();
        for x in [0.0, 1.0] {
            for (dx, dy) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
                s.positions.push([x + dx, dy, 0.0]);
            }
        }
        let a = s.begin_part(name_a);
        s.push_polygon(&[0, 1, 2, 3], a);
        let b = s.begin_part(name_b);
        s.push_polygon(&[4, 5, 6, 7], b);
        s
    }

    #[test]
    fn without_parts_the_whole_soup_is_welded_as_one_mesh() {
        let (m, r) = two_squares("a", "b").finish(false, Path::new("t")).unwrap();
        assert_eq!((m.positions.len(), r.welded), (6, 2));
        assert_eq!(m.triangles.len(), 4);
        assert!(m.parts.is_empty());
    }

    #[test]
    fn with_parts_vertices_weld_only_within_a_part() {
        let (m, r) = two_squares("", "").finish(true, Path::new("t")).unwrap();
        assert_eq!((m.positions.len(), r.welded), (8, 0));
        let names: Vec<&str> = m.parts.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["part-1", "part-2"]);
        assert_eq!(m.parts[1].triangles, 2..4);
        let (m, _) = two_squares("bolt", "bolt")
            .finish(true, Path::new("t"))
            .unwrap();
        assert_eq!(m.parts[1].name, "bolt-2");
    }

    #[test]
    fn triangles_of_a_part_given_twice_are_grouped() {
        let mut s = two_squares("a", "b");
        let a = 0;
        s.push([0, 2, 3], a);
        let (m, _) = s.finish(true, Path::new("t")).unwrap();
        assert_eq!(m.parts[0].triangles, 0..3);
        assert_eq!(m.parts[1].triangles, 3..5);
    }

    #[test]
    fn bad_soups_are_refused_and_degenerate_faces_counted() {
        let mut s = two_squares("a", "b");
        s.positions[3][1] = f32::NAN;
        let e = s.finish(false, Path::new("n.stl")).unwrap_err().to_string();
        assert!(e.contains("n.stl") && e.contains("vertex 4"), "{e}");
        let mut s = two_squares("a", "b");
        s.push([0, 1, 99], 0);
        assert!(s.finish(false, Path::new("t")).is_err());
        let mut s = two_squares("a", "b");
        s.push([0, 1, 1], 0);
        s.push([0, 1, 5], 0); // collinear: (0,0), (1,0), (2,0) after welding
        let (_, r) = s.finish(false, Path::new("t")).unwrap();
        assert_eq!(r.degenerate, 2);
        assert!(Soup::default().finish(false, Path::new("t")).is_err());
    }
}
