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

# A seed sweep (--seeds), and the same sweep in two shards joined by `rl merge`: the serial
# run's seeds.md and seeds.json byte for byte (training is deterministic per seed).
sweep=(rl train --env reach --iterations 2 --n-steps 64 --seed 7 --seeds 3 --score-episodes 4)
"$tactile" "${sweep[@]}" -o "$tmp/sweep" >"$tmp/sweep.out" 2>/dev/null
for s in 7 8 9; do [ -s "$tmp/sweep/seed_$s/policy.pt" ] || { echo "no policy of seed $s"; exit 1; }; done
grep -q '^| held_out_reward | 3 | ' "$tmp/sweep/seeds.md"
for k in 1 2; do "$tactile" "${sweep[@]}" --shard "$k/2" -o "$tmp/swept" >/dev/null 2>&1; done
"$tactile" rl merge "$tmp/swept/seeds_part_2_of_2.json" "$tmp/swept/seeds_part_1_of_2.json" \
  --json "$tmp/swept/all.json" --table "$tmp/swept/all.md" >/dev/null
cmp "$tmp/sweep/seeds.md" "$tmp/swept/all.md"
cmp "$tmp/sweep/seeds.json" "$tmp/swept/all.json"
expect_error "shard 1/2 is missing" "$tmp/x.md" rl merge "$tmp/swept/seeds_part_2_of_2.json" \
  --table "$tmp/x.md"
echo "cli.rl: ok"
