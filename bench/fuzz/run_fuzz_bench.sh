#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fuzz benchmark: runs every libFuzzer harness (or the ones named) for RUNS executions or
# SECONDS, whichever comes first, two at a time, and prints a markdown table per harness:
# executions, time, corpus size, edge coverage, features and crashes (crash, leak, timeout or
# out-of-memory artifacts). Needs the fuzz tree: tools/check --fuzz (or cmake -DSKETCHMO_FUZZ=ON
# with clang). Each harness starts from its saved corpus in tests/data/fuzz/NAME and writes new
# inputs to a scratch folder; crashes are kept in OUT (default: a new temporary folder) and
# named in the table, ready to be copied into tests/data/fuzz/NAME as regression inputs.
# Usage: bench/fuzz/run_fuzz_bench.sh [-b BUILD_DIR] [-n RUNS] [-t SECONDS] [-j JOBS] [-o OUT] [NAME...]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$root/build/fuzz
runs=1000000
seconds=1800
jobs=2
out=
while getopts "b:n:t:j:o:h" opt; do
  case $opt in
    b) build=$OPTARG ;;
    n) runs=$OPTARG ;;
    t) seconds=$OPTARG ;;
    j) jobs=$OPTARG ;;
    o) out=$OPTARG ;;
    *) sed -n '3,10p' "$0"; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
names=("$@")
if [ ${#names[@]} -eq 0 ]; then
  read -r -a names <<<"$(sed -n 's/^set(_harnesses \(.*\))$/\1/p' "$root/tests/fuzz/CMakeLists.txt")"
fi
[ -n "$out" ] || out=$(mktemp -d -t sketchmo-fuzz-XXXXXX)
mkdir -p "$out"
for name in "${names[@]}"; do
  [ -x "$build/tests/fuzz/fuzz_$name" ] || {
    echo "run_fuzz_bench: $build/tests/fuzz/fuzz_$name missing (tools/check --fuzz builds it)" >&2
    exit 2
  }
done
# The query harness answers from the builder's test bundle.
if [[ " ${names[*]} " == *" query_line "* ]] && [ ! -f "$build/tests/builder/test.sketchmo" ]; then
  ctest --test-dir "$build" -R '^builder_make_test_bundle$' >/dev/null
fi
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

run_one() {
  local name=$1
  local work=$out/$name
  mkdir -p "$work/corpus" "$work/artifacts"
  local start=$SECONDS
  "$build/tests/fuzz/fuzz_$name" -runs="$runs" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$work/artifacts/" "$work/corpus" "$root/tests/data/fuzz/$name" \
      >"$work/log.txt" 2>&1 || true
  echo $((SECONDS - start)) >"$work/seconds"
}
export -f run_one
export out build runs seconds root
printf '%s\n' "${names[@]}" | xargs -P "$jobs" -I{} bash -c 'run_one {}'

echo "| harness | executions | seconds | exec/s | corpus | coverage (edges) | features | crashes |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|"
total_crashes=0
for name in "${names[@]}"; do
  log=$out/$name/log.txt
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  corpus=$(find "$out/$name/corpus" "$root/tests/data/fuzz/$name" -type f | wc -l)
  crashes=$(find "$out/$name/artifacts" -type f | wc -l)
  total_crashes=$((total_crashes + crashes))
  secs=$(cat "$out/$name/seconds")
  rate=$(( ${execs:-0} / (secs > 0 ? secs : 1) ))
  echo "| $name | ${execs:-?} | $secs | $rate | $corpus | ${cov:-?} | ${ft:-?} | $crashes |"
done
echo
echo "runs limit $runs, time limit ${seconds}s per harness, $jobs at a time; logs and artifacts in $out"
[ "$total_crashes" -eq 0 ]
