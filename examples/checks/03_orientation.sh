#!/usr/bin/env bash
# example.03_orientation: Madgwick (MARG) on testdata/recordings/marg_turn.csv, a sensor
# lying flat that turns by 1 rad about the vertical (make_marg_turn.py): the final yaw
# must be 1 rad and the tilt 0, to the filter's accuracy; one line per second.
set -euo pipefail
example=$1 data=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$example" "$data/recordings/marg_turn.csv" | tee "$tmp/out"
read -r yaw tilt < <(sed -nE 's/^final yaw (-?[0-9.]+) rad, tilt (-?[0-9.]+) rad$/\1 \2/p' "$tmp/out")
[ -n "${tilt:-}" ] || { echo "no final line"; exit 1; }
awk -v y="$yaw" -v t="$tilt" 'BEGIN { d = y - 1; exit !(d * d < 0.02 * 0.02 && t < 0.01) }' ||
  { echo "final yaw $yaw rad (expected 1), tilt $tilt rad (expected 0)"; exit 1; }
[ "$(grep -c '^t ' "$tmp/out")" -eq 4 ] || { echo "expected 4 lines (1 per second)"; exit 1; }

set +e
"$example" "$data/recordings/missing.csv" 2>"$tmp/err"
rc=$?
set -e
[ "$rc" -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] || { echo "bad input: rc $rc"; exit 1; }
echo "ok"
