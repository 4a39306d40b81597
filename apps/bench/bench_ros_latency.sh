#!/usr/bin/env bash
# Live-session latencies over ROS 1 (doc/ros.md): `tactile ros session --simulated-robot`
# on surface 3 with the thesis' 20 mm grid (3 x 9), at the real sensor rates (--speed 1)
# and as fast as the nodes go (--speed 0), the pressure node's 100 Hz loop at both speeds,
# and the saved-policy step of the pressure node's Eigen path (tactile_bench). Prints the
# summary's latencies:
#   contact_to_published: wall time from the arrival of a contact's first frame at the
#     sensing node to the contact's publication (it includes the hold and the retreat,
#     which the detection needs before it can decide);
#   detection_processing: the sensing node's work per motion (working bag + extraction).
#   bash apps/bench/bench_ros_latency.sh BUILD_DIR [SPEEDS="1 0"]
set -euo pipefail
build=$(realpath "$1")
speeds=${2:-"1 0"}
command -v rosmaster >/dev/null || { echo "rosmaster absent (apt-get install python3-rosmaster)"; exit 77; }
tmp=$(mktemp -d /tmp/tactile_bench_ros.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
unset ROS_MASTER_URI
echo "load average before: $(cut -d" " -f1-3 /proc/loadavg) on $(nproc) cores"
for speed in $speeds; do
  "$build/bin/tactile" ros session --simulated-robot --surface 3 --spacing 20 --speed "$speed" \
    -o "$tmp/s$speed" >/dev/null 2>&1
  /usr/bin/python3 - "$tmp/s$speed/summary.json" "$speed" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
l = s["latency_s"]
c, p = l["contact_to_published"], l["detection_processing"]
print(f"--speed {sys.argv[2]}: {s['contacts']} contacts, {s['motions']} motions, {s['wall_s']:.1f} s; "
      f"contact to published: median {c['median']:.3f} s, p99 {c['p99']:.3f} s (n {c['count']}); "
      f"detection per motion: median {p['median']:.3f} s, p99 {p['p99']:.3f} s, max {p['max']:.3f} s")
PY
done
# The pressure node's loop (doc/ros.md, "Pressure node"): a 2 x 5 grid, then 5 waypoints
# adjusted with the integral baseline, one control step per frame (--adjust-period 0.01: a
# 100 Hz loop) at the real rate and as fast as it goes.
if [ -x "$build/bin/tactile_pressure_node" ]; then
  for speed in $speeds; do
    "$build/bin/tactile" ros session --simulated-robot --surface 3 --spacing 40 --speed "$speed" \
      --adjust 5 --adjust-period 0.01 -o "$tmp/p$speed" >/dev/null 2>&1
    /usr/bin/python3 - "$tmp/p$speed/adjusted.json" "$speed" <<'PY'
import json, sys
a = json.load(open(sys.argv[1]))
l, n = a["latency"], a["summary"]
steps = sum(w.get("steps", 0) + w.get("paused_steps", 0) for w in a["waypoints"])
print(f"--speed {sys.argv[2]} pressure loop at 100 Hz: {n['settled']} of {n['waypoints']} settled, "
      f"{steps} steps; act median {l['act_us_median']:.2f} us, p99 {l['act_us_p99']:.2f} us; "
      f"step (goal to readings) median {1e3 * l['step_wall_s_median']:.2f} ms, "
      f"p99 {1e3 * l['step_wall_s_p99']:.2f} ms")
PY
  done
fi
if [ -x "$build/bin/tactile_bench" ]; then
  "$build/bin/tactile_bench" --benchmark_filter='SavedPolicy' --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true 2>/dev/null | grep -E "median|SavedPolicy" || true
fi
