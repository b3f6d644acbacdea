//! Reading an OBJ file into a welded, validated triangle mesh (§3: "a single
//! 3D triangle mesh in the .obj format").
//!
//! The text is parsed by [`super::obj`], which names the line of any
//! error; the welding and the rest of the validation are [`Soup::finish`]'s.

use super::soup::Soup;
use crate::{Error, Result};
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
    let soup = super::obj::read(text, path)?;
    if soup.triangles.is_empty() {
        return Err(bad("no faces (an OBJ mesh needs `f` lines)".into()));
    }
    Ok(soup)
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
