#!/usr/bin/env bash
# example.07_evaluate_in_chunks: a reconstruction of surface 3 sampled into a binary PLY
# cloud (by `tactile eval --ply`), evaluated in blocks by the example; its numbers must be
# `tactile eval --metrics c2m`'s on the whole cloud, and its PLY the same bytes.
set -euo pipefail
example=$1 tactile=$2 data=$3
[ "$tactile" != none ] || { echo "skipped: the check needs the tactile command"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
truth=$data/surfaces/surface3.stl

"$tactile" reconstruct --contacts "$data/contacts/surface3.csv" -o "$tmp/s3.stl" >/dev/null
"$tactile" eval --reference "$truth" --compared "$tmp/s3.stl" --metrics c2m --sample 30000 \
  --ply "$tmp/cloud.ply" -q >/dev/null
"$example" "$truth" "$tmp/cloud.ply" 7000 "$tmp/example.ply" | tee "$tmp/out"
read -r n mean std p95 < <(sed -nE 's/^([0-9]+) points: signed C2M (-?[0-9.]+) ± ([0-9.]+) mm, p95 of \|C2M\| ([0-9.]+) mm$/\1 \2 \3 \4/p' "$tmp/out")
[ "${n:-}" = 30000 ] || { echo "expected 30000 points"; exit 1; }

"$tactile" eval --reference "$truth" --compared "$tmp/cloud.ply" --metrics c2m \
  --ply "$tmp/whole.ply" -q >"$tmp/eval"
read -r _ eval_mean eval_std _ < <(grep '^c2m_signed ' "$tmp/eval")
read -r _ _ _ _ _ eval_p95 _ < <(grep '^c2m ' "$tmp/eval")
if [ "$mean $std $p95" != "$eval_mean $eval_std $eval_p95" ]; then
  echo "example: $mean ± $std, p95 $p95; tactile eval: $eval_mean ± $eval_std, p95 $eval_p95"
  exit 1
fi
cmp "$tmp/example.ply" "$tmp/whole.ply" || { echo "example.ply differs from the whole-cloud PLY"; exit 1; }

# Bad input: one line on stderr, exit code 2, no output file.
set +e
"$example" "$truth" "$tmp/s3.stl" 100 "$tmp/bad.ply" 2>"$tmp/err"
rc=$?
set -e
[ "$rc" -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && [ ! -e "$tmp/bad.ply" ] ||
  { echo "bad input: rc $rc"; cat "$tmp/err"; exit 1; }
echo "ok"
