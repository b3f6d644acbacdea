//! Reading an OBJ file into a welded, validated triangle mesh (§3: "a single
//! 3D triangle mesh in the .obj format").
//!
//! tobj parses the text (`triangulate`, `single_index`; points and lines
//! ignored). It accepts NaN and infinite coordinates, degenerate faces and
//! files without faces silently, and its errors carry no line number, so
//! everything is validated afterwards and, on an error, the text is scanned
//! once more to name the offending line.

use super::soup::Soup;
use crate::{Error, Result};
use std::collections::HashMap;
use std::path::Path;

pub use super::soup::weld;
pub use super::trimesh::{LoadReport, Part, TriMesh};

/// Files larger than this are refused (a 1M-triangle OBJ is about 40 MB).
pub const MAX_FILE_BYTES: u64 = 1 << 30;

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
    load_obj_parts(bytes, path, false)
}

/// [`load_obj_bytes`], keeping each object or group (`o`, `g`) as a part
/// when `split_parts` is set. Objects of the same name are one part.
pub fn load_obj_parts(
    bytes: &[u8],
    path: &Path,
    split_parts: bool,
) -> Result<(TriMesh, LoadReport)> {
    read_obj(bytes, path)?.finish(split_parts, path)
}

/// Parses OBJ text into a soup of every face, checked for what only the
/// text can tell (an empty or binary file, a bad line, no faces); the
/// welding and the rest of the validation are [`Soup::finish`]'s.
pub(crate) fn read_obj(bytes: &[u8], path: &Path) -> Result<Soup> {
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

    let soup = merge_models(&models);
    if soup
        .positions
        .iter()
        .any(|p| !p.iter().all(|c| c.is_finite()))
    {
        if let Some(why) = locate(text) {
            return Err(bad(why));
        }
    }
    if soup.triangles.is_empty() {
        return Err(bad("no faces (an OBJ mesh needs `f` lines)".into()));
    }
    Ok(soup)
}

/// Concatenates tobj's models (one per `o`/`g`) into one soup, a part per
/// distinct name (tobj calls a model before any `o`/`g` `unnamed_object`).
fn merge_models(models: &[tobj::Model]) -> Soup {
    let nv: usize = models.iter().map(|m| m.mesh.positions.len() / 3).sum();
    let ni: usize = models.iter().map(|m| m.mesh.indices.len()).sum();
    let mut soup = Soup {
        positions: Vec::with_capacity(nv),
        triangles: Vec::with_capacity(ni / 3),
        triangle_parts: Vec::with_capacity(ni / 3),
        part_names: Vec::new(),
    };
    let mut by_name: HashMap<&str, u32> = HashMap::new();
    for m in models {
        let name = match m.name.as_str() {
            "unnamed_object" => "",
            n => n,
        };
        let part = match by_name.get(name) {
            Some(&p) => p,
            None => {
                let p = soup.begin_part(name);
                by_name.insert(name, p);
                p
            }
        };
        let base = soup.positions.len() as u32;
        soup.positions
            .extend(m.mesh.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
        for t in m.mesh.indices.chunks_exact(3) {
            soup.push([base + t[0], base + t[1], base + t[2]], part);
        }
    }
    soup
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
        // f 5 4 3 welds onto f 1 2 3 (kept: duplicates are not degenerate;
        // it runs every edge the same way as its twin, so orientation
        // turns it over, mesh::orient); f 1 2 6 is collinear.
        assert_eq!(r.degenerate, 1);
        assert_eq!(r.reoriented, 1);
        assert_eq!(m.triangles, vec![[0, 1, 2], [0, 2, 1]]);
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
