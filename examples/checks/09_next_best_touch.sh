#!/usr/bin/env bash
# example.09_next_best_touch: 25 touches with each criterion on the example's own lattice
# (15 x 17 points, 5 mm): every chosen point is new, the footprint's mean posterior
# variance falls with every touch, and after 10 touches the integrated criterion has
# lowered it at least 20 % more than the largest-variance criterion (what it optimises;
# 2.86 against 4.78 mm^2 when this was written; the two meet by 25 touches); bad arguments
# exit 2 with one line.
set -euo pipefail
example=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

for criterion in integrated variance; do
  "$example" 25 "$criterion" | tee "$tmp/$criterion"
  [ "$(tail -n +2 "$tmp/$criterion" | wc -l)" -eq 25 ] || { echo "$criterion: expected 25 touches"; exit 1; }
  [ "$(tail -n +2 "$tmp/$criterion" | awk '{ print $2, $3 }' | sort -u | wc -l)" -eq 25 ] ||
    { echo "$criterion: a point was touched twice"; exit 1; }
  tail -n +2 "$tmp/$criterion" | awk 'NR > 1 && $5 > last { bad = 1 } { last = $5 } END { exit bad }' ||
    { echo "$criterion: the mean variance rose after a touch"; exit 1; }
done
integrated=$(awk '$1 == 10 { print $5 }' "$tmp/integrated")
variance=$(awk '$1 == 10 { print $5 }' "$tmp/variance")
awk -v a="$integrated" -v b="$variance" 'BEGIN { exit !(a < 0.8 * b) }' ||
  { echo "integrated criterion left $integrated mm^2, variance criterion $variance"; exit 1; }

set +e
"$example" 0 2>"$tmp/err"
rc=$?
set -e
[ "$rc" -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] || { echo "bad input: rc $rc"; exit 1; }
echo "ok: mean variance after 10 touches: integrated $integrated, variance $variance mm^2"
