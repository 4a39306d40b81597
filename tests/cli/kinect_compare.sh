#!/usr/bin/env bash
# End-to-end: tactile kinect compare on a simulated cloud of surface 1 (load, crop, SOR,
# align, measure: the mean C2M is the Kinect's noise, about 1 mm), and the bad-input
# paths: an empty crop, a bag without the topic (one line, exit 2, no output file).
set -euo pipefail
tactile=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

source "$(dirname "${BASH_SOURCE[0]}")/lib/expect_error.bash"
source "$(dirname "${BASH_SOURCE[0]}")/lib/skip.bash"
require_python "read the comparison report"

ref="$data/surfaces/surface1.stl"
"$tactile" kinect simulate --mesh "$ref" --distance 700 --seed 2 -o "$tmp/k.ply" >/dev/null
"$tactile" kinect compare --cloud "$tmp/k.ply" --reference "$ref" \
  --crop -1000,1000,-1000,1000,3,100 --sor 20,2 --samples 50000 \
  --json "$tmp/c.json" --heatmap "$tmp/c.png" --ply "$tmp/c_dist.ply" >"$tmp/stdout"
grep -q "crop .* -> .* points" "$tmp/stdout"
for f in c.json c.png c_dist.ply; do [ -s "$tmp/$f" ] || { echo "missing $f"; exit 1; }; done
/usr/bin/python3 - "$tmp/c.json" <<'PY' || exit 1
import json, sys
j = json.load(open(sys.argv[1]))
m = j["metrics"]["c2m"]["mean"]
assert 0.6 < m < 1.4, f"C2M mean {m} mm is not the Kinect's noise at 700 mm"
assert j["kinect"]["roi"][0]["step"] == "crop"
PY

expect_error "crop step keeps none" "$tmp/out.json" kinect compare --cloud "$tmp/k.ply" --reference "$ref" \
  --crop 500,600,0,1,0,1 --json "$tmp/out.json"
bag="$data/../../shared/data/rosbags/watercan.bag"
if [ -f "$bag" ]; then
  expect_error "topic '/nope' is not in the bag" "$tmp/out.json" kinect compare --cloud "$bag" --topic /nope \
    --reference "$ref" --json "$tmp/out.json"
else
  printf 'not a bag' >"$tmp/none.bag"
  expect_error "none.bag" "$tmp/out.json" kinect compare --cloud "$tmp/none.bag" --topic /points \
    --reference "$ref" --json "$tmp/out.json"
  skip_part "$bag absent (the missing-topic check needs ../shared)"
fi
skip_finish
echo "kinect compare: ok"
