//! Which format a mesh file holds, told from its first bytes rather than
//! its name (docs/ARCHITECTURE.md, "Mesh input").

use std::path::Path;

/// The mesh formats fewlines reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Format {
    /// Wavefront OBJ text.
    Obj,
    /// Binary STL: an 80-byte header, a triangle count, 50 bytes a triangle.
    StlBinary,
    /// ASCII STL: `solid … facet … vertex … endsolid`.
    StlAscii,
    /// Stanford PLY, ASCII or binary.
    Ply,
    /// glTF 2.0 JSON (`.gltf`).
    Gltf,
    /// Binary glTF 2.0 (`.glb`).
    Glb,
}

impl Format {
    /// The name used in messages.
    pub fn name(self) -> &'static str {
        match self {
            Format::Obj => "OBJ",
            Format::StlBinary => "binary STL",
            Format::StlAscii => "ASCII STL",
            Format::Ply => "PLY",
            Format::Gltf => "glTF",
            Format::Glb => "GLB",
        }
    }

    /// The format a file extension names, if any (STL's two kinds share one).
    pub fn from_extension(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        Some(match ext.as_str() {
            "obj" => Format::Obj,
            "stl" => Format::StlBinary,
            "ply" => Format::Ply,
            "gltf" => Format::Gltf,
            "glb" => Format::Glb,
            _ => return None,
        })
    }

    /// Whether `self` and `other` are the same format up to STL's kinds.
    pub fn same_family(self, other: Format) -> bool {
        let family = |f| match f {
            Format::StlAscii => Format::StlBinary,
            f => f,
        };
        family(self) == family(other)
    }

    /// The unit lengths are in when the file does not say (none of the
    /// formats does, except that glTF is metres by its specification).
    pub fn default_units(self) -> crate::mesh::units::Units {
        match self {
            Format::Gltf | Format::Glb => crate::mesh::units::Units::M,
            _ => crate::mesh::units::Units::Mm,
        }
    }
}

/// The format `bytes` hold, judged by content alone; `None` when nothing
/// is recognised (the caller then goes by the extension, or OBJ).
///
/// Binary STL is recognised by its exact length (84 + 50·n bytes for the
/// count n at byte 80) before anything else, since its free header may
/// begin with `solid` like an ASCII STL; an ASCII STL must begin with
/// `solid` and hold only text in its first kilobyte with a `facet` or
/// `endsolid` in it.
pub fn detect(bytes: &[u8]) -> Option<Format> {
    if bytes.starts_with(b"glTF") {
        return Some(Format::Glb);
    }
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]);
        if 84 + 50 * n as u64 == bytes.len() as u64 {
            return Some(Format::StlBinary);
        }
    }
    if bytes.starts_with(b"ply\n") || bytes.starts_with(b"ply\r\n") {
        return Some(Format::Ply);
    }
    let text = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    let start = text.iter().position(|b| !b.is_ascii_whitespace())?;
    let text = &text[start..];
    if text.starts_with(b"{") {
        return Some(Format::Gltf);
    }
    let head = &text[..text.len().min(1024)];
    let is_text = head
        .iter()
        .all(|&b| b != 0 && (b >= 0x20 || b.is_ascii_whitespace()));
    if head.starts_with(b"solid") && is_text {
        let has = |w: &[u8]| head.windows(w.len()).any(|x| x == w);
        if has(b"facet") || has(b"endsolid") {
            return Some(Format::StlAscii);
        }
    }
    if is_text && starts_like_obj(head) {
        return Some(Format::Obj);
    }
    None
}

/// The kind of raster image `bytes` hold by their signature (PNG, JPEG,
/// GIF, WebP, TIFF, BMP), if they hold one: a photograph given to `mesh`.
pub fn image_kind(bytes: &[u8]) -> Option<&'static str> {
    const SIGNATURES: [(&[u8], &str); 7] = [
        (b"\x89PNG\r\n\x1a\n", "PNG"),
        (b"\xff\xd8\xff", "JPEG"),
        (b"GIF87a", "GIF"),
        (b"GIF89a", "GIF"),
        (b"II*\0", "TIFF"),
        (b"MM\0*", "TIFF"),
        (b"BM", "BMP"),
    ];
    if bytes.len() >= 12 && bytes.starts_with(b"RIFF") && &bytes[8..12] == b"WEBP" {
        return Some("WebP");
    }
    SIGNATURES
        .iter()
        .find(|(magic, _)| bytes.starts_with(magic))
        .map(|(_, kind)| *kind)
        // "BM" also begins some text; a BMP has its size and header too.
        .filter(|kind| {
            *kind != "BMP" || bytes.len() >= 26 && bytes[14] >= 12 && bytes[15..18] == [0, 0, 0]
        })
}

/// Whether the first line that is neither blank nor a `#` comment begins
/// with an OBJ statement.
fn starts_like_obj(head: &[u8]) -> bool {
    const WORDS: [&str; 12] = [
        "v", "vt", "vn", "vp", "f", "l", "p", "o", "g", "s", "mtllib", "usemtl",
    ];
    let text = String::from_utf8_lossy(head);
    let first = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'));
    first
        .and_then(|l| l.split_whitespace().next())
        .is_some_and(|w| WORDS.contains(&w))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn content_decides_before_the_name() {
        let mut stl = vec![0u8; 84 + 50];
        stl[..5].copy_from_slice(b"solid");
        stl[80] = 1;
        assert_eq!(detect(&stl), Some(Format::StlBinary));
        stl.pop();
        assert_eq!(detect(&stl), None, "a truncated binary STL is not ASCII");
        assert_eq!(
            detect(b"solid cube\n facet normal 0 0 1\n"),
            Some(Format::StlAscii)
        );
        assert_eq!(detect(b"ply\nformat ascii 1.0\n"), Some(Format::Ply));
        assert_eq!(detect(b"glTF\x02\0\0\0"), Some(Format::Glb));
        assert_eq!(detect(b"\n  {\"asset\": {}}"), Some(Format::Gltf));
        assert_eq!(detect(b"# cube\nv 0 0 0\nf 1 2 3\n"), Some(Format::Obj));
        assert_eq!(detect(b"hello\n"), None);
        assert_eq!(detect(b"solid but not stl"), None);
        assert_eq!(
            Format::from_extension(Path::new("a/B.GLB")),
            Some(Format::Glb)
        );
        assert!(Format::StlAscii.same_family(Format::StlBinary));
        assert_eq!(image_kind(b"\x89PNG\r\n\x1a\n\0\0"), Some("PNG"));
        assert_eq!(image_kind(b"\xff\xd8\xff\xe0"), Some("JPEG"));
        assert_eq!(image_kind(b"RIFF\0\0\0\0WEBPVP8 "), Some("WebP"));
        assert_eq!(
            image_kind(b"BMW car body\nv 0 0 0\n"),
            None,
            "text is no BMP"
        );
        assert_eq!(image_kind(b"v 0 0 0\n"), None);
        assert!(!Format::Ply.same_family(Format::Obj));
    }
}
