//! Writers of a [`Drawing`]: layered SVG, and a PNG rendering of that SVG.
//! The format follows the output file's extension.

pub mod png;
pub mod svg;

use crate::{Drawing, Error, Result};
use std::io::Write;
use std::path::Path;

/// The output formats, chosen by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Layered, editable SVG.
    Svg,
    /// A plain raster rendering of the SVG.
    Png,
}

impl Format {
    /// The format for `path`'s extension, or a [`Error::BadParameter`].
    pub fn from_path(path: &Path) -> Result<Format> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        match ext.as_deref() {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            _ => Err(Error::BadParameter(format!(
                "{}: unsupported output format (use .svg or .png)",
                path.display()
            ))),
        }
    }
}

/// Writes `drawing` to `path` in the format its extension names. The bytes go
/// to a temporary file beside the target, which is then renamed, so a failure
/// never leaves a partial output.
pub fn write_drawing(drawing: &Drawing, path: &Path) -> Result<()> {
    let bytes = match Format::from_path(path)? {
        Format::Svg => svg::to_string(drawing).into_bytes(),
        Format::Png => png::render(drawing, 1.0)?,
    };
    write_atomic(path, &bytes)
}

/// Writes `bytes` to a temporary file beside `path`, then renames it.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let fail = |e: std::io::Error| Error::Write {
        path: path.to_path_buf(),
        cause: e.to_string(),
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        name.unwrap_or_default(),
        std::process::id()
    ));
    let result = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|_| f.sync_all()))
        .and_then(|_| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(fail)
}
