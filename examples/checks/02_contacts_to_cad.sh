#!/usr/bin/env bash
# example.02_contacts_to_cad: surface 3's contacts -> STL + STEP; the STL must be the bytes
# `tactile reconstruct` writes for the same contacts and samples, the STEP a STEP file
# with one B-spline face per patch.
set -euo pipefail
example=$1 tactile=$2 data=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$example" "$data/contacts/surface3.csv" "$tmp/s3.stl" "$tmp/s3.stp" | tee "$tmp/out"
grep -qE '^[0-9]+x[0-9]+ contacts -> [0-9]+ hermite patches' "$tmp/out"
patches=$(sed -nE 's/.* -> ([0-9]+) hermite patches.*/\1/p' "$tmp/out")
head -c 13 "$tmp/s3.stp" | grep -q 'ISO-10303-21' || { echo "not a STEP file"; exit 1; }
faces=$(grep -c 'B_SPLINE_SURFACE' "$tmp/s3.stp" || true)
[ "$faces" -ge "$patches" ] || { echo "$faces B-spline surfaces for $patches patches"; exit 1; }

"$example" "$data/contacts/surface3.csv" "$tmp/t.stl" "$tmp/t.stp" thesis | grep -q 'thesis patches'
set +e
"$example" "$data/contacts/surface3.csv" "$tmp/x.stl" "$tmp/x.stp" bspline 2>"$tmp/err"
rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "unknown patch method 'bspline'" "$tmp/err" || { echo "rc $rc"; exit 1; }

if [ "$tactile" != none ]; then
  "$tactile" reconstruct --contacts "$data/contacts/surface3.csv" -o "$tmp/cli.stl" --samples 16 \
    >/dev/null
  cmp "$tmp/s3.stl" "$tmp/cli.stl" || { echo "STL differs from tactile reconstruct's"; exit 1; }
fi
echo "ok"
