//! User guidance from an edited SVG (image paper §6; docs/ARCHITECTURE.md,
//! "SVG"): the user draws curves in the `guidance` layer of a drawing
//! fewlines wrote; [`Edited`] reads them back with the provenance and the
//! embedded source, re-runs the image pipeline with the gradient bent by
//! eqs. (12)–(13) ([`crate::raster::guidance`]), and writes the new lines
//! into the user's document, keeping everything else as it was
//! ([`splice`]).
//!
//! The provenance holds the options records the drawing was made with
//! ([`ImageOptions`], [`OutputSettings`]); [`Edited::stored_options`] and
//! [`Edited::stored_output`] give them back, and the caller lays what the
//! user gave now over them.
//!
//! Nothing outside the SVG is ever read: entity declarations are refused,
//! and usvg gets no resources directory and an image resolver that resolves
//! nothing ([`curves::sealed_options`]).

pub mod curves;
pub mod edits;
pub mod read;
pub mod splice;

pub use curves::Guidance;

use crate::pipeline::ImagePipeline;
use crate::raster::{load, ImageOptions};
use crate::render::{self, Format, OutputOptions, OutputSettings};
use crate::{Drawing, Error, Provenance, Result};
use std::path::Path;

/// The result of a re-run.
pub struct Rerun {
    /// The new document: the edited SVG with its generated layers replaced.
    pub svg: String,
    /// The new drawing.
    pub drawing: Drawing,
    /// Warnings to show the user (no or empty guidance layer, skipped
    /// points, a GPU fallback).
    pub warnings: Vec<String>,
}

/// An edited SVG, parsed, with the provenance fewlines wrote into it.
pub struct Edited<'a> {
    path: &'a Path,
    text: &'a str,
    doc: roxmltree::Document<'a>,
    provenance: Option<Provenance>,
    source: Option<&'a Path>,
}

impl<'a> Edited<'a> {
    /// Parses the edited SVG `text` (read from `path`). The source image is
    /// `source` when given, else the one embedded in the SVG. An SVG that
    /// fewlines did not write needs `source`; one drawn from a mesh is
    /// refused.
    pub fn parse(path: &'a Path, text: &'a str, source: Option<&'a Path>) -> Result<Edited<'a>> {
        Edited::parse_with(path, text, source, &read::SvgLimits::default())
    }

    /// [`Edited::parse`] within `limits` (`--max-svg-bytes`,
    /// `--max-svg-nodes`).
    pub fn parse_with(
        path: &'a Path,
        text: &'a str,
        source: Option<&'a Path>,
        limits: &read::SvgLimits,
    ) -> Result<Edited<'a>> {
        let doc = read::parse_with(path, text, limits)?;
        let provenance = read::provenance(path, &doc)?;
        if provenance.is_none() && source.is_none() {
            return Err(Error::bad_input(
                path,
                "not written by fewlines (no provenance metadata); pass --source IMAGE",
            ));
        }
        if let Some(p) = &provenance {
            if !p.input_kind.is_empty() && p.input_kind != "image" {
                return Err(Error::bad_input(
                    path,
                    format!(
                        "drawn from a {}, not an image; guidance re-runs image drawings only",
                        p.input_kind
                    ),
                ));
            }
        }
        Ok(Edited {
            path,
            text,
            doc,
            provenance,
            source,
        })
    }

    /// The image options the drawing was made with (the defaults for an SVG
    /// without provenance).
    pub fn stored_options(&self) -> Result<ImageOptions> {
        match &self.provenance {
            Some(p) if !p.parameters.is_null() => {
                ImageOptions::from_stored(&p.parameters).map_err(|e| {
                    Error::bad_input(self.path, format!("the stored options are not valid: {e}"))
                })
            }
            _ => Ok(ImageOptions::default()),
        }
    }

    /// The output settings the drawing was written with (the defaults where
    /// none are stored).
    pub fn stored_output(&self) -> OutputSettings {
        self.provenance
            .as_ref()
            .and_then(|p| p.output.clone())
            .unwrap_or_default()
    }

    /// The source image the drawing is re-run on, within `limits`: the one
    /// given, else the embedded one, else the one linked by a relative path.
    pub fn load_source(&self, limits: &load::ImageLimits) -> Result<load::LoadedImage> {
        let path = self.path;
        Ok(match self.source {
            Some(src) => load::load_image(src, limits)?,
            None => match read::embedded_source(path, &self.doc)? {
                Some(bytes) => {
                    let label = format!("{} (embedded source)", path.display());
                    load::decode_image(Path::new(&label), bytes, limits)?
                }
                None => {
                    let linked = read::linked_source(path, &self.doc).ok_or_else(|| {
                        Error::bad_input(
                            path,
                            "no source image (neither embedded nor linked by a relative path in <image id=\"source-image\">); pass --source IMAGE",
                        )
                    })?;
                    // Only a regular file: a FIFO or device would block or never end.
                    if !std::fs::metadata(&linked).is_ok_and(|m| m.is_file()) {
                        return Err(Error::bad_input(
                            path,
                            format!(
                                "the linked source {} is not a readable regular file; pass --source IMAGE",
                                linked.display()
                            ),
                        ));
                    }
                    load::load_image(&linked, limits)
                        .map_err(|e| Error::bad_input(path, format!("the linked source: {e}")))?
                }
            },
        })
    }

    /// The guidance curves drawn in the document, for a source of
    /// `width`×`height` pixels (the viewBox must be its grid).
    pub fn guidance(&self, width: u32, height: u32) -> Result<Guidance> {
        read::check_grid(self.path, &self.doc, width, height)?;
        curves::read_guidance(self.path, &self.doc, width, height)
    }

    /// The name the new drawing's provenance records for its source.
    pub fn source_name(&self) -> String {
        match (self.source, &self.provenance) {
            (Some(src), _) => crate::drawing::recorded_name(src),
            (None, Some(p)) => p.source.clone(),
            (None, None) => String::new(),
        }
    }

    /// Re-runs the drawing with the guidance drawn in it, with `options`,
    /// and writes the new layers with `output` into the document.
    pub fn rerun(&self, options: &ImageOptions, output: &OutputSettings) -> Result<Rerun> {
        options.validate()?;
        let writing = OutputOptions::resolve(output)?;
        let loaded = self.load_source(&options.limits())?;
        let (w, h) = (loaded.image.width(), loaded.image.height());
        let guidance = self.guidance(w, h)?;
        let name = self.source_name();
        let mut pipeline = ImagePipeline::from_loaded(loaded, &name, options.clone());
        pipeline.set_guidance(Some(guidance.curves));
        let mut drawing = pipeline.drawing()?;
        let mut warnings = guidance.warnings;
        warnings.extend(pipeline.backend_report().warning());
        drawing.provenance.seed = self.provenance.as_ref().map_or(0, |p| p.seed);
        drawing.provenance.output = Some(output.clone());
        let fresh = self.with_user_edits(&mut drawing, output, &writing)?;
        let svg = splice::splice(self.text, &self.doc, &fresh, self.source.is_some())?;
        Ok(Rerun {
            svg,
            drawing,
            warnings,
        })
    }
}

impl Edited<'_> {
    /// The SVG of `drawing` with the user's edits to the old lines carried
    /// over ([`edits`]): deleted strokes left out (and recorded in the
    /// provenance), repainted ones repainted.
    fn with_user_edits(
        &self,
        drawing: &mut Drawing,
        output: &OutputSettings,
        writing: &OutputOptions,
    ) -> Result<String> {
        let stored = self
            .provenance
            .as_ref()
            .map_or(&[][..], |p| p.deleted.as_slice());
        let first = edits::Edits::read(&self.doc, stored, None);
        let ids = render::svg::stroke_ids(drawing);
        drawing.provenance.deleted = first.remove_deleted(drawing, &ids);
        let encode = |d: &Drawing| -> Result<String> {
            let (bytes, _) = render::encode(d, Format::Svg, writing)?;
            String::from_utf8(bytes)
                .map_err(|e| Error::Internal(format!("the new SVG is not UTF-8: {e}")))
        };
        let mut fresh = encode(drawing)?;
        // A changed fill is told from the style's own only under the style
        // the drawing was made with.
        let same_style = self.stored_output().style == output.style;
        let fills = same_style.then(|| kind_fills(&fresh)).flatten();
        let fill_of = |id: &str| {
            let fills = fills.as_ref()?;
            let (kind, _) = id.rsplit_once('-')?;
            fills.get(kind).cloned()
        };
        let repaints = if same_style {
            edits::Edits::read(&self.doc, stored, Some(&fill_of))
        } else {
            first
        };
        let ids = render::svg::stroke_ids(drawing);
        for (id, attrs) in repaints.matches(&drawing.strokes, &ids) {
            fresh = edits::repaint(&fresh, &id, &attrs);
        }
        Ok(fresh)
    }
}

/// The fill of each line kind's first path in fewlines' own `svg`, by the
/// id's kind part (`image`, `silhouette-hidden`).
fn kind_fills(svg: &str) -> Option<std::collections::HashMap<String, String>> {
    let doc = roxmltree::Document::parse(svg).ok()?;
    let mut out = std::collections::HashMap::new();
    for n in doc.descendants().filter(|n| n.has_tag_name("path")) {
        let (Some(id), Some(fill)) = (n.attribute("id"), n.attribute("fill")) else {
            continue;
        };
        if let Some((kind, _)) = id.rsplit_once('-') {
            out.entry(kind.to_string())
                .or_insert_with(|| fill.to_string());
        }
    }
    Some(out)
}

/// The guidance curves drawn in the SVG `guide`, whose viewBox must be the
/// pixel grid of a `width`×`height` image (`fewlines image --guide`).
pub fn read_guidance_file(guide: &Path, width: u32, height: u32) -> Result<Guidance> {
    let text = read::read_text(guide)?;
    let doc = read::parse(guide, &text)?;
    read::check_grid(guide, &doc, width, height)?;
    curves::read_guidance(guide, &doc, width, height)
}
