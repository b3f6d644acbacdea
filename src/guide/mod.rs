//! User guidance from an edited SVG (image paper §6, DESIGN.md "SVG"): the
//! user draws curves in the `guidance` layer of a drawing fewlines wrote;
//! [`rerun`] reads them back with the provenance and the embedded source,
//! re-runs the image pipeline with the gradient bent by eqs. (12)–(13)
//! ([`crate::raster::guidance`]), and writes the new lines into the user's
//! document, keeping everything else as it was ([`splice`]).
//!
//! Nothing outside the SVG is ever read: entity declarations are refused,
//! and usvg gets no resources directory and an image resolver that resolves
//! nothing ([`curves::sealed_options`]).

pub mod curves;
pub mod read;
pub mod splice;

pub use curves::Guidance;

use crate::raster::{self, load, ImageOptions, Stages};
use crate::render::{self, Format, OutputOptions};
use crate::{Drawing, Error, Result};
use std::path::Path;

/// Chooses the options and the guidance kernel radius of a re-run from the
/// parameters stored in the document (`None` when it has none).
pub type ChooseOptions<'a> = dyn Fn(Option<&serde_json::Value>) -> Result<(ImageOptions, f32)> + 'a;

/// The result of a re-run.
pub struct Rerun {
    /// The new document: the edited SVG with its generated layers replaced.
    pub svg: String,
    /// The new drawing.
    pub drawing: Drawing,
    /// Warnings to show the user (no or empty guidance layer, skipped points).
    pub warnings: Vec<String>,
}

/// Re-runs the edited SVG `text` (read from `path`) with the guidance drawn
/// in it, rendering the new layers with `output` (style, page). The source
/// image is `source` when given, else the one embedded in the SVG. `choose`
/// gets the stored parameters (the provenance's `parameters` object, `None`
/// for an SVG fewlines did not write) and returns the options and the
/// guidance kernel radius to run with.
pub fn rerun(
    path: &Path,
    text: &str,
    source: Option<&Path>,
    choose: &ChooseOptions,
    output: &OutputOptions,
) -> Result<Rerun> {
    let doc = read::parse(path, text)?;
    let prov = read::provenance(path, &doc)?;
    if prov.is_none() && source.is_none() {
        return Err(Error::bad_input(
            path,
            "not written by fewlines (no provenance metadata); pass --source IMAGE",
        ));
    }
    if let Some(kind) = prov.as_ref().and_then(|p| p["input_kind"].as_str()) {
        if kind != "image" {
            return Err(Error::bad_input(
                path,
                format!("drawn from a {kind}, not an image; guidance re-runs image drawings only"),
            ));
        }
    }
    let (opts, radius) = choose(prov.as_ref().and_then(|p| p.get("parameters")))?;
    let loaded = match source {
        Some(src) => load::load_image(src, &opts.limits)?,
        None => {
            let bytes = read::embedded_source(path, &doc)?.ok_or_else(|| {
                Error::bad_input(
                    path,
                    "no embedded source image (<image id=\"source-image\"> with a data: URL); pass --source IMAGE",
                )
            })?;
            let label = format!("{} (embedded source)", path.display());
            load::decode_image(Path::new(&label), bytes, &opts.limits)?
        }
    };
    let (w, h) = (loaded.image.width(), loaded.image.height());
    read::check_grid(path, &doc, w, h)?;
    let guidance = curves::read_guidance(path, &doc, w, h)?;
    let stages = run(&loaded.image, &guidance, radius, &opts)?;
    let mut warnings = guidance.warnings;
    warnings.extend(stages.backend.warning());
    let mut drawing = raster::drawing_from_stages(&stages, &opts);
    drawing.source = loaded.source;
    drawing.provenance.source = match (source, &prov) {
        (Some(src), _) => src.display().to_string(),
        (None, Some(p)) => p["source"].as_str().unwrap_or_default().to_string(),
        (None, None) => String::new(),
    };
    drawing.provenance.seed = prov.as_ref().and_then(|p| p["seed"].as_u64()).unwrap_or(0);
    drawing.provenance.parameters["guide-radius"] = radius.into();
    let (bytes, _) = render::encode(&drawing, Format::Svg, output)?;
    let fresh = String::from_utf8(bytes)
        .map_err(|e| Error::BadParameter(format!("internal: the new SVG is not UTF-8: {e}")))?;
    let svg = splice::splice(text, &doc, &fresh, source.is_some())?;
    Ok(Rerun {
        svg,
        drawing,
        warnings,
    })
}

/// Draws the image file `image` with the guidance drawn in the SVG `guide`,
/// whose viewBox must be the image's pixel grid. Returns the drawing (with
/// the source embedded), the stages and the guidance read (curves and
/// warnings).
pub fn draw_guided_file(
    image: &Path,
    guide: &Path,
    opts: &ImageOptions,
    radius: f32,
) -> Result<(Drawing, Stages, Guidance)> {
    let loaded = load::load_image(image, &opts.limits)?;
    let (w, h) = (loaded.image.width(), loaded.image.height());
    let text = read::read_text(guide)?;
    let doc = read::parse(guide, &text)?;
    read::check_grid(guide, &doc, w, h)?;
    let mut guidance = curves::read_guidance(guide, &doc, w, h)?;
    let stages = run(&loaded.image, &guidance, radius, opts)?;
    guidance.warnings.extend(stages.backend.warning());
    let mut drawing = raster::drawing_from_stages(&stages, opts);
    drawing.source = loaded.source;
    drawing.provenance.source = image.display().to_string();
    drawing.provenance.parameters["guide"] = guide.display().to_string().into();
    drawing.provenance.parameters["guide-radius"] = radius.into();
    Ok((drawing, stages, guidance))
}

fn run(
    image: &image::DynamicImage,
    g: &Guidance,
    radius: f32,
    opts: &ImageOptions,
) -> Result<Stages> {
    let (w, h) = (image.width() as usize, image.height() as usize);
    raster::run_guided(
        raster::colour::Planes::of(image, opts.gradient),
        w,
        h,
        &g.curves,
        radius,
        opts,
    )
}
