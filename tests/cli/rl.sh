#!/usr/bin/env bash
# End-to-end: tactile rl train on the reach task, rl eval of the saved policy, bad input.
set -euo pipefail
tactile=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

source "$(dirname "${BASH_SOURCE[0]}")/lib/expect_error.bash"

"$tactile" rl train --env reach --iterations 2 --n-steps 128 --envs 2 --seed 3 -o "$tmp/policy" >"$tmp/stdout"
grep -q "^iter 2 steps 512 " "$tmp/stdout"
for f in policy.pt policy.json training_log.csv; do [ -s "$tmp/policy/$f" ] || { echo "missing $f"; exit 1; }; done
[ "$(wc -l <"$tmp/policy/training_log.csv")" -eq 3 ]

"$tactile" rl eval --policy "$tmp/policy" --episodes 3 --json "$tmp/eval.json" >/dev/null
grep -q '"mean_episode_reward"' "$tmp/eval.json"
grep -q '"mean_episode_length": 50.0' "$tmp/eval.json"
grep -q '"episodes": 3' "$tmp/eval.json"

expect_error "nowhere/policy.json: file not found" "$tmp/e1.json" \
  rl eval --policy "$tmp/nowhere" --json "$tmp/e1.json"
cp -r "$tmp/policy" "$tmp/corrupt"
echo garbage >"$tmp/corrupt/policy.pt"
expect_error "corrupt/policy.pt: not a TorchScript policy" "$tmp/e2.json" \
  rl eval --policy "$tmp/corrupt" --json "$tmp/e2.json"
# rl act: the policy on recorded observations (the reach task's: position, target).
printf 't,position,target\n0,0.5,-0.5\n0.1,-0.5,0.5\n' >"$tmp/obs.csv"
"$tactile" rl act --policy "$tmp/policy" --observations "$tmp/obs.csv" -o "$tmp/actions.csv" >/dev/null
[ "$(head -1 "$tmp/actions.csv")" = "t,action_0" ]
[ "$(wc -l <"$tmp/actions.csv")" -eq 3 ]
printf 't,position,target\n0,0.5,-0.5\n0.1,nan,0.5\n' >"$tmp/nan.csv"
expect_error "nan.csv: line 3: column 'position' is not a finite number" "$tmp/a2.csv" \
  rl act --policy "$tmp/policy" --observations "$tmp/nan.csv" -o "$tmp/a2.csv"
printf 't,position\n0,0.5\n' >"$tmp/narrow.csv"
expect_error "narrow.csv: has 1 observation columns, the policy takes 2" "$tmp/a3.csv" \
  rl act --policy "$tmp/policy" --observations "$tmp/narrow.csv" -o "$tmp/a3.csv"
expect_error "no column 'speed'" "$tmp/a4.csv" \
  rl act --policy "$tmp/policy" --observations "$tmp/obs.csv" --columns position,speed -o "$tmp/a4.csv"

expect_error "unknown environment 'nope'" "$tmp/never" rl train --env nope -o "$tmp/never"
echo "cli.rl: ok"
