#!/usr/bin/env bash
# End-to-end: tactile kinect simulate | load | capture on the committed surfaces, a
# fakenect dump made here, and the bad-input paths (one line, exit 2, no output).
set -euo pipefail
tactile=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

source "$(dirname "${BASH_SOURCE[0]}")/lib/expect_error.bash"
source "$(dirname "${BASH_SOURCE[0]}")/lib/skip.bash"
json_number() {  # json_number FILE KEY: the first top-level "KEY": N
  grep -o "\"$2\": [0-9.e+-]*" "$1" | head -n 1 | awk '{print $2}'
}

# Simulate surface 1 from 800 mm above its box centre: a few thousand points, each on the
# surface within the Kinect's noise; the same seed gives the same bytes.
"$tactile" kinect simulate --mesh "$data/surfaces/surface1.stl" --seed 3 -o "$tmp/sim.ply" \
  --depth "$tmp/sim.png" --summary "$tmp/sim.json" >"$tmp/stdout"
grep -q "kinect simulate: [0-9]* points" "$tmp/stdout"
n=$(json_number "$tmp/sim.json" points_out)
[ "$n" -gt 2000 ] || { echo "too few simulated points: $n"; exit 1; }
"$tactile" kinect simulate --mesh "$data/surfaces/surface1.stl" --seed 3 -o "$tmp/sim2.ply" >/dev/null
cmp -s "$tmp/sim.ply" "$tmp/sim2.ply" || { echo "same seed, different clouds"; exit 1; }
"$tactile" kinect simulate --mesh "$data/surfaces/surface1.stl" --seed 4 -o "$tmp/sim3.ply" >/dev/null
! cmp -s "$tmp/sim.ply" "$tmp/sim3.ply" || { echo "other seed, same cloud"; exit 1; }

# Load it back and crop to the middle 40 x 40 mm: fewer points, all inside the box.
"$tactile" kinect load --cloud "$tmp/sim.ply" --crop 20,60,20,60,-100,100 -o "$tmp/crop.xyz" \
  --summary "$tmp/crop.json" >"$tmp/stdout"
grep -q "crop *$n -> " "$tmp/stdout"
m=$(json_number "$tmp/crop.json" points_out)
[ "$m" -gt 100 ] && [ "$m" -lt "$n" ] || { echo "crop kept $m of $n"; exit 1; }
awk 'NR > 1 && ($1 < 20 || $1 > 60 || $2 < 20 || $2 > 60) { bad = 1 } END { exit bad }' \
  "$tmp/crop.xyz" || { echo "a cropped point lies outside the box"; exit 1; }
[ "$(($(wc -l <"$tmp/crop.xyz") - 1))" -eq "$m" ]

# The simulated depth image back-projects to as many points (camera frame).
"$tactile" kinect load --depth "$tmp/sim.png" --scale 1 -o "$tmp/depth.ply" \
  --summary "$tmp/depth.json" >/dev/null
[ "$(json_number "$tmp/depth.json" points_out)" -eq "$n" ]

# A fakenect dump made by hand: one depth frame, every raw value 0x0303 = 771
# -> 351.3 / (1092.5 - 771) m = 1092.69 mm.
mkdir "$tmp/dump"
{ printf 'P5 640 480 65535\n'; head -c 614400 /dev/zero | tr '\0' '\003'; } \
  >"$tmp/dump/d-1.000000-100.pgm"
echo "d-1.000000-100.pgm" >"$tmp/dump/INDEX.txt"
"$tactile" kinect load --fakenect "$tmp/dump" -o "$tmp/dump.xyz" --summary "$tmp/dump.json" >/dev/null
[ "$(json_number "$tmp/dump.json" points_out)" -eq 307200 ]
awk 'NR > 1 && ($3 < 1092.68 || $3 > 1092.70) { bad = 1 } END { exit bad }' "$tmp/dump.xyz"

# Capture through libfreenect's fakenect library replays the dump (Debian ships it).
fakenect=/usr/lib/x86_64-linux-gnu/fakenect
if [ -e "$fakenect/libfreenect.so.0.5" ]; then
  FAKENECT_PATH="$tmp/dump" LD_LIBRARY_PATH="$fakenect" \
    "$tactile" kinect capture -o "$tmp/replay" --frames 1 --no-rgb >"$tmp/capture.log"
  cmp -s "$tmp/dump/d-1.000000-100.pgm" "$tmp/replay/$(head -n 1 "$tmp/replay/INDEX.txt")" \
    || { echo "fakenect replay differs from the dump"; cat "$tmp/capture.log"; exit 1; }
else
  echo "note: $fakenect not present, fakenect capture not checked"
fi

# Bad input: one line, exit 2, nothing written.
expect_error "the crop step keeps none of the $n points" "$tmp/out.ply" \
  kinect load --cloud "$tmp/sim.ply" --crop 500,600,500,600,0,1 -o "$tmp/out.ply"
printf 'P5 2 2 255\n\001\002\003\004' >"$tmp/eight.pgm"
expect_error "eight.pgm: 8-bit image: expected 16-bit or 32-bit float depth" "$tmp/out.ply" \
  kinect load --depth "$tmp/eight.pgm" -o "$tmp/out.ply"
"$tactile" kinect simulate --mesh "$data/surfaces/surface1.stl" --intrinsics 262.5,262.5,159.5,119.5,320,240 \
  -o "$tmp/small.ply" --depth "$tmp/small.png" >/dev/null
expect_error "small.png: depth image is 320x240, intrinsics are for 640x480" "$tmp/out.ply" \
  kinect load --depth "$tmp/small.png" -o "$tmp/out.ply"
expect_error "missing.png: file not found" "$tmp/out.ply" \
  kinect load --depth "$tmp/missing.png" -o "$tmp/out.ply"
expect_error "give exactly one of --depth, --cloud, --fakenect" "$tmp/out.ply" \
  kinect load --depth "$tmp/sim.png" --cloud "$tmp/sim.ply" -o "$tmp/out.ply"
expect_error "crop: expected 6 comma-separated numbers, got 5" "$tmp/out.ply" \
  kinect load --cloud "$tmp/sim.ply" --crop 1,2,3,4,5 -o "$tmp/out.ply"
expect_error "output cloud must be" "$tmp/out.stl" \
  kinect load --cloud "$tmp/sim.ply" -o "$tmp/out.stl"
printf 'not a bag' >"$tmp/none.bag"
expect_error "none.bag" "$tmp/out.ply" \
  kinect load --cloud "$tmp/none.bag" --topic /points -o "$tmp/out.ply"
# The real jsk_recognition bag (../shared, when present): one PointCloud2, metres -> mm.
bag="$data/../../shared/data/rosbags/watercan.bag"
if [ -f "$bag" ]; then
  "$tactile" kinect load --cloud "$bag" -o "$tmp/watercan.ply" --summary "$tmp/w.json" >/dev/null
  grep -q '"frame_id": "/ground"' "$tmp/w.json"
  grep -q "element vertex 13966" "$tmp/watercan.ply"
else
  skip_part "$bag absent (the watercan check needs ../shared)"
fi
expect_error "sees none of the mesh" "$tmp/out.ply" \
  kinect simulate --mesh "$data/surfaces/surface1.stl" --pose 0,0,800,0,0,1600 -o "$tmp/out.ply"
expect_error "kinect: no Kinect found" "$tmp/none/INDEX.txt" kinect capture -o "$tmp/none"
skip_finish
echo "kinect CLI: all checks passed"
