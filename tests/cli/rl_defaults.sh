#!/usr/bin/env bash
# The documented claim of `tactile rl train --env pressure` with no other options (doc/rl.md,
# doc/cli.md): the default recipe (training_recipe.hpp) trains a policy that `tactile rl
# eval`, also with its defaults, scores at >= 40 reward and >= 45 steps of 50, within 180 s
# of CPU time (the issue's 3 minutes on 2 cores, measured as CPU: the CI machine is shared).
# Label `learning` as well as `cli` (tests/CMakeLists.txt): about 35 s of CPU.
set -euo pipefail
tactile=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
seed=${RL_DEFAULTS_SEED:-1}

TIMEFORMAT='%R %U %S'
{ time "$tactile" rl train --env pressure --seed "$seed" -o "$tmp/policy" >"$tmp/train.txt"; } \
  2>"$tmp/time.txt" || { cat "$tmp/train.txt" "$tmp/time.txt"; exit 1; }
grep -q "^training: 120 updates x 2048 steps x 1 copies, initial log sigma -1" "$tmp/train.txt" ||
  { echo "the defaults are not the documented recipe:"; grep "^training:" "$tmp/train.txt"; exit 1; }
read -r wall user sys <"$tmp/time.txt"
cpu=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.1f", u + s }')

"$tactile" rl eval --policy "$tmp/policy" --json "$tmp/eval.json" >"$tmp/eval.txt"
reward=$(grep -o '"mean_episode_reward": [-0-9.e+]*' "$tmp/eval.json" | awk '{print $2}')
length=$(grep -o '"mean_episode_length": [-0-9.e+]*' "$tmp/eval.json" | awk '{print $2}')
echo "seed $seed: $(tail -n 1 "$tmp/eval.txt"); trained in $wall s wall, $cpu s CPU"
awk -v r="$reward" -v l="$length" -v c="$cpu" 'BEGIN {
  bad = 0
  if (r < 40) { print "mean episode reward " r " < 40"; bad = 1 }
  if (l < 45) { print "mean episode length " l " < 45"; bad = 1 }
  if (c > 180) { print "training took " c " s of CPU > 180"; bad = 1 }
  exit bad }'
echo "cli.rl_defaults: ok"
