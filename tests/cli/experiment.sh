#!/usr/bin/env bash
# CI-sized runs of `tactile experiment table-5.1|table-5.2|table-5.3` (coarse meshes, few
# evaluation samples) compared with the committed expectations
# testdata/expected/table-5.{1,2,3}.json: every metric's mean and standard deviation
# within a tenth of its seed-to-seed standard deviation (at least 0.0005 mm; the spread of
# the same runs over seeds 2-4 is testdata/expected/experiment-spread.json), the probing
# counts exactly, the Kinect point counts within a tenth of their spread. A run is
# deterministic for its seed, so a tenth of sigma passes only last-digit changes (a
# library, a compiler), and every row's C2M/C2C mean and std made 5 % worse must fail: the
# widest spread, the comb's tactile C2M in table 5.3 (31 % of its mean), still gives 3 %.
# (tests/cli/lib/experiment_compare.py; the old rule, 0.05 mm + 10 %, let 5-10 % through.) table-5.2 takes its
# tactile side from the table-5.1 run (--tactile), so nothing is probed twice.
# Regenerate the expectations after an intended change with:
#   EXPERIMENT_UPDATE=1 bash tests/cli/experiment.sh TACTILE TESTDATA
# and the spread (seeds 2-5; a few minutes) with:
#   EXPERIMENT_SPREAD="2 3 4 5" bash tests/cli/experiment.sh TACTILE TESTDATA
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

# The default alignment is the user's (placement), reported per row with the oracle's C/M
# beside it, and the table counts the fallbacks to the automatic alignment.
"$py" - "$tmp/t51/table.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
a = t["alignment"]
assert a["method"] == "placement" and a["rows"] == 5 and "fallbacks" in a, a
for row in t["rows"]:
    assert row["alignment"]["method"].startswith("placement (3 mm, 2 deg)"), row["alignment"]
    assert row["oracle"]["c2m"]["mean"] > 0, row["name"]
PY

cmp_py="$(dirname "${BASH_SOURCE[0]}")/lib/experiment_compare.py"
spread="$testdata/expected/experiment-spread.json"

# The seed-to-seed spread behind the tolerances: the same CI-sized runs with other seeds.
if [ -n "${EXPERIMENT_SPREAD:-}" ]; then
  for seed in $EXPERIMENT_SPREAD; do
    s=(--seed "$seed" "${ci[@]:2}")
    "$tactile" experiment table-5.1 "${s[@]}" --compare-method none -o "$tmp/s$seed/t51" >/dev/null 2>&1
    "$tactile" experiment table-5.2 "${s[@]}" --tactile "$tmp/s$seed/t51/table.json" \
      -o "$tmp/s$seed/t52" >/dev/null 2>&1
    "$tactile" experiment table-5.3 "${s[@]}" -o "$tmp/s$seed/t53" >/dev/null 2>&1
  done
  for t in 1 2 3; do
    runs=()
    for seed in $EXPERIMENT_SPREAD; do runs+=("$tmp/s$seed/t5$t/table.json"); done
    "$py" "$cmp_py" spread "table-5.$t" "$spread" "${runs[@]}"
  done
  echo "updated $spread (seeds $EXPERIMENT_SPREAD)"
fi

for t in 1 2 3; do
  expected="$testdata/expected/table-5.$t.json"
  if [ "${EXPERIMENT_UPDATE:-0}" = 1 ]; then
    cp "$tmp/t5$t/table.json" "$expected"
    echo "updated $expected"
    continue
  fi
  "$py" "$cmp_py" compare "$tmp/t5$t/table.json" "$expected" "$spread" "table-5.$t"
  # The comparison can fail: every row's C2M/C2C mean and std, each made 5 % worse in a copy
  # of the expectation, must be caught (the tolerances are below 5 % everywhere).
  "$py" "$cmp_py" selftest "$expected" "$spread" "table-5.$t"
done
echo "experiment: ok"
