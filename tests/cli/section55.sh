#!/usr/bin/env bash
# End-to-end: tactile texture collect and the reduced `tactile experiment section-5.5 --quick`
# (sliding simulator -> data sets -> LSTM and VAE encoder -> JSON, Markdown, figures).
set -euo pipefail
tactile=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/lib/skip.bash"
require_python "check the data set and the report"

"$tactile" texture collect --adjust off --runs 1 --val-runs 1 --test-runs 1 --trajectories 1 \
  -o "$tmp/ds" >/dev/null
[ "$(ls "$tmp/ds"/*.csv | wc -l)" -eq 12 ] || { echo "expected 12 recordings"; ls "$tmp/ds"; exit 1; }
/usr/bin/python3 - "$tmp/ds/manifest.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
assert m["classes"] == ["3a", "3b", "3c", "3d"], m["classes"]
assert len(m["channels"]) == 10, m["channels"]
for e in m["recordings"]:
    assert e["adjustment"] in (False, "off") and e["trajectory"] == "t1" and "seed" in e, e
    assert e["split"] in ("train", "val", "test"), e
assert sorted({e["split"] for e in m["recordings"]}) == ["test", "train", "val"], m["recordings"]
PY
head -1 "$tmp/ds/3a_t1_train_01.csv" | grep -q 'baro' || { echo "no baro column"; exit 1; }

# Planned waypoints (the default): the estimate and the plan are recorded; with adjustment
# every texture's waypoints were adjusted by the default controller, and the recordings
# slide through the adjusted poses: the first frame's joints are the first pose (quantised
# to encoder ticks, plus repeatability and jitter).
"$tactile" texture collect --adjust on --runs 2 --val-runs 0 --test-runs 0 --trajectories 2 \
  -o "$tmp/on" >/dev/null
/usr/bin/python3 - "$tmp/on" "$tmp/ds" <<'PY'
import csv, json, os, sys
on, off = sys.argv[1], sys.argv[2]
w = json.load(open(os.path.join(on, "waypoints.json")))
assert w["estimate"]["surface"] == "3" and w["estimate"]["contacts"] > 10, w["estimate"]
assert w["controller"] == "integral", w["controller"]
assert [t["name"] for t in w["trajectories"]] == ["t1", "t2"], w["trajectories"]
for t in w["trajectories"]:
    assert len(t["planned"]) == 3 and all(p["reachable"] for p in t["planned"]), t["planned"]
    assert sorted(t["adjusted"]) == ["3a", "3b", "3c", "3d"], t["adjusted"].keys()
    ends = [a["end"] for log in t["adjusted"].values() for a in log]
    assert ends.count("settled") >= len(ends) - 2, ends
# Every execution adjusts on its own: 2 executions x 4 textures x 2 trajectories x 3.
assert w["executions_adjusted"] == 2 and sum(w["adjustment_ends"].values()) == 48, w
assert w["adjustment_ends"].get("settled", 0) >= 40, w["adjustment_ends"]
pose = w["trajectories"][0]["adjusted"]["3b"][0]["pose"]
row = next(csv.DictReader(l for l in open(os.path.join(on, "3b_t1_train_01.csv")) if not l.startswith("#")))
for j in range(4):
    assert abs(float(row["j%d" % (j + 1)]) - pose[j]) < 0.01, (j, row, pose)
# Without adjustment the arm stands on the estimate's own points: no adjusted poses.
wo = json.load(open(os.path.join(off, "waypoints.json")))
assert all("adjusted" not in t for t in wo["trajectories"]), wo
PY
"$tactile" texture collect --waypoints ideal --runs 1 --val-runs 0 --trajectories 1 -o "$tmp/ideal" >/dev/null
[ ! -e "$tmp/ideal/waypoints.json" ] || { echo "ideal waypoints wrote waypoints.json"; exit 1; }

set +e
"$tactile" texture collect --adjust maybe -o "$tmp/bad" 2>/dev/null
rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "expected exit 2 for --adjust maybe, got $rc"; exit 1; }
set +e
"$tactile" texture collect --policy "$tmp/no-such-policy" -o "$tmp/bad2" 2>"$tmp/err"
rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "expected exit 2 for a missing policy, got $rc"; exit 1; }
grep -q "no-such-policy" "$tmp/err" || { echo "error does not name the policy:"; cat "$tmp/err"; exit 1; }
[ ! -e "$tmp/bad2/manifest.json" ] || { echo "a failed collect left a manifest"; exit 1; }

"$tactile" experiment section-5.5 --quick -o "$tmp/run" >/dev/null
# The two executions of one texture and trajectory start from their own contact: their
# first frames' joints differ by more than the encoder's tick.
/usr/bin/python3 - "$tmp/on" <<'PY'
import csv, os, sys
def first(name):
    rows = csv.DictReader(l for l in open(os.path.join(sys.argv[1], name)) if not l.startswith("#"))
    r = next(rows)
    return [float(r["j%d" % (j + 1)]) for j in range(4)]
a, b = first("3a_t1_train_01.csv"), first("3a_t1_train_02.csv")
assert max(abs(x - y) for x, y in zip(a, b)) > 0.0015, (a, b)
PY
for f in section-5.5.json section-5.5.md confusion-adjusted-plain.png confusion-unadjusted-encoder.png \
         fig-5.7-baro-adjusted.png fig-5.8-baro-unadjusted.png fig-5.9-acc-x.png; do
  [ -s "$tmp/run/$f" ] || { echo "missing $f"; exit 1; }
done
/usr/bin/python3 - "$tmp/run/section-5.5.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
def unit(a):
    return isinstance(a, float) and 0.0 <= a <= 1.0
for cond in ("adjusted", "unadjusted"):
    for head in ("plain", "encoder"):
        assert unit(j[cond][head]), (cond, head, j[cond][head])         # test
        assert unit(j["validation"][cond][head]), (cond, head, j["validation"])
    for control in ("baro_only", "no_baro"):
        assert unit(j["controls"][control][cond]), (control, cond, j["controls"])
    p = j["pressure"][cond]
    bins = ("below_5", "5_150", "150_250", "250_350", "above_350")
    assert all(unit(float(p[b])) for b in bins) and abs(sum(p[b] for b in bins) - 1) < 1e-9, p
    assert j[cond]["test_windows"] > 0, j[cond]
assert j["waypoints"] == "planned" and j["split"] == "test", j
assert j["controls"]["chance"] == 0.25, j["controls"]
PY
echo "section-5.5 ok"
