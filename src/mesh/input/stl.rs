//! STL, binary and ASCII, read into a [`Soup`]: one part per ASCII `solid`,
//! one part for a binary file.
//!
//! A reader of our own rather than `stl_io`: that crate reads only the first
//! solid of an ASCII file (parts are the point here) and names no line in
//! its errors; the format itself is a few dozen lines.

use crate::mesh::soup::Soup;
use crate::{Error, Result};
use std::path::Path;

/// Bytes of the binary header and count.
const HEADER: usize = 84;
/// Bytes of one binary triangle record: normal, three corners, attribute.
const RECORD: usize = 50;

/// Reads a binary STL; the one part is named after the file.
pub fn read_binary(bytes: &[u8], path: &Path) -> Result<Soup> {
    let bad = |cause: String| Error::bad_input(path, cause);
    if bytes.len() < HEADER {
        return Err(bad(format!(
            "truncated binary STL: {} bytes, shorter than the 84-byte header",
            bytes.len()
        )));
    }
    let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
    let expected = HEADER as u64 + RECORD as u64 * n as u64;
    let len = bytes.len() as u64;
    if len < expected {
        return Err(bad(format!(
            "truncated binary STL: the header promises {n} triangles ({expected} bytes) but the file has {len} bytes"
        )));
    }
    if len > expected {
        return Err(bad(format!(
            "binary STL with {} bytes after the {n} triangles its header promises",
            len - expected
        )));
    }
    let mut soup = Soup {
        positions: Vec::with_capacity(3 * n),
        triangles: Vec::with_capacity(n),
        triangle_parts: Vec::with_capacity(n),
        part_names: Vec::new(),
    };
    let part = soup.begin_part(&super::stem(path));
    let f = |b: &[u8], at: usize| f32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]]);
    for (i, rec) in bytes[HEADER..].chunks_exact(RECORD).enumerate() {
        let base = soup.positions.len() as u32;
        for c in 0..3 {
            let at = 12 + 12 * c;
            let p = [f(rec, at), f(rec, at + 4), f(rec, at + 8)];
            if !p.iter().all(|v| v.is_finite()) {
                return Err(bad(format!(
                    "triangle {}: a coordinate is NaN or infinite",
                    i + 1
                )));
            }
            soup.positions.push(p);
        }
        soup.push([base, base + 1, base + 2], part);
    }
    Ok(soup)
}

/// Reads an ASCII STL: every `solid … endsolid` is a part named by the
/// word(s) after `solid`. Errors name the line.
pub fn read_ascii(bytes: &[u8], path: &Path) -> Result<Soup> {
    let at = |n: usize, cause: &str| Error::bad_input(path, format!("line {n}: {cause}"));
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        at(line, "binary data in an ASCII STL")
    })?;
    let mut soup = Soup::default();
    let mut part: Option<u32> = None;
    let mut facet: Option<Vec<u32>> = None;
    let mut last = 0;
    for (k, line) in text.lines().enumerate() {
        let n = k + 1;
        last = n;
        let line = line.trim();
        let mut words = line.split_whitespace();
        let Some(word) = words.next() else {
            continue;
        };
        match (word, part, facet.as_mut()) {
            ("solid", None, _) => {
                part = Some(soup.begin_part(line[5..].trim()));
            }
            ("endsolid", Some(_), None) => part = None,
            ("facet", Some(_), None) => facet = Some(Vec::with_capacity(3)),
            ("outer", Some(_), Some(_)) | ("endloop", Some(_), Some(_)) => {}
            ("vertex", Some(_), Some(corners)) => {
                let xyz: Vec<f32> = words
                    .map(|w| w.parse::<f32>())
                    .collect::<std::result::Result<_, _>>()
                    .map_err(|_| at(n, "a vertex needs three numbers"))?;
                if xyz.len() != 3 {
                    return Err(at(n, "a vertex needs three numbers"));
                }
                if !xyz.iter().all(|v| v.is_finite()) {
                    return Err(at(n, "a coordinate is NaN or infinite"));
                }
                corners.push(soup.positions.len() as u32);
                soup.positions.push([xyz[0], xyz[1], xyz[2]]);
            }
            ("endfacet", Some(p), Some(corners)) => {
                if corners.len() < 3 {
                    return Err(at(
                        n,
                        &format!("a facet with {} vertices (needs 3)", corners.len()),
                    ));
                }
                soup.push_polygon(corners, p);
                facet = None;
            }
            (w, _, _) => return Err(at(n, &format!("unexpected `{w}` in an ASCII STL"))),
        }
    }
    if part.is_some() || facet.is_some() {
        return Err(at(last, "the file ends before `endsolid` (truncated?)"));
    }
    Ok(soup)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn binary(tris: &[[[f32; 3]; 3]]) -> Vec<u8> {
        let mut b = vec![b' '; 80];
        b.extend((tris.len() as u32).to_le_bytes());
        for t in tris {
            b.extend([0u8; 12]);
            for c in t {
                c.iter().for_each(|v| b.extend(v.to_le_bytes()));
            }
            b.extend([0u8; 2]);
        }
        b
    }

    const TRI: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];

    #[test]
    fn binary_records_become_triangles_and_lengths_are_checked() {
        let b = binary(&[TRI, TRI]);
        let s = read_binary(&b, Path::new("w.stl")).unwrap();
        assert_eq!((s.positions.len(), s.triangles.len()), (6, 2));
        assert_eq!(s.part_names, ["w"]);
        let e = read_binary(&b[..b.len() - 1], Path::new("w.stl")).unwrap_err();
        assert!(e.to_string().contains("truncated"), "{e}");
        let mut long = b.clone();
        long.push(0);
        assert!(read_binary(&long, Path::new("w.stl")).is_err());
        let mut nan = binary(&[TRI]);
        nan[84 + 12..84 + 16].copy_from_slice(&f32::NAN.to_le_bytes());
        let e = read_binary(&nan, Path::new("w.stl")).unwrap_err();
        assert!(e.to_string().contains("triangle 1"), "{e}");
    }

    #[test]
    fn ascii_solids_are_parts_and_errors_name_the_line() {
        let facet = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
        let text = format!("solid base\n{facet}endsolid base\nsolid\n{facet}{facet}endsolid\n");
        let s = read_ascii(text.as_bytes(), Path::new("a.stl")).unwrap();
        assert_eq!(s.part_names, ["base", ""]);
        assert_eq!(s.triangle_parts, [0, 1, 1]);
        let e = |t: &str| {
            read_ascii(t.as_bytes(), Path::new("a.stl"))
                .unwrap_err()
                .to_string()
        };
        assert!(e("solid x\nfacet normal 0 0 1\nvertex 0 nan 0\n").contains("line 3"));
        assert!(e("solid x\nfacet normal 0 0 1\nvertex 0 0\n").contains("line 3"));
        assert!(e(&format!("solid x\n{facet}")).contains("truncated"));
        assert!(e("solid x\nfacet\nendfacet\nendsolid\n").contains("line 3"));
        assert!(e("solid x\nbogus\n").contains("unexpected `bogus`"));
    }
}
