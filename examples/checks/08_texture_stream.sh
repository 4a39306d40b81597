#!/usr/bin/env bash
# example.08_texture_stream: streamed frame by frame, the held-out recordings of the tiny
# texture model give `tactile texture classify --recording`'s windows (same frames, labels
# and probabilities) and their own class; a missing file is one line, exit 2.
set -euo pipefail
example=$1 tactile=$2 data=$3
dir=$data/textures
[ -s "$dir/model/model.json" ] || { echo "skipped: $dir/model is missing"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

for class in low high; do
  "$example" "$dir/model" "$dir/${class}_test.csv" >"$tmp/$class"
  cat "$tmp/$class"
  windows=$(grep -c '^frames ' "$tmp/$class")
  [ "$windows" -gt 0 ] && [ "$(grep -c ": $class " "$tmp/$class")" -eq "$windows" ] ||
    { echo "${class}_test.csv not labelled $class in every window"; exit 1; }
  if [ "$tactile" != none ]; then
    "$tactile" texture classify --model "$dir/model" --recording "$dir/${class}_test.csv" \
      --format series-csv -o "$tmp/$class.csv" 2>/dev/null
    # first,last,t,label,p... -> "frames first-last ... label p..." to 3 decimals
    awk -F, 'NR > 1 { printf "%s-%s %s", $1, $2, $4; for (i = 5; i <= NF; i++) printf " %.3f", $i; print "" }' \
      "$tmp/$class.csv" >"$tmp/$class.cli"
    sed -nE 's/^frames ([0-9]+-[0-9]+) \(t [^)]*\): (.*)$/\1 \2/p' "$tmp/$class" >"$tmp/$class.ex"
    diff "$tmp/$class.cli" "$tmp/$class.ex" || { echo "the stream differs from classify"; exit 1; }
  fi
done

set +e
"$example" "$dir/model" "$dir/missing.csv" 2>"$tmp/err"
rc=$?
set -e
[ "$rc" -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] || { echo "bad input: rc $rc"; exit 1; }
echo "ok"
