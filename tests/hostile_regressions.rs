//! Hostile inputs kept for good: every file under `fixtures/bad/fuzz/TARGET/`
//! (the cases fuzzing found, and our own malformed, oversized and
//! entity-attack files) runs through the fuzz body of TARGET, which panics
//! where a contract breaks (docs/fuzzing.md). The limits of
//! `fewlines mesh` and `fewlines guide` refuse with one line, exit code 2
//! and no output.

use fewlines::fuzzing;
use std::path::{Path, PathBuf};
use std::process::Command;

fn files(target: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures/bad/fuzz")
        .join(target);
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.map(|e| e.unwrap().path()).collect())
        .unwrap_or_default();
    v.sort();
    v
}

fn each(target: &str, body: fn(&[u8])) -> usize {
    let all = files(target);
    for f in &all {
        let bytes = std::fs::read(f).unwrap();
        if std::panic::catch_unwind(|| body(&bytes)).is_err() {
            panic!("{} broke a contract again", f.display());
        }
    }
    all.len()
}

#[test]
fn every_kept_hostile_input_is_refused_or_drawn_cleanly() {
    let bad = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/bad");
    for e in std::fs::read_dir(&bad).unwrap() {
        let p = e.unwrap().path();
        if p.is_file() {
            fuzzing::image(&std::fs::read(&p).unwrap());
        }
    }
    let n = each("image", fuzzing::image)
        + each("mesh", fuzzing::mesh)
        + each("guide", fuzzing::guide)
        + each("style", fuzzing::style)
        + each("provenance", fuzzing::provenance);
    assert!(n >= 8, "the hostile corpus is there ({n} files)");
}

/// Runs fewlines; returns (exit code, stderr).
fn fewlines(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_fewlines"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A refusal: exit code 2, one line naming `file` and holding `cause`.
fn assert_refused((code, err): (i32, String), file: &str, cause: &str) {
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains(file) && err.contains(cause), "{err}");
}

#[test]
fn mesh_limits_refuse_with_one_line_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let cube = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/meshes/cube-blender.obj");
    let cube = cube.to_str().unwrap();
    let out = dir.path().join("cube.svg");
    let o = out.to_str().unwrap();
    let r = fewlines(&["mesh", cube, "-o", o, "--max-triangles", "11"]);
    assert_refused(
        r,
        "cube-blender.obj",
        "over the limit of 11 triangles by line",
    );
    let r = fewlines(&["mesh", cube, "-o", o, "--max-line-bytes", "20"]);
    assert_refused(r, "cube-blender.obj", "bytes long, over the limit of 20");
    // Binary STL goes through the same check after reading.
    let mut stl = vec![0u8; 80];
    stl.extend(2u32.to_le_bytes());
    for t in [
        [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
    ] {
        stl.extend([0u8; 12]);
        stl.extend(t.iter().flat_map(|c| c.to_le_bytes()));
        stl.extend([0u8; 2]);
    }
    let stl_path = dir.path().join("two.stl");
    std::fs::write(&stl_path, stl).unwrap();
    let r = fewlines(&[
        "mesh",
        stl_path.to_str().unwrap(),
        "-o",
        o,
        "--max-triangles",
        "1",
    ]);
    assert_refused(r, "two.stl", "2 triangles, over the limit of 1");
    assert!(!out.exists());
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(
        names,
        vec![std::ffi::OsString::from("two.stl")],
        "nothing written"
    );
    // Within the limits the same file draws.
    let (code, err) = fewlines(&["mesh", cube, "-o", o, "--max-triangles", "12"]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn guide_limits_refuse_with_one_line_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/guide/edited-inkscape.svg");
    let input = dir.path().join("edited.svg");
    std::fs::copy(&fixture, &input).unwrap();
    let before = std::fs::read(&input).unwrap();
    let i = input.to_str().unwrap();
    let out = dir.path().join("new.svg");
    let o = out.to_str().unwrap();
    let r = fewlines(&["guide", i, "-o", o, "--max-svg-bytes", "1000"]);
    assert_refused(
        r,
        "edited.svg",
        "over the limit of 1000 (see --max-svg-bytes)",
    );
    let r = fewlines(&["guide", i, "-o", o, "--max-svg-nodes", "50"]);
    assert_refused(r, "edited.svg", "more than 50 XML nodes");
    let r = fewlines(&["guide", i, "--in-place", "--max-svg-nodes", "50"]);
    assert_refused(r, "edited.svg", "--max-svg-nodes");
    assert!(!out.exists());
    assert_eq!(
        std::fs::read(&input).unwrap(),
        before,
        "the input is untouched"
    );
    assert!(
        !dir.path().join("edited.svg.bak").exists(),
        "no backup written"
    );
}
