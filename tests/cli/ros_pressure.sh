#!/usr/bin/env bash
# Live pressure adjustment over ROS 1 (doc/ros.md, "Pressure node"): `tactile ros session
# --simulated-robot --adjust 5` probes surface 3 at 40 mm, plans a 5-waypoint trajectory on
# the live reconstruction and adjusts it with the tuned integral baseline through the
# simulated robot's servo topic. The waypoints that settle hold the barometer in the band,
# and `tactile trajectory adjust` on the same plan (the pressure env, offline) settles them
# at the same offsets along the normal within 0.5 mm. A barometer silent for 1 s pauses
# the plan (the arm holds) and the waypoint still settles; NaN and out-of-order messages
# and a restarted master leave the adjustment as it was. A saved policy runs on its Eigen
# path in the same loop; a policy for another observation size is refused before anything
# starts. Skips when Debian's rosmaster is absent.
set -euo pipefail
tactile=$1
testdata=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/lib/skip.bash"
source "$(dirname "${BASH_SOURCE[0]}")/lib/expect_error.bash"
require_python "check the adjustment's files"
command -v rosmaster >/dev/null || skip "rosmaster absent (apt-get install python3-rosmaster)"
unset ROS_MASTER_URI
node="$(dirname "$tactile")/tactile_pressure_node"

# session DIR [ARGS...]: surface 3 at 40 mm, as fast as the nodes go, then --adjust.
session() {
  local dir=$1
  shift
  timeout 200 "$tactile" ros session --simulated-robot --surface 3 --spacing 40 --speed 0 \
    -o "$dir" "$@" >"$tmp/stdout" 2>"$tmp/stderr" ||
    { echo "session $* failed:"; cat "$tmp/stdout" "$tmp/stderr"; tail -n 20 "$dir"/logs/*.log; exit 1; }
}

# A policy for another observation size: one line naming the directory, nothing written.
cp -r "$testdata/policies/pressure_tiny" "$tmp/policy8"
echo '{"env": "pressure", "thesis_observation": true}' >"$tmp/policy8/env.json"
tactile=$node expect_error "a policy for observations of size 9" "$tmp/none" --policy "$tmp/policy8" --contacts "$tmp/none.csv" -o "$tmp/none"

run="$tmp/run"
session "$run" --adjust 5
"$tactile" trajectory adjust --plan "$run/trajectory_plan.json" --controller integral \
  -o "$run/offline_adjusted.json" >/dev/null 2>&1
/usr/bin/python3 - "$run" <<'PY'
import json, sys
run = sys.argv[1]
live = json.load(open(run + "/adjusted.json"))
offline = json.load(open(run + "/offline_adjusted.json"))
s = json.load(open(run + "/summary.json"))
assert live["live"] and live["controller"]["kind"] == "integral", live["controller"]
assert s["adjustment"]["settled"] == live["summary"]["settled"], s["adjustment"]
assert live["summary"]["adjusted"] == 5 and live["summary"]["settled"] >= 3, live["summary"]
for w in live["waypoints"]:
    if w["success"]:
        assert 150 <= w["baro"] <= 250 and len(w["log"]) == w["steps"], w
        assert all(150 <= x["baro"] <= 250 for x in w["log"][-3:]), w["log"]
both = [(a, b) for a, b in zip(live["waypoints"], offline["waypoints"])
        if a.get("success") and b.get("success")]
assert len(both) >= 3, (live["summary"], offline["summary"])
for a, b in both:
    assert abs(a["offset_mm"] - b["offset_mm"]) < 0.5, (a["index"], a["offset_mm"], b["offset_mm"])
print("live: %d of 5 settled, offline %d; offsets of %d common ones within 0.5 mm; act %.2f us"
      % (live["summary"]["settled"], offline["summary"]["settled"], len(both),
         live["latency"]["act_us_median"]))
PY
if pgrep -af "tactile_(sim_robot|pressure_node)" | grep -F "$run" >/dev/null; then
  echo "nodes left running"; exit 1
fi

# A dropped topic: the robot leaves /barometer silent for 1 simulated s from just before the
# second step of a waypoint of the run above. The node warns, holds the pose (the same goal
# again) until the barometer is back and settles that waypoint at the clean run's offset.
at=$(/usr/bin/python3 -c "
import json, sys
w = [w for w in json.load(open(sys.argv[1]))['waypoints'] if w.get('steps', 0) >= 4][0]
print(w['index'], w['log'][1]['t'] - 0.05)" "$run/adjusted.json")
dropped="$tmp/dropped"
session "$dropped" --adjust 5 --drop-topic /barometer --drop-at "${at#* }" --drop-for 1
grep -q "/barometer is silent; holding waypoint ${at% *}" "$dropped/logs/pressure_node.log" ||
  { echo "no warning about the silent barometer"; cat "$dropped/logs/pressure_node.log"; exit 1; }
/usr/bin/python3 - "$run/adjusted.json" "$dropped/adjusted.json" "${at% *}" <<'PY'
import json, sys
clean, dropped, k = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), int(sys.argv[3])
a, b = clean["waypoints"][k], dropped["waypoints"][k]
assert b["success"] and 8 <= b["paused_steps"] <= 11, b
assert abs(a["offset_mm"] - b["offset_mm"]) < 0.2, (a["offset_mm"], b["offset_mm"])
assert dropped["summary"]["settled"] == clean["summary"]["settled"], dropped["summary"]
print(f"dropped barometer: waypoint {k} held {b['paused_steps']} steps, settled at "
      f"{b['offset_mm']:.2f} mm (clean {a['offset_mm']:.2f})")
PY

# Bad messages and a restarted master in one session: the robot also sends a NaN IMU
# message and a barometer message stamped a frame late after every 7th frame, and the
# master is stopped 3 s into the probing and started empty. The pressure node's gate drops
# and counts the stale barometer readings; the robot registers its topics again, so the
# pressure node, which starts after the probing, still finds them; the adjustment is the
# clean run's.
faulty="$tmp/faulty"
session "$faulty" --adjust 5 --inject-faults 7 --restart-master-after 3
grep -q "restarting the ROS master" "$tmp/stdout" || { echo "the master was not restarted"; exit 1; }
/usr/bin/python3 - "$run/adjusted.json" "$faulty/adjusted.json" <<'PY'
import json, sys
clean, faulty = (json.load(open(p)) for p in sys.argv[1:])
assert faulty["rejected_messages"]["/barometer"]["out_of_order"] > 0, faulty["rejected_messages"]
for a, b in zip(clean["waypoints"], faulty["waypoints"]):
    assert a["end"] == b["end"] and abs(a["offset_mm"] - b["offset_mm"]) < 1e-9, (a, b)
print("bad messages (%d stale barometer readings rejected) and a restarted master: the same "
      "adjustment" % faulty["rejected_messages"]["/barometer"]["out_of_order"])
PY

# A saved policy in the same loop (the tiny one controls badly: only the path is checked).
policy="$tmp/policy"
session "$policy" --cols 2 --adjust 2 --adjust-policy "$testdata/policies/pressure_tiny"
/usr/bin/python3 - "$policy/adjusted.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))
assert a["controller"]["kind"] == "policy" and a["summary"]["adjusted"] == 2, a["summary"]
assert all(w["steps"] >= 1 for w in a["waypoints"]), a["waypoints"]
assert 0 < a["latency"]["act_us_median"] < 1000, a["latency"]
PY
