#!/usr/bin/env bash
# End-to-end: --salvage on ROS 1 bags cut short (doc/rosbag.md): the real sparkfun_razor.bag
# (bz2, 2 chunks; ../shared) cut inside its second chunk is refused as it is, and with
# --salvage `tactile orient` reads its first chunk and warns how many messages were dropped;
# the intact bag with --salvage reads as without; --salvage on a CSV and a bag with no
# complete chunk are one-line errors (exit 2, no output).
set -euo pipefail
tactile=$1
data=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/lib/expect_error.bash"
source "$(dirname "${BASH_SOURCE[0]}")/lib/skip.bash"

bag="$data/../../shared/data/rosbags/sparkfun_razor.bag"
[ -f "$bag" ] || skip "$bag absent (needs ../shared)"
size=$(stat -c %s "$bag")
head -c $((size * 3 / 4)) "$bag" >"$tmp/cut.bag"

expect_error "truncated or corrupt ROS 1 bag" "$tmp/q.csv" orient --recording "$tmp/cut.bag" -o "$tmp/q.csv"

"$tactile" orient --recording "$tmp/cut.bag" --salvage -o "$tmp/q.csv" >"$tmp/stdout" 2>"$tmp/stderr"
grep -q "^tactile: warning: .*cut.bag: salvaged 1 complete chunk ([0-9]* messages); dropped a cut-off compressed chunk" "$tmp/stderr" ||
  { echo "no salvage warning:"; cat "$tmp/stderr"; exit 1; }
[ "$(wc -l <"$tmp/stderr")" -eq 1 ] || { cat "$tmp/stderr"; exit 1; }
kept=$(($(wc -l <"$tmp/q.csv") - 1))
[ "$kept" -gt 100 ] && [ "$kept" -lt 2144 ] || { echo "expected part of 2144 orientations, got $kept"; exit 1; }

# The intact bag: no warning, every message, as without --salvage.
"$tactile" orient --recording "$bag" --salvage -o "$tmp/all.csv" >/dev/null 2>"$tmp/stderr"
[ ! -s "$tmp/stderr" ] || { echo "warning for an intact bag:"; cat "$tmp/stderr"; exit 1; }
"$tactile" orient --recording "$bag" -o "$tmp/plain.csv" >/dev/null
cmp "$tmp/all.csv" "$tmp/plain.csv"
[ "$(($(wc -l <"$tmp/all.csv") - 1))" -eq 2144 ]

# The first 5000 bytes: inside the first chunk.
head -c 5000 "$bag" >"$tmp/head.bag"
expect_error "nothing to salvage" "$tmp/q2.csv" orient --recording "$tmp/head.bag" --salvage -o "$tmp/q2.csv"
printf 't,ax,ay,az,gx,gy,gz\n0,0,0,9.8,0,0,0\n' >"$tmp/rec.csv"
expect_error "only for ROS 1 bags" "$tmp/q3.csv" orient --recording "$tmp/rec.csv" --salvage -o "$tmp/q3.csv"
echo "salvage: ok"
