#!/usr/bin/env bash
# Whole-process timings and peak memory for BENCHMARKS.md.
# Needs hyperfine and GNU time (apt-get install hyperfine time), Pillow for
# the resized inputs, and ../shared/data (the shared photographs and meshes).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/fewlines
data=../shared/data
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
python3 - "$data/images/astronaut.png" "$tmp" <<'PY'
import sys
from PIL import Image
src, out = sys.argv[1], sys.argv[2]
im = Image.open(src).convert("RGB")
for side in (512, 2048):
    im.resize((side, side), Image.BICUBIC).save(f"{out}/astronaut-{side}.png")
PY
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
for side in 512 2048; do
  hyperfine -N -w 2 -r 15 --export-json "$tmp/h$side.json" \
    "$bin image $tmp/astronaut-$side.png -o $tmp/out-$side.svg" >/dev/null
  median=$(python3 -c "import json,sys; print(round(json.load(open('$tmp/h$side.json'))['results'][0]['median']*1000,1))")
  peak=$(/usr/bin/time -v "$bin" image "$tmp/astronaut-$side.png" -o "$tmp/out-$side.svg" 2>&1 | awk '/Maximum resident/ {print $6}')
  echo "image $side x $side: median ${median} ms, peak ${peak} KB"
done
for mesh in stanford-bunny.obj; do
  hyperfine -N -w 2 -r 15 --export-json "$tmp/m.json" \
    "$bin mesh $data/meshes/$mesh -o $tmp/mesh.svg" >/dev/null
  median=$(python3 -c "import json; print(round(json.load(open('$tmp/m.json'))['results'][0]['median']*1000,1))")
  peak=$(/usr/bin/time -v "$bin" mesh "$data/meshes/$mesh" -o "$tmp/mesh.svg" 2>&1 | awk '/Maximum resident/ {print $6}')
  echo "mesh $mesh: median ${median} ms, peak ${peak} KB"
done
