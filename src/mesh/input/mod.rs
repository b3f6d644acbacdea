//! Mesh files of every format fewlines reads, chosen by content: OBJ
//! ([`crate::mesh::load`]), STL ([`stl`]), PLY ([`ply`]) and glTF
//! ([`gltf`]), all ending in the same welding and validation
//! ([`crate::mesh::soup`]). See docs/ARCHITECTURE.md, "Mesh input".

pub mod gltf;
pub mod limits;
pub mod lines;
pub mod ply;
pub mod sniff;
pub mod stl;
pub mod uri;

use crate::mesh::load::{self, MAX_FILE_BYTES};
use crate::mesh::trimesh::{LoadReport, TriMesh};
use crate::{Error, Result};
pub use limits::LoadLimits;
use sniff::Format;
use std::path::Path;

/// Reads and validates the mesh file at `path`, in whatever format its
/// content is; with `split_parts` its parts are kept ([`TriMesh::parts`]).
pub fn load_file(path: &Path, split_parts: bool) -> Result<(TriMesh, LoadReport)> {
    load_file_with(path, split_parts, &LoadLimits::default())
}

/// [`load_file`] within `limits`.
pub fn load_file_with(
    path: &Path,
    split_parts: bool,
    limits: &LoadLimits,
) -> Result<(TriMesh, LoadReport)> {
    let meta = std::fs::metadata(path).map_err(|e| Error::unreadable(path, &e))?;
    if meta.is_dir() {
        return Err(Error::bad_input(path, "is a directory, not a mesh file"));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(Error::bad_input(
            path,
            format!("file of {} bytes is over the 1 GiB limit", meta.len()),
        ));
    }
    let bytes = std::fs::read(path).map_err(|e| Error::unreadable(path, &e))?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    load_bytes_with(&bytes, path, split_parts, Some(dir), limits)
}

/// Reads and validates a mesh held in memory; `path` names it in errors
/// (and by its extension breaks ties), `dir` is where a glTF's external
/// buffers are looked for (`None`: they are refused).
pub fn load_bytes(
    bytes: &[u8],
    path: &Path,
    split_parts: bool,
    dir: Option<&Path>,
) -> Result<(TriMesh, LoadReport)> {
    load_bytes_with(bytes, path, split_parts, dir, &LoadLimits::default())
}

/// [`load_bytes`] within `limits`: a text format's lines (and an OBJ's
/// faces) are checked before it is parsed, every format's triangles before
/// they are welded.
pub fn load_bytes_with(
    bytes: &[u8],
    path: &Path,
    split_parts: bool,
    dir: Option<&Path>,
    limits: &LoadLimits,
) -> Result<(TriMesh, LoadReport)> {
    if let Some(kind) = sniff::image_kind(bytes) {
        return Err(Error::bad_input(
            path,
            format!(
                "a {kind} image, not a mesh (fewlines mesh reads OBJ, STL, PLY and glTF/GLB; draw photographs with fewlines image)"
            ),
        ));
    }
    let named = Format::from_extension(path);
    let format = detect_or_guess(bytes, named);
    if matches!(format, Format::Obj | Format::StlAscii) {
        limits.check_text(path, bytes, format == Format::Obj)?;
    }
    let soup = match format {
        Format::Obj => load::read_obj(bytes, path)?,
        Format::StlBinary => stl::read_binary(bytes, path)?,
        Format::StlAscii => stl::read_ascii(bytes, path)?,
        Format::Ply => ply::read(bytes, path)?,
        Format::Gltf => gltf::read(bytes, path, false, dir)?,
        Format::Glb => gltf::read(bytes, path, true, dir)?,
    };
    limits.check_triangles(path, soup.triangles.len() as u64)?;
    let (mesh, mut report) = soup.finish(split_parts, path)?;
    report.format = Some(format);
    if let Some(n) = named.filter(|n| !n.same_family(format)) {
        report.notes.push(format!(
            "the content is {}, not {} as the extension says; read as {}",
            format.name(),
            n.name(),
            format.name()
        ));
    }
    Ok((mesh, report))
}

/// The format by content; where the content is not recognised, the one
/// the extension names (its reader then says what is wrong), else OBJ.
fn detect_or_guess(bytes: &[u8], named: Option<Format>) -> Format {
    if let Some(f) = sniff::detect(bytes) {
        return f;
    }
    match named {
        Some(Format::StlBinary)
            if bytes.starts_with(b"solid") && std::str::from_utf8(bytes).is_ok() =>
        {
            Format::StlAscii
        }
        Some(f) => f,
        None => Format::Obj,
    }
}

/// The file name without its extension: the part name of formats that
/// carry none (binary STL, PLY).
pub(crate) fn stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn content_wins_over_the_extension_with_a_note() {
        let obj = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let (m, r) = load_bytes(obj, Path::new("x.stl"), false, None).unwrap();
        assert_eq!(m.triangles.len(), 1);
        assert_eq!(r.format, Some(Format::Obj));
        assert!(
            r.notes[0].contains("content is OBJ, not binary STL"),
            "{:?}",
            r.notes
        );
        let (_, r) = load_bytes(obj, Path::new("x.obj"), false, None).unwrap();
        assert!(r.notes.is_empty());
        let e = load_bytes(b"garbage!", Path::new("x.ply"), false, None).unwrap_err();
        assert!(e.to_string().contains("not a PLY file"), "{e}");
    }
}
