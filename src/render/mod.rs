//! Writers of a [`Drawing`]: layered SVG, layered PDF and a textured PNG,
//! all in a [`Style`] and at a physical size. The format follows the output
//! file's extension.

pub mod page;
pub mod pdf;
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
        )
        .into_bytes(),
        Format::Pdf => pdf::write(drawing, parts, &marks, plan.as_ref(), &placement, options)?,
        Format::Png => {
            let scale = options.raster_scale(&placement);
            png::render_marks(drawing, &options.style, &marks, plan.as_ref(), scale)?
        }
    };
    Ok((bytes, report))
}

/// Writes `bytes` to a temporary file beside `path`, then renames it.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let fail = |source: std::io::Error| Error::Write {
        path: path.to_path_buf(),
        source,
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
