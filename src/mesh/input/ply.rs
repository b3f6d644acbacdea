//! Stanford PLY (ASCII, binary little and big endian; triangles and
//! polygons) read into a [`Soup`] of one part named after the file.
//!
//! A reader of our own rather than `ply-rs`: that crate stores every
//! vertex as a hash map of named properties (several hundred bytes and a
//! few allocations a vertex, against the 600 bytes a triangle this project
//! allows for everything), is no longer maintained, and its errors name
//! neither the element nor the line. Only `x`, `y`, `z` of `vertex` and the
//! index list of `face` are kept; every other element and property is read
//! past.

use crate::mesh::soup::Soup;
use crate::{Error, Result};
use std::path::Path;

/// How the data after the header is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Encoding {
    Ascii,
    Little,
    Big,
}

/// A scalar type of the header, by its size and kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(word: &str) -> Option<Scalar> {
        Some(match word {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    /// The value at the start of `b` (at least `size()` bytes).
    fn read(self, b: &[u8], enc: Encoding) -> f64 {
        let mut a = [0u8; 8];
        a[..self.size()].copy_from_slice(&b[..self.size()]);
        if enc == Encoding::Big {
            a[..self.size()].reverse();
        }
        match self {
            Scalar::I8 => f64::from(a[0] as i8),
            Scalar::U8 => f64::from(a[0]),
            Scalar::I16 => f64::from(i16::from_le_bytes([a[0], a[1]])),
            Scalar::U16 => f64::from(u16::from_le_bytes([a[0], a[1]])),
            Scalar::I32 => f64::from(i32::from_le_bytes([a[0], a[1], a[2], a[3]])),
            Scalar::U32 => f64::from(u32::from_le_bytes([a[0], a[1], a[2], a[3]])),
            Scalar::F32 => f64::from(f32::from_le_bytes([a[0], a[1], a[2], a[3]])),
            Scalar::F64 => f64::from_le_bytes(a),
        }
    }
}

/// A property of an element.
#[derive(Clone, Debug)]
enum Property {
    Scalar(Scalar, String),
    List(Scalar, Scalar, String),
}

/// An element of the header: its name, count and properties.
#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: usize,
    properties: Vec<Property>,
}

/// What each property of the element means to the mesh.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Role {
    Coordinate(usize),
    Indices,
    Skip,
}

impl Element {
    fn roles(&self) -> Vec<Role> {
        self.properties
            .iter()
            .map(|p| match (self.name.as_str(), p) {
                ("vertex", Property::Scalar(_, n)) if n == "x" => Role::Coordinate(0),
                ("vertex", Property::Scalar(_, n)) if n == "y" => Role::Coordinate(1),
                ("vertex", Property::Scalar(_, n)) if n == "z" => Role::Coordinate(2),
                ("face", Property::List(_, _, n))
                    if n == "vertex_indices" || n == "vertex_index" =>
                {
                    Role::Indices
                }
                _ => Role::Skip,
            })
            .collect()
    }
}

/// Reads a PLY file.
pub fn read(bytes: &[u8], path: &Path) -> Result<Soup> {
    let bad = |cause: String| Error::bad_input(path, cause);
    let (enc, elements, body, header_lines) = header(bytes).map_err(bad)?;
    let vertex = elements.iter().find(|e| e.name == "vertex");
    let Some(vertex) = vertex else {
        return Err(bad("PLY header declares no `vertex` element".into()));
    };
    if (0..3).any(|c| !vertex.roles().contains(&Role::Coordinate(c))) {
        return Err(bad("PLY `vertex` element lacks x, y or z".into()));
    }
    match elements.iter().find(|e| e.name == "face") {
        Some(f) if f.roles().contains(&Role::Indices) => {}
        Some(_) => return Err(bad("PLY `face` element has no vertex_indices list".into())),
        None => {
            return Err(bad(
                "no faces (PLY header declares no `face` element)".into()
            ))
        }
    }
    let mut soup = Soup::default();
    let part = soup.begin_part(&super::stem(path));
    let mut faces: Vec<u32> = Vec::new();
    let mut face_starts: Vec<u32> = Vec::new();
    let mut sink = Sink {
        soup: &mut soup,
        faces: &mut faces,
        face_starts: &mut face_starts,
    };
    match enc {
        Encoding::Ascii => ascii(body, header_lines, &elements, &mut sink),
        _ => binary(body, enc, &elements, &mut sink),
    }
    .map_err(bad)?;
    let n = soup.positions.len();
    face_starts.push(faces.len() as u32);
    for (f, w) in face_starts.windows(2).enumerate() {
        let corners = &faces[w[0] as usize..w[1] as usize];
        if corners.len() < 3 {
            return Err(bad(format!(
                "face {} has {} corners (needs at least 3)",
                f + 1,
                corners.len()
            )));
        }
        if let Some(v) = corners.iter().find(|&&v| v as usize >= n) {
            return Err(bad(format!(
                "face {}: vertex index {v} is out of range (0..{n})",
                f + 1
            )));
        }
        soup.push_polygon(corners, part);
    }
    Ok(soup)
}

/// Where the data goes: positions into the soup, face corners into a flat
/// list with the start of each face.
struct Sink<'a> {
    soup: &'a mut Soup,
    faces: &'a mut Vec<u32>,
    face_starts: &'a mut Vec<u32>,
}

impl Sink<'_> {
    /// Room for `count` records of at least `min_bytes` each, but no more
    /// than `available` bytes could hold (a header may lie).
    fn reserve(&mut self, e: &Element, available: usize, min_bytes: usize) {
        let n = e.count.min(available / min_bytes.max(1));
        match e.name.as_str() {
            "vertex" => self.soup.positions.reserve(n),
            "face" => {
                self.face_starts.reserve(n);
                self.faces.reserve(3 * n);
            }
            _ => {}
        }
    }

    /// An index value as a vertex number; negative or fractional values
    /// become `u32::MAX`, which the range check refuses.
    fn index(v: f64) -> u32 {
        if v >= 0.0 && v < f64::from(u32::MAX) && v.fract() == 0.0 {
            v as u32
        } else {
            u32::MAX
        }
    }
}

/// A parsed header: the encoding, the elements, the bytes after
/// `end_header` and the number of header lines.
type Header<'a> = (Encoding, Vec<Element>, &'a [u8], usize);

/// Parses the header.
fn header(bytes: &[u8]) -> std::result::Result<Header<'_>, String> {
    if !(bytes.starts_with(b"ply\n") || bytes.starts_with(b"ply\r\n")) {
        return Err("not a PLY file (it does not begin with a `ply` line)".into());
    }
    let mut at = 0;
    let mut lines = 0;
    let mut enc = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let Some(len) = bytes[at..].iter().position(|&b| b == b'\n') else {
            return Err("PLY header has no `end_header`".into());
        };
        let line = std::str::from_utf8(&bytes[at..at + len])
            .map_err(|_| format!("line {}: binary data in the PLY header", lines + 1))?
            .trim();
        at += len + 1;
        lines += 1;
        let words: Vec<&str> = line.split_whitespace().collect();
        let fail = |what: &str| format!("line {lines}: {what}");
        match words.as_slice() {
            ["ply"] if lines == 1 => {}
            ["format", kind, "1.0"] => {
                enc = Some(match *kind {
                    "ascii" => Encoding::Ascii,
                    "binary_little_endian" => Encoding::Little,
                    "binary_big_endian" => Encoding::Big,
                    _ => return Err(fail(&format!("unknown PLY format `{kind}`"))),
                })
            }
            ["comment", ..] | ["obj_info", ..] | [] => {}
            ["element", name, count] => {
                let count = count
                    .parse::<usize>()
                    .map_err(|_| fail(&format!("element count `{count}` is not a number")))?;
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    properties: Vec::new(),
                });
            }
            ["property", "list", c, i, name] => {
                let (Some(c), Some(i)) = (Scalar::parse(c), Scalar::parse(i)) else {
                    return Err(fail("unknown property type"));
                };
                if matches!(c, Scalar::F32 | Scalar::F64) {
                    return Err(fail("a list count must be an integer type"));
                }
                let e = elements
                    .last_mut()
                    .ok_or_else(|| fail("property before any element"))?;
                e.properties.push(Property::List(c, i, name.to_string()));
            }
            ["property", t, name] => {
                let t = Scalar::parse(t)
                    .ok_or_else(|| fail(&format!("unknown property type `{t}`")))?;
                let e = elements
                    .last_mut()
                    .ok_or_else(|| fail("property before any element"))?;
                e.properties.push(Property::Scalar(t, name.to_string()));
            }
            ["end_header"] => break,
            _ => return Err(fail(&format!("unexpected `{line}` in the PLY header"))),
        }
    }
    let enc = enc.ok_or("PLY header has no `format` line")?;
    Ok((enc, elements, &bytes[at..], lines))
}

/// Reads ASCII data: one record a line.
fn ascii(
    body: &[u8],
    header_lines: usize,
    elements: &[Element],
    sink: &mut Sink,
) -> std::result::Result<(), String> {
    let text = std::str::from_utf8(body).map_err(|_| "binary data in an ASCII PLY".to_string())?;
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(k, l)| (header_lines + k + 1, l))
        .filter(|(_, l)| !l.trim().is_empty());
    for e in elements {
        let roles = e.roles();
        sink.reserve(e, body.len(), 2);
        for i in 0..e.count {
            let Some((n, line)) = lines.next() else {
                return Err(format!(
                    "the header promises {} `{}` elements but the data ends after {i}",
                    e.count, e.name
                ));
            };
            let fail = |what: &str| format!("line {n}: {what}");
            let mut words = line.split_whitespace();
            let mut next = || -> std::result::Result<f64, String> {
                let w = words
                    .next()
                    .ok_or_else(|| fail(&format!("too few values for a `{}`", e.name)))?;
                w.parse::<f64>()
                    .map_err(|_| fail(&format!("`{w}` is not a number")))
            };
            let mut p = [0f32; 3];
            for (prop, role) in e.properties.iter().zip(&roles) {
                match (prop, role) {
                    (Property::Scalar(..), Role::Coordinate(c)) => {
                        let v = next()?;
                        p[*c] = v as f32;
                        if !p[*c].is_finite() {
                            return Err(fail("a coordinate is NaN, infinite or too large"));
                        }
                    }
                    (Property::Scalar(..), _) => {
                        next()?;
                    }
                    (Property::List(..), role) => {
                        let k = next()?;
                        if !(k >= 0.0 && k.fract() == 0.0 && k <= 1e6) {
                            return Err(fail(&format!("list length {k} is not a count")));
                        }
                        if *role == Role::Indices {
                            sink.face_starts.push(sink.faces.len() as u32);
                        }
                        for _ in 0..k as usize {
                            let v = next()?;
                            if *role == Role::Indices {
                                sink.faces.push(Sink::index(v));
                            }
                        }
                    }
                }
            }
            if words.next().is_some() {
                return Err(fail(&format!("more values than a `{}` has", e.name)));
            }
            if e.name == "vertex" {
                sink.soup.positions.push(p);
            }
        }
    }
    if let Some((n, _)) = lines.next() {
        return Err(format!(
            "line {n}: data after the last element the header declares"
        ));
    }
    Ok(())
}

/// Reads binary data of either byte order.
fn binary(
    body: &[u8],
    enc: Encoding,
    elements: &[Element],
    sink: &mut Sink,
) -> std::result::Result<(), String> {
    let mut at = 0usize;
    for e in elements {
        let roles = e.roles();
        let min: usize = e
            .properties
            .iter()
            .map(|p| match p {
                Property::Scalar(t, _) => t.size(),
                Property::List(c, _, _) => c.size(),
            })
            .sum();
        sink.reserve(e, body.len() - at, min);
        for i in 0..e.count {
            let short = || {
                format!(
                    "the header promises {} `{}` elements but the data ends in number {}",
                    e.count,
                    e.name,
                    i + 1
                )
            };
            let mut take = |t: Scalar| -> std::result::Result<f64, String> {
                let b = body.get(at..at + t.size()).ok_or_else(short)?;
                at += t.size();
                Ok(t.read(b, enc))
            };
            let mut p = [0f32; 3];
            for (prop, role) in e.properties.iter().zip(&roles) {
                match (prop, role) {
                    (Property::Scalar(t, _), Role::Coordinate(c)) => {
                        p[*c] = take(*t)? as f32;
                        if !p[*c].is_finite() {
                            return Err(format!(
                                "`{}` {}: a coordinate is NaN or infinite",
                                e.name,
                                i + 1
                            ));
                        }
                    }
                    (Property::Scalar(t, _), _) => {
                        take(*t)?;
                    }
                    (Property::List(c, t, _), role) => {
                        let k = take(*c)?;
                        if k < 0.0 {
                            return Err(format!("`{}` {}: negative list length", e.name, i + 1));
                        }
                        if *role == Role::Indices {
                            sink.face_starts.push(sink.faces.len() as u32);
                        }
                        for _ in 0..k as usize {
                            let v = take(*t)?;
                            if *role == Role::Indices {
                                sink.faces.push(Sink::index(v));
                            }
                        }
                    }
                }
            }
            if e.name == "vertex" {
                sink.soup.positions.push(p);
            }
        }
    }
    if at < body.len() {
        return Err(format!(
            "{} bytes after the last element the header declares",
            body.len() - at
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n\
                        element face 1\nproperty list uchar int vertex_indices\nend_header\n";

    fn read_str(s: &str) -> std::result::Result<Soup, String> {
        read(s.as_bytes(), Path::new("q.ply")).map_err(|e| e.to_string())
    }

    #[test]
    fn ascii_quads_are_fanned_into_triangles() {
        let s = read_str(&format!(
            "ply\nformat ascii 1.0\ncomment hi\n{HEAD}0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"
        ))
        .unwrap();
        assert_eq!(s.triangles, [[0, 1, 2], [0, 2, 3]]);
        assert_eq!(s.part_names, ["q"]);
    }

    #[test]
    fn both_byte_orders_read_alike() {
        for (enc, big) in [("binary_little_endian", false), ("binary_big_endian", true)] {
            let mut b = format!("ply\nformat {enc} 1.0\n{HEAD}").into_bytes();
            let f = |v: f32| {
                if big {
                    v.to_be_bytes()
                } else {
                    v.to_le_bytes()
                }
            };
            let i = |v: i32| {
                if big {
                    v.to_be_bytes()
                } else {
                    v.to_le_bytes()
                }
            };
            for p in [
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.5],
            ] {
                p.iter().for_each(|&v| b.extend(f(v)));
            }
            b.push(4);
            (0..4).for_each(|v| b.extend(i(v)));
            let s = read(&b, Path::new("q.ply")).unwrap();
            assert_eq!(s.positions[3], [0.0, 1.0, 0.5], "{enc}");
            assert_eq!(s.triangles.len(), 2);
            let e = read(&b[..b.len() - 2], Path::new("q.ply")).unwrap_err();
            assert!(e.to_string().contains("promises 1 `face`"), "{e}");
        }
    }

    #[test]
    fn lying_headers_and_bad_indices_are_refused() {
        let e = read_str(&format!(
            "ply\nformat ascii 1.0\n{HEAD}0 0 0\n1 0 0\n1 1 0\n"
        ))
        .unwrap_err();
        assert!(e.contains("promises 4 `vertex`"), "{e}");
        let e = read_str(&format!(
            "ply\nformat ascii 1.0\n{HEAD}0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n"
        ))
        .unwrap_err();
        assert!(
            e.contains("line 15") && e.contains("after the last element"),
            "{e}"
        );
        let e = read_str(&format!(
            "ply\nformat ascii 1.0\n{HEAD}0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 7\n"
        ))
        .unwrap_err();
        assert!(e.contains("face 1: vertex index 7"), "{e}");
        assert!(read_str("ply\nformat ascii 1.0\nelement vertex 1\n").is_err());
        assert!(read_str("ply\nformat ebcdic 1.0\nend_header\n")
            .unwrap_err()
            .contains("line 2"));
        let e = read_str(&format!("ply\nformat ascii 1.0\n{HEAD}0 0 x\n")).unwrap_err();
        assert!(e.contains("line 10") && e.contains("`x`"), "{e}");
    }
}
