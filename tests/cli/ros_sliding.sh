#!/usr/bin/env bash
# Live sliding over ROS 1 (doc/ros.md, "Sliding node"): `tactile ros session
# --simulated-robot --surface 3a --adjust 5 --adjust-start 100,-10 --slide-model M` probes
# texture 3a, adjusts five waypoints from the start of the model's first training path,
# slides through the settled poses (the simulated robot's sliding simulator) and classifies
# the texture frame by frame. The live windows equal `tactile texture classify
# --recording` on the slide's frames (slide.csv), also when the robot sends NaN and
# out-of-order messages; a magnetometer silent for 0.5 s costs its frames and a warning; a
# model for other channels and a slide without adjustment are refused with one line. Skips when Debian's rosmaster is absent.
set -euo pipefail
tactile=$1
testdata=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/lib/skip.bash"
source "$(dirname "${BASH_SOURCE[0]}")/lib/expect_error.bash"
require_python "check the slide's files"
command -v rosmaster >/dev/null || skip "rosmaster absent (apt-get install python3-rosmaster)"
unset ROS_MASTER_URI
model="$testdata/textures/sliding_lstm"

expect_error "slide-model: needs --adjust 2 or more" "$tmp/bad" ros session --simulated-robot \
  --surface 3a --slide-model "$model" -o "$tmp/bad"
# A model for other channels (a, b): refused by the node before it touches ROS.
echo '{"format": "tactile-trajectory-adjusted", "waypoints": [
  {"success": true, "pose_i": [0, 0.1, 0.5, 0.9]}, {"success": true, "pose_i": [0, 0.1, 0.5, 1.0]}]}' \
  >"$tmp/adjusted.json"
tactile="$(dirname "$tactile")/tactile_sliding_node" expect_error "no column 'a'" "$tmp/none" \
  --adjusted "$tmp/adjusted.json" --model "$testdata/textures/model" -o "$tmp/none"

run="$tmp/run"
timeout 240 "$tactile" ros session --simulated-robot --surface 3a --spacing 40 --speed 0 \
  --adjust 5 --adjust-start 100,-10 --slide-model "$model" -o "$run" \
  >"$tmp/stdout" 2>"$tmp/stderr" ||
  { cat "$tmp/stdout" "$tmp/stderr"; tail -n 20 "$run"/logs/*.log; exit 1; }
for f in adjusted.json slide.csv texture.csv sliding.json summary.json; do
  [ -s "$run/$f" ] || { echo "missing $f"; ls -l "$run"; exit 1; }
done
"$tactile" texture classify --model "$model" --recording "$run/slide.csv" --format series-csv \
  -o "$tmp/offline.csv" 2>/dev/null
/usr/bin/python3 - "$run" "$tmp/offline.csv" <<'PY'
import csv, json, sys
run, offline = sys.argv[1], sys.argv[2]
live = list(csv.DictReader(open(run + "/texture.csv")))
off = list(csv.DictReader(open(offline)))
assert live and len(live) == len(off), (len(live), len(off))
for a, b in zip(live, off):
    assert (a["first_frame"], a["last_frame"], a["label"]) == (b["first_frame"], b["last_frame"], b["label"]), (a, b)
    for k in a:
        if k.startswith("p_"):
            assert abs(float(a[k]) - float(b[k])) < 1e-5, (k, a, b)
s = json.load(open(run + "/summary.json"))
t = s["texture"]
assert t["truth"] == "3a" and t["windows"] == len(live), t
assert abs(sum(t["mean_probabilities"].values()) - 1.0) < 1e-4, t
sliding = json.load(open(run + "/sliding.json"))
assert sliding["poses"] >= 2 and sliding["unmatched_messages"] == 0, sliding
print(f"{len(live)} live windows equal the offline ones; label {t['label']} (truth 3a), "
      f"mean p {json.dumps(t['mean_probabilities'])}")
PY

# Bad messages (a NaN IMU message and a barometer message a frame late after every 7th
# frame): the sliding node's gates drop and count them and the windows are the clean run's.
faulty="$tmp/faulty"
timeout 240 "$tactile" ros session --simulated-robot --surface 3a --spacing 40 --speed 0 \
  --adjust 5 --adjust-start 100,-10 --slide-model "$model" --inject-faults 7 -o "$faulty" \
  >"$tmp/stdout" 2>"$tmp/stderr" ||
  { cat "$tmp/stdout" "$tmp/stderr"; tail -n 20 "$faulty"/logs/*.log; exit 1; }
/usr/bin/python3 - "$run" "$faulty" <<'PY'
import json, sys
clean, faulty = sys.argv[1], sys.argv[2]
r = json.load(open(faulty + "/sliding.json"))["rejected_messages"]
assert r["/imu/data_raw"]["non_finite"] > 0 and r["/barometer"]["out_of_order"] > 0, r
assert open(clean + "/texture.csv").read() == open(faulty + "/texture.csv").read()
print("bad messages:", json.dumps(r), "- the same windows")
PY

# A silent topic: the magnetometer drops out for 0.5 s in the middle of the slide. The
# sliding node warns, its frames skip that stretch (the other topics' messages go unmatched)
# and the slide is classified on the rest.
at=$(/usr/bin/python3 -c "
import csv, sys
t = [float(r['t']) for r in csv.DictReader(open(sys.argv[1]))]
print(t[len(t) // 2])" "$run/slide.csv")
silent="$tmp/silent"
timeout 240 "$tactile" ros session --simulated-robot --surface 3a --spacing 40 --speed 0 \
  --adjust 5 --adjust-start 100,-10 --slide-model "$model" --drop-topic /imu/mag \
  --drop-at "$at" --drop-for 0.5 -o "$silent" >"$tmp/stdout" 2>"$tmp/stderr" ||
  { cat "$tmp/stdout" "$tmp/stderr"; tail -n 20 "$silent"/logs/*.log; exit 1; }
grep -q "frames lost on a sensor topic" "$silent/logs/sliding_node.log" ||
  { echo "no warning about the lost frames"; cat "$silent/logs/sliding_node.log"; exit 1; }
/usr/bin/python3 - "$run/sliding.json" "$silent/sliding.json" <<'PY'
import json, sys
clean, silent = (json.load(open(p)) for p in sys.argv[1:])
lost = clean["frames"] - silent["frames"]
assert 55 <= lost <= 65 and silent["unmatched_messages"] >= 3 * lost, (clean, silent)
assert silent["windows"] >= 1, silent
print(f"silent magnetometer: {lost} frames lost, {silent['unmatched_messages']} unmatched "
      f"messages, {silent['windows']} windows, label {silent['label']}")
PY
