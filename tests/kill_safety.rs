//! Outputs survive a kill: `fewlines` killed with SIGKILL at several
//! moments of a large run leaves the target absent, the old file whole, or
//! the new file whole, never a partial one; `guide --in-place` leaves the
//! drawing it rewrites whole; and what a killed run can leave behind is
//! only a hidden `.NAME.fewlines-tmp-PID` file (docs/fuzzing.md, "Outputs
//! and kills").

#[path = "common/mutate.rs"]
mod mutate;
#[path = "common/random_inputs.rs"]
mod random_inputs;

use fewlines::render::TEMP_MARK;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

const BIN: &str = env!("CARGO_BIN_EXE_fewlines");

/// Moments after the start at which a run is killed, in ms, besides the
/// quarters of a whole run's length ([`kill_points`]).
const KILL_AFTER_MS: [u64; 4] = [0, 50, 150, 300];

/// When to kill a run that takes about `whole` when left alone: the fixed
/// moments and every quarter of `whole` up to just past its end, so that
/// some kills land while it decodes, computes and writes.
fn kill_points(whole: Duration) -> Vec<u64> {
    let ms = whole.as_millis() as u64;
    let mut points: Vec<u64> = KILL_AFTER_MS.to_vec();
    points.extend((1..=5).map(|k| ms * k / 4));
    points
}

/// Runs `fewlines args` to its end; returns how long it took.
fn whole_run(args: &[&str]) -> Duration {
    let start = std::time::Instant::now();
    let status = Command::new(BIN)
        .args(args)
        .env("RAYON_NUM_THREADS", "1")
        .stderr(Stdio::null())
        .status()
        .expect("run fewlines");
    assert!(status.success(), "{args:?}");
    start.elapsed()
}

/// Starts `fewlines args`, kills it after `ms`, and waits for it.
fn kill_after(args: &[&str], ms: u64) {
    let mut child = Command::new(BIN)
        .args(args)
        .env("RAYON_NUM_THREADS", "1")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start fewlines");
    std::thread::sleep(Duration::from_millis(ms));
    let _ = child.kill(); // SIGKILL on Unix; an error when it already ended
    child.wait().expect("wait for fewlines");
}

/// A complete SVG as fewlines writes it: it parses, and ends with the root.
fn complete_svg(bytes: &[u8]) -> bool {
    std::str::from_utf8(bytes)
        .is_ok_and(|t| t.trim_end().ends_with("</svg>") && roxmltree::Document::parse(t).is_ok())
}

/// Every name in `dir` other than `allowed` is a hidden temporary file
/// named as such; returns how many there are.
fn only_marked_temporaries(dir: &Path, allowed: &[&str]) -> usize {
    let mut temporaries = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        if allowed.contains(&name.as_str()) {
            continue;
        }
        assert!(
            name.starts_with('.') && name.contains(TEMP_MARK),
            "a stray file a user could take for output: {name}"
        );
        temporaries += 1;
    }
    temporaries
}

/// A picture large enough that drawing it takes about a second.
fn big_picture(dir: &Path) -> String {
    let mut rng = mutate::XorShift::new(7);
    let img = random_inputs::picture(&mut rng, 640, 480);
    let path = dir.join("big.png");
    std::fs::write(&path, random_inputs::png(&img)).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn a_killed_run_leaves_no_partial_output_and_keeps_the_old_one() {
    let dir = tempfile::tempdir().unwrap();
    let input = big_picture(dir.path());
    let fresh = dir.path().join("fresh.svg");
    let old = dir.path().join("old.svg");
    let old_bytes = b"<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n<!-- the old drawing -->\n";
    let whole = whole_run(&[
        "image",
        &input,
        "--backend",
        "cpu",
        "-o",
        fresh.to_str().unwrap(),
    ]);
    for ms in kill_points(whole) {
        // No file before: afterwards none, or a whole one.
        let _ = std::fs::remove_file(&fresh);
        kill_after(
            &[
                "image",
                &input,
                "--backend",
                "cpu",
                "-o",
                fresh.to_str().unwrap(),
            ],
            ms,
        );
        if let Ok(bytes) = std::fs::read(&fresh) {
            assert!(
                complete_svg(&bytes),
                "killed after {ms} ms: a partial new file"
            );
        }
        // A file before: afterwards the same bytes, or a whole new one.
        std::fs::write(&old, old_bytes).unwrap();
        kill_after(
            &[
                "image",
                &input,
                "--backend",
                "cpu",
                "-o",
                old.to_str().unwrap(),
            ],
            ms,
        );
        let bytes = std::fs::read(&old).expect("the old file is never removed");
        assert!(
            bytes == old_bytes || complete_svg(&bytes),
            "killed after {ms} ms: the old file is neither kept nor replaced whole"
        );
        let left = only_marked_temporaries(dir.path(), &["big.png", "fresh.svg", "old.svg"]);
        eprintln!("killed after {ms} ms: {left} temporary files so far");
    }
    // A run that ends leaves its output and no temporary file.
    let _ = std::fs::remove_file(&fresh);
    let status = Command::new(BIN)
        .args([
            "image",
            &input,
            "--backend",
            "cpu",
            "-o",
            fresh.to_str().unwrap(),
        ])
        .status()
        .unwrap();
    assert!(status.success());
    assert!(complete_svg(&std::fs::read(&fresh).unwrap()));
    for e in std::fs::read_dir(dir.path()).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        if name.contains(TEMP_MARK) {
            std::fs::remove_file(dir.path().join(&name)).unwrap(); // a killed run's
        }
    }
    let status = Command::new(BIN)
        .args([
            "image",
            &input,
            "--backend",
            "cpu",
            "-o",
            old.to_str().unwrap(),
        ])
        .status()
        .unwrap();
    assert!(status.success());
    assert_eq!(
        only_marked_temporaries(dir.path(), &["big.png", "fresh.svg", "old.svg"]),
        0
    );
}

#[test]
fn a_killed_in_place_guide_keeps_the_drawing_whole() {
    let dir = tempfile::tempdir().unwrap();
    let input = big_picture(dir.path());
    let drawing = dir.path().join("d.svg");
    whole_run(&[
        "image",
        &input,
        "--backend",
        "cpu",
        "-o",
        drawing.to_str().unwrap(),
    ]);
    let before = std::fs::read(&drawing).unwrap();
    let bak = dir.path().join("d.svg.bak");
    let guide = [
        "guide",
        drawing.to_str().unwrap(),
        "--in-place",
        "--backend",
        "cpu",
    ];
    let whole = whole_run(&guide);
    for ms in kill_points(whole) {
        kill_after(&guide, ms);
        let now = std::fs::read(&drawing).expect("the drawing is never removed");
        assert!(
            complete_svg(&now),
            "killed after {ms} ms: the drawing is partial"
        );
        if let Ok(b) = std::fs::read(&bak) {
            assert!(complete_svg(&b), "killed after {ms} ms: a partial backup");
        }
        only_marked_temporaries(dir.path(), &["big.png", "d.svg", "d.svg.bak"]);
    }
    // The drawing is still one fewlines can re-run.
    let now = std::fs::read(&drawing).unwrap();
    assert!(now == before || complete_svg(&now));
}
