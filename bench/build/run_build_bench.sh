#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Benchmark of the default bundle build: sketchmo-build on the shipped corpus with 2 threads,
# RUNS times (default 5); prints each run's summary line and the median wall time.
# Usage: bench/build/run_build_bench.sh [BUILD_DIR] [RUNS]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build/release}
runs=${2:-5}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for i in $(seq "$runs"); do
  "$build/tools/builder/sketchmo-build" "$root/assets/cmu" --threads 2 -q --out "$out/b.sketchmo" |
    grep -E "^  (time|motions)" | tr '\n' ' '
  echo
done | tee "$out/runs.txt"
echo "median wall: $(grep -o 'time [0-9.]*' "$out/runs.txt" | cut -d' ' -f2 | sort -n |
                     awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}') s over $runs runs"
