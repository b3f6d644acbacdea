//! The editor's session over a photograph, or over a drawing fewlines made
//! from one: one [`ImagePipeline`] kept for the whole session, so that a
//! slider re-runs only the stages downstream of its option, and the guides
//! drawn on the page.

use super::command::{options_differing, shell_quote};
use crate::export::finish_image;
use crate::guide::{curves::read_guidance, read, Edited};
use crate::pipeline::{ImagePipeline, StageRuns};
use crate::raster::{load, ImageOptions};
use crate::render::{self, Format, OutputOptions, OutputSettings};
use crate::{Drawing, Error, Provenance, Result, SourceImage};
use kurbo::Point;
use std::path::Path;

/// How many times a guide is written and read back before it is taken as
/// it stands (each pass can only drop points; two passes settle it).
const SETTLE_PASSES: usize = 8;

/// An image being edited.
pub struct ImageSession {
    pipeline: ImagePipeline,
    /// The input's file name, for the command line.
    input: String,
    /// The input's stem, for the names of exports.
    stem: String,
    /// True when the input is a drawing (an SVG) rather than a photograph.
    from_drawing: bool,
    settings: OutputSettings,
    writing: OutputOptions,
    /// Guides in pixel coordinates, as a reader of the exported SVG finds
    /// them.
    guides: Vec<Vec<Point>>,
    /// Warnings from opening, for the page.
    pub warnings: Vec<String>,
    source: SourceImage,
}

impl ImageSession {
    /// Opens the photograph `path` with the command line's defaults.
    pub fn open_image(path: &Path) -> Result<ImageSession> {
        let options = cli_defaults();
        let loaded = load::load_image(path, &options.limits())?;
        let name = crate::drawing::recorded_name(path);
        let source = loaded.source.clone();
        let pipeline = ImagePipeline::from_loaded(loaded, &name, options);
        ImageSession::new(path, pipeline, source, OutputSettings::default(), false)
    }

    /// Opens a drawing fewlines made from a photograph, with its stored
    /// options, output settings and guides (as `fewlines guide` reads them).
    pub fn open_drawing(path: &Path) -> Result<ImageSession> {
        let text = read::read_text(path)?;
        let edited = Edited::parse(path, &text, None)?;
        let mut options = edited.stored_options()?;
        options.backend = cli_defaults().backend;
        let settings = edited.stored_output();
        let loaded = edited.load_source(&options.limits())?;
        let (w, h) = (loaded.image.width(), loaded.image.height());
        let guidance = edited.guidance(w, h)?;
        let source = loaded.source.clone();
        let pipeline = ImagePipeline::from_loaded(loaded, &edited.source_name(), options);
        let mut session = ImageSession::new(path, pipeline, source, settings, true)?;
        session.set_guides(guidance.curves)?;
        Ok(session)
    }

    fn new(
        path: &Path,
        mut pipeline: ImagePipeline,
        source: SourceImage,
        settings: OutputSettings,
        from_drawing: bool,
    ) -> Result<ImageSession> {
        let writing = OutputOptions::resolve(&settings)?;
        // A new guide then recomputes only the rows it reaches.
        pipeline.keep_bands(true);
        Ok(ImageSession {
            pipeline,
            input: crate::drawing::recorded_name(path),
            stem: path
                .file_stem()
                .map_or("drawing".into(), |s| s.to_string_lossy().into_owned()),
            from_drawing,
            settings,
            writing,
            guides: Vec::new(),
            warnings: Vec::new(),
            source,
        })
    }

    /// The input's file name.
    pub fn name(&self) -> &str {
        &self.input
    }

    /// The canvas size in pixels.
    pub fn size(&self) -> (u32, u32) {
        let (w, h) = self.pipeline.size();
        (w as u32, h as u32)
    }

    /// The options record in use.
    pub fn options(&self) -> &ImageOptions {
        self.pipeline.options()
    }

    /// The output settings in use.
    pub fn settings(&self) -> &OutputSettings {
        &self.settings
    }

    /// The guides, in pixel coordinates.
    pub fn guides(&self) -> &[Vec<Point>] {
        &self.guides
    }

    /// How many times each stage has run.
    pub fn runs(&self) -> StageRuns {
        self.pipeline.runs()
    }

    /// The source image's bytes and MIME type, when it has them.
    pub fn source(&self) -> Option<(&'static str, &[u8])> {
        match &self.source {
            SourceImage::Encoded { mime, bytes } => Some((mime, bytes)),
            _ => None,
        }
    }

    /// Takes new options (checked; the machine-side fields kept) and output
    /// settings.
    pub fn set_options(
        &mut self,
        mut options: ImageOptions,
        settings: OutputSettings,
    ) -> Result<()> {
        let current = self.pipeline.options();
        options.backend = current.backend;
        options.max_pixels = current.max_pixels;
        options.validate()?;
        if settings != self.settings {
            self.writing = OutputOptions::resolve(&settings)?;
            self.settings = settings;
        }
        self.pipeline.set_options(options);
        Ok(())
    }

    /// Takes the guides drawn on the page: each settled to what a reader
    /// of the exported SVG finds (see [`SETTLE_PASSES`]); none means the
    /// unguided pipeline, as `fewlines image` without `--guide`.
    pub fn set_guides(&mut self, curves: Vec<Vec<Point>>) -> Result<()> {
        let mut curves: Vec<Vec<Point>> = curves
            .into_iter()
            .filter(|c| c.len() > 1 && c.iter().all(|p| p.x.is_finite() && p.y.is_finite()))
            .collect();
        for _ in 0..SETTLE_PASSES {
            let again = self.read_back(&curves)?;
            if again == curves {
                break;
            }
            curves = again;
        }
        self.pipeline
            .set_guidance((!curves.is_empty()).then(|| curves.clone()));
        self.guides = curves;
        Ok(())
    }

    /// `curves` written into the guidance layer of an SVG with this
    /// session's placement and read back as `fewlines image --guide` reads
    /// them.
    fn read_back(&self, curves: &[Vec<Point>]) -> Result<Vec<Vec<Point>>> {
        if curves.is_empty() {
            return Ok(Vec::new());
        }
        let (w, h) = self.size();
        let bare = Drawing {
            width: w,
            height: h,
            strokes: Vec::new(),
            source: SourceImage::None,
            provenance: empty_provenance(),
            guides: curves.to_vec(),
        };
        let (bytes, _) = render::encode(&bare, Format::Svg, &self.writing)?;
        let text = String::from_utf8(bytes)
            .map_err(|e| Error::Internal(format!("the guide SVG is not UTF-8: {e}")))?;
        let label = Path::new("editor guides");
        let doc = read::parse(label, &text)?;
        Ok(read_guidance(label, &doc, w, h)?.curves)
    }

    /// The file name exports are offered under, for `format`; a guided
    /// export's SVG is also the guide file the command line reads.
    pub fn export_name(&self, format: Format) -> String {
        let stem = if self.from_drawing {
            format!("{}-edited", self.stem)
        } else {
            self.stem.clone()
        };
        format!("{stem}.{}", extension(format))
    }

    /// The drawing as the command line would write it.
    fn drawing(&mut self) -> Result<Drawing> {
        let mut drawing = self.pipeline.drawing()?;
        let guide = (!self.guides.is_empty()).then(|| self.export_name(Format::Svg));
        finish_image(
            &mut drawing,
            guide.as_deref(),
            self.guides.clone(),
            &self.settings,
        );
        Ok(drawing)
    }

    /// The SVG the page shows: the drawing on its pixel grid, without the
    /// source (the page lays it underneath itself) and without the guides
    /// (the page draws them), and the number of strokes.
    pub fn preview(&mut self) -> Result<(String, usize)> {
        let mut drawing = self.drawing()?;
        drawing.source = SourceImage::None;
        drawing.guides.clear();
        let mut grid = self.writing.clone();
        grid.size = Default::default();
        let (bytes, _) = render::encode(&drawing, Format::Svg, &grid)?;
        let svg = String::from_utf8(bytes)
            .map_err(|e| Error::Internal(format!("the preview SVG is not UTF-8: {e}")))?;
        Ok((svg, drawing.strokes.len()))
    }

    /// The bytes `fewlines image` writes for this state in `format`.
    pub fn export(&mut self, format: Format) -> Result<Vec<u8>> {
        let drawing = self.drawing()?;
        Ok(render::encode(&drawing, format, &self.writing)?.0)
    }

    /// The command line that writes what [`ImageSession::export`] gives.
    pub fn command(&self) -> String {
        let mut words = Vec::new();
        let out = self.export_name(Format::Svg);
        if self.from_drawing {
            // The exported SVG holds the source, the options and the guides.
            words.push(format!("fewlines guide {}", shell_quote(&out)));
            words.push(format!(
                "-o {}",
                shell_quote(&format!("{}-redrawn.svg", self.stem))
            ));
            return words.join(" ");
        }
        words.push(format!("fewlines image {}", shell_quote(&self.input)));
        if self.guides.is_empty() {
            words.push(format!("-o {}", shell_quote(&out)));
        } else {
            words.push(format!("--guide {}", shell_quote(&out)));
            words.push(format!(
                "-o {}",
                shell_quote(&format!("{}-redrawn.svg", self.stem))
            ));
        }
        let mut options = self.pipeline.options().clone();
        options.backend = cli_defaults().backend;
        words.extend(options_differing(&options, cli_defaults()));
        words.extend(options_differing(&self.settings, OutputSettings::default()));
        words.join(" ")
    }
}

/// The options `fewlines image` starts from: the defaults, computed where
/// the command line computes them (`--backend auto`).
pub fn cli_defaults() -> ImageOptions {
    ImageOptions {
        backend: crate::raster::options::Backend::Auto,
        ..ImageOptions::default()
    }
}

fn empty_provenance() -> Provenance {
    Provenance {
        generator: String::new(),
        input_kind: "image".into(),
        source: String::new(),
        parameters: serde_json::Value::Null,
        output: None,
        seed: 0,
        deleted: Vec::new(),
    }
}

/// The file extension of `format`.
pub fn extension(format: Format) -> &'static str {
    match format {
        Format::Svg => "svg",
        Format::Pdf => "pdf",
        Format::Png => "png",
    }
}
