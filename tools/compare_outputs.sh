#!/usr/bin/env bash
# Draws every fixture in fixtures/images and fixtures/meshes with two
# fewlines binaries and compares the outputs byte for byte, with the SVG
# provenance (<metadata id="fewlines-provenance">…</metadata>) left out.
# SVG for every fixture; PDF and PNG, and a styled page, for a few. Exit
# codes and stderr are compared too.
#
#   tools/compare_outputs.sh BEFORE_BIN AFTER_BIN [WORK_DIR]
#
# BEFORE_BIN's outputs are kept in WORK_DIR/before and reused while the
# binary is unchanged (its checksum is stored beside them).
set -euo pipefail
before=${1:?usage: compare_outputs.sh BEFORE_BIN AFTER_BIN [WORK_DIR]}
after=${2:?usage: compare_outputs.sh BEFORE_BIN AFTER_BIN [WORK_DIR]}
work=${3:-/tmp/fewlines-compare}
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

draw_all() { # BIN OUT_DIR
    local bin=$1 out=$2
    rm -rf "$out" && mkdir -p "$out"
    for f in fixtures/images/*; do
        local n; n=$(basename "$f")
        "$bin" image "$f" -o "$out/$n.svg" >"$out/$n.svg.log" 2>&1 || echo "exit $?" >>"$out/$n.svg.log"
    done
    for f in fixtures/meshes/*.obj; do
        local n; n=$(basename "$f")
        "$bin" mesh "$f" -o "$out/$n.svg" >"$out/$n.svg.log" 2>&1 || echo "exit $?" >>"$out/$n.svg.log"
    done
    for n in coffee.png text.png; do
        "$bin" image "fixtures/images/$n" -o "$out/$n.pdf" >/dev/null 2>&1
        "$bin" image "fixtures/images/$n" -o "$out/$n.png" >/dev/null 2>&1
        "$bin" image "fixtures/images/$n" -o "$out/$n.sumi-a5.svg" --style sumi --page A5 >/dev/null 2>&1
    done
    "$bin" mesh fixtures/meshes/bunny-npm.obj -o "$out/bunny.pdf" --cmyk >/dev/null 2>&1
    "$bin" mesh fixtures/meshes/bunny-npm.obj -o "$out/bunny.png" --size 400x400 >/dev/null 2>&1
    "$bin" mesh fixtures/meshes/fat-torus.obj -o "$out/torus-hidden.svg" --hidden --style technical >/dev/null 2>&1
    "$bin" mesh fixtures/meshes/fat-torus.obj -o "$out/torus-hidden.pdf" --hidden >/dev/null 2>&1
    # Guidance: image --guide writes the guides into the guidance layer, and
    # guide re-runs the fixture Inkscape saved.
    "$bin" image fixtures/guide/source.png --guide fixtures/guide/edited-inkscape.svg \
        -o "$out/guided.svg" >"$out/guided.svg.log" 2>&1 || echo "exit $?" >>"$out/guided.svg.log"
    "$bin" guide fixtures/guide/edited-inkscape.svg -o "$out/rerun.svg" \
        >"$out/rerun.svg.log" 2>&1 || echo "exit $?" >>"$out/rerun.svg.log"
    for f in "$out"/*.svg; do
        python3 - "$f" <<'PY'
import re, sys
p = sys.argv[1]
t = open(p, encoding="utf-8").read()
t = re.sub(r'<metadata id="fewlines-provenance">.*?</metadata>', "<metadata/>", t, flags=re.S)
open(p + ".stripped", "w", encoding="utf-8").write(t)
PY
    done
}

sum=$(cat "$before" "$0" | sha256sum | cut -d' ' -f1)
if [[ ! -f "$work/before/.sum" || $(cat "$work/before/.sum") != "$sum" ]]; then
    draw_all "$before" "$work/before"
    echo "$sum" >"$work/before/.sum"
fi
draw_all "$after" "$work/after"

status=0
count=0
for f in "$work/before"/*; do
    n=$(basename "$f")
    case "$n" in *.svg) continue ;; esac # compared through .stripped
    count=$((count + 1))
    if ! cmp -s "$f" "$work/after/$n"; then
        echo "DIFFERS: $n"
        status=1
    fi
done
echo "$count files compared (SVGs without their provenance): $([[ $status == 0 ]] && echo all identical || echo some differ)"
exit $status
