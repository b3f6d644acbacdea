//! Writers of a [`Drawing`]: layered SVG, layered PDF and a textured PNG,
//! all in a [`Style`] and at a physical size. The format follows the output
//! file's extension.

pub mod editable;
pub mod page;
pub mod pdf;
mod pdf_content;
mod pdf_path;
pub mod plot;
pub mod png;
pub mod raster;
pub mod settings;
pub mod svg;
pub mod tessellate;

pub use page::{PhysicalSize, Placement};
pub use plot::PlotStats;
pub use settings::OutputSettings;

use crate::style::Style;
use crate::{Drawing, Error, PartLayers, Result};
use rayon::prelude::*;
use std::io::Write;
use std::path::Path;

/// The output formats, chosen by file extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Layered, editable SVG.
    Svg,
    /// A textured raster rendering.
    Png,
    /// A one-page PDF with layers.
    Pdf,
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
            Some("pdf") => Ok(Format::Pdf),
            _ => Err(Error::BadParameter(format!(
                "{}: unsupported output format (use .svg, .pdf or .png)",
                path.display()
            ))),
        }
    }
}

/// How to write a drawing: its style, physical size and raster resolution.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OutputOptions {
    /// The look of the strokes.
    pub style: Style,
    /// Physical size (`--page`, `--width`).
    pub size: PhysicalSize,
    /// Margin in mm around a drawing fitted on a page.
    pub margin: f64,
    /// PDF colours as CMYK (black as K only).
    pub cmyk: bool,
    /// Centre lines for a pen plotter, whatever the style.
    pub plotter: bool,
    /// PNG pixels per canvas pixel (`--scale`); `None` means 1, or `--dpi`.
    pub scale: Option<f64>,
    /// PNG resolution in dots per inch of the physical size (`--dpi`).
    pub dpi: Option<f64>,
    /// SVG strokes also as Inkscape Power Strokes (`--editable-strokes`).
    pub editable_strokes: bool,
}

impl OutputOptions {
    /// `style` at the default size and margin.
    pub fn new(style: Style) -> OutputOptions {
        OutputOptions {
            style,
            margin: OutputSettings::default().margin,
            ..OutputOptions::default()
        }
    }

    /// What the writers read for `settings`, checked: the style loaded and
    /// the size parsed.
    pub fn resolve(settings: &OutputSettings) -> Result<OutputOptions> {
        settings.validate()?;
        Ok(OutputOptions {
            style: crate::style::load(&settings.style)?,
            size: settings.size()?,
            margin: settings.margin,
            cmyk: settings.cmyk,
            plotter: settings.plotter,
            scale: settings.scale,
            dpi: settings.dpi,
            editable_strokes: settings.editable_strokes,
        })
    }

    /// Where the canvas lies on the page.
    pub fn placement(&self, drawing: &Drawing) -> Result<Placement> {
        Placement::new(drawing.width, drawing.height, self.size, self.margin)
    }

    /// True when centre lines for a pen plotter are asked for.
    pub fn plotting(&self) -> bool {
        self.plotter || self.style.plotter()
    }

    /// PNG pixels per canvas pixel.
    pub fn raster_scale(&self, placement: &Placement) -> f64 {
        match (self.scale, self.dpi) {
            (Some(s), _) => s,
            (None, Some(dpi)) => dpi / page::MM_PER_INCH * placement.mm_per_px,
            (None, None) => 1.0,
        }
    }
}

/// What writing produced besides the file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WriteReport {
    /// Pen travel, in plotter mode.
    pub plot: Option<PlotStats>,
}

/// Writes `drawing` to `path` in the default style (see [`write_drawing_with`]).
pub fn write_drawing(drawing: &Drawing, path: &Path) -> Result<()> {
    write_drawing_with(drawing, path, &OutputOptions::new(Style::default())).map(|_| ())
}

/// Writes `drawing` to `path` in the format its extension names, with
/// `options`. The bytes go to a temporary file beside the target, which is
/// then renamed, so a failure never leaves a partial output.
pub fn write_drawing_with(
    drawing: &Drawing,
    path: &Path,
    options: &OutputOptions,
) -> Result<WriteReport> {
    write_drawing_parts(drawing, None, path, options)
}

/// [`write_drawing_with`], with each part of `parts` as a sub-layer (SVG)
/// or nested optional content group (PDF).
pub fn write_drawing_parts(
    drawing: &Drawing,
    parts: Option<&PartLayers>,
    path: &Path,
    options: &OutputOptions,
) -> Result<WriteReport> {
    let (bytes, report) = encode_parts(drawing, parts, Format::from_path(path)?, options)?;
    write_atomic(path, &bytes)?;
    Ok(report)
}

/// The bytes of `drawing` in `format`, and the report.
pub fn encode(
    drawing: &Drawing,
    format: Format,
    options: &OutputOptions,
) -> Result<(Vec<u8>, WriteReport)> {
    encode_parts(drawing, None, format, options)
}

/// [`encode`] with the strokes grouped by `parts` (the PNG ignores them).
pub fn encode_parts(
    drawing: &Drawing,
    parts: Option<&PartLayers>,
    format: Format,
    options: &OutputOptions,
) -> Result<(Vec<u8>, WriteReport)> {
    let placement = options.placement(drawing)?;
    let marks = crate::style::resolve(drawing, &options.style, placement.px_per_mm());
    let plan = options
        .plotting()
        .then(|| plot::plan(drawing, &marks, plot::JOIN_TOLERANCE));
    let report = WriteReport {
        plot: plan.as_ref().map(plot::Plan::stats),
    };
    let bytes = match format {
        Format::Svg => svg::write(
            drawing,
            parts,
            &options.style,
            &marks,
            plan.as_ref(),
            &placement,
            options.editable_strokes,
        )
        .into_bytes(),
        Format::Pdf => pdf::write(drawing, parts, &marks, plan.as_ref(), &placement, options)?,
        Format::Png => {
            let scale = options.raster_scale(&placement);
            png::render_marks(drawing, &options.style, &marks, plan.as_ref(), scale)?
        }
    };
    // The marks hold a few vectors a stroke; freeing them on one thread
    // after a parallel writer is a serial tail, so they are freed in
    // parallel too.
    marks.into_par_iter().for_each(drop);
    Ok((bytes, report))
}

/// The temporary file [`write_atomic`] writes before renaming it to
/// `path`: beside it, hidden, and named as temporary,
/// `.NAME.fewlines-tmp-PID`. A process killed (SIGKILL, power loss) before
/// the rename leaves it behind; the target itself is never partial.
pub fn temp_path(path: &Path) -> std::path::PathBuf {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    dir.join(format!(".{name}.{TEMP_MARK}{}", std::process::id()))
}

/// What every temporary output's name holds (see [`temp_path`]).
pub const TEMP_MARK: &str = "fewlines-tmp-";

/// Writes `bytes` to a temporary file beside `path` ([`temp_path`]),
/// flushes it to disk, then renames it over `path`: at every moment `path`
/// is absent, the old file or the complete new one. On an error the
/// temporary file is removed. A file (or link) already at the temporary
/// name, left by an earlier process of the same id, is replaced rather
/// than written through.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let fail = |source: std::io::Error| Error::Write {
        path: path.to_path_buf(),
        source,
    };
    let tmp = temp_path(path);
    let create = || {
        std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
    };
    let file = match create() {
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
            std::fs::remove_file(&tmp).and_then(|_| create())
        }
        other => other,
    };
    let result = file
        .and_then(|mut f| f.write_all(bytes).and_then(|_| f.sync_all()))
        .and_then(|_| std::fs::rename(&tmp, path));
    match result {
        Ok(()) => {
            // The rename itself reaches the disk with the directory.
            if let Some(dir) = tmp.parent() {
                let _ = std::fs::File::open(dir).and_then(|d| d.sync_all());
            }
            Ok(())
        }
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(fail(e))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_writes_replace_the_target_and_leave_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.svg");
        std::fs::write(&target, b"old").unwrap();
        // A stale temporary file of this process id is replaced, not appended to.
        std::fs::write(temp_path(&target), b"stale stale stale").unwrap();
        write_atomic(&target, b"new").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("out.svg")]);
        let name = temp_path(&target);
        let name = name.file_name().unwrap().to_str().unwrap();
        assert!(name.starts_with(".out.svg.fewlines-tmp-"), "{name}");
        // A failed write (the target is a directory) removes its temporary file.
        let sub = dir.path().join("sub.svg");
        std::fs::create_dir(&sub).unwrap();
        std::fs::write(sub.join("x"), b"x").unwrap();
        assert!(write_atomic(&sub, b"new").is_err());
        assert!(!temp_path(&sub).exists());
    }
}
