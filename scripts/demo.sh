#!/usr/bin/env bash
# The main job on the embedded default data: thesis surface 5 (200 x 160 x 10 mm), probed
# on its 11 x 9 grid at 20 mm (testdata/contacts/surface5.csv, exact contacts), is
# reconstructed with the default (Hermite) and the thesis method, exported to STL, IGES and
# STEP, and compared with the ground-truth solid.
set -euo pipefail
tactile=${1:-build/bin/tactile}
out=${2:-out/demo}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"

echo "== ground truth: thesis surface 5"
"$tactile" make-surface 5 -o "$out/surface5_truth.stl"

for method in hermite thesis; do
  echo "== reconstruct ($method)"
  "$tactile" reconstruct --contacts "$root/testdata/contacts/surface5.csv" --method "$method" \
    --samples 16 -o "$out/surface5_$method.stl" --iges "$out/surface5_$method.igs" \
    --step "$out/surface5_$method.stp" --reference "$out/surface5_truth.stl" \
    --summary "$out/surface5_$method.json"
done

echo
echo "results in $out/:"
ls -1 "$out"
