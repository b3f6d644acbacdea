//! What the user reads: one prefix for every message, one line for every
//! refusal, each naming its file; warnings for options the output format
//! does not use.

mod common;

use common::{fewlines, fixture, s};

fn stderr(r: &std::process::Output) -> String {
    String::from_utf8_lossy(&r.stderr).into_owned()
}

/// Exit 2, one line with the prefix, containing every one of `parts`.
fn refused(r: &std::process::Output, parts: &[&str]) {
    let err = stderr(r);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.starts_with("fewlines: "), "{err}");
    for p in parts {
        assert!(err.contains(p), "{p:?} in {err}");
    }
}

#[test]
fn refusals_are_one_prefixed_line_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o.svg");
    let coffee = fixture("images/coffee.png");
    let r = fewlines(&["image", s(&coffee), "-o", s(&out), "--width", "-5mm"]);
    refused(&r, &["--width", "-5mm"]);
    let r = fewlines(&["image", s(&coffee), "-o", s(&out), "--bogus"]);
    refused(&r, &["--bogus"]);
    let missing = dir.path().join("gone.obj");
    let r = fewlines(&["mesh", s(&missing), "-o", s(&out)]);
    refused(&r, &["gone.obj", "no such file"]);
    let r = fewlines(&["mesh", s(&coffee), "-o", s(&out)]);
    refused(&r, &["coffee.png", "a PNG image, not a mesh"]);
    assert!(!out.exists());
}

#[test]
fn options_the_format_does_not_use_are_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    let disk = fixture("images/disk.png");
    let out = dir.path().join("d.svg");
    let r = fewlines(&[
        "image",
        s(&disk),
        "-o",
        s(&out),
        "--cmyk",
        "--dpi",
        "300",
        "--margin",
        "5",
    ]);
    assert!(r.status.success(), "{}", stderr(&r));
    let err = stderr(&r);
    for option in ["--cmyk", "--dpi", "--margin"] {
        assert!(
            err.lines().any(|l| l.starts_with("fewlines: warning: ")
                && l.contains(option)
                && l.contains("d.svg")),
            "{option}: {err}"
        );
    }
    let pdf = dir.path().join("d.pdf");
    let r = fewlines(&[
        "image",
        s(&disk),
        "-o",
        s(&pdf),
        "--scale",
        "2",
        "--cmyk",
        "--editable-strokes",
    ]);
    assert!(r.status.success());
    let err = stderr(&r);
    assert!(err.contains("--scale applies to PNG only"), "{err}");
    assert!(
        err.contains("--editable-strokes applies to SVG only"),
        "{err}"
    );
    assert!(!err.contains("--cmyk"), "--cmyk applies to a PDF: {err}");
}
