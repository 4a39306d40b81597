#!/usr/bin/env bash
# End-to-end: a seed study of `tactile experiment table-5.1` (--seeds S), the same study in
# shards (--shard K/N) joined by `tactile experiment merge`, which must give the serial
# run's seeds.md and seeds.json byte for byte; the bad merges. (`rl train --seeds`: rl.sh.)
set -euo pipefail
tactile=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "$0")/lib/expect_error.bash"

common=(experiment table-5.1 --surfaces 1,3 --resolution 2 --eval-samples 1500
  --compare-method none --seed 4 --seeds 3)
study=("${common[@]}" --spacing 30)
"$tactile" "${study[@]}" -o "$tmp/serial" >"$tmp/serial.out" 2>"$tmp/serial.err"
for s in 4 5 6; do [ -s "$tmp/serial/seed_$s/table.json" ] || { echo "no run of seed $s"; exit 1; }; done
grep -q '^| surface3 c2m mean | 3 | ' "$tmp/serial/seeds.md"
grep -q 'seed study: 3 of 3 done' "$tmp/serial.err"  # progress with ETA
# The seeds differ (else the study would be meaningless): seed 4 and 5 give other C/M.
/usr/bin/python3 - "$tmp/serial/seeds.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert [r["seed"] for r in j["runs"]] == [4, 5, 6], j["runs"]
s = {v["name"]: v for v in j["summary"]}
cm = s["surface1 c2m mean"]
assert cm["n"] == 3 and cm["std"] > 0 and cm["min"] < cm["max"], cm
runs = [{v["name"]: v["value"] for v in r["values"]}["surface1 c2m mean"] for r in j["runs"]]
assert abs(sum(runs) / 3 - cm["mean"]) < 1e-12, (runs, cm)
PY

# Three shards, given to the merge in another order.
for k in 1 2 3; do
  "$tactile" "${study[@]}" --shard "$k/3" -o "$tmp/sharded" >/dev/null 2>&1
done
[ -d "$tmp/sharded/seed_5" ] && [ ! -e "$tmp/sharded/seeds.md" ]
parts=("$tmp/sharded/seeds_part_3_of_3.json" "$tmp/sharded/seeds_part_1_of_3.json"
  "$tmp/sharded/seeds_part_2_of_3.json")
"$tactile" experiment merge "${parts[@]}" --json "$tmp/all.json" --table "$tmp/all.md" >/dev/null
cmp "$tmp/serial/seeds.md" "$tmp/all.md"
cmp "$tmp/serial/seeds.json" "$tmp/all.json"

# Bad merges: nothing written, one line naming the problem.
expect_error "shard 2/3 is missing" "$tmp/x.md" experiment merge "${parts[0]}" "${parts[1]}" \
  --table "$tmp/x.md"
expect_error "given twice" "$tmp/x.md" experiment merge "${parts[@]}" "${parts[1]}" --table "$tmp/x.md"
"$tactile" "${common[@]}" --spacing 25 --shard 2/3 -o "$tmp/other" >/dev/null 2>&1
expect_error "another study" "$tmp/x.md" experiment merge "${parts[1]}" \
  "$tmp/other/seeds_part_2_of_3.json" "${parts[0]}" --table "$tmp/x.md"
echo '{"study": 1' >"$tmp/broken.json"
expect_error "broken.json: not valid JSON" "$tmp/x.md" experiment merge "$tmp/broken.json" --table "$tmp/x.md"
expect_error "not K/N" "$tmp/y/seeds.md" "${study[@]}" --shard 4/3 -o "$tmp/y"
echo "seed study OK"
