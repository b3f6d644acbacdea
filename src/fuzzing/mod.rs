//! The bodies of the fuzz targets (`fuzz/fuzz_targets/*.rs`, run with
//! cargo-fuzz on nightly) and of the bounded randomized tests that run the
//! same bodies on stable (`tests/hostile_fuzz.rs`). See docs/fuzzing.md.
//!
//! Each body takes arbitrary bytes, runs one parser and the pipeline
//! behind it on small limits, and panics only where a contract is broken:
//! an error that is not bad input (exit 2), an error message over more
//! than one line or not naming the input, a non-finite coordinate in an
//! output, an SVG that does not parse. A bad input returning an error is
//! the expected outcome, not a finding.
//!
//! Not part of the public API: hidden from the documentation, and free to
//! change with the targets.

use crate::guide::{read, splice, Edited};
use crate::mesh::{draw_mesh_bytes, MeshOptions, View};
use crate::pipeline::{draw_image, ImagePipeline};
use crate::raster::load::{decode_image, ImageLimits};
use crate::raster::options::Backend;
use crate::raster::ImageOptions;
use crate::render::{self, Format, OutputOptions, OutputSettings};
use crate::style::{presets, Style, StyleSpec};
use crate::Drawing;
use std::path::Path;
use std::sync::OnceLock;

pub mod checks;
pub mod checksums;
pub mod seeds;

pub use checks::{check_drawing, check_svg, expect_bad_input};

/// The largest input the targets are run on (`-max_len`).
pub const MAX_INPUT: usize = 65_536;

/// Largest pixel count of an image the bodies draw (64 × 64), so that one
/// execution stays in milliseconds.
pub const MAX_PIXELS: u64 = 64 * 64;

/// The canvas side of the mesh drawings, in px.
pub const MESH_CANVAS: u32 = 64;

/// Image decode and the whole image pipeline on the CPU, then the SVG; a
/// PNG whose chunk checksums a mutation broke runs a second time with them
/// mended, so that the decoder and the pipeline behind it see the change.
pub fn image(data: &[u8]) {
    draw_image_bytes(data);
    if let Some(mended) = checksums::png_with_crcs(data) {
        draw_image_bytes(&mended);
    }
}

fn draw_image_bytes(data: &[u8]) {
    let path = Path::new("fuzz.img");
    let limits = ImageLimits {
        max_side: 4096,
        max_pixels: MAX_PIXELS,
    };
    let loaded = match decode_image(path, data.to_vec(), &limits) {
        Ok(l) => l,
        Err(e) => return expect_bad_input(&e, "fuzz.img"),
    };
    let options = ImageOptions {
        max_pixels: MAX_PIXELS,
        backend: Backend::Cpu,
        ..ImageOptions::default()
    };
    let mut pipeline = ImagePipeline::from_loaded(loaded, "fuzz.img", options);
    let drawing = pipeline.drawing().expect("the CPU pipeline does not fail");
    check_drawing(&drawing);
    check_svg(&render::svg::to_string(&drawing));
}

/// Mesh load (every format, by content) and the whole mesh pipeline on a
/// small canvas, then the SVG.
pub fn mesh(data: &[u8]) {
    let options = MeshOptions {
        view: View {
            width: MESH_CANVAS,
            height: MESH_CANVAS,
            ..View::default()
        },
        hidden: true,
        ..MeshOptions::default()
    };
    let result = match draw_mesh_bytes(data, "fuzz.obj", &options) {
        Ok(r) => r,
        Err(e) => return expect_bad_input(&e, "fuzz.obj"),
    };
    check_drawing(&result.drawing);
    let writing = OutputOptions::new(Style::default());
    let (bytes, _) = render::encode_parts(
        &result.drawing,
        result.parts.as_ref(),
        Format::Svg,
        &writing,
    )
    .expect("a mesh drawing encodes");
    check_svg(std::str::from_utf8(&bytes).expect("the SVG is UTF-8"));
}

/// A fixed drawing fewlines wrote, for splicing into arbitrary documents.
fn fresh_svg() -> &'static str {
    static FRESH: OnceLock<String> = OnceLock::new();
    FRESH.get_or_init(|| render::svg::to_string(small_drawing()))
}

/// Guidance SVG read, the splice of a fixed drawing into it, and (for a
/// document fewlines could have written) the guided re-run.
pub fn guide(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("fuzz.svg");
    let doc = match read::parse(path, text) {
        Ok(d) => d,
        Err(e) => return expect_bad_input(&e, "fuzz.svg"),
    };
    for replace_source in [false, true] {
        let out = splice::splice(text, &doc, fresh_svg(), replace_source)
            .expect("the splice of fewlines' own SVG succeeds");
        let spliced = roxmltree::Document::parse_with_options(
            &out,
            roxmltree::ParsingOptions {
                allow_dtd: true,
                ..roxmltree::ParsingOptions::default()
            },
        );
        if let Err(e) = spliced {
            panic!("the spliced document does not parse: {e}\n{out}");
        }
    }
    let edited = match Edited::parse(path, text, None) {
        Ok(e) => e,
        Err(e) => return expect_bad_input(&e, "fuzz.svg"),
    };
    let mut options = match edited.stored_options() {
        Ok(o) => o,
        Err(e) => return expect_bad_input(&e, "fuzz.svg"),
    };
    options.max_pixels = MAX_PIXELS;
    options.backend = Backend::Cpu;
    let output = hermetic(edited.stored_output());
    match edited.rerun(&options, &output) {
        Ok(r) => {
            check_drawing(&r.drawing);
            if let Err(e) = roxmltree::Document::parse_with_options(
                &r.svg,
                roxmltree::ParsingOptions {
                    allow_dtd: true,
                    ..roxmltree::ParsingOptions::default()
                },
            ) {
                panic!("the re-run's document does not parse: {e}");
            }
        }
        Err(e) => expect_bad_input(&e, ""),
    }
}

/// `settings` with a style that names no file (a stored style may be a
/// path; the bodies read nothing from disk).
fn hermetic(mut settings: OutputSettings) -> OutputSettings {
    if !presets::names().contains(&settings.style.as_str()) {
        settings.style = OutputSettings::default().style;
    }
    settings
}

/// A small image drawing (a disk and a bar), made once.
pub fn small_drawing() -> &'static Drawing {
    static DRAWING: OnceLock<Drawing> = OnceLock::new();
    DRAWING.get_or_init(|| {
        let img = image::GrayImage::from_fn(48, 40, |x, y| {
            let (dx, dy) = (x as f32 - 18.0, y as f32 - 20.0);
            let disk = dx * dx + dy * dy < 120.0;
            let bar = (34..40).contains(&x) && (6..34).contains(&y);
            image::Luma([if disk || bar { 20 } else { 235 }])
        });
        draw_image(
            &image::DynamicImage::ImageLuma8(img),
            &ImageOptions::default(),
        )
    })
}

/// Style TOML parse and resolve, then the small drawing written as SVG,
/// PDF and PNG in that style.
pub fn style(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let spec = match StyleSpec::parse(text) {
        Ok(s) => s,
        Err(e) => {
            let line = e.to_string();
            assert!(!line.contains('\n'), "a style error is one line: {line:?}");
            return;
        }
    };
    let style = match Style::from_spec("fuzz", spec, None) {
        Ok(s) => s,
        Err(e) => return expect_bad_input(&e, ""),
    };
    let drawing = small_drawing();
    let writing = OutputOptions::new(style);
    let placement = writing.placement(drawing).expect("the default page fits");
    let marks = crate::style::resolve(drawing, &writing.style, placement.px_per_mm());
    for mark in marks.iter().flatten() {
        let mesh = render::tessellate::tessellate(mark, 1.0);
        let finite = mesh
            .vertices
            .iter()
            .all(|v| v.x.is_finite() && v.y.is_finite());
        assert!(
            finite,
            "a PNG outline of stroke {} is not finite",
            mark.stroke
        );
    }
    for format in [Format::Svg, Format::Pdf, Format::Png] {
        let (bytes, _) = match render::encode(drawing, format, &writing) {
            Ok(b) => b,
            Err(e) => {
                expect_bad_input(&e, "");
                continue;
            }
        };
        assert!(!bytes.is_empty(), "{format:?} wrote nothing");
        if format == Format::Svg {
            check_svg(std::str::from_utf8(&bytes).expect("the SVG is UTF-8"));
        }
    }
}

/// The provenance reader: `data` as the text of the provenance metadata of
/// an otherwise empty drawing, then the stored options and output settings
/// read back and checked; what reads writes back to the same record.
pub fn provenance(data: &[u8]) {
    let Ok(json) = std::str::from_utf8(data) else {
        return;
    };
    let svg = format!(
        "<svg xmlns=\"{}\" viewBox=\"0 0 8 8\"><metadata id=\"{}\">{}</metadata></svg>",
        crate::vocabulary::SVG_NS,
        crate::vocabulary::PROVENANCE_ID,
        escape_text(json)
    );
    let path = Path::new("fuzz.svg");
    let Ok(doc) = read::parse(path, &svg) else {
        return; // characters XML does not allow
    };
    let prov = match read::provenance(path, &doc) {
        Ok(Some(p)) => p,
        Ok(None) => panic!("the metadata element is there"),
        Err(e) => return expect_bad_input(&e, "fuzz.svg"),
    };
    let again: crate::Provenance =
        serde_json::from_str(&serde_json::to_string(&prov).expect("the provenance serialises"))
            .expect("a written provenance reads back");
    assert_eq!(again.seed, prov.seed);
    assert_eq!(again.output, prov.output);
    if let Ok(options) = ImageOptions::from_stored(&prov.parameters) {
        if let Err(e) = options.validate() {
            expect_bad_input(&e, "");
        }
    }
    if let Ok(options) = serde_json::from_value::<MeshOptions>(prov.parameters.clone()) {
        if let Err(e) = options.validate() {
            expect_bad_input(&e, "");
        }
    }
    if let Some(settings) = prov.output {
        if let Err(e) = OutputOptions::resolve(&hermetic(settings)) {
            expect_bad_input(&e, "");
        }
    }
    if let Err(e) = Edited::parse(path, &svg, None) {
        expect_bad_input(&e, "fuzz.svg");
    }
}

/// `text` with the characters XML text may not hold literally escaped.
fn escape_text(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;")
}
