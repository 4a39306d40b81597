#!/usr/bin/env bash
# CI-sized runs of `tactile experiment table-5.1|table-5.2|table-5.3` (coarse meshes, few
# evaluation samples) compared with the committed expectations
# testdata/expected/table-5.{1,2,3}.json: every metric's mean and standard deviation
# within 0.05 mm + 10 %, the probing counts exactly, the Kinect point counts within 2 %.
# The comparison itself is checked to fail on a changed expectation. table-5.2 takes its
# tactile side from the table-5.1 run (--tactile), so nothing is probed twice.
# Regenerate the expectations after an intended change with:
#   EXPERIMENT_UPDATE=1 bash tests/cli/experiment.sh TACTILE TESTDATA
set -euo pipefail
tactile=$1
testdata=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
py=/usr/bin/python3
source "$(dirname "${BASH_SOURCE[0]}")/lib/skip.bash"
require_python "compare the tables"
ci=(--seed 1 --eval-samples 3000 --resolution 2 --threads 2)

"$tactile" experiment table-5.1 "${ci[@]}" --compare-method none -o "$tmp/t51" >/dev/null 2>&1
"$tactile" experiment table-5.2 "${ci[@]}" --tactile "$tmp/t51/table.json" -o "$tmp/t52" \
  >/dev/null 2>&1
"$tactile" experiment table-5.3 "${ci[@]}" -o "$tmp/t53" >/dev/null 2>&1
for f in t51/table-5.1.md t51/surface1_c2m.png t51/surface5_c2m.png \
  t52/table-5.2.md t52/figure-5.1.png t52/surface3_kinect_c2m.png t52/surface3_kinect.ply \
  t53/table-5.3.md t53/mug_tactile_c2m.png t53/comb_kinect_c2m.png; do
  [ -s "$tmp/$f" ] || { echo "missing $f"; exit 1; }
done

compare() {  # compare GOT EXPECTED: exit 1 with the differences
  "$py" - "$1" "$2" <<'PY'
import json, sys
got, want = (json.load(open(p)) for p in sys.argv[1:3])
bad = []
for key in ("rows", "rows_tactile", "rows_tactile_truth", "rows_kinect_truth"):
    if key not in want:
        continue
    g_rows, w_rows = got.get(key, []), want[key]
    if [r["name"] for r in g_rows] != [r["name"] for r in w_rows]:
        bad.append(f"{key}: names differ")
        continue
    for g, w in zip(g_rows, w_rows):
        where = f"{key} {g['name']}"
        if "error" in g:
            bad.append(f"{where}: {g['error']}")
            continue
        for count in ("contacts", "missing", "blocked_by_case"):
            if count in w.get("probing", {}) and g["probing"][count] != w["probing"][count]:
                bad.append(f"{where} {count}: {g['probing'][count]} != {w['probing'][count]}")
        if "kinect" in w:
            a, b = g["kinect"]["points"], w["kinect"]["points"]
            if abs(a - b) > 0.02 * b:
                bad.append(f"{where} Kinect points: {a} vs expected {b}")
        for metric in ("c2m", "c2m_signed", "c2c", "c2c_x", "c2c_y", "c2c_z"):
            if metric not in w:
                continue
            if metric not in g:
                bad.append(f"{where} {metric} missing")
                continue
            for stat in ("mean", "std"):
                a, b = g[metric][stat], w[metric][stat]
                if abs(a - b) > 0.05 + 0.1 * abs(b):
                    bad.append(f"{where} {metric}.{stat}: {a:.4f} vs expected {b:.4f}")
if bad:
    print(f"{sys.argv[1]} differs from {sys.argv[2]}:\n  " + "\n  ".join(bad))
    sys.exit(1)
PY
}

for t in 1 2 3; do
  expected="$testdata/expected/table-5.$t.json"
  if [ "${EXPERIMENT_UPDATE:-0}" = 1 ]; then
    cp "$tmp/t5$t/table.json" "$expected"
    echo "updated $expected"
    continue
  fi
  compare "$tmp/t5$t/table.json" "$expected"
  # The comparison can fail: the first row's first metric mean, moved by 0.5 mm.
  "$py" - "$expected" "$tmp/changed.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
row = t["rows"][0]
metric = next(m for m in ("c2m", "c2c") if m in row)
row[metric]["mean"] += 0.5
json.dump(t, open(sys.argv[2], "w"))
PY
  if compare "$tmp/t5$t/table.json" "$tmp/changed.json" >/dev/null; then
    echo "table-5.$t: a changed expectation was not detected"
    exit 1
  fi
done
echo "experiment: ok"
