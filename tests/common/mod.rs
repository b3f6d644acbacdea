//! What the integration tests share: the fixtures, the binary, and a few
//! readers of the SVG fewlines writes. Each test file that needs them says
//! `mod common;` (cargo does not build `tests/common/` as a test of its own).
#![allow(dead_code)] // each test file uses a part

pub mod editor;
pub mod webdriver;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The `fewlines` binary cargo built for these tests.
pub const BIN: &str = env!("CARGO_BIN_EXE_fewlines");

/// The drawing re-saved by Inkscape 1.2, with guides and a user layer.
pub const GUIDE_FIXTURE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/fixtures/guide/edited-inkscape.svg"
);

/// The source image of [`GUIDE_FIXTURE`].
pub const GUIDE_SOURCE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/fixtures/guide/source.png");

/// The Inkscape namespace.
pub const INKSCAPE_NS: &str = "http://www.inkscape.org/namespaces/inkscape";

/// A file under `fixtures/` (e.g. `images/disk.png`).
pub fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(name)
}

/// Runs fewlines with `args` and waits for it.
pub fn fewlines(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("run fewlines")
}

/// A path as the `&str` an argument list wants.
pub fn s(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

/// The run's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The labels of the top-level Inkscape layers, in document order.
pub fn layer_labels(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("well-formed SVG");
    doc.root_element()
        .children()
        .filter(|n| n.attribute((INKSCAPE_NS, "groupmode")) == Some("layer"))
        .map(|n| {
            n.attribute((INKSCAPE_NS, "label"))
                .unwrap_or("")
                .to_string()
        })
        .collect()
}

/// The text of the element with `id` (panics if there is none).
pub fn element_text<'a>(text: &'a str, id: &str) -> &'a str {
    let doc = roxmltree::Document::parse(text).expect("well-formed SVG");
    let r = doc
        .descendants()
        .find(|n| n.attribute("id") == Some(id))
        .unwrap_or_else(|| panic!("no #{id}"))
        .range();
    &text[r]
}

/// A grey picture of `f` (values in [0, 1]) at pixel centres, 4×4
/// supersampled, plus uniform noise of ±`noise` from a fixed generator.
pub fn picture(w: u32, h: u32, noise: f32, f: impl Fn(f32, f32) -> f32) -> image::DynamicImage {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
    };
    image::DynamicImage::ImageLuma8(image::GrayImage::from_fn(w, h, |x, y| {
        let mut sum = 0.0;
        for sy in 0..4 {
            for sx in 0..4 {
                sum += f(
                    x as f32 + (sx as f32 + 0.5) / 4.0,
                    y as f32 + (sy as f32 + 0.5) / 4.0,
                );
            }
        }
        let v = sum / 16.0 + noise * next();
        image::Luma([(v.clamp(0.0, 1.0) * 255.0).round() as u8])
    }))
}
