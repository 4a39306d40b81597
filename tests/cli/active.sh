#!/usr/bin/env bash
# End-to-end: tactile experiment active (active.json's keys, the curves, the plot) at CI
# size, tactile probe --active --budget N (every chosen point reachable, its contacts
# reconstructed by GPIS), and the bad-input paths.
set -euo pipefail
tactile=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

source "$(dirname "${BASH_SOURCE[0]}")/lib/expect_error.bash"

"$tactile" experiment active --quick -o "$tmp/run" >"$tmp/stdout" 2>/dev/null
grep -q "Active probing against the grid" "$tmp/stdout"
for f in active.json active.md active_surface1.png; do
  [ -s "$tmp/run/$f" ] || { echo "missing $f"; exit 1; }
done
/usr/bin/python3 - "$tmp/run/active.json" <<'PY'
import json, math, sys
j = json.load(open(sys.argv[1]))
assert j["seeds"] == [1], j["seeds"]
s = j["surfaces"]["surface1"]
assert set(s) == {"grid_contacts", "grid_cm_mm", "active_contacts_to_match",
                  "random_contacts_to_match"}, sorted(s)
assert s["grid_contacts"] == 25, s
assert 0.05 < s["grid_cm_mm"] < 3.0, s
for key in ("active_contacts_to_match", "random_contacts_to_match"):
    v = s[key]
    assert v is None or 9 <= v <= 25, (key, v)
curves = j["curves"]["surface1"]
assert set(curves) == {"grid", "random", "active"}, sorted(curves)
for name, points in curves.items():
    counts = [p["contacts"] for p in points]
    assert counts == [9, 15, 25], (name, counts)
    for p in points:
        assert 0.01 < p["cm_mm"] < 5.0, (name, p)
# "to match" is the first checkpoint at or below the grid's C/M (null when none).
for key, name in (("active_contacts_to_match", "active"), ("random_contacts_to_match", "random")):
    first = next((p["contacts"] for p in curves[name] if p["cm_mm"] <= s["grid_cm_mm"]), None)
    assert s[key] == first, (key, s[key], first)
assert j["settings"]["criterion"] == "integrated", j["settings"]  # the default
t = j["timing"]
assert t["touches_planned"] == 16 and 0 < t["plan_ms_max"] < 100, t
PY

# probe --active: a budget of 14 on surface 1; the chosen points lie in the grid's
# footprint and the arm reaches them straight down (approaches.json: exact pitch).
"$tactile" probe --surface 1 --active --budget 14 -o "$tmp/probe" >"$tmp/probe.out"
grep -q "14 approaches" "$tmp/probe.out"
/usr/bin/python3 - "$tmp/probe" <<'PY'
import json, sys
d = sys.argv[1]
a = json.load(open(d + "/active.json"))
assert a["budget"] == 14 and len(a["chosen"]) == 5, a
lo, hi = a["area_mm"]["lo"], a["area_mm"]["hi"]
for c in a["chosen"]:
    x, y = c["xy_mm"]
    assert lo[0] - 1e-9 <= x <= hi[0] + 1e-9 and lo[1] - 1e-9 <= y <= hi[1] + 1e-9, c
ap = json.load(open(d + "/approaches.json"))["approaches"]
assert len(ap) == 14 and all(p["exact_pitch"] for p in ap), ap
PY
# Placed so far out that most candidates are out of reach (and 6 of the 9 seed points):
# with --max-tilt 0 every approach made must be at the exact straight-down pitch.
"$tactile" probe --surface 1 --at 260,0 --active --budget 15 --max-tilt 0 -o "$tmp/far" \
  >"$tmp/far.out"
grep -q "15 approaches (3 seed, 12 chosen" "$tmp/far.out"
/usr/bin/python3 - "$tmp/far" <<'PY'
import json, sys
d = sys.argv[1]
a = json.load(open(d + "/active.json"))
assert 0 < a["reachable_candidates"] < a["candidates"] / 2, a
ap = json.load(open(d + "/approaches.json"))["approaches"]
assert len(ap) == 15 and all(p["exact_pitch"] and p["contact"] for p in ap), ap
PY
# The largest-variance criterion and the value-only integrated score (stop 22's) choose
# other points from the same seed than the default (a touch's value and normal).
"$tactile" probe --surface 1 --active --budget 14 --criterion variance -o "$tmp/var" >/dev/null
"$tactile" probe --surface 1 --active --budget 14 --criterion integrated-value -o "$tmp/val" \
  >/dev/null
/usr/bin/python3 - "$tmp/probe/active.json" "$tmp/var/active.json" "$tmp/val/active.json" <<'PY'
import json, sys
a, b, c = (json.load(open(f)) for f in sys.argv[1:])
assert (a["criterion"], b["criterion"], c["criterion"]) == ("integrated", "variance", "integrated-value")
chosen = [[p["xy_mm"] for p in x["chosen"]] for x in (a, b, c)]
assert chosen[0] != chosen[1] and chosen[0] != chosen[2], chosen
PY
"$tactile" reconstruct --contacts "$tmp/probe/contacts.csv" --method gpis -o "$tmp/probe.stl" \
  >/dev/null
[ -s "$tmp/probe.stl" ]

expect_error "surface" "$tmp/bad" experiment active --surfaces 7 -o "$tmp/bad"
expect_error "fraction" "$tmp/bad" experiment active --fractions 0.5,2 -o "$tmp/bad"
expect_error "criterion" "$tmp/bad4" probe --surface 1 --active --criterion mean -o "$tmp/bad4"
expect_error "criterion" "$tmp/bad5" experiment active --criterion mean -o "$tmp/bad5"
expect_error "budget" "$tmp/bad2" probe --surface 1 --active --budget 4 -o "$tmp/bad2"
expect_error "needs --active" "$tmp/bad3" probe --surface 1 --budget 12 -o "$tmp/bad3"
echo "active: ok"
