//! The fuzz bodies of `fewlines::fuzzing` on stable, as bounded randomized
//! tests: each target runs on its seeds (generated, and the fixtures) and
//! then on a fixed number of seeded mutations of them (docs/fuzzing.md).
//! A body panics where a contract breaks (a non-bad-input error, an error
//! over two lines, a non-finite coordinate, an SVG that does not parse);
//! the input that broke it is written under the test target directory.
//! `FEWLINES_FUZZ_SCALE=N` runs N times the iterations.

#[path = "common/mutate.rs"]
mod mutate;
#[path = "common/mesh_writers.rs"]
mod writers;

use fewlines::fuzzing::{self, seeds, MAX_INPUT};
use mutate::{mutate, XorShift};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

/// The files of `fixtures/DIR` no larger than `max` bytes.
fn fixtures(dir: &str, max: u64) -> Vec<Vec<u8>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(dir);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && p.metadata().unwrap().len() <= max)
        .collect();
    files.sort();
    files.iter().map(|p| std::fs::read(p).unwrap()).collect()
}

/// Runs `body` on every seed, then on `iterations` mutations of them,
/// from the generator seeded with `seed`.
fn run(name: &str, body: fn(&[u8]), corpus: Vec<Vec<u8>>, words: &[&str], iterations: u64) {
    assert!(!corpus.is_empty(), "{name}: no seeds");
    let scale: u64 = std::env::var("FEWLINES_FUZZ_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let mut rng = XorShift::new(name.bytes().fold(0, |h, b| h * 31 + u64::from(b)));
    let attempt = |i: u64, input: &[u8]| {
        if catch_unwind(AssertUnwindSafe(|| body(input))).is_err() {
            let dir = Path::new(env!("CARGO_TARGET_TMPDIR"));
            let file = dir.join(format!("hostile-{name}-{i}"));
            std::fs::write(&file, input).unwrap();
            panic!(
                "{name}: case {i} broke a contract; input in {}",
                file.display()
            );
        }
    };
    for (i, seed) in corpus.iter().enumerate() {
        attempt(i as u64, seed);
    }
    for i in 0..iterations * scale {
        let base = &corpus[rng.below(corpus.len())];
        let input = mutate(&mut rng, base, &corpus, words, MAX_INPUT);
        attempt(corpus.len() as u64 + i, &input);
    }
}

#[test]
fn image_decode_and_pipeline_survive_mutated_images() {
    let mut corpus = seeds::images();
    corpus.extend(fixtures("images", 8192));
    corpus.extend(fixtures("bad", 8192));
    run(
        "image",
        fuzzing::image,
        corpus,
        &["IHDR", "IDAT", "IEND", "\u{ff}\u{d8}"],
        20_000,
    );
}

#[test]
fn mesh_load_and_pipeline_survive_mutated_meshes() {
    let mut corpus = seeds::meshes();
    corpus.extend(fixtures("meshes", 40_000));
    let cube = writers::cube(1.0);
    corpus.push(writers::glb(&[("cube", &cube)]));
    let (_, bin) = writers::gltf_parts(&[("cube", &cube)], None);
    let uri = format!(
        "data:application/octet-stream;base64,{}",
        base64::Engine::encode(&base64::engine::general_purpose::STANDARD, bin)
    );
    let (json, _) = writers::gltf_parts(&[("cube", &cube)], Some(&uri));
    corpus.push(json.into_bytes());
    let words = [
        "\nf ",
        "\nv ",
        "\no x\n",
        "facet",
        "endsolid",
        "element face ",
        "\"indices\":",
    ];
    run("mesh", fuzzing::mesh, corpus, &words, 10_000);
}

#[test]
fn guide_read_and_splice_survive_mutated_documents() {
    let mut corpus = seeds::guides();
    corpus.extend(
        fixtures("guide", 20_000)
            .into_iter()
            .filter(|f| f.starts_with(b"<")),
    );
    let words = [
        "<g>",
        "</g>",
        "<!DOCTYPE svg [<!ENTITY x \"y\">]>",
        "<!-- -->",
        "<![CDATA[",
        " id=\"layer-lines\"",
        " id=\"fewlines-provenance\"",
        " inkscape:label=\"guidance\" inkscape:groupmode=\"layer\"",
        "/>",
        "&amp;",
    ];
    run("guide", fuzzing::guide, corpus, &words, 5_000);
}

#[test]
fn style_parse_and_writers_survive_mutated_styles() {
    let words = [
        "[width]\n",
        "[opacity]\n",
        "[texture]\n",
        "= 1e308\n",
        "dash = [",
        "passes = ",
    ];
    run("style", fuzzing::style, seeds::styles(), &words, 8_000);
}

#[test]
fn provenance_reader_survives_mutated_records() {
    let words = [
        "{",
        "}",
        "[",
        "]",
        "\"parameters\":",
        "null",
        "\"output\":",
        "\\u0000",
    ];
    run(
        "provenance",
        fuzzing::provenance,
        seeds::provenances(),
        &words,
        30_000,
    );
}
