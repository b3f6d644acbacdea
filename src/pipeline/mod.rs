//! The staged image pipeline: one object built from a decoded image and a
//! backend, which runs the stages of [`crate::raster::stages`] — fields
//! (guidance-aware) → ridges → linking → strokes — and keeps each output.
//! A stage re-runs only when its own inputs changed (its options, or the
//! output of the stage before), so a caller that changes f_l re-runs only
//! stroke selection, and one that moves a guidance curve re-runs all.
//!
//! The command line (`image`, its batches, `guide`) and the library's
//! [`draw_image`] all go through it. Whether the per-pixel stages run on
//! the GPU or the CPU is decided here, once ([`backend`]).
//!
//! ```
//! use fewlines::pipeline::{backend::Backend, ImagePipeline};
//! use fewlines::raster::ImageOptions;
//! use image::{DynamicImage, GrayImage, Luma};
//!
//! let img = GrayImage::from_fn(64, 64, |x, y| {
//!     let (dx, dy) = (x as f32 - 32.0, y as f32 - 32.0);
//!     Luma([if dx * dx + dy * dy < 400.0 { 0 } else { 255 }])
//! });
//! let mut p = ImagePipeline::new(&DynamicImage::ImageLuma8(img), Backend::Cpu);
//! let first = p.drawing().unwrap();
//! p.set_options(ImageOptions { detail: (0.0, 0.7), ..ImageOptions::default() });
//! let again = p.drawing().unwrap();
//! assert_eq!(p.runs().fields, 1); // only stroke selection ran again
//! assert_eq!(p.runs().strokes, 2);
//! assert_eq!(first.strokes.len(), again.strokes.len());
//! ```

pub mod backend;

use crate::raster::colour::{GradientKind, Planes};
use crate::raster::fields::{Band, FieldParams, Fields};
use crate::raster::gradient::Gradient;
use crate::raster::guidance::{self, GuidanceField};
use crate::raster::load::{self, LoadedImage};
use crate::raster::ridge::Ridges;
use crate::raster::stages::{self, LinkKey, Linked};
use crate::raster::strokes::StrokeParams;
use crate::raster::{ImageOptions, Stages};
use crate::{Drawing, Provenance, Result, SourceImage, Stroke};
use backend::{Backend, BackendReport};
use image::DynamicImage;
use kurbo::Point;
use std::path::Path;

/// How many times each stage has run, for tests and for an editor that
/// wants to show what a change cost.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StageRuns {
    /// Gradient and fields (guidance applied).
    pub fields: u32,
    /// Ridge detection.
    pub ridges: u32,
    /// Linking: clusters and pixel paths.
    pub linking: u32,
    /// The salience cut by T_h of contour linking's paths.
    pub cut: u32,
    /// Stroke selection: width, opacity, omission.
    pub strokes: u32,
}

/// The curves a run is guided by (§6), in pixel coordinates, and the radius
/// of their weights.
#[derive(Clone, Debug, PartialEq)]
struct GuideKey {
    curves: Vec<Vec<Point>>,
    radius: f32,
}

/// What the fields stage read: the gradient's kind, the kernel radii and
/// the guidance.
#[derive(Clone, Debug, PartialEq)]
struct FieldsKey {
    gradient: GradientKind,
    params: FieldParams,
    guide: Option<GuideKey>,
}

/// The fields stage's output. The GPU finds the ridges with the fields in
/// one pass; they are kept with the T_l they were found at, for the ridges
/// stage to take.
struct FieldsOut {
    key: FieldsKey,
    gradient: Gradient,
    fields: Fields,
    gpu_ridges: Option<(f32, Ridges)>,
    /// The guidance weight w_i of every pixel, under guidance.
    guided: Option<Vec<f32>>,
    /// The bands of a CPU run, kept under [`ImagePipeline::keep_bands`].
    bands: Vec<Band>,
}

/// A staged run of the image pipeline over one image (see the module docs).
pub struct ImagePipeline {
    /// Luminance and CIELAB; `planes.gradient` is set from the options
    /// before each fields run.
    planes: Planes,
    width: usize,
    height: usize,
    source: SourceImage,
    name: String,
    backend: Backend,
    report: BackendReport,
    options: ImageOptions,
    guidance: Option<Vec<Vec<Point>>>,
    fields: Option<FieldsOut>,
    ridges: Option<(f32, Ridges)>,
    linked: Option<(LinkKey, Linked)>,
    /// The paths linking kept at T_h (`None` inside: all of them, under
    /// paper linking), with the T_h cut at.
    cut: Option<(f32, Option<Linked>)>,
    strokes: Option<(StrokeParams, Vec<Stroke>)>,
    runs: StageRuns,
    keep_bands: bool,
}

impl ImagePipeline {
    /// A pipeline over a decoded `image`, with the default options, running
    /// the per-pixel stages on `backend` (its `options.backend` is not read
    /// again: the choice is made here). No source is embedded.
    pub fn new(image: &DynamicImage, backend: Backend) -> ImagePipeline {
        ImagePipeline {
            planes: Planes::of(image, GradientKind::Colour),
            width: image.width() as usize,
            height: image.height() as usize,
            source: SourceImage::None,
            name: String::new(),
            backend,
            report: BackendReport::default(),
            options: ImageOptions::default(),
            guidance: None,
            fields: None,
            ridges: None,
            linked: None,
            cut: None,
            strokes: None,
            runs: StageRuns::default(),
            keep_bands: false,
        }
    }

    /// A pipeline over a loaded image file: `name` (the input as given) and
    /// its bytes go into the drawing's provenance and `source` layer.
    pub fn from_loaded(loaded: LoadedImage, name: &str, options: ImageOptions) -> ImagePipeline {
        let mut p = ImagePipeline::new(&loaded.image, options.backend);
        p.source = loaded.source;
        p.name = name.to_string();
        p.options = options;
        p
    }

    /// Reads, checks (`options`' limits) and opens the image file `path`.
    pub fn open(path: &Path, options: ImageOptions) -> Result<ImagePipeline> {
        let loaded = load::load_image(path, &options.limits())?;
        Ok(ImagePipeline::from_loaded(
            loaded,
            &crate::drawing::recorded_name(path),
            options,
        ))
    }

    /// The image size in pixels.
    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// The options in use.
    pub fn options(&self) -> &ImageOptions {
        &self.options
    }

    /// Uses `options` from now on; the next run re-runs only the stages
    /// whose inputs they change.
    pub fn set_options(&mut self, options: ImageOptions) {
        self.options = options;
    }

    /// Guides the run with `curves` (polylines in pixel coordinates, §6),
    /// or with none (`None`: the unguided pipeline; `Some` of no curves is a
    /// guided run without guidance).
    pub fn set_guidance(&mut self, curves: Option<Vec<Vec<Point>>>) {
        self.guidance = curves;
    }

    /// Keeps the fields stage's bands between runs (on the CPU), so that a
    /// change of the guides recomputes only the rows it reaches, with the
    /// same fields as a full run. Off by default: the bands hold about three
    /// times the image in floats. The editor turns it on.
    pub fn keep_bands(&mut self, on: bool) {
        self.keep_bands = on;
    }

    /// How many times each stage has run.
    pub fn runs(&self) -> StageRuns {
        self.runs
    }

    /// Where the per-pixel stages ran (set by the fields stage).
    pub fn backend_report(&self) -> &BackendReport {
        &self.report
    }

    /// Runs every stage whose inputs changed since it last ran. Fails only
    /// where [`Backend::Gpu`] was asked for and the GPU failed.
    pub fn run(&mut self) -> Result<()> {
        self.run_fields()?;
        self.run_ridges();
        self.run_linking();
        self.run_cut();
        self.run_strokes();
        Ok(())
    }

    /// The strokes of the current options, running what is needed.
    pub fn strokes(&mut self) -> Result<&[Stroke]> {
        self.run()?;
        Ok(self.strokes.as_ref().map_or(&[][..], |s| &s.1))
    }

    /// The drawing of the current options, with its source and provenance
    /// (the options record, the backend that ran, the guidance radius).
    pub fn drawing(&mut self) -> Result<Drawing> {
        self.run()?;
        Ok(self.assemble())
    }

    /// The drawing of the strokes the last run selected (none before a run).
    fn assemble(&self) -> Drawing {
        let strokes = self.strokes.as_ref().map_or(Vec::new(), |s| s.1.clone());
        let mut stored = self.options.clone();
        if self.guidance.is_some() {
            stored.guide_radius = Some(self.options.guide_radius_or_default());
        }
        let mut parameters = serde_json::to_value(&stored).unwrap_or_default();
        parameters["backend"] = self.report.used().into();
        Drawing {
            width: self.width as u32,
            height: self.height as u32,
            strokes,
            source: self.source.clone(),
            provenance: Provenance {
                generator: format!("fewlines {}", env!("CARGO_PKG_VERSION")),
                input_kind: "image".into(),
                source: self.name.clone(),
                parameters,
                output: None,
                seed: 0,
                deleted: Vec::new(),
            },
            guides: Vec::new(),
        }
    }

    /// Every intermediate result of the last run, once it has run.
    pub fn stages(&self) -> Option<Stages<'_>> {
        let f = self.fields.as_ref()?;
        let (_, ridges) = self.ridges.as_ref()?;
        let (_, all) = self.linked.as_ref()?;
        let linked = self.cut.as_ref()?.1.as_ref().unwrap_or(all);
        Some(Stages {
            luminance: &self.planes.luminance,
            gradient: &f.gradient,
            fields: &f.fields,
            ridges,
            clusters: &linked.clusters,
            paths: &linked.paths,
        })
    }

    fn run_fields(&mut self) -> Result<()> {
        let key = FieldsKey {
            gradient: self.options.gradient,
            params: self.options.field_params(),
            guide: self.guidance.as_ref().map(|curves| GuideKey {
                curves: curves.clone(),
                radius: self.options.guide_radius_or_default(),
            }),
        };
        if self.fields.as_ref().is_some_and(|f| f.key == key) {
            return Ok(());
        }
        let size = (self.width, self.height);
        let guide: Option<GuidanceField> = key
            .guide
            .as_ref()
            .map(|g| guidance::field(&g.curves, self.width, self.height, g.radius));
        // The GPU finds the ridges too, except under guidance (they need
        // the renormalised fields).
        let ridge_low = guide.is_none().then_some(stages::ridges_key(&self.options));
        let asked = self.backend;
        let mut report = BackendReport::default();
        self.planes.gradient = key.gradient;
        let gpu = backend::try_gpu(
            asked,
            &self.planes,
            size,
            &key.params,
            guide.as_ref(),
            ridge_low,
            &mut report,
        )?;
        let out = match gpu {
            Some(out) => {
                let mut fields = out.fields;
                stages::renormalise(&mut fields, guide.as_ref());
                FieldsOut {
                    key,
                    gradient: out.gradient,
                    fields,
                    gpu_ridges: ridge_low.zip(out.ridges),
                    guided: guide.map(|g| g.weight),
                    bands: Vec::new(),
                }
            }
            None => {
                // Under `auto` a fallback is final: later runs go to the CPU
                // directly.
                self.backend = Backend::Cpu;
                let (gradient, fields, bands) = if self.keep_bands {
                    let earlier = self
                        .fields
                        .as_ref()
                        .filter(|f| {
                            f.key.gradient == key.gradient
                                && f.key.params == key.params
                                && !f.bands.is_empty()
                        })
                        .map(|f| (&f.gradient, &f.bands[..]));
                    stages::cpu_fields_reusing(
                        &self.planes,
                        size,
                        &key.params,
                        guide.as_ref(),
                        earlier,
                    )
                } else {
                    let (g, f) =
                        stages::cpu_fields(&self.planes, size, &key.params, guide.as_ref());
                    (g, f, Vec::new())
                };
                FieldsOut {
                    key,
                    gradient,
                    fields,
                    gpu_ridges: None,
                    guided: guide.map(|g| g.weight),
                    bands,
                }
            }
        };
        if asked != Backend::Cpu {
            self.report = report;
        }
        self.fields = Some(out);
        self.ridges = None;
        self.runs.fields += 1;
        Ok(())
    }

    fn run_ridges(&mut self) {
        let Some(f) = self.fields.as_mut() else {
            return;
        };
        let low = stages::ridges_key(&self.options);
        if self.ridges.as_ref().is_some_and(|(k, _)| *k == low) {
            return;
        }
        let ridges = match f.gpu_ridges.take() {
            Some((at, r)) if at == low => r,
            _ => stages::ridges(&f.fields, &self.options),
        };
        self.ridges = Some((low, ridges));
        self.linked = None;
        self.runs.ridges += 1;
    }

    fn run_linking(&mut self) {
        let (Some(f), Some((_, ridges))) = (&self.fields, &self.ridges) else {
            return;
        };
        let key = stages::link_key(&self.options);
        if self.linked.as_ref().is_some_and(|(k, _)| *k == key) {
            return;
        }
        let linked = stages::link(
            ridges,
            &f.fields,
            &self.planes,
            f.guided.as_deref(),
            &self.options,
        );
        self.linked = Some((key, linked));
        self.cut = None;
        self.runs.linking += 1;
    }

    fn run_cut(&mut self) {
        let Some((_, linked)) = &self.linked else {
            return;
        };
        let high = self.options.ridge_high;
        if self
            .cut
            .as_ref()
            .is_some_and(|(k, _)| k.to_bits() == high.to_bits())
        {
            return;
        }
        self.cut = Some((high, stages::cut(linked, &self.options)));
        self.strokes = None;
        self.runs.cut += 1;
    }

    fn run_strokes(&mut self) {
        let (Some(f), Some((_, ridges)), Some((_, all)), Some((_, cut))) =
            (&self.fields, &self.ridges, &self.linked, &self.cut)
        else {
            return;
        };
        let linked = cut.as_ref().unwrap_or(all);
        let key = stages::strokes_key(&self.options);
        if self.strokes.as_ref().is_some_and(|(k, _)| *k == key) {
            return;
        }
        let strokes = stages::strokes(linked, ridges, &f.fields, &self.options);
        self.strokes = Some((key, strokes));
        self.runs.strokes += 1;
    }
}

/// Draws a decoded image with `opts` (no source embedded). Under
/// [`Backend::Gpu`] a GPU failure falls back to the CPU here (use
/// [`ImagePipeline`] to see the error).
pub fn draw_image(image: &DynamicImage, opts: &ImageOptions) -> Drawing {
    let mut p = ImagePipeline::new(image, opts.backend);
    p.set_options(opts.clone());
    if p.run().is_err() {
        // Only the GPU can fail; on the CPU every stage runs.
        p = ImagePipeline::new(image, Backend::Cpu);
        p.set_options(opts.clone());
        let _ = p.run();
    }
    p.assemble()
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{GrayImage, Luma};

    fn disk_and_bar() -> DynamicImage {
        DynamicImage::ImageLuma8(GrayImage::from_fn(80, 60, |x, y| {
            let (dx, dy) = (x as f32 - 30.0, y as f32 - 30.0);
            let dark = dx * dx + dy * dy < 300.0 || (60..64).contains(&x);
            Luma([if dark { 20 } else { 230 }])
        }))
    }

    #[test]
    fn changing_only_detail_low_reruns_only_stroke_selection() {
        let mut p = ImagePipeline::new(&disk_and_bar(), Backend::Cpu);
        let before = p.drawing().unwrap();
        let one = StageRuns {
            fields: 1,
            ridges: 1,
            linking: 1,
            cut: 1,
            strokes: 1,
        };
        assert_eq!(p.runs(), one);
        // Nothing changed: nothing runs.
        p.run().unwrap();
        assert_eq!(p.runs(), one);
        // f_l past every stroke's feature scale: only selection re-runs,
        // and it drops the strokes.
        p.set_options(ImageOptions {
            detail: (1.0, 1.0),
            ..ImageOptions::default()
        });
        let after = p.drawing().unwrap();
        assert_eq!(p.runs(), StageRuns { strokes: 2, ..one });
        assert!(!before.strokes.is_empty());
        assert!(after.strokes.len() < before.strokes.len());
        // The fresh result equals a pipeline that ran once with them.
        let fresh = draw_image(&disk_and_bar(), p.options());
        assert_eq!(fresh.strokes.len(), after.strokes.len());
    }

    #[test]
    fn kept_bands_give_the_fields_of_a_full_run() {
        let guides = [
            vec![vec![Point::new(5.0, 5.0), Point::new(70.0, 20.0)]],
            vec![vec![Point::new(5.0, 40.0), Point::new(30.0, 55.0)]],
            vec![],
        ];
        let mut kept = ImagePipeline::new(&disk_and_bar(), Backend::Cpu);
        kept.keep_bands(true);
        kept.run().unwrap();
        for g in guides {
            kept.set_guidance(Some(g.clone()));
            kept.run().unwrap();
            let mut fresh = ImagePipeline::new(&disk_and_bar(), Backend::Cpu);
            fresh.set_guidance(Some(g));
            fresh.run().unwrap();
            let (a, b) = (kept.stages().unwrap(), fresh.stages().unwrap());
            let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&a.fields.likelihood), bits(&b.fields.likelihood));
            assert_eq!(bits(&a.fields.error_large), bits(&b.fields.error_large));
            assert_eq!(a.paths, b.paths);
        }
        assert_eq!(kept.runs().fields, 4);
    }

    #[test]
    fn each_option_invalidates_its_own_stage_and_those_after_it() {
        let mut p = ImagePipeline::new(&disk_and_bar(), Backend::Cpu);
        p.run().unwrap();
        p.set_options(ImageOptions {
            ridge_high: 0.2,
            ..ImageOptions::default()
        });
        p.run().unwrap();
        let r = p.runs();
        // Under contour linking T_h only cuts the traced paths.
        assert_eq!(
            (r.fields, r.ridges, r.linking, r.cut, r.strokes),
            (1, 1, 1, 2, 2)
        );
        p.set_options(ImageOptions {
            ridge_high: 0.2,
            ridge_low: 0.01,
            ..ImageOptions::default()
        });
        p.run().unwrap();
        let r = p.runs();
        assert_eq!(
            (r.fields, r.ridges, r.linking, r.cut, r.strokes),
            (1, 2, 2, 3, 3)
        );
        p.set_guidance(Some(vec![vec![
            Point::new(5.0, 5.0),
            Point::new(70.0, 50.0),
        ]]));
        p.run().unwrap();
        let r = p.runs();
        assert_eq!(
            (r.fields, r.ridges, r.linking, r.cut, r.strokes),
            (2, 3, 3, 4, 4)
        );
        // Under paper linking T_h is part of the linking.
        p.set_options(ImageOptions {
            linking: crate::raster::link::Linking::Paper,
            ..ImageOptions::default()
        });
        p.run().unwrap();
        p.set_options(ImageOptions {
            linking: crate::raster::link::Linking::Paper,
            ridge_high: 0.3,
            ..ImageOptions::default()
        });
        p.run().unwrap();
        let r = p.runs();
        assert_eq!((r.linking, r.cut, r.strokes), (5, 6, 6));
        assert!(p.stages().is_some());
    }
}
