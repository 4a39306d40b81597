#!/usr/bin/env bash
# example.05_pressure_policy: the committed tiny policy acts for 10 steps; every action lies
# in [-1, 1], every reward in [0, 1], and the policy's own TorchScript copy is not needed.
set -euo pipefail
example=$1 data=$3
policy=$data/policies/pressure_tiny
[ -s "$policy/policy.json" ] || { echo "skipped: $policy is missing"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

"$example" "$policy" 10 | tee "$tmp/out"
lines=$(grep -c '^step ' "$tmp/out")
[ "$lines" -ge 1 ] && [ "$lines" -le 10 ] || { echo "$lines step lines"; exit 1; }
awk '/^step / { a = $4 + 0; r = $8 + 0; if (a < -1 || a > 1 || r < 0 || r > 1) bad = 1 }
     END { exit bad }' "$tmp/out" || { echo "action or reward out of range"; exit 1; }
grep -qE '^total reward [0-9.]+$' "$tmp/out"
# The same observations give the same actions (deterministic policy, seeded environment).
"$example" "$policy" 10 | cmp - "$tmp/out"

set +e
"$example" "$data/policies/missing" 2>"$tmp/err"
rc=$?
set -e
[ "$rc" -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] || { echo "bad input: rc $rc"; exit 1; }
echo "ok"
