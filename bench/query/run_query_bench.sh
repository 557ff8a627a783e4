#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The query-latency figures in one go: bench_query on the default bundle (3000 queries), on an
# --every-frame bundle of the shipped corpus (1000 queries), and, when a full corpus is there
# (CORPUS, default ../shared/cmu beside the repository), on an --every-frame --playback-fps 60
# bundle of it (the issue-13 scale: about a million points; 500 single-posture queries, no
# sequences). Bundles are built into a temporary folder. Run after tools/check or tools/kiosk.
# Usage: bench/query/run_query_bench.sh [BUILD_DIR] [CORPUS]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build/release}
corpus=${2:-$root/../shared/cmu}
source "$root/tools/lib/common.sh"
default=$(sketchmo_default_bundle "$build")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/tools/builder/sketchmo-build" "$root/assets/cmu" --every-frame --threads 2 -q \
  --out "$out/every-frame.sketchmo" > /dev/null
"$build/bench/query/bench_query" "$default" --queries 3000
echo
"$build/bench/query/bench_query" "$out/every-frame.sketchmo" --queries 1000
if [ -d "$corpus" ]; then
  echo
  start=$(date +%s.%N)
  "$build/tools/builder/sketchmo-build" "$corpus" --every-frame --playback-fps 60 --threads 2 -q \
    --out "$out/full.sketchmo" > /dev/null
  echo "built $corpus every frame at 60 fps in $(echo "$(date +%s.%N) - $start" | bc) s"
  "$build/bench/query/bench_query" "$out/full.sketchmo" --queries 500 --sequences 0 --partial 0
fi
