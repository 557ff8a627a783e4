#!/bin/sh
# SPDX-License-Identifier: MIT
# Rebuilds assets/cmu from the read-only CMU subset: gzip -9n (deterministic bytes) each motion
# listed in selection.csv, copies the ASF skeletons they need and index.csv, writes MANIFEST.csv
# (sha256 of the uncompressed file). Usage: assets/cmu/make_corpus.sh [CMU_DIR]
# (CMU_DIR defaults to ../shared/cmu beside the repository)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
src=${1:-$here/../../../shared/cmu}
cd "$here"
rm -rf amc bvh asf
mkdir -p amc bvh asf
echo "file,source,sha256_uncompressed,bytes_uncompressed" > MANIFEST.csv
tail -n +2 selection.csv | cut -d, -f1 | while read -r rel; do
  name=$(basename "$rel")
  dir=$(dirname "$rel")
  gzip -9n < "$src/$rel" > "$dir/$name.gz"
  echo "$dir/$name.gz,$rel,$(sha256sum < "$src/$rel" | cut -d' ' -f1),$(wc -c < "$src/$rel")" >> MANIFEST.csv
  if [ "$dir" = amc ]; then
    subj=${name%%_*}
    if [ ! -f "asf/$subj.asf" ]; then
      cp "$src/asf/$subj.asf" "asf/$subj.asf"
      chmod 644 "asf/$subj.asf"
      echo "asf/$subj.asf,asf/$subj.asf,$(sha256sum < "$src/asf/$subj.asf" | cut -d' ' -f1),$(wc -c < "$src/asf/$subj.asf")" >> MANIFEST.csv
    fi
  fi
done
cp "$src/index.csv" index.csv
chmod 644 index.csv
echo "index.csv,index.csv,$(sha256sum < index.csv | cut -d' ' -f1),$(wc -c < index.csv)" >> MANIFEST.csv
