#!/usr/bin/env bash
# example.06_texture_classify: the committed tiny texture model (two classes, a 3 Hz and an
# 11 Hz texture; testdata/textures/README.md) must label its two held-out recordings.
set -euo pipefail
example=$1 data=$3
dir=$data/textures
[ -s "$dir/model/model.json" ] || { echo "skipped: $dir/model is missing"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

for class in low high; do
  "$example" "$dir/model" "$dir/${class}_test.csv" | tee "$tmp/$class"
  grep -qE "^[0-9]+ windows of [0-9]+ frames: $class\$" "$tmp/$class" ||
    { echo "${class}_test.csv not labelled $class"; exit 1; }
done

set +e
"$example" "$dir/model" "$dir/missing.csv" 2>"$tmp/err"
rc=$?
set -e
[ "$rc" -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] || { echo "bad input: rc $rc"; exit 1; }
echo "ok"
