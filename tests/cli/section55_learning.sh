#!/usr/bin/env bash
# Learning test (label `learning`): a reduced Section 5.5 over 3 seeds tests the thesis'
# claim instead of assuming it. Fails, saying why, unless
#  * the adjusted condition's mean TEST accuracy (plain LSTM) is above the unadjusted one
#    by more than the seed-to-seed spread (std over seeds) of that gap, and
#  * the barometer-only control in the adjusted condition stays within 15 points of chance
#    (a higher score means the adjustment leaves a texture fingerprint in the level).
# Reduced: 6 + 3 + 3 executions per trajectory, 3 trajectories, 32 units, <= 20 epochs.
set -euo pipefail
tactile=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/lib/skip.bash"
require_python "compare the seeds"

for seed in 1 2 3; do
  "$tactile" experiment section-5.5 --seed "$seed" --runs 6 --val-runs 3 --test-runs 3 \
    --trajectories 3 --hidden 32 --epochs 20 --patience 5 -o "$tmp/s$seed" >"$tmp/s$seed.log" 2>&1 ||
    { echo "section-5.5 --seed $seed failed:"; tail -20 "$tmp/s$seed.log"; exit 1; }
done
/usr/bin/python3 - "$tmp" <<'PY'
import json, statistics, sys
runs = [json.load(open("%s/s%d/section-5.5.json" % (sys.argv[1], s))) for s in (1, 2, 3)]
adj = [r["adjusted"]["plain"] for r in runs]
off = [r["unadjusted"]["plain"] for r in runs]
gaps = [a - u for a, u in zip(adj, off)]
gap, spread = statistics.mean(gaps), statistics.stdev(gaps)
baro = [r["controls"]["baro_only"]["adjusted"] for r in runs]
chance = runs[0]["controls"]["chance"]
print("test top-1 adjusted %s, unadjusted %s; gap %.3f +- %.3f" % (adj, off, gap, spread))
print("barometer-only control, adjusted: %s (chance %.2f)" % (baro, chance))
ok = True
if not gap > spread:
    print("FAIL: the adjusted test accuracy is not above the unadjusted one by more than the "
          "seed-to-seed spread (gap %.3f, spread %.3f)" % (gap, spread))
    ok = False
if abs(statistics.mean(baro) - chance) > 0.15:
    print("FAIL: the barometer alone classifies the adjusted data at %.3f, more than 15 points "
          "from chance %.2f: the adjustment leaks the texture into the level"
          % (statistics.mean(baro), chance))
    ok = False
sys.exit(0 if ok else 1)
PY
echo "section-5.5 learning ok"
