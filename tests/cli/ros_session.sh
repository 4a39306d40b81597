#!/usr/bin/env bash
# End-to-end over ROS 1 (doc/ros.md): `tactile ros session --simulated-robot` on surface 3
# with a coarse grid starts its own rosmaster, runs the simulated robot, the sensing and the
# probing node and the bag recorder, and writes the mesh, contacts, plan and summary; the
# recorded bag read offline by `tactile reconstruct --recording` gives the same contacts
# (grid indices, positions within 1e-6 mm); a session whose robot also sends NaN and
# out-of-order messages drops and counts them and gives the same contacts; a session whose
# robot leaves the barometer silent for 4 s flags and repeats the motions it overlaps; a
# session whose master is restarted goes on, its nodes registered again; an unstamped
# Float32 barometer gives the same contacts. Skips when Debian's rosmaster is absent.
set -euo pipefail
tactile=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/lib/skip.bash"
source "$(dirname "${BASH_SOURCE[0]}")/lib/expect_error.bash"
require_python "check the session's files"
command -v rosmaster >/dev/null || skip "rosmaster absent (apt-get install python3-rosmaster)"
unset ROS_MASTER_URI  # the session starts its own master on a free port

# session DIR [ARGS...]: a simulated session on surface 3 at 40 mm, recorded into DIR.
session() {
  local dir=$1
  shift
  timeout 300 "$tactile" ros session --simulated-robot --surface 3 --spacing 40 \
    --record "$dir/session.bag" -o "$dir" "$@" >"$tmp/stdout" 2>"$tmp/stderr" ||
    { echo "session $* failed:"; cat "$tmp/stdout" "$tmp/stderr"; tail -n 20 "$dir"/logs/*.log; exit 1; }
}
# same_contacts TOLERANCE A.csv B.csv...: every file has A's grid indices and positions
# (and normals) within TOLERANCE mm.
cat >"$tmp/same_contacts.py" <<'PY'
import csv, sys
tol = float(sys.argv[1])
def rows(p):
    with open(p) as f:
        return [r for r in csv.DictReader(f)]
first = rows(sys.argv[2])
assert first, sys.argv[2]
for other in sys.argv[3:]:
    got = rows(other)
    assert len(got) == len(first), (other, len(got), len(first))
    for a, b in zip(first, got):
        assert (a["row"], a["col"]) == (b["row"], b["col"]), (other, a, b)
        for k in ("x", "y", "z", "nx", "ny", "nz"):
            assert abs(float(a[k]) - float(b[k])) <= tol, (other, k, a, b)
print(f"{len(first)} contacts agree with {len(sys.argv) - 3} other file(s)")
PY
# offline DIR: the recorded bag read by `tactile reconstruct --recording` (the joint and
# barometer topics found by their types) into DIR/offline.csv.
offline() {
  "$tactile" reconstruct --recording "$1/session.bag" --grid "$1/plan.json" \
    --contacts-out "$1/offline.csv" -o "$1/offline.stl" >/dev/null
}

# Bad input before anything starts: one line, exit 2, nothing written.
set +e
"$tactile" ros session --simulated-robot --drop-topic /bogus -o "$tmp/bad" 2>"$tmp/err" >/dev/null
rc=$?
set -e
{ [ "$rc" -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && [ ! -e "$tmp/bad" ] &&
  grep -q "drop-topic: '/bogus' is not one of" "$tmp/err"; } ||
  { echo "bad --drop-topic: rc $rc"; cat "$tmp/err"; exit 1; }

# A node against a master that never answers: one line after --master-timeout, exit 2.
set +e
ROS_MASTER_URI=http://127.0.0.1:9/ timeout 20 "$(dirname "$tactile")/tactile_sim_robot" --surface 3 \
  --master-timeout 1 2>"$tmp/err" >/dev/null
rc=$?
set -e
{ [ "$rc" -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
  grep -q "ROS master: no master at http://127.0.0.1:9/ within 1 s" "$tmp/err"; } ||
  { echo "unreachable master: rc $rc"; cat "$tmp/err"; exit 1; }

run="$tmp/run"
session "$run" --speed 4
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
assert s["sensor_gaps"] == [] and s["master_restarts"] == 0, s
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
# The offline path on the recorded bag: the same contacts.
offline "$run"
/usr/bin/python3 "$tmp/same_contacts.py" 1e-6 "$run/contacts.csv" "$run/offline.csv"

# An unstamped barometer (std_msgs/Float32 counts, --baro-type float32): the sensing node
# gives the k-th message the k-th IMU message's stamp and finds the stamped session's
# contacts exactly, as fast as the nodes go. The recorder takes stamped messages only, so a
# recorded float32 session is refused.
expect_error "baro-type: float32 works for the probing alone" "$tmp/f32bad" ros session \
  --simulated-robot --baro-type float32 --record "$tmp/f32bad/s.bag" -o "$tmp/f32bad"
timeout 300 "$tactile" ros session --simulated-robot --surface 3 --spacing 40 --speed 0 \
  --baro-type float32 -o "$tmp/f32" >"$tmp/stdout" 2>"$tmp/stderr" ||
  { cat "$tmp/stdout" "$tmp/stderr"; tail -n 20 "$tmp/f32"/logs/*.log; exit 1; }
/usr/bin/python3 "$tmp/same_contacts.py" 1e-9 "$run/contacts.csv" "$tmp/f32/contacts.csv"

# Bad messages: the simulated robot also sends, every 7th frame, an IMU message with a NaN
# and a barometer message stamped one frame late. The sensing node and the recorder drop
# and count them, so the session gives the clean run's contacts, live and offline.
faulty="$tmp/faulty"
session "$faulty" --speed 4 --inject-faults 7
offline "$faulty"
/usr/bin/python3 - "$faulty/summary.json" <<'PY'
import json, sys
rejected = json.load(open(sys.argv[1]))["rejected_messages"]
assert rejected["/imu/data_raw"]["non_finite"] > 0, rejected
assert rejected["/barometer"]["out_of_order"] > 0, rejected
assert rejected["/imu/mag"] == {"non_finite": 0, "out_of_order": 0}, rejected
print("faults dropped:", json.dumps(rejected))
PY
/usr/bin/python3 "$tmp/same_contacts.py" 1e-9 "$run/contacts.csv" "$faulty/contacts.csv" \
  "$faulty/offline.csv"

# A dropped topic: the robot leaves /barometer silent for 4 simulated seconds, across the
# end of the second motion. The sensing node warns, stops waiting for it after --stall
# (2 s wall) and flags the motions the silence overlaps; the probing node probes that point
# again (twice: the retry starts inside the silence) instead of trusting interpolated
# pressure. No crash, every contact, and the bag still gives the live contacts offline.
dropped="$tmp/dropped"
session "$dropped" --speed 0 --drop-topic /barometer --drop-at 16 --drop-for 4
grep -q "/barometer was silent for 4.0" "$dropped/logs/sensing_node.log" ||
  { echo "no warning about the silent topic"; cat "$dropped/logs/sensing_node.log"; exit 1; }
grep -q "/barometer has not reached the end of motion" "$dropped/logs/sensing_node.log" ||
  { echo "no warning about the stalled motion"; cat "$dropped/logs/sensing_node.log"; exit 1; }
offline "$dropped"
/usr/bin/python3 - "$dropped" <<'PY'
import json, sys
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
print(f"dropped topic: {len(flagged)} flagged motions, {s['motions']} motions for {n} points")
PY
/usr/bin/python3 "$tmp/same_contacts.py" 1e-6 "$dropped/contacts.csv" "$dropped/offline.csv"

# A restarted master: the session stops its rosmaster 8 s into the probing and starts an
# empty one on the same port. The nodes keep their peer connections, notice the master
# coming back and register their topics again (each log says how many the master took).
restarted="$tmp/restarted"
session "$restarted" --speed 4 --restart-master-after 8
grep -q "restarting the ROS master" "$tmp/stdout" || { echo "the master was not restarted"; exit 1; }
for n in sim_robot sensing_node probing_node bag_recorder; do
  grep -Eq "the ROS master is back: registered ([0-9]+) of \1 topics again" "$restarted/logs/$n.log" ||
    { echo "$n did not register again:"; cat "$restarted/logs/$n.log"; exit 1; }
done
offline "$restarted"
/usr/bin/python3 - "$restarted/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
n = s["grid"]["rows"] * s["grid"]["cols"]
assert s["master_restarts"] == 1, s["master_restarts"]
assert s["contacts"] == n and s["failures"] == [], s
print(f"restarted master: {s['motions']} motions, {len(s['sensor_gaps'])} sensor gaps")
PY
/usr/bin/python3 "$tmp/same_contacts.py" 1e-6 "$restarted/contacts.csv" "$restarted/offline.csv"
