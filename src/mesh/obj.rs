//! Reading OBJ text into a [`Soup`]: `v` positions, `f` faces (fans from
//! their first corner), and `o` / `g` statements that start a new object,
//! whose name becomes its part. Everything else (`vt`, `vn`, `l`, `p`, `s`,
//! `usemtl`, `mtllib`, comments, unknown statements) is skipped. The rules,
//! and why this reader replaced tobj, are in docs/ARCHITECTURE.md ("Mesh
//! input").
//!
//! The text is cut at line ends into chunks that are read in parallel. A
//! first pass counts each chunk's lines and vertices, so that every chunk
//! knows its first line's number and how many vertices come before it:
//! negative (relative) indices are resolved and every index is checked
//! while the chunk is read, and an error names its line. The chunks' faces
//! are then joined in file order, so the result does not depend on how the
//! text was cut.
//!
//! The soup is the one tobj gave (with `single_index`): each object's
//! vertices in the order its faces first use them, a vertex used by two
//! objects given once to each (welding joins them again), unused vertices
//! left out.

use super::input::lines::chunk_ends;
use super::soup::Soup;
use crate::{Error, Result};
use rayon::prelude::*;
use std::collections::HashMap;
use std::path::Path;

/// A statement of a chunk that names the objects after it.
struct Name {
    /// Faces of the chunk read before the statement.
    faces_before: usize,
    /// The name (empty: unnamed).
    name: String,
}

/// What one chunk of lines holds.
#[derive(Default)]
struct Chunk {
    /// Its vertices, in file order.
    positions: Vec<[f32; 3]>,
    /// Every face's corners, as 0-based indices into the file's vertices.
    corners: Vec<u32>,
    /// The end of each face's corners in `corners`.
    face_ends: Vec<u32>,
    /// Its `o` and `g` statements, in order.
    names: Vec<Name>,
}

/// Where a chunk stands in the file.
#[derive(Clone, Copy)]
struct Place {
    /// Lines before the chunk's first.
    lines_before: usize,
    /// Vertices (`v` lines) before the chunk's first line.
    vertices_before: usize,
}

/// Parses OBJ `text` into a soup of every face. Errors name `path` and the
/// line: a `v` line without three finite coordinates (or with a weight of
/// zero, or one that makes a coordinate infinite), or an `f` line with no
/// corners or with a corner whose vertex index is not an integer, is zero,
/// or is out of range (positive indices may reach the file's last vertex;
/// negative ones count back from the vertices read so far). Faces of one or
/// two corners are points and lines, and are skipped.
pub fn read(text: &str, path: &Path) -> Result<Soup> {
    let mut start = 0;
    let pieces: Vec<&str> = chunk_ends(text.as_bytes())
        .into_iter()
        .map(|end| {
            // Every cut follows a `\n`, so it is a character boundary.
            let piece = &text[start..end];
            start = end;
            piece
        })
        .collect();
    let counts: Vec<(usize, usize)> = pieces.par_iter().map(|p| count(p)).collect();
    let total: usize = counts.iter().map(|c| c.1).sum();
    let mut places = Vec::with_capacity(pieces.len());
    let mut before = Place {
        lines_before: 0,
        vertices_before: 0,
    };
    for &(lines, vertices) in &counts {
        places.push(before);
        before.lines_before += lines;
        before.vertices_before += vertices;
    }
    let read: Vec<std::result::Result<Chunk, String>> = pieces
        .par_iter()
        .zip(&places)
        .map(|(p, &place)| read_chunk(p, place, total))
        .collect();
    let mut chunks = Vec::with_capacity(read.len());
    for r in read {
        chunks.push(r.map_err(|cause| Error::bad_input(path, cause))?);
    }
    Ok(join(&chunks, total))
}

/// The line ends and the `v` lines of a chunk.
fn count(chunk: &str) -> (usize, usize) {
    let mut line_ends = 0;
    let mut vertices = 0;
    for line in chunk.split('\n') {
        line_ends += 1;
        if line.split_ascii_whitespace().next() == Some("v") {
            vertices += 1;
        }
    }
    // `split` yields one piece more than there are line ends.
    (line_ends - 1, vertices)
}

/// The words of a statement up to a comment.
fn words(rest: std::str::SplitAsciiWhitespace<'_>) -> impl Iterator<Item = &str> {
    rest.take_while(|w| !w.starts_with('#'))
}

/// Reads one chunk at `place` in a file of `total` vertices.
fn read_chunk(text: &str, place: Place, total: usize) -> std::result::Result<Chunk, String> {
    let mut chunk = Chunk::default();
    let mut seen = place.vertices_before;
    for (k, line) in text.split('\n').enumerate() {
        let n = place.lines_before + k + 1;
        let mut rest = line.split_ascii_whitespace();
        match rest.next() {
            Some("v") => {
                chunk
                    .positions
                    .push(vertex(rest).map_err(|e| format!("line {n}: {e}"))?);
                seen += 1;
            }
            Some("f") => {
                face(rest, seen, total, &mut chunk).map_err(|e| format!("line {n}: {e}"))?
            }
            Some(keyword @ ("o" | "g")) => {
                let after = line.trim_start().strip_prefix(keyword).unwrap_or("");
                chunk.names.push(Name {
                    faces_before: chunk.face_ends.len(),
                    name: after.trim().to_string(),
                });
            }
            _ => {}
        }
    }
    Ok(chunk)
}

/// The position of a `v` statement: x y z, divided by a fourth number
/// (the weight w) where there is one and no more; further numbers (vertex
/// colours) are ignored.
fn vertex(rest: std::str::SplitAsciiWhitespace<'_>) -> std::result::Result<[f32; 3], String> {
    let mut rest = words(rest);
    let number = |w: &str| {
        w.parse::<f32>()
            .map_err(|_| format!("coordinate `{w}` is not a number"))
    };
    let mut p = [0.0f32; 3];
    for c in &mut p {
        let w = rest.next().ok_or("vertex needs three coordinates")?;
        *c = number(w)?;
        if !c.is_finite() {
            return Err(format!("coordinate `{w}` is not finite"));
        }
    }
    if let (Some(w), None) = (rest.next(), rest.next()) {
        let weight = number(w)?;
        if weight == 0.0 {
            return Err("vertex weight is zero".into());
        }
        p = p.map(|c| c / weight);
        if !p.iter().all(|c| c.is_finite()) {
            return Err(format!(
                "coordinates divided by the weight `{w}` are not finite"
            ));
        }
    }
    Ok(p)
}

/// Appends the corners of an `f` statement to `chunk`, with `seen`
/// vertices read so far in a file of `total`.
fn face(
    rest: std::str::SplitAsciiWhitespace<'_>,
    seen: usize,
    total: usize,
    chunk: &mut Chunk,
) -> std::result::Result<(), String> {
    let start = chunk.corners.len();
    for w in words(rest) {
        // v, v/vt, v/vt/vn or v//vn: only v is read.
        let v = w
            .as_bytes()
            .iter()
            .position(|&b| b == b'/')
            .map_or(w, |end| &w[..end]);
        let Ok(i) = v.parse::<i64>() else {
            return Err(format!("face index `{w}` is not an integer"));
        };
        let index = if i > 0 && i as u64 <= total as u64 {
            i - 1
        } else if i < 0 && i.unsigned_abs() <= seen as u64 {
            seen as i64 + i
        } else {
            return Err(format!(
                "face index {i} is out of range (1..={total}, or -1..=-{seen})"
            ));
        };
        chunk.corners.push(index as u32);
    }
    match chunk.corners.len() - start {
        0 => Err("face has no corners".into()),
        1 | 2 => {
            chunk.corners.truncate(start);
            Ok(())
        }
        _ => {
            chunk.face_ends.push(chunk.corners.len() as u32);
            Ok(())
        }
    }
}

/// The chunks' faces in file order as one soup: an `o` or `g` statement
/// after a face starts a new object (one before any face of the current
/// object only renames it), objects of one name are one part, and each
/// object's vertices come in the order its faces first use them.
fn join(chunks: &[Chunk], total: usize) -> Soup {
    let positions: Vec<[f32; 3]> = chunks
        .iter()
        .flat_map(|c| c.positions.iter().copied())
        .collect();
    debug_assert_eq!(positions.len(), total);
    let faces: usize = chunks.iter().map(|c| c.face_ends.len()).sum();
    let mut soup = Soup {
        positions: Vec::with_capacity(total),
        triangles: Vec::with_capacity(faces),
        triangle_parts: Vec::with_capacity(faces),
        part_names: Vec::new(),
    };
    let mut parts: HashMap<String, u32> = HashMap::new();
    // The current object: its number, its name, its part once it has a face.
    let mut object = 0u32;
    let mut name = String::new();
    let mut part: Option<u32> = None;
    // For each file vertex, the object that last used it and its index in
    // the soup there.
    let mut used_by = vec![u32::MAX; positions.len()];
    let mut soup_index = vec![0u32; positions.len()];
    let mut corners = Vec::new();
    for chunk in chunks {
        let mut names = chunk.names.iter().peekable();
        let mut start = 0usize;
        for (f, &end) in chunk.face_ends.iter().enumerate() {
            while let Some(n) = names.next_if(|n| n.faces_before == f) {
                if part.take().is_some() {
                    object += 1;
                }
                name.clone_from(&n.name);
            }
            let p = *part.get_or_insert_with(|| {
                *parts
                    .entry(name.clone())
                    .or_insert_with(|| soup.begin_part(&name))
            });
            corners.clear();
            for &v in &chunk.corners[start..end as usize] {
                let v = v as usize;
                if used_by[v] != object {
                    used_by[v] = object;
                    soup_index[v] = soup.positions.len() as u32;
                    soup.positions.push(positions[v]);
                }
                corners.push(soup_index[v]);
            }
            soup.push_polygon(&corners, p);
            start = end as usize;
        }
        for n in names {
            if part.take().is_some() {
                object += 1;
            }
            name.clone_from(&n.name);
        }
    }
    soup
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_str(s: &str) -> Result<Soup> {
        read(s, Path::new("t.obj"))
    }

    fn err(s: &str) -> String {
        read_str(s).unwrap_err().to_string()
    }

    #[test]
    fn vertices_come_in_the_order_faces_first_use_them() {
        let soup =
            read_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 9 9 9\nv 1 1 0\nf 3 1 2\nf 2 5 3\n").unwrap();
        // Vertex 4 is unused; 3, 1, 2 come first, then 5.
        assert_eq!(
            soup.positions,
            vec![
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0]
            ]
        );
        assert_eq!(soup.triangles, vec![[0, 1, 2], [2, 3, 0]]);
    }

    #[test]
    fn polygons_are_fans_and_relative_indices_count_back() {
        let soup = read_str("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nf -5 -4 -3 -2 -1\n")
            .unwrap();
        assert_eq!(soup.triangles, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
        // A relative index counts back from the vertices above its line
        // only; a positive one may point further down the file.
        let soup = read_str("v 0 0 0\nv 1 0 0\nf -2 -1 3\nv 0 1 0\n").unwrap();
        assert_eq!(soup.positions[2], [0.0, 1.0, 0.0]);
    }

    #[test]
    fn texture_and_normal_indices_weights_and_comments_are_read_past() {
        let soup = read_str(
            "# a comment\nv 0 0 0 # origin\nv 2 0 0 2\nv 0 1 0 0.5 0.5 0.5\nvt 0 0\nvn 0 0 1\n\
             s off\nusemtl red\nf 1/1/1 2//1 3/1 # one face\nl 1 2 3\np 1\nf 1 2\n",
        )
        .unwrap();
        // The weight divides; three more numbers are a colour, ignored.
        assert_eq!(
            soup.positions,
            vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
        );
        // The line and the two-corner face are not faces.
        assert_eq!(soup.triangles, vec![[0, 1, 2]]);
    }

    #[test]
    fn objects_and_groups_are_parts_and_each_has_its_own_vertices() {
        let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n\
                   f 1 2 3\no lid\ng rim  \nf 2 4 3\ng\nf 1 2 4\no lid\nf 1 3 4\n";
        let soup = read_str(obj).unwrap();
        // Unnamed, then `rim` (the `o lid` before it had no face), then
        // unnamed again, then `lid`.
        assert_eq!(soup.part_names, vec!["", "rim", "lid"]);
        assert_eq!(soup.triangle_parts, vec![0, 1, 0, 2]);
        // Four objects: each gives its vertices anew.
        assert_eq!(soup.positions.len(), 12);
        assert_eq!(soup.triangles[1], [3, 4, 5]);
    }

    #[test]
    fn errors_name_the_line_and_the_cause() {
        let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
        assert_eq!(
            err("v 0 0\nf 1 2 3\n"),
            "t.obj: line 1: vertex needs three coordinates"
        );
        assert!(
            err("v 0 0 0\nv 1 x 0\n").starts_with("t.obj: line 2: coordinate `x` is not a number")
        );
        assert!(err("v 0 0 0\nv 1 inf 0\n").contains("line 2: coordinate `inf` is not finite"));
        assert!(err("v 0 0 0 0\n").contains("line 1: vertex weight is zero"));
        assert!(err("v 1e30 0 0 1e-30\n").contains("line 1: coordinates divided"));
        assert!(err(&format!("{tri}f 1 2 4\n"))
            .contains("line 4: face index 4 is out of range (1..=3, or -1..=-3)"));
        assert!(err(&format!("{tri}f 1 2 -4\n")).contains("line 4: face index -4"));
        assert!(err(&format!("{tri}f 1 0 2\n")).contains("line 4: face index 0"));
        assert!(err(&format!("{tri}f 1 2 a/1\n"))
            .contains("line 4: face index `a/1` is not an integer"));
        assert!(err(&format!("{tri}f\n")).contains("line 4: face has no corners"));
        assert!(err(&format!("{tri}f -1 -2 -3\nf -1 -2 -5\n")).contains("line 5:"));
    }

    #[test]
    fn the_result_does_not_depend_on_where_the_text_is_cut() {
        // Long enough for several chunks: a strip of quads with relative
        // indices, objects every so often, and an error at the very end.
        let mut obj = String::new();
        for i in 0..20_000 {
            obj.push_str(&format!("v {i} 0 0\nv {i} 1 0\n"));
            if i > 0 {
                obj.push_str("f -4 -2 -1 -3\n");
            }
            if i % 3_000 == 0 {
                obj.push_str(&format!("o part{}\n", i % 2));
            }
        }
        let whole = join(
            &[read_chunk(
                &obj,
                Place {
                    lines_before: 0,
                    vertices_before: 0,
                },
                40_000,
            )
            .unwrap()],
            40_000,
        );
        let cut = read_str(&obj).unwrap();
        assert!(chunk_ends(obj.as_bytes()).len() > 1);
        assert_eq!(cut.positions, whole.positions);
        assert_eq!(cut.triangles, whole.triangles);
        assert_eq!(cut.triangle_parts, whole.triangle_parts);
        assert_eq!(cut.part_names, whole.part_names);
        let lines = obj.lines().count();
        obj.push_str("f 1 2 40001\n");
        assert!(err(&obj).contains(&format!("line {}: face index 40001", lines + 1)));
    }
}
