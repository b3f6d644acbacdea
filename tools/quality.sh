#!/usr/bin/env bash
# Line quality on the BSDS500 validation photographs: runs the shared
# bsds-sweep protocol (../shared/tools/bsds-sweep: --ridge-high swept over
# 0.04…0.30, centre lines rasterised 1 px wide, standard BSDS matching) on
# the release binary, for the default linking and for `--linking paper`.
# Prints one line each: ODS OIS AP F_default. About 10–15 min each for 50
# images on 2 cores.
#
# Usage: tools/quality.sh [N_IMAGES (default 50)] [extra fewlines options]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-50}
shift $(( $# >= 1 ? 1 : 0 ))
sweep=../shared/tools/bsds-sweep
[ -x "$sweep" ] || { echo "quality.sh: $sweep not found (it lives in the shared folder beside the repository)" >&2; exit 2; }
cargo build --release --quiet
bin=target/release/fewlines
echo "commit $(git rev-parse --short HEAD)"
echo "default:         $("$sweep" "$bin" "$n" -- "$@" 2>/dev/null)"
echo "--linking paper: $("$sweep" "$bin" "$n" -- --linking paper "$@" 2>/dev/null)"
