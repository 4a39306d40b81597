#!/usr/bin/env bash
# Table 5.1 with the default alignment (--align placement) over seeds 1-5, and per surface
# the placement C/M beside the oracle's (ICP from the simulation's exact frame), the
# fallbacks and the ties (doc/results.md, "Alignment as a user does it").
#   bash scripts/studies/placement_vs_oracle.sh [TACTILE] [OUT]
set -euo pipefail
tactile=${1:-build/bin/tactile}
out=${2:-out/placement-vs-oracle}
mkdir -p "$out"
for seed in 1 2 3 4 5; do
  start=$(date +%s)
  "$tactile" experiment table-5.1 --seed "$seed" --compare-method none -o "$out/s$seed" >/dev/null
  echo "seed $seed: $(($(date +%s) - start)) s" >&2
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
print("| seed | surface | alignment | C/M placement | C/M oracle | difference |")
print("| --- | --- | --- | --- | --- | --- |")
worst = 0.0
for seed in range(1, 6):
    table = json.load(open(f"{out}/s{seed}/table.json"))
    for row in table["rows"]:
        a = row["alignment"]
        p, o = row["c2m"]["mean"], row["oracle"]["c2m"]["mean"]
        worst = max(worst, abs(p - o))
        how = "fallback: " + a["fallback"] if "fallback" in a else "placement"
        if a.get("tied_hypotheses", 0):
            how += f" ({a['tied_hypotheses']} tied)"
        print(f"| {seed} | {row['name']} | {how} | {p:.4f} | {o:.4f} | {p - o:+.4f} |")
    print(f"seed {seed}: {table['alignment']}", file=sys.stderr)
print(f"\nlargest |placement - oracle|: {worst:.4f} mm")
PY
