//! Property tests of the contracts of docs/ARCHITECTURE.md, over random
//! inputs from a seeded generator (our own loop over xorshift64*, not
//! proptest: the cases are small and fixed, so shrinking buys little, and a
//! new dependency tree would lengthen every CI build on its two cores):
//! the splice keeps every byte outside the generated layers; outputs are
//! byte-identical for 1, 2 and 4 threads; no output has a non-finite
//! coordinate; every SVG parses with usvg; every PDF passes `qpdf --check`.

mod common_style;
#[path = "common/mutate.rs"]
mod mutate;
#[path = "common/random_inputs.rs"]
mod random_inputs;

use fewlines::fuzzing::{check_drawing, check_svg, seeds, small_drawing};
use fewlines::guide::splice::splice;
use fewlines::mesh::{draw_mesh_bytes, GraphKind, MeshOptions};
use fewlines::pipeline::ImagePipeline;
use fewlines::raster::load::decode_image;
use fewlines::raster::ImageOptions;
use fewlines::render::{encode, Format, OutputOptions, OutputSettings};
use fewlines::vocabulary::is_generated;
use fewlines::Drawing;
use mutate::XorShift;
use random_inputs::{bumpy_sphere, picture, png, uniform, user_content};
use std::ops::Range;
use std::path::Path;
use std::process::Command;

/// The outermost elements of `text` a re-run replaces, in document order.
fn generated_ranges(text: &str) -> Vec<Range<usize>> {
    let doc = roxmltree::Document::parse(text).expect("the document parses");
    let mut out: Vec<Range<usize>> = Vec::new();
    for n in doc.root_element().descendants().skip(1) {
        let Some(id) = n.attribute("id") else {
            continue;
        };
        if n.is_element()
            && is_generated(id, false)
            && !out
                .iter()
                .any(|r| r.start <= n.range().start && n.range().end <= r.end)
        {
            out.push(n.range());
        }
    }
    out
}

/// `doc` with random user content put between its top-level elements,
/// inside its guidance layer and as attributes of its root.
fn with_user_content(rng: &mut XorShift, doc: &str) -> String {
    let parsed = roxmltree::Document::parse(doc).unwrap();
    let root = parsed.root_element();
    let mut points: Vec<usize> = root
        .children()
        .filter(|n| n.is_element())
        .map(|n| n.range().end)
        .collect();
    let open_end = doc[root.range()].find('>').unwrap() + root.range().start;
    points.push(open_end + 1);
    if let Some(g) = root
        .children()
        .find(|n| n.attribute("id") == Some("layer-guidance"))
    {
        let r = g.range();
        if let Some(close) = doc[r.clone()].rfind("</") {
            points.push(r.start + close);
        }
    }
    points.sort();
    let mut next_id = 0;
    let mut out = String::new();
    let mut pos = 0;
    for &at in &points {
        out.push_str(&doc[pos..at]);
        for _ in 0..rng.below(3) {
            out.push_str(&user_content(rng, 2, &mut next_id));
        }
        pos = at;
    }
    out.push_str(&doc[pos..]);
    if rng.below(2) == 0 {
        let tag_end = out.find("<svg").unwrap() + 4;
        out.insert_str(tag_end, " data-user='kept' ");
    }
    out
}

#[test]
fn the_splice_keeps_every_byte_outside_the_generated_layers() {
    let mut rng = XorShift::new(14);
    let base = String::from_utf8(seeds::guides().remove(0)).unwrap();
    let fresh = fewlines::render::svg::to_string(small_drawing());
    let fresh_lines = generated_ranges(&fresh)
        .into_iter()
        .map(|r| fresh[r].to_string())
        .collect::<Vec<_>>();
    for case in 0..60 {
        let original = with_user_content(&mut rng, &base);
        let doc = roxmltree::Document::parse(&original)
            .unwrap_or_else(|e| panic!("case {case}: the generated document: {e}\n{original}"));
        let out = splice(&original, &doc, &fresh, false).unwrap();
        assert!(roxmltree::Document::parse(&out).is_ok(), "case {case}");
        // Every byte outside the old generated elements is in the output,
        // in order, each run whole.
        let mut pos = 0;
        let mut cursor = 0;
        let mut runs = Vec::new();
        for r in generated_ranges(&original) {
            runs.push(&original[pos..r.start]);
            pos = r.end;
        }
        runs.push(&original[pos..]);
        for run in runs {
            let run = run.strip_prefix('\n').unwrap_or(run);
            let found = out[cursor..]
                .find(run)
                .unwrap_or_else(|| panic!("case {case}: user bytes lost: {run:?}\nin\n{out}"));
            cursor += found + run.len();
        }
        // And the generated elements are the fresh drawing's.
        let now: Vec<String> = generated_ranges(&out)
            .into_iter()
            .map(|r| out[r].to_string())
            .collect();
        assert_eq!(now, fresh_lines, "case {case}");
    }
}

/// A random picture drawn with random options, its source embedded.
fn random_image_drawing(rng: &mut XorShift) -> Drawing {
    let (w, h) = (16 + rng.below(56) as u32, 16 + rng.below(56) as u32);
    let bytes = png(&picture(rng, w, h));
    let loaded =
        decode_image(Path::new("r.png"), bytes, &ImageOptions::default().limits()).unwrap();
    let lo = uniform(rng, 0.0, 0.6) as f32;
    let b = uniform(rng, 0.0, 0.5) as f32;
    let options = ImageOptions {
        small_kernel: uniform(rng, 1.5, 4.0) as f32,
        large_kernel: uniform(rng, 4.5, 9.0) as f32,
        detail: (lo, lo + uniform(rng, 0.05, 0.4) as f32),
        focus: (b, b + uniform(rng, 0.05, 0.4) as f32),
        min_length: uniform(rng, 0.0, 20.0) as f32,
        keep_details: rng.below(2) == 0,
        linking: ["contour", "paper"][rng.below(2)].parse().unwrap(),
        gradient: ["colour", "luminance"][rng.below(2)].parse().unwrap(),
        ..ImageOptions::default()
    };
    options.validate().unwrap();
    let mut p = ImagePipeline::from_loaded(loaded, "r.png", options);
    p.drawing().unwrap()
}

/// A random bumpy sphere drawn from a random view with random options.
fn random_mesh_drawing(rng: &mut XorShift) -> Drawing {
    let (rings, segments) = (4 + rng.below(12), 6 + rng.below(20));
    let obj = bumpy_sphere(rng, rings, segments);
    let mut o = MeshOptions::default();
    o.view.azimuth = uniform(rng, -180.0, 180.0);
    o.view.elevation = uniform(rng, -89.0, 89.0);
    o.view.ortho = rng.below(2) == 0;
    o.view.width = 32 + rng.below(200) as u32;
    o.view.height = 32 + rng.below(200) as u32;
    o.hidden = rng.below(2) == 0;
    o.order = fewlines::mesh::PerKind::uniform(2 + rng.below(5));
    o.graph = fewlines::mesh::PerKind::uniform(
        [GraphKind::Undirected, GraphKind::Directed][rng.below(2)],
    );
    o.seed = rng.next();
    let r = draw_mesh_bytes(obj.as_bytes(), "r.obj", &o).unwrap();
    r.drawing
}

/// Random output settings: any preset, on a page or not, plotter or CMYK.
fn random_output(rng: &mut XorShift) -> OutputOptions {
    let styles = fewlines::style::presets::names();
    let settings = OutputSettings {
        style: styles[rng.below(styles.len())].to_string(),
        page: [None, Some("A5"), Some("A4"), Some("letter")][rng.below(4)].map(Into::into),
        margin: uniform(rng, 0.0, 20.0),
        cmyk: rng.below(2) == 0,
        plotter: rng.below(4) == 0,
        ..OutputSettings::default()
    };
    OutputOptions::resolve(&settings).unwrap()
}

#[test]
fn every_output_is_finite_parses_with_usvg_and_passes_qpdf() {
    let qpdf = common_style::tool("qpdf");
    let dir = tempfile::tempdir().unwrap();
    let mut rng = XorShift::new(1414);
    let usvg_options = usvg::Options::default();
    for case in 0..24 {
        let drawing = if case % 2 == 0 {
            random_image_drawing(&mut rng)
        } else {
            random_mesh_drawing(&mut rng)
        };
        check_drawing(&drawing);
        let out = random_output(&mut rng);
        let (svg, _) = encode(&drawing, Format::Svg, &out).unwrap();
        let svg = String::from_utf8(svg).unwrap();
        check_svg(&svg);
        if let Err(e) = usvg::Tree::from_str(&svg, &usvg_options) {
            panic!("case {case}: usvg refuses the SVG: {e}");
        }
        let (pdf, _) = encode(&drawing, Format::Pdf, &out).unwrap();
        if let Some(qpdf) = &qpdf {
            let path = dir.path().join(format!("case-{case}.pdf"));
            std::fs::write(&path, pdf).unwrap();
            let check = common_style::run(qpdf, &["--check", path.to_str().unwrap()]);
            assert!(
                check.contains("No syntax or stream encoding errors"),
                "case {case}: {check}"
            );
        }
    }
}

/// Runs the built binary with `RAYON_NUM_THREADS=threads` and returns the
/// bytes it wrote to `out`.
fn run_with_threads(args: &[&str], out: &Path, threads: usize) -> Vec<u8> {
    let _ = std::fs::remove_file(out);
    let status = Command::new(env!("CARGO_BIN_EXE_fewlines"))
        .args(args)
        .arg("-o")
        .arg(out)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .expect("run fewlines");
    assert!(
        status.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    std::fs::read(out).unwrap()
}

#[test]
fn outputs_are_byte_identical_for_one_two_and_four_threads() {
    let dir = tempfile::tempdir().unwrap();
    let mut rng = XorShift::new(2024);
    for case in 0..2 {
        let img = dir.path().join(format!("in-{case}.png"));
        std::fs::write(&img, png(&picture(&mut rng, 160, 120))).unwrap();
        let obj = dir.path().join(format!("in-{case}.obj"));
        std::fs::write(&obj, bumpy_sphere(&mut rng, 24, 40)).unwrap();
        let img = img.to_str().unwrap();
        let obj = obj.to_str().unwrap();
        let runs: [(&[&str], &str); 4] = [
            (&["image", img, "--backend", "cpu"], "svg"),
            (
                &["image", img, "--backend", "cpu", "--style", "crayon"],
                "png",
            ),
            (&["mesh", obj, "--hidden", "--graph", "directed"], "svg"),
            (&["mesh", obj, "--style", "sumi", "--page", "A5"], "pdf"),
        ];
        for (args, ext) in runs {
            let out = dir.path().join(format!("out.{ext}"));
            let one = run_with_threads(args, &out, 1);
            assert!(!one.is_empty());
            for threads in [2, 4] {
                assert!(
                    run_with_threads(args, &out, threads) == one,
                    "case {case} {args:?}: {threads} threads differ from one"
                );
            }
        }
    }
}
