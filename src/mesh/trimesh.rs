//! The loaded mesh every reader ends in: welded positions, triangles, the
//! parts of an assembly, and what loading repaired.

use super::input::sniff::Format;
use std::ops::Range;

/// A triangle mesh: positions welded by exact equality, triangles indexing
/// them, degenerate triangles already dropped.
#[derive(Clone, Debug, Default)]
pub struct TriMesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Counter-clockwise triangles (OBJ order) as vertex indices.
    pub triangles: Vec<[u32; 3]>,
    /// The parts (`--parts`), each a run of `triangles`; empty when the mesh
    /// was loaded as one whole.
    pub parts: Vec<Part>,
}

/// One part of an assembly: an OBJ object or group, a glTF node, an STL
/// solid. Its vertices are its own (welded within the part only).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Part {
    /// The name, unique within the mesh (docs/ARCHITECTURE.md, "Mesh input").
    pub name: String,
    /// Its triangles, a range of [`TriMesh::triangles`].
    pub triangles: Range<usize>,
}

impl TriMesh {
    /// The part of each vertex (the part of a triangle using it; 0 for a
    /// vertex no triangle uses), or `None` for a mesh without parts.
    pub fn vertex_parts(&self) -> Option<Vec<u32>> {
        if self.parts.is_empty() {
            return None;
        }
        let mut of = vec![0u32; self.positions.len()];
        for (p, part) in self.parts.iter().enumerate() {
            for t in &self.triangles[part.triangles.clone()] {
                for &v in t {
                    of[v as usize] = p as u32;
                }
            }
        }
        Some(of)
    }
}

/// What loading repaired rather than refused, and what it found.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LoadReport {
    /// Vertices merged into an earlier one at exactly the same position.
    pub welded: usize,
    /// Triangles dropped because two corners coincide or the area is zero.
    pub degenerate: usize,
    /// Triangles turned over to agree with the orientation of their
    /// connected sheet ([`super::orient`]).
    pub reoriented: usize,
    /// The format the content was read as (`None` for a mesh built in code).
    pub format: Option<Format>,
    /// Things worth a warning about the file itself (its extension names
    /// another format than its content).
    pub notes: Vec<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertices_take_the_part_of_their_triangles() {
        let mut m = TriMesh {
            positions: vec![[0.0; 3]; 6],
            triangles: vec![[0, 1, 2], [3, 4, 5]],
            parts: Vec::new(),
        };
        assert_eq!(m.vertex_parts(), None);
        m.parts = vec![
            Part {
                name: "a".into(),
                triangles: 0..1,
            },
            Part {
                name: "b".into(),
                triangles: 1..2,
            },
        ];
        assert_eq!(m.vertex_parts().unwrap(), [0, 0, 0, 1, 1, 1]);
    }
}
