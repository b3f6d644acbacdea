//! STL, binary and ASCII, read into a [`Soup`]: one part per ASCII `solid`,
//! one part for a binary file.
//!
//! A reader of our own rather than `stl_io`: that crate reads only the first
//! solid of an ASCII file (parts are the point here) and names no line in
//! its errors; the format itself is a few dozen lines.

use crate::mesh::soup::Soup;
use crate::{Error, Result};
use rayon::prelude::*;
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
///
/// An ASCII STL is several times the size of the same mesh as OBJ (every
/// facet spells its three corners out in full), so the lines are read in
/// parallel pieces into [`Statement`]s, and one sequential pass then checks
/// their order and builds the soup.
pub fn read_ascii(bytes: &[u8], path: &Path) -> Result<Soup> {
    let at = |n: usize, cause: &str| Error::bad_input(path, format!("line {n}: {cause}"));
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        at(line, "binary data in an ASCII STL")
    })?;
    let pieces = split_lines(text, PIECE_BYTES);
    let firsts: Vec<usize> = pieces
        .iter()
        .scan(1, |line, p| {
            let first = *line;
            *line += p.bytes().filter(|&b| b == b'\n').count();
            Some(first)
        })
        .collect();
    let parsed: Vec<std::result::Result<Vec<Statement>, (usize, String)>> = pieces
        .par_iter()
        .zip(&firsts)
        .map(|(p, &first)| statements(p, first))
        .collect();
    let mut soup = Soup::default();
    soup.positions.reserve(bytes.len() / 90);
    let mut part: Option<u32> = None;
    let mut facet = false;
    let mut corners: Vec<u32> = Vec::with_capacity(3);
    let mut last = 0;
    for piece in parsed {
        let piece = piece.map_err(|(n, why)| at(n, &why))?;
        for st in piece {
            let n = st.line as usize;
            last = n;
            match (st.what, part, facet) {
                (What::Vertex(p), Some(_), true) => {
                    corners.push(soup.positions.len() as u32);
                    soup.positions.push(p);
                }
                (What::Loop, Some(_), true) => {}
                (What::Facet, Some(_), false) => {
                    facet = true;
                    corners.clear();
                }
                (What::EndFacet, Some(p), true) => {
                    if corners.len() < 3 {
                        return Err(at(
                            n,
                            &format!("a facet with {} vertices (needs 3)", corners.len()),
                        ));
                    }
                    soup.push_polygon(&corners, p);
                    facet = false;
                }
                (What::Solid(name), None, _) => part = Some(soup.begin_part(name)),
                (What::EndSolid, Some(_), false) => part = None,
                (w, _, _) => {
                    return Err(at(n, &format!("unexpected `{}` in an ASCII STL", w.word())))
                }
            }
        }
    }
    if part.is_some() || facet {
        return Err(at(
            last.max(1),
            "the file ends before `endsolid` (truncated?)",
        ));
    }
    Ok(soup)
}

/// Bytes of text per piece read in parallel.
const PIECE_BYTES: usize = 1 << 20;

/// One non-blank line of an ASCII STL.
struct Statement<'a> {
    line: u32,
    what: What<'a>,
}

/// What a line says.
enum What<'a> {
    Solid(&'a str),
    EndSolid,
    Facet,
    Loop,
    Vertex([f32; 3]),
    EndFacet,
    Other(&'a str),
}

impl What<'_> {
    fn word(&self) -> &str {
        match self {
            What::Solid(_) => "solid",
            What::EndSolid => "endsolid",
            What::Facet => "facet",
            What::Loop => "outer loop` or `endloop",
            What::Vertex(_) => "vertex",
            What::EndFacet => "endfacet",
            What::Other(w) => w,
        }
    }
}

/// `text` cut after a newline about every `size` bytes.
fn split_lines(text: &str, size: usize) -> Vec<&str> {
    let mut pieces = Vec::new();
    let mut rest = text;
    while rest.len() > size {
        let after = rest.as_bytes()[size..].iter().position(|&b| b == b'\n');
        let cut = after.map_or(rest.len(), |i| size + i + 1);
        let (a, b) = rest.split_at(cut);
        pieces.push(a);
        rest = b;
    }
    pieces.push(rest);
    pieces
}

/// The statements of a piece whose first line is number `first`; a vertex
/// whose numbers do not read is an error (line, cause).
fn statements(
    piece: &str,
    first: usize,
) -> std::result::Result<Vec<Statement<'_>>, (usize, String)> {
    let mut out = Vec::with_capacity(piece.len() / 40);
    for (k, line) in piece.split('\n').enumerate() {
        let n = first + k;
        let line = line.trim_ascii();
        let cut = line
            .bytes()
            .position(|b| b.is_ascii_whitespace())
            .unwrap_or(line.len());
        let (word, rest) = line.split_at(cut);
        let what = match word {
            "" => continue,
            "vertex" => {
                let mut xyz = rest.split_ascii_whitespace().map(str::parse::<f32>);
                let mut next = || match xyz.next() {
                    Some(Ok(v)) if v.is_finite() => Ok(v),
                    Some(Ok(_)) => Err((n, "a coordinate is NaN or infinite".to_string())),
                    _ => Err((n, "a vertex needs three numbers".to_string())),
                };
                let p = [next()?, next()?, next()?];
                if xyz.next().is_some() {
                    return Err((n, "a vertex needs three numbers".into()));
                }
                What::Vertex(p)
            }
            "outer" | "endloop" => What::Loop,
            "facet" => What::Facet,
            "endfacet" => What::EndFacet,
            "solid" => What::Solid(rest.trim()),
            "endsolid" => What::EndSolid,
            w => What::Other(w),
        };
        out.push(Statement {
            line: n as u32,
            what,
        });
    }
    Ok(out)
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

    #[test]
    fn pieces_cut_at_line_ends_and_keep_every_byte() {
        let text = "solid ä\nfacet\nvertex 1 2 3\n\nendfacet\nendsolid\n";
        for size in [1, 5, 12, 100] {
            let pieces = split_lines(text, size);
            assert_eq!(pieces.concat(), text);
            assert!(pieces[..pieces.len() - 1].iter().all(|p| p.ends_with('\n')));
        }
        let st = statements("\n  vertex 1 2 3\n", 7).unwrap();
        assert_eq!(st.len(), 1);
        assert!(matches!(
            st[0],
            Statement {
                line: 8,
                what: What::Vertex([1.0, 2.0, 3.0])
            }
        ));
        assert_eq!(statements("vertex 1 x 3", 40).err().unwrap().0, 40);
    }
}
