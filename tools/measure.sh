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
# A guided re-run at 512²: the astronaut's drawing with five guide curves
# written into its guidance layer (as a user would draw them in Inkscape).
"$bin" image "$tmp/astronaut-512.png" -o "$tmp/plain-512.svg"
python3 - "$tmp/plain-512.svg" "$tmp/guided-512.svg" <<'PY'
import sys
svg = open(sys.argv[1]).read()
guides = [
    "M 60 400 C 150 330 250 330 330 420",
    "M 100 100 L 200 140",
    "M 300 60 Q 360 120 420 60",
    "M 256 200 L 262 480",
    "M 380 300 A 40 40 0 1 1 379 300",
]
paths = "".join(f'<path id="g{i}" d="{d}" fill="none" stroke="red"/>' for i, d in enumerate(guides))
empty = '<g id="layer-guidance" inkscape:groupmode="layer" inkscape:label="guidance"/>'
assert empty in svg
full = '<g id="layer-guidance" inkscape:groupmode="layer" inkscape:label="guidance">' + paths + '</g>'
open(sys.argv[2], "w").write(svg.replace(empty, full))
PY
hyperfine -N -w 2 -r 15 --export-json "$tmp/g.json" \
  "$bin guide $tmp/guided-512.svg -o $tmp/reguided-512.svg" >/dev/null
median=$(python3 -c "import json; print(round(json.load(open('$tmp/g.json'))['results'][0]['median']*1000,1))")
echo "guide 512 x 512, five guides: median ${median} ms"
for mesh in stanford-bunny.obj; do
  hyperfine -N -w 2 -r 15 --export-json "$tmp/m.json" \
    "$bin mesh $data/meshes/$mesh -o $tmp/mesh.svg" >/dev/null
  median=$(python3 -c "import json; print(round(json.load(open('$tmp/m.json'))['results'][0]['median']*1000,1))")
  peak=$(/usr/bin/time -v "$bin" mesh "$data/meshes/$mesh" -o "$tmp/mesh.svg" 2>&1 | awk '/Maximum resident/ {print $6}')
  echo "mesh $mesh: median ${median} ms, peak ${peak} KB"
done
