//! Reading an OBJ file into a welded, validated triangle mesh (§3: "a single
//! 3D triangle mesh in the .obj format").
//!
//! tobj parses the text (`triangulate`, `single_index`; points and lines
//! ignored). It accepts NaN and infinite coordinates, degenerate faces and
//! files without faces silently, and its errors carry no line number, so
//! everything is validated afterwards and, on an error, the text is scanned
//! once more to name the offending line.

use crate::{Error, Result};
use std::collections::HashMap;
use std::path::Path;

/// Files larger than this are refused (a 1M-triangle OBJ is about 40 MB).
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// A triangle mesh: positions welded by exact equality, triangles indexing
/// them, degenerate triangles already dropped.
#[derive(Clone, Debug, Default)]
pub struct TriMesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// Counter-clockwise triangles (OBJ order) as vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

/// What loading repaired rather than refused.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LoadReport {
    /// Vertices merged into an earlier one at exactly the same position.
    pub welded: usize,
    /// Triangles dropped because two corners coincide or the area is zero.
    pub degenerate: usize,
}

/// Reads and validates the OBJ file at `path`.
pub fn load_obj_file(path: &Path) -> Result<(TriMesh, LoadReport)> {
    let meta = std::fs::metadata(path).map_err(|e| Error::bad_input(path, e))?;
    if meta.is_dir() {
        return Err(Error::bad_input(path, "is a directory, not an OBJ file"));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(Error::bad_input(
            path,
            format!("file of {} bytes is over the 1 GiB limit", meta.len()),
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| Error::bad_input(path, e))?;
    load_obj_bytes(&bytes, path)
}

/// Parses and validates OBJ text; `path` only names the input in errors.
pub fn load_obj_bytes(bytes: &[u8], path: &Path) -> Result<(TriMesh, LoadReport)> {
    let bad = |cause: String| Error::bad_input(path, cause);
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(bad("empty OBJ file".into()));
    }
    let text = match std::str::from_utf8(bytes) {
        Ok(t) if !t.contains('\0') => t,
        _ => {
            let line = binary_line(bytes);
            return Err(bad(format!(
                "line {line}: binary data, not a text OBJ file"
            )));
        }
    };
    let opts = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let mut reader = std::io::Cursor::new(bytes);
    let (models, _) =
        tobj::load_obj_buf(&mut reader, &opts, |_| Err(tobj::LoadError::OpenFileFailed))
            .map_err(|e| bad(locate(text).unwrap_or_else(|| format!("malformed OBJ ({e})"))))?;

    let (positions, corners) = merge_models(&models);
    if let Some(i) = positions
        .iter()
        .position(|p| !p.iter().all(|c| c.is_finite()))
    {
        let why = locate(text)
            .unwrap_or_else(|| format!("vertex {} has a NaN or infinite coordinate", i + 1));
        return Err(bad(why));
    }
    if corners.is_empty() {
        return Err(bad("no faces (an OBJ mesh needs `f` lines)".into()));
    }
    let (positions, remap, welded) = weld(&positions);
    let mut triangles = Vec::with_capacity(corners.len() / 3);
    let mut degenerate = 0;
    for t in corners.chunks_exact(3) {
        let tri = [
            remap[t[0] as usize],
            remap[t[1] as usize],
            remap[t[2] as usize],
        ];
        if is_degenerate(&positions, tri) {
            degenerate += 1;
        } else {
            triangles.push(tri);
        }
    }
    if triangles.is_empty() {
        return Err(bad(format!(
            "all {degenerate} faces are degenerate (zero area)"
        )));
    }
    Ok((
        TriMesh {
            positions,
            triangles,
        },
        LoadReport { welded, degenerate },
    ))
}

/// Concatenates tobj's models (one per `o`/`g`) into one position list and
/// one corner list.
fn merge_models(models: &[tobj::Model]) -> (Vec<[f32; 3]>, Vec<u32>) {
    let nv: usize = models.iter().map(|m| m.mesh.positions.len() / 3).sum();
    let ni: usize = models.iter().map(|m| m.mesh.indices.len()).sum();
    let mut positions = Vec::with_capacity(nv);
    let mut corners = Vec::with_capacity(ni);
    for m in models {
        let base = positions.len() as u32;
        positions.extend(m.mesh.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
        corners.extend(m.mesh.indices.iter().map(|&i| base + i));
    }
    (positions, corners)
}

/// Welds vertices at exactly the same position (−0 equals +0). Returns the
/// kept positions in order of first appearance, the old→new index map and
/// the number merged.
pub fn weld(positions: &[[f32; 3]]) -> (Vec<[f32; 3]>, Vec<u32>, usize) {
    let key = |p: &[f32; 3]| p.map(|c| if c == 0.0 { 0 } else { c.to_bits() });
    let mut first: HashMap<[u32; 3], u32, FxBuild> =
        HashMap::with_capacity_and_hasher(positions.len(), FxBuild);
    let mut kept = Vec::with_capacity(positions.len());
    let mut remap = Vec::with_capacity(positions.len());
    for p in positions {
        let next = kept.len() as u32;
        let id = *first.entry(key(p)).or_insert(next);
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

/// The 1-based line holding the first NUL or invalid UTF-8 byte.
fn binary_line(bytes: &[u8]) -> usize {
    let bad = match std::str::from_utf8(bytes) {
        Err(e) => e.valid_up_to(),
        Ok(t) => t.find('\0').unwrap_or(0),
    };
    let nul = bytes.iter().position(|&b| b == 0).unwrap_or(bad);
    let at = bad.min(nul);
    1 + bytes[..at].iter().filter(|&&b| b == b'\n').count()
}

/// Scans the text for the first line that makes the file invalid and says
/// why, with its 1-based line number: a `v` line without three finite
/// numbers, or an `f` line with fewer than three corners or an index that is
/// zero, unparsable, or out of range (negative indices count back from the
/// vertices read so far; positive ones may not exceed the file's count).
pub fn locate(text: &str) -> Option<String> {
    let total = text
        .lines()
        .filter(|l| l.split_whitespace().next() == Some("v"))
        .count() as i64;
    let mut seen = 0i64;
    for (n, line) in text.lines().enumerate() {
        let n = n + 1;
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                seen += 1;
                let xyz: Vec<&str> = words.take(3).collect();
                if xyz.len() < 3 {
                    return Some(format!("line {n}: vertex needs three coordinates"));
                }
                for w in xyz {
                    match w.parse::<f32>() {
                        Ok(x) if x.is_finite() => {}
                        Ok(_) => return Some(format!("line {n}: coordinate `{w}` is not finite")),
                        Err(_) => {
                            return Some(format!("line {n}: coordinate `{w}` is not a number"))
                        }
                    }
                }
            }
            Some("f") => {
                let corners: Vec<&str> = words.collect();
                if corners.len() < 3 {
                    return Some(format!("line {n}: face needs at least three corners"));
                }
                for c in corners {
                    let first = c.split('/').next().unwrap_or("");
                    let Ok(i) = first.parse::<i64>() else {
                        return Some(format!("line {n}: face index `{c}` is not an integer"));
                    };
                    let ok = if i > 0 {
                        i <= total
                    } else {
                        i < 0 && -i <= seen
                    };
                    if !ok {
                        return Some(format!(
                            "line {n}: face index {i} is out of range (1..={total}, or -1..=-{seen})"
                        ));
                    }
                }
            }
            _ => {}
        }
    }
    None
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

    fn load(s: &str) -> Result<(TriMesh, LoadReport)> {
        load_obj_bytes(s.as_bytes(), Path::new("t.obj"))
    }

    #[test]
    fn welds_split_vertices_and_drops_degenerate_faces() {
        let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nv 0 0 -0\nv 2 0 0\n\
                   f 1 2 3\nf 5 4 3\nf 1 2 6\n";
        let (m, r) = load(obj).unwrap();
        assert_eq!(m.positions.len(), 4);
        assert_eq!(r.welded, 2);
        // f 5 4 3 welds onto f 1 2 3 (kept: duplicates are not degenerate);
        // f 1 2 6 is collinear.
        assert_eq!(r.degenerate, 1);
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 1, 2]]);
    }

    #[test]
    fn quads_and_negative_indices_triangulate() {
        let (m, _) = load("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4 -3 -2 -1\n").unwrap();
        assert_eq!(m.triangles.len(), 2);
    }

    #[test]
    fn bad_inputs_name_the_line() {
        let e = |s: &str| load(s).unwrap_err().to_string();
        assert!(e("").contains("empty"));
        assert!(e("v 0 0 0\n").contains("no faces"));
        assert!(e("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").contains("line 4"));
        assert!(e("v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n").contains("line 2"));
        assert!(e("v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n").contains("not finite"));
        assert!(e("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n").contains("line 4"));
        assert!(e("v 0 0 0\n\u{0}\u{1}\u{2}").contains("binary"));
        let garbage = [0x89u8, 0x50, 0xff, 0xfe, 0x00, 0x12];
        let err = load_obj_bytes(&garbage, Path::new("g.obj")).unwrap_err();
        assert!(err.is_bad_input() && err.to_string().contains("g.obj"));
        assert!(e("v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n").contains("degenerate"));
    }
}
