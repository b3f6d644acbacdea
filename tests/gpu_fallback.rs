//! `--backend` as a user meets it: with no Vulkan driver (`VK_ICD_FILENAMES`
//! pointing at nothing) `auto` falls back to the CPU with a warning and
//! `gpu` ends with one line and exit code 2; with an adapter `gpu` runs on
//! it and says so in the provenance.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn fixture(name: &str) -> PathBuf {
    common::fixture(&format!("images/{name}"))
}

/// Runs fewlines; `no_driver` hides every Vulkan driver from the loader.
fn fewlines(args: &[&str], no_driver: bool) -> Output {
    let mut c = Command::new(common::BIN);
    c.arg("image").args(args);
    if no_driver {
        // Older loaders read the first, newer ones the second.
        c.env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
            .env("VK_DRIVER_FILES", "/nonexistent/icd.json");
    }
    c.output().expect("run fewlines")
}

/// Draws `disk.png` into a fresh directory with `--backend backend`: the
/// run, the output path and the directory (kept alive by the caller).
fn draw_disk(backend: &str, no_driver: bool) -> (Output, PathBuf, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("disk.svg");
    let input = fixture("disk.png");
    let r = fewlines(
        &[
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--backend",
            backend,
        ],
        no_driver,
    );
    (r, out, dir)
}

fn backend_in(svg: &Path) -> String {
    let text = std::fs::read_to_string(svg).unwrap();
    let key = "backend&quot;:&quot;";
    let at = text.find(key).expect("provenance names the backend") + key.len();
    text[at..].split('&').next().unwrap().to_string()
}

#[test]
fn auto_without_a_driver_falls_back_to_the_cpu_with_a_warning() {
    let (r, out, _dir) = draw_disk("auto", true);
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success(), "{err}");
    if cfg!(feature = "gpu") {
        assert!(
            err.contains("warning") && err.contains("using the CPU"),
            "{err}"
        );
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(backend_in(&out), "cpu");
}

#[test]
fn gpu_without_a_driver_ends_with_one_line_and_exit_code_2() {
    let (r, out, _dir) = draw_disk("gpu", true);
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    assert!(err.starts_with("fewlines: GPU backend: "), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.exists());
}

#[test]
fn cpu_is_the_cpu_and_an_unknown_backend_is_refused() {
    let (r, out, _dir) = draw_disk("cpu", true);
    assert!(r.status.success());
    assert!(
        r.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    assert_eq!(backend_in(&out), "cpu");
    let (bad, _, _bad_dir) = draw_disk("cuda", false);
    assert_eq!(bad.status.code(), Some(2));
}

#[cfg(feature = "gpu")]
#[test]
fn gpu_with_an_adapter_runs_there_quietly_and_records_it() {
    use fewlines::gpu::{AdapterPolicy, Gpu};
    if let Err(e) = Gpu::shared(AdapterPolicy::Any) {
        if std::env::var("FEWLINES_REQUIRE_GPU").as_deref() == Ok("1") {
            panic!("FEWLINES_REQUIRE_GPU=1 but no GPU adapter works: {e}");
        }
        eprintln!("skipping: {e} (set FEWLINES_REQUIRE_GPU=1 to fail instead)");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let input = fixture("camera.png");
    let gpu = dir.path().join("gpu.svg");
    let r = fewlines(
        &[
            input.to_str().unwrap(),
            "-o",
            gpu.to_str().unwrap(),
            "--backend",
            "gpu",
        ],
        false,
    );
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(
        r.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    assert_eq!(backend_in(&gpu), "gpu");
    // `auto` never picks a software adapter; a hardware one it may.
    let auto = dir.path().join("auto.svg");
    let r = fewlines(
        &[input.to_str().unwrap(), "-o", auto.to_str().unwrap()],
        false,
    );
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let hardware = fewlines::gpu::adapters()
        .iter()
        .any(|a| !fewlines::gpu::is_software(a));
    if !hardware {
        assert_eq!(backend_in(&auto), "cpu");
        assert!(
            r.stderr.is_empty(),
            "{}",
            String::from_utf8_lossy(&r.stderr)
        );
    }
}

#[cfg(not(feature = "gpu"))]
#[test]
fn gpu_in_a_build_without_the_feature_ends_with_exit_code_2() {
    let (r, _out, _dir) = draw_disk("gpu", false);
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(err.contains("without the gpu feature"), "{err}");
}
