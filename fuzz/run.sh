#!/usr/bin/env bash
# Runs one fuzz target for SECONDS (default 600) on one core, with the
# limits of issue 14: no input over 64 KiB, 10 s an input, 1 GiB of memory.
# The corpus starts from the generated seeds and the small fixtures
# (docs/fuzzing.md); new inputs collect in fuzz/corpus/TARGET, crashes in
# fuzz/artifacts/TARGET. Needs the nightly toolchain and cargo-fuzz.
#   fuzz/run.sh TARGET [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
target=$1
seconds=${2:-600}
corpus=fuzz/corpus/$target
mkdir -p "$corpus" fuzz/artifacts/"$target"
cargo run --release --example fuzz_seeds -- fuzz/corpus >/dev/null
small() { find "$@" -maxdepth 1 -type f -size -64k; }
case $target in
  image) small fixtures/images fixtures/bad | xargs -I{} cp {} "$corpus"/ ;;
  mesh) small fixtures/meshes | xargs -I{} cp {} "$corpus"/ ;;
  guide) cp fixtures/guide/edited-inkscape.svg "$corpus"/ ;;
  style) cp styles/*.toml "$corpus"/ ;;
  provenance) ;;
esac
if [ -d fixtures/bad/fuzz/"$target" ]; then cp fixtures/bad/fuzz/"$target"/* "$corpus"/ 2>/dev/null || true; fi
cd fuzz
exec cargo +nightly fuzz run "$target" -O -a -s none "corpus/$target" -- \
  -workers=1 -jobs=1 -rss_limit_mb=1024 -malloc_limit_mb=1024 -timeout=10 \
  -max_len=65536 -max_total_time="$seconds" -print_final_stats=1 \
  -artifact_prefix="artifacts/$target/"
