//! What the integration tests share: the fixtures, the binary, and a few
//! readers of the SVG fewlines writes. Each test file that needs them says
//! `mod common;` (cargo does not build `tests/common/` as a test of its own).
#![allow(dead_code)] // each test file uses a part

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
