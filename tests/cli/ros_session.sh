#!/usr/bin/env bash
# End-to-end over ROS 1 (doc/ros.md): `tactile ros session --simulated-robot` on surface 3
# with a coarse grid starts its own rosmaster, runs the simulated robot, the sensing and the
# probing node and the bag recorder, and writes the mesh, contacts, plan and summary; the
# recorded bag read offline by `tactile reconstruct --recording` gives the same contacts
# (grid indices, positions within 1e-6 mm); a session whose robot also sends NaN and
# out-of-order messages drops and counts them and gives the same contacts; a session whose
# robot leaves the barometer silent for 4 s flags and repeats the motions it overlaps; a
# session whose master is restarted goes on, its nodes registered again. Skips when
# Debian's rosmaster is absent.
set -euo pipefail
tactile=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/lib/skip.bash"
require_python "check the session's files"
command -v rosmaster >/dev/null || skip "rosmaster absent (apt-get install python3-rosmaster)"
unset ROS_MASTER_URI  # the session starts its own master on a free port

run="$tmp/run"
timeout 300 "$tactile" ros session --simulated-robot --surface 3 --spacing 40 --speed 4 \
  --record "$run/session.bag" -o "$run" >"$tmp/stdout" 2>"$tmp/stderr" ||
  { echo "session failed:"; cat "$tmp/stdout" "$tmp/stderr"; tail -n 20 "$run"/logs/*.log; exit 1; }
for f in surface.stl contacts.csv plan.json summary.json session.bag; do
  [ -s "$run/$f" ] || { echo "missing $f"; ls -l "$run"; exit 1; }
done
/usr/bin/python3 - "$run" <<'PY'
import json, sys
run = sys.argv[1]
s = json.load(open(run + "/summary.json"))
plan = json.load(open(run + "/plan.json"))
n = s["grid"]["rows"] * s["grid"]["cols"]
assert s["contacts"] == n, s
assert s["failures"] == [], s
assert s["truth"]["mean_unsigned_c2m_mm"] < 2.0, s["truth"]
assert s["latency_s"]["contact_to_published"]["count"] >= n, s["latency_s"]
# The marker shows the signed distance to the truth on a diverging map whose range is the
# largest |distance| of the vertices: the session's own (unsigned) maximum, up to the float
# rounding of the vertices in surface.stl, which the session measures (1e-5 mm here).
m = s["marker_colour"]
assert m["by"] == "signed_distance_mm" and m["map"] == "diverging", m
assert m["low"] == -m["high"] and abs(m["high"] - s["truth"]["max_unsigned_c2m_mm"]) < 1e-4, (m, s)
PY
# Nothing the session started is left running.
if pgrep -af "tactile_(sensing_node|probing_node|bag_recorder)" | grep -F "$run" >/dev/null; then
  echo "nodes left running"; exit 1
fi

# The offline path on the recorded bag: the same contacts, the joint and barometer topics
# found by their types.
"$tactile" reconstruct --recording "$run/session.bag" --grid "$run/plan.json" \
  --contacts-out "$tmp/offline.csv" -o "$tmp/offline.stl" >/dev/null
/usr/bin/python3 - "$run/contacts.csv" "$tmp/offline.csv" <<'PY'
import csv, sys
def rows(p):
    with open(p) as f:
        return [r for r in csv.DictReader(f)]
live, off = rows(sys.argv[1]), rows(sys.argv[2])
assert len(live) == len(off) and live, (len(live), len(off))
for a, b in zip(live, off):
    assert (a["row"], a["col"]) == (b["row"], b["col"]), (a, b)
    for k in ("x", "y", "z"):
        assert abs(float(a[k]) - float(b[k])) <= 1e-6, (k, a, b)
print(f"{len(live)} contacts agree")
PY

# Bad messages: the simulated robot also sends, every 7th frame, an IMU message with a NaN
# and a barometer message stamped one frame late. The sensing node and the recorder drop
# and count them, so the session gives the clean run's contacts, live and offline.
faulty="$tmp/faulty"
timeout 300 "$tactile" ros session --simulated-robot --surface 3 --spacing 40 --speed 4 \
  --inject-faults 7 --record "$faulty/session.bag" -o "$faulty" >"$tmp/stdout" 2>"$tmp/stderr" ||
  { echo "faulty session failed:"; cat "$tmp/stdout" "$tmp/stderr"; tail -n 20 "$faulty"/logs/*.log; exit 1; }
"$tactile" reconstruct --recording "$faulty/session.bag" --grid "$faulty/plan.json" \
  --contacts-out "$tmp/faulty_offline.csv" -o "$tmp/faulty_offline.stl" >/dev/null
/usr/bin/python3 - "$faulty/summary.json" "$run/contacts.csv" "$faulty/contacts.csv" \
  "$tmp/faulty_offline.csv" <<'PY'
import csv, json, sys
s = json.load(open(sys.argv[1]))
rejected = s["rejected_messages"]
assert rejected["/imu/data_raw"]["non_finite"] > 0, rejected
assert rejected["/barometer"]["out_of_order"] > 0, rejected
assert rejected["/imu/mag"] == {"non_finite": 0, "out_of_order": 0}, rejected
def rows(p):
    with open(p) as f:
        return [r for r in csv.DictReader(f)]
clean = rows(sys.argv[2])
for other in sys.argv[3:]:
    got = rows(other)
    assert len(got) == len(clean), (other, len(got), len(clean))
    for a, b in zip(clean, got):
        assert (a["row"], a["col"]) == (b["row"], b["col"]), (a, b)
        for k in ("x", "y", "z", "nx", "ny", "nz"):
            assert abs(float(a[k]) - float(b[k])) <= 1e-9, (other, k, a, b)
print("faults dropped:", json.dumps(rejected))
PY

# A dropped topic: the robot leaves /barometer silent for 4 simulated seconds, across the
# end of the second motion. The sensing node warns, stops waiting for it after --stall
# (2 s wall) and flags the motions the silence overlaps; the probing node probes that point
# again (twice: the retry starts inside the silence) instead of trusting interpolated
# pressure. No crash, every contact, and the bag still gives the live contacts offline.
dropped="$tmp/dropped"
timeout 300 "$tactile" ros session --simulated-robot --surface 3 --spacing 40 --speed 0 \
  --drop-topic /barometer --drop-at 16 --drop-for 4 --record "$dropped/session.bag" \
  -o "$dropped" >"$tmp/stdout" 2>"$tmp/stderr" ||
  { echo "session with a dropped topic failed:"; cat "$tmp/stdout" "$tmp/stderr"; tail -n 20 "$dropped"/logs/*.log; exit 1; }
grep -q "/barometer was silent for 4.0" "$dropped/logs/sensing_node.log" ||
  { echo "no warning about the silent topic"; cat "$dropped/logs/sensing_node.log"; exit 1; }
grep -q "/barometer has not reached the end of motion" "$dropped/logs/sensing_node.log" ||
  { echo "no warning about the stalled motion"; cat "$dropped/logs/sensing_node.log"; exit 1; }
"$tactile" reconstruct --recording "$dropped/session.bag" --grid "$dropped/plan.json" \
  --contacts-out "$tmp/dropped_offline.csv" -o "$tmp/dropped_offline.stl" >/dev/null
/usr/bin/python3 - "$dropped" "$tmp/dropped_offline.csv" <<'PY'
import csv, json, sys
run = sys.argv[1]
s = json.load(open(run + "/summary.json"))
n = s["grid"]["rows"] * s["grid"]["cols"]
gaps = s["sensor_gaps"]
assert len(gaps) == 1 and gaps[0]["topic"] == "/barometer" and not gaps[0]["open"], gaps
assert 3.9 < gaps[0]["silent_s"] < 4.1, gaps
assert s["contacts"] == n and s["failures"] == [], s
assert s["motions"] >= n + 1, s["motions"]       # the flagged point was probed again
visits = json.load(open(run + "/probing.json"))["visits"]
flagged = [v for v in visits if v["sensor_gaps"] > 0]
assert flagged and all(not v["contact"] for v in flagged), flagged
def rows(p):
    with open(p) as f:
        return [r for r in csv.DictReader(f)]
live, off = rows(run + "/contacts.csv"), rows(sys.argv[2])
assert len(live) == len(off) == n, (len(live), len(off))
for a, b in zip(live, off):
    assert (a["row"], a["col"]) == (b["row"], b["col"]), (a, b)
    for k in ("x", "y", "z"):
        assert abs(float(a[k]) - float(b[k])) <= 1e-6, (k, a, b)
print(f"dropped topic: {len(flagged)} flagged motions, {s['motions']} motions for {n} points")
PY

# A restarted master: the session stops its rosmaster 8 s into the probing and starts an
# empty one on the same port. The nodes keep their peer connections, notice the master
# coming back and register their topics again (each log says how many the master took).
restarted="$tmp/restarted"
timeout 300 "$tactile" ros session --simulated-robot --surface 3 --spacing 40 --speed 4 \
  --restart-master-after 8 --record "$restarted/session.bag" -o "$restarted" \
  >"$tmp/stdout" 2>"$tmp/stderr" ||
  { echo "session with a restarted master failed:"; cat "$tmp/stdout" "$tmp/stderr"; tail -n 20 "$restarted"/logs/*.log; exit 1; }
grep -q "restarting the ROS master" "$tmp/stdout" || { echo "the master was not restarted"; exit 1; }
for n in sim_robot sensing_node probing_node bag_recorder; do
  grep -Eq "the ROS master is back: registered ([0-9]+) of \1 topics again" "$restarted/logs/$n.log" ||
    { echo "$n did not register again:"; cat "$restarted/logs/$n.log"; exit 1; }
done
"$tactile" reconstruct --recording "$restarted/session.bag" --grid "$restarted/plan.json" \
  --contacts-out "$tmp/restarted_offline.csv" -o "$tmp/restarted_offline.stl" >/dev/null
/usr/bin/python3 - "$restarted" "$tmp/restarted_offline.csv" <<'PY'
import csv, json, sys
run = sys.argv[1]
s = json.load(open(run + "/summary.json"))
n = s["grid"]["rows"] * s["grid"]["cols"]
assert s["master_restarts"] == 1, s["master_restarts"]
assert s["contacts"] == n and s["failures"] == [], s
def rows(p):
    with open(p) as f:
        return [r for r in csv.DictReader(f)]
live, off = rows(run + "/contacts.csv"), rows(sys.argv[2])
assert len(live) == len(off) == n, (len(live), len(off))
for a, b in zip(live, off):
    assert (a["row"], a["col"]) == (b["row"], b["col"]), (a, b)
    for k in ("x", "y", "z"):
        assert abs(float(a[k]) - float(b[k])) <= 1e-6, (k, a, b)
print(f"restarted master: {s['motions']} motions, {len(s['sensor_gaps'])} sensor gaps")
PY
