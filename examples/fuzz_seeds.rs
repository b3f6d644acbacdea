//! Writes the generated seed inputs of every fuzz target as corpus files:
//! `cargo run --release --example fuzz_seeds -- fuzz/corpus` makes
//! `fuzz/corpus/TARGET/seed-N` (docs/fuzzing.md).

use std::path::PathBuf;

fn main() -> std::io::Result<()> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or("fuzz/corpus".into()));
    for target in ["image", "mesh", "guide", "style", "provenance"] {
        let sub = dir.join(target);
        std::fs::create_dir_all(&sub)?;
        for (i, seed) in fewlines::fuzzing::seeds::of(target).iter().enumerate() {
            std::fs::write(sub.join(format!("seed-{i}")), seed)?;
        }
    }
    Ok(())
}
