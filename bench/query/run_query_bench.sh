#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The query-latency figures of the retrieval issue in one go: bench_query on the default bundle
# (3000 queries) and on an --every-frame bundle of the shipped corpus (1000 queries), built
# into a temporary folder. Run after tools/check or tools/kiosk.
# Usage: bench/query/run_query_bench.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build/release}
source "$root/tools/lib/common.sh"
default=$(sketchmo_default_bundle "$build")
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/tools/builder/sketchmo-build" "$root/assets/cmu" --every-frame --threads 2 -q \
  --out "$out/every-frame.sketchmo" > /dev/null
"$build/bench/query/bench_query" "$default" --queries 3000
echo
"$build/bench/query/bench_query" "$out/every-frame.sketchmo" --queries 1000
