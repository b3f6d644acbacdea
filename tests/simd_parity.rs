//! The vectorised per-pixel loops (AVX2, chosen at run time) against the
//! baseline build's (docs/ARCHITECTURE.md, "CPU speed"): on every image
//! fixture the fields agree (within 1e-5; the design gives them bit for
//! bit) and `fewlines image` writes the same file.

mod common;

use common::{fixture, BIN};
use fewlines::raster::colour::{GradientKind, Planes};
use fewlines::raster::simd::{self, Isa};
use fewlines::raster::{fields, ImageOptions};
use std::path::PathBuf;
use std::process::Command;

/// The image fixtures the pipeline draws (the unreadable ones are in
/// `fixtures/bad`).
fn image_fixtures() -> Vec<PathBuf> {
    let mut all: Vec<PathBuf> = std::fs::read_dir(fixture("images"))
        .expect("fixtures/images")
        .map(|e| e.expect("entry").path())
        .collect();
    all.sort();
    assert!(all.len() >= 10, "{} fixtures", all.len());
    all
}

/// The vector path this processor takes, or `None` (with a note) where it
/// has only the baseline, so that there is nothing to compare.
fn vector_isa() -> Option<Isa> {
    let isa = simd::active();
    if isa == Isa::Scalar {
        eprintln!("skipping: this processor runs only the baseline path (no AVX2)");
        return None;
    }
    Some(isa)
}

#[test]
fn fields_are_the_same_on_both_paths_for_every_fixture() {
    let Some(isa) = vector_isa() else {
        return;
    };
    let params = ImageOptions::default().field_params();
    for path in image_fixtures() {
        let image = image::open(&path).expect("fixture decodes");
        let (w, h) = (image.width() as usize, image.height() as usize);
        let planes = Planes::of(&image, GradientKind::Colour);
        let grad = planes.gradient(w, h);
        let scalar = fields::compute_fields_on(Isa::Scalar, &grad, &params);
        let vector = fields::compute_fields_on(isa, &grad, &params);
        let pairs = [
            ("likelihood", &scalar.likelihood, &vector.likelihood),
            ("blurriness", &scalar.blurriness, &vector.blurriness),
            (
                "feature scale",
                &scalar.feature_scale,
                &vector.feature_scale,
            ),
            ("small error", &scalar.error_small, &vector.error_small),
            ("large error", &scalar.error_large, &vector.error_large),
        ];
        for (name, a, b) in pairs {
            let worst = a
                .iter()
                .zip(b.iter())
                .map(|(x, y)| (x - y).abs())
                .fold(0.0f32, f32::max);
            assert!(
                worst <= 1e-5,
                "{}: {name} differs by {worst}",
                path.display()
            );
        }
        // Some structure was fitted, so the comparison means something.
        if w * h > 1 && path.file_name().is_some_and(|n| n != "flat.png") {
            assert!(
                scalar.error_small.iter().any(|&e| e < 1.0),
                "{}: nothing fitted",
                path.display()
            );
        }
    }
}

#[test]
fn the_drawing_is_the_same_file_on_both_paths_for_every_fixture() {
    if vector_isa().is_none() {
        return;
    }
    let dir = tempfile::tempdir().expect("temp dir");
    for path in image_fixtures() {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let mut outputs = Vec::new();
        for mode in ["scalar", "avx2"] {
            let out = dir.path().join(format!("{name}.{mode}.svg"));
            let run = Command::new(BIN)
                .env("FEWLINES_SIMD", mode)
                .args(["image", path.to_str().unwrap(), "-o", out.to_str().unwrap()])
                .output()
                .expect("run fewlines");
            assert!(
                run.status.success(),
                "{name} ({mode}): {}",
                String::from_utf8_lossy(&run.stderr)
            );
            outputs.push(std::fs::read(&out).expect("svg written"));
        }
        assert!(
            outputs[0] == outputs[1],
            "{name}: the scalar and vector paths wrote different drawings"
        );
    }
}
