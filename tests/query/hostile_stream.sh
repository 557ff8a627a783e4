#!/bin/sh
# SPDX-License-Identifier: MIT
# Feeds sketchmo-query the hostile lines of issue 16, then one good query, and prints the
# answers. Usage: hostile_stream.sh TOOL BUNDLE GOOD_QUERIES_FILE WORK_DIR
set -eu
tool=$1 bundle=$2 good=$3 dir=$4
mkdir -p "$dir"
in="$dir/hostile.jsonl"
{
  printf '{"id": 1, "sketches": [{"joints": {"Head": [1e400, 2]}}]}\n'
  printf '{"id": "caf\351", "sketches": []}\n'
  printf '{"id": '
  head -c 70000 /dev/zero | tr '\0' '['
  head -c 70000 /dev/zero | tr '\0' ']'
  printf ', "sketches": []}\n'
  printf 'not json\n'
  head -n 1 "$good"
} >"$in"
"$tool" --bundle "$bundle" --in "$in" >"$dir/answers.jsonl"
echo "exit $?"
# Every answer must be valid UTF-8.
iconv -f UTF-8 -t UTF-8 "$dir/answers.jsonl" >/dev/null || echo "answers are not UTF-8"
cat "$dir/answers.jsonl"
