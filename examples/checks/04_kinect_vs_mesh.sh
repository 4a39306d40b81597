#!/usr/bin/env bash
# example.04_kinect_vs_mesh: a simulated Kinect frame of surface 3 against its mesh. The
# cloud the example saved, given to `tactile eval --align best`, must give the same C2M and
# C2C; the numbers must be a Kinect's at 0.7 m (a millimetre or two, not tens).
set -euo pipefail
example=$1 tactile=$2 data=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$example" "$data/surfaces/surface3.stl" -o "$tmp/kinect.ply" | tee "$tmp/out"
read -r mean std < <(sed -nE 's/^c2m +([0-9.]+) ± ([0-9.]+) mm$/\1 \2/p' "$tmp/out")
read -r c2c_mean c2c_std < <(sed -nE 's/^c2c +([0-9.]+) ± ([0-9.]+) mm$/\1 \2/p' "$tmp/out")
[ -n "${std:-}" ] && [ -n "${c2c_std:-}" ] || { echo "missing c2m / c2c lines"; exit 1; }
awk -v m="$mean" 'BEGIN { exit !(m > 0.1 && m < 5) }' || { echo "implausible C2M $mean"; exit 1; }

# The saved cloud read back (it is what was evaluated) gives the same numbers.
"$example" "$data/surfaces/surface3.stl" "$tmp/kinect.ply" >"$tmp/again"
diff <(tail -n +2 "$tmp/out") <(tail -n +2 "$tmp/again") || { echo "read-back differs"; exit 1; }

if [ "$tactile" != none ]; then
  "$tactile" eval --reference "$data/surfaces/surface3.stl" --compared "$tmp/kinect.ply" \
    --align best --metrics c2m,c2c -q >"$tmp/eval"
  read -r _ eval_mean eval_std _ < <(grep '^c2m ' "$tmp/eval")
  read -r _ eval_c2c_mean eval_c2c_std _ < <(grep '^c2c ' "$tmp/eval")
  if [ "$mean $std $c2c_mean $c2c_std" != "$eval_mean $eval_std $eval_c2c_mean $eval_c2c_std" ]; then
    echo "example: $mean $std $c2c_mean $c2c_std; tactile eval: $eval_mean $eval_std $eval_c2c_mean $eval_c2c_std"
    exit 1
  fi
fi
echo "ok"
