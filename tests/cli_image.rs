//! `fewlines image` as a user runs it: outputs, layers, determinism, batches
//! and every kind of bad input.

mod common;

use common::{fewlines, fixture, layer_labels, s};
use std::path::{Path, PathBuf};

#[test]
fn draws_a_disk_into_a_layered_svg_that_usvg_reads() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("disk.svg");
    let r = fewlines(&["image", s(&fixture("images/disk.png")), "-o", s(&out)]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let svg = std::fs::read_to_string(&out).unwrap();
    assert_eq!(
        layer_labels(&svg),
        ["source", "lines", "centerlines", "guidance"]
    );
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let root = doc.root_element();
    assert_eq!(root.attribute("viewBox"), Some("0 0 96 96"));
    let lines: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("path") && n.attribute("data-feature-scale").is_some())
        .collect();
    assert_eq!(lines.len(), 1);
    for attr in ["id", "d", "fill", "fill-opacity", "data-blurriness"] {
        assert!(lines[0].attribute(attr).is_some(), "missing {attr}");
    }
    let image = doc.descendants().find(|n| n.has_tag_name("image")).unwrap();
    let href = image
        .attribute(("http://www.w3.org/1999/xlink", "href"))
        .unwrap();
    assert!(href.starts_with("data:image/png;base64,"));
    let meta = doc
        .descendants()
        .find(|n| n.has_tag_name("metadata"))
        .unwrap();
    let provenance: serde_json::Value = serde_json::from_str(meta.text().unwrap()).unwrap();
    assert_eq!(provenance["parameters"]["small-kernel"], 3.0);
    assert!(provenance["source"].as_str().unwrap().ends_with("disk.png"));
    usvg::Tree::from_str(&svg, &usvg::Options::default()).expect("usvg parses it");
}

#[test]
fn identical_runs_give_identical_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.svg"), dir.path().join("b.svg"));
    for out in [&a, &b] {
        let r = fewlines(&["image", s(&fixture("images/camera.png")), "-o", s(out)]);
        assert!(r.status.success());
    }
    let (a, b) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap());
    assert!(a.len() > 10_000);
    assert!(a == b, "two runs differ");
}

#[test]
fn png_output_is_a_rendering_of_the_drawing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("disk.png");
    let r = fewlines(&["image", s(&fixture("images/disk.png")), "-o", s(&out)]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let img = image::open(&out).unwrap().to_luma8();
    assert_eq!(img.dimensions(), (96, 96));
    // Dark on the circle of radius 30 around (48, 48), white at the centre.
    assert!(img.get_pixel(48, 48).0[0] > 250);
    let on_circle = img.get_pixel(18, 48).0[0].min(img.get_pixel(17, 48).0[0]);
    assert!(on_circle < 128, "{on_circle}");
}

#[test]
fn every_input_encoding_gives_the_disk() {
    let dir = tempfile::tempdir().unwrap();
    for name in [
        "disk-16bit.png",
        "disk-alpha.png",
        "disk-palette.png",
        "disk-cmyk.jpg",
        "disk.jpg",
        "disk.webp",
        "disk.tiff",
        "disk.gif",
    ] {
        let out = dir.path().join(format!("{name}.svg"));
        let r = fewlines(&[
            "image",
            s(&fixture(&format!("images/{name}"))),
            "-o",
            s(&out),
        ]);
        assert!(
            r.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&r.stderr)
        );
        let svg = std::fs::read_to_string(&out).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        // The longest stroke's centre line runs round the circle.
        let longest = doc
            .descendants()
            .filter(|n| n.attribute("id").is_some_and(|id| id.ends_with("-c")))
            .max_by_key(|n| n.attribute("d").unwrap().len())
            .unwrap_or_else(|| panic!("{name}: no strokes"));
        let path = kurbo::BezPath::from_svg(longest.attribute("d").unwrap()).unwrap();
        let b = kurbo::Shape::bounding_box(&path);
        assert!(
            (b.width() - 60.0).abs() < 6.0 && (b.height() - 60.0).abs() < 6.0,
            "{name}: {b:?}"
        );
    }
}

#[test]
fn flat_and_single_pixel_images_give_valid_svgs_without_strokes() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["flat.png", "one-pixel.png"] {
        let out = dir.path().join(format!("{name}.svg"));
        let r = fewlines(&[
            "image",
            s(&fixture(&format!("images/{name}"))),
            "-o",
            s(&out),
        ]);
        assert!(r.status.success(), "{name}");
        let svg = std::fs::read_to_string(&out).unwrap();
        assert_eq!(
            layer_labels(&svg),
            ["source", "lines", "centerlines", "guidance"]
        );
        assert!(!svg.contains("data-feature-scale"));
    }
}

/// Runs a command expected to fail on bad input: exit code 2, one line on
/// stderr naming `names`, no panic, and no output file.
fn assert_bad_input(args: &[&str], out: &Path, names: &str, cause: &str) {
    let r = fewlines(args);
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(err.contains(names), "names {names}: {err}");
    assert!(err.to_lowercase().contains(cause), "says {cause}: {err}");
    assert!(!err.contains("panicked"));
    assert!(!out.exists(), "{} was written", out.display());
    let leftovers: Vec<_> = std::fs::read_dir(out.parent().unwrap()).unwrap().collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn bad_inputs_end_with_one_line_exit_code_2_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.svg");
    let o = s(&out);
    let cases: [(PathBuf, &str, &str); 6] = [
        (fixture("bad/empty.png"), "empty.png", "empty"),
        (
            fixture("bad/not-an-image.png"),
            "not-an-image.png",
            "not an image",
        ),
        (fixture("bad/truncated.png"), "truncated.png", "decode"),
        (
            fixture("bad/huge-header.png"),
            "huge-header.png",
            "over the limit",
        ),
        (fixture("bad/missing.png"), "missing.png", "no such file"),
        (fixture("bad"), "bad", "directory"),
    ];
    for (input, names, cause) in &cases {
        assert_bad_input(&["image", s(input), "-o", o], &out, names, cause);
    }
    assert_bad_input(
        &[
            "image",
            s(&fixture("images/camera.png")),
            "-o",
            o,
            "--max-pixels",
            "1000",
        ],
        &out,
        "camera.png",
        "over the limit",
    );
}

#[test]
fn unsupported_formats_and_usage_errors_exit_with_2() {
    let dir = tempfile::tempdir().unwrap();
    // A BMP header: recognised, but not a format fewlines reads.
    let bmp = dir.path().join("in.bmp");
    let mut bytes = b"BM".to_vec();
    bytes.resize(64, 0);
    std::fs::write(&bmp, bytes).unwrap();
    let out_dir = tempfile::tempdir().unwrap();
    let out = out_dir.path().join("x.svg");
    assert_bad_input(&["image", s(&bmp), "-o", s(&out)], &out, "in.bmp", "");
    let r = fewlines(&[
        "image",
        s(&fixture("images/disk.png")),
        "-o",
        s(&out),
        "--detail",
        "0.8,0.2",
    ]);
    assert_eq!(r.status.code(), Some(2));
    let r = fewlines(&[
        "image",
        s(&fixture("images/disk.png")),
        "-o",
        s(&out_dir.path().join("x.bmp")),
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("unsupported output format"));
    let r = fewlines(&["image"]);
    assert_eq!(r.status.code(), Some(2));
}

#[test]
fn an_output_equal_to_an_input_is_refused_and_the_input_kept() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("photo.png");
    std::fs::copy(fixture("images/disk.png"), &input).unwrap();
    let before = std::fs::read(&input).unwrap();
    // Same file through another spelling of its path.
    let other = dir.path().join(".").join("photo.png");
    let r = fewlines(&["image", s(&input), "-o", s(&other)]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("same file as an input"));
    assert_eq!(std::fs::read(&input).unwrap(), before);
}

#[test]
fn several_inputs_run_as_a_batch_into_a_directory() {
    let dir = tempfile::tempdir().unwrap();
    let out = format!("{}/drawings/", dir.path().display());
    let r = fewlines(&[
        "image",
        s(&fixture("images/disk.png")),
        s(&fixture("images/text.png")),
        "-o",
        &out,
        "--debug-dir",
        s(&dir.path().join("debug")),
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let err = String::from_utf8_lossy(&r.stderr);
    let last = err.trim().lines().last().unwrap_or("");
    assert!(
        last.starts_with("fewlines: 2 drawn, 0 failed, ") && last.ends_with(" s"),
        "one summary line: {err}"
    );
    for name in ["disk.svg", "text.svg"] {
        let svg = std::fs::read_to_string(dir.path().join("drawings").join(name)).unwrap();
        assert!(svg.contains("inkscape:label=\"lines\""));
    }
    for field in [
        "gradient",
        "error-small",
        "error-large",
        "likelihood",
        "blurriness",
        "feature-scale",
        "ridges",
        "clusters",
    ] {
        let png = dir.path().join("debug/disk").join(format!("{field}.png"));
        let img = image::open(&png).unwrap_or_else(|e| panic!("{}: {e}", png.display()));
        assert_eq!(img.width(), 96);
    }
    // One bad input in a batch: the others are still drawn, the exit code is 2.
    let out2 = format!("{}/second/", dir.path().display());
    let r = fewlines(&[
        "image",
        s(&fixture("images/disk.png")),
        s(&fixture("bad/empty.png")),
        "-o",
        &out2,
    ]);
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    let lines: Vec<&str> = err.trim().lines().collect();
    assert_eq!(lines.len(), 2, "{err}");
    assert!(lines[0].contains("empty.png"), "{err}");
    assert!(
        lines[1].starts_with("fewlines: 1 drawn, 1 failed, "),
        "{err}"
    );
    assert!(dir.path().join("second/disk.svg").exists());
    assert!(!dir.path().join("second/empty.svg").exists());
}
