//! Drawings and helpers shared by the style, PDF and plotter tests.
#![allow(dead_code)]

use fewlines::mesh::{draw_mesh, MeshOptions};
use fewlines::pipeline::draw_image;
use fewlines::raster::ImageOptions;
use fewlines::render::{encode, Format, OutputOptions};
use fewlines::Drawing;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The camera fixture at 256², drawn with the default options.
pub fn image_drawing() -> Drawing {
    let img = image::open(fixture("fixtures/images/camera.png")).expect("camera fixture");
    let img = img.resize_exact(256, 256, image::imageops::FilterType::Triangle);
    draw_image(&img, &ImageOptions::default())
}

/// A sphere behind a cube at 256², hidden lines kept.
pub fn mesh_drawing() -> Drawing {
    let mut o = MeshOptions::default();
    o.view.width = 256;
    o.view.height = 256;
    o.hidden = true;
    draw_mesh(&fixture("fixtures/meshes/sphere-behind-cube.obj"), &o)
        .expect("mesh fixture")
        .drawing
}

/// A path inside the repository.
pub fn fixture(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Output options for a preset.
pub fn options(style: &str) -> OutputOptions {
    OutputOptions::new(fewlines::style::preset(style).expect("preset"))
}

/// The bytes of `drawing` in `format` and `style`.
pub fn bytes(drawing: &Drawing, format: Format, o: &OutputOptions) -> Vec<u8> {
    encode(drawing, format, o).expect("encode").0
}

/// The path of an external program, or None when it is absent and
/// `FEWLINES_REQUIRE_TOOLS` is unset (CI sets it, so there a missing tool fails).
pub fn tool(name: &str) -> Option<PathBuf> {
    let found = std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join(name))
            .find(|p| p.is_file())
    });
    if found.is_none() {
        assert!(
            std::env::var_os("FEWLINES_REQUIRE_TOOLS").is_none(),
            "{name} is required (FEWLINES_REQUIRE_TOOLS is set): .ci/run installs it"
        );
        eprintln!("skipping: {name} is not installed");
    }
    found
}

/// Runs a program, panicking with its stderr when it fails.
pub fn run(program: &Path, args: &[&str]) -> String {
    let out = Command::new(program).args(args).output().expect("run");
    assert!(
        out.status.success(),
        "{} {:?}: {}",
        program.display(),
        args,
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Mean absolute difference per channel (0..255) of two RGB images of one size.
pub fn mean_difference(a: &image::RgbImage, b: &image::RgbImage) -> f64 {
    assert_eq!(a.dimensions(), b.dimensions());
    let sum: u64 = a
        .as_raw()
        .iter()
        .zip(b.as_raw())
        .map(|(&x, &y)| u64::from(x.abs_diff(y)))
        .sum();
    sum as f64 / a.as_raw().len() as f64
}
