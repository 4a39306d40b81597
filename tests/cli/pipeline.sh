#!/usr/bin/env bash
# End-to-end: tactile pipeline --quick, further reduced by a configuration file: every table
# and figure exists and is non-trivial; a second run reuses every stage within seconds; a
# changed parameter reruns only the stages that depend on it; a bad key or value is one line
# naming the key and what it accepts, exit 2, before any stage runs.
set -euo pipefail
tactile=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
py=/usr/bin/python3
source "$(dirname "${BASH_SOURCE[0]}")/lib/skip.bash"
require_python "check the reports"

cat >"$tmp/ci.yaml" <<'YAML'
# smaller than --quick: one surface, coarse meshes, few samples, two PPO updates
surfaces:
  names: "3"
  resolution_mm: 3
evaluation:
  points: 1000
reconstruction:
  compare_method: none
sensitivity:
  surfaces: "3"
  spacings_mm: "25,30"
  tilts_deg: "0,4"
rl:
  iterations: 2
  n_steps: 256
  eval_episodes: 2
pressure:
  iterations: 4
  eval_episodes: 5
texture:
  runs: 2
  val_runs: 1
  epochs: 2
  patience: 1
YAML

expect_config_error() {  # expect_config_error PATTERN CONFIG-TEXT
  printf '%s\n' "$2" >"$tmp/bad.yaml"
  set +e
  "$tactile" pipeline --quick --config "$tmp/bad.yaml" -o "$tmp/bad-run" 2>"$tmp/stderr" >/dev/null
  local rc=$?
  set -e
  [ "$rc" -eq 2 ] || { echo "expected exit 2, got $rc for: $2"; cat "$tmp/stderr"; exit 1; }
  [ "$(wc -l <"$tmp/stderr")" -eq 1 ] || { echo "expected one line:"; cat "$tmp/stderr"; exit 1; }
  grep -q -- "$1" "$tmp/stderr" || { echo "stderr lacks '$1':"; cat "$tmp/stderr"; exit 1; }
  [ ! -e "$tmp/bad-run" ] || { echo "a stage ran despite the bad configuration"; exit 1; }
}
expect_config_error "unknown key 'probing.spacng_mm'" "probing: {spacng_mm: 20}"
expect_config_error "key 'reconstruction.method' must be one of hermite, thesis, coons" \
  "reconstruction: {method: nurbs}"
expect_config_error "key 'probing.spacing_mm' must be a number from 5 to 60" "probing.spacing_mm: 0"
expect_config_error "key 'surfaces.names' must be comma-separated surface numbers" "surfaces: {names: '1,7'}"

# --print-config is valid YAML that the pipeline reads back unchanged.
"$tactile" pipeline --quick --print-config >"$tmp/printed.yaml"
grep -q 'spacing_mm: 20' "$tmp/printed.yaml"
"$tactile" pipeline --quick --config "$tmp/printed.yaml" --print-config | cmp - "$tmp/printed.yaml"

run() {  # run RUN-FOLDER [CONFIG]: the pipeline's wall time in milliseconds on stdout
  local start end
  start=$(date +%s%N)
  "$tactile" pipeline --quick --config "${2:-$tmp/ci.yaml}" -o "$1" 2>"$tmp/progress.txt" >/dev/null ||
    { cat "$tmp/progress.txt"; exit 1; }
  end=$(date +%s%N)
  echo $(((end - start) / 1000000))
}
status_of() {  # status_of RUN STAGE: ran or reused
  "$py" -c 'import json,sys; print({s["name"]: s["status"] for s in json.load(open(sys.argv[1]))["stages"]}[sys.argv[2]])' \
    "$1/run.json" "$2"
}

first=$(run "$tmp/run")
for f in config.yaml run.json report.html tables/table-5.1.md tables/table-5.1.json \
  tables/sensitivity.md tables/sensitivity.json tables/rl-reach.md tables/rl-reach.json \
  tables/table-5.2.md tables/table-5.2.json tables/table-5.3.md tables/table-5.3.json \
  figures/figure-5.1.png figures/surface3_kinect_c2m.png figures/mug_tactile_c2m.png \
  figures/surface3_c2m.png figures/sensitivity_spacing.png figures/sensitivity_orientation.png \
  figures/rl_reach_training.png tables/rl-pressure.md tables/rl-pressure.json \
  figures/reward_curve.png figures/episode_length_curve.png tables/table-5.4.md \
  tables/table-5.4.json tables/section-5.5.md tables/section-5.5.json \
  figures/confusion-adjusted-plain.png figures/fig-5.7-baro-adjusted.png; do
  [ -s "$tmp/run/$f" ] || { echo "missing or empty: $f"; exit 1; }
done
for f in "$tmp"/run/figures/*.png; do
  [ "$(stat -c %s "$f")" -gt 5000 ] || { echo "trivially small figure: $f"; exit 1; }
  head -c 8 "$f" | od -An -tx1 | grep -q '89 50 4e 47' || { echo "not a PNG: $f"; exit 1; }
done
grep -q '| 3 |' "$tmp/run/tables/table-5.1.md" || { echo "Table 5.1 lacks surface 3's row"; exit 1; }
grep -q 'Thesis' "$tmp/run/tables/table-5.1.md"
"$py" - "$tmp/run" <<'PY'
import json, sys
run = sys.argv[1]
t = json.load(open(run + "/tables/table-5.1.json"))
row = t["rows"][0]
assert "error" not in row, row.get("error")
assert 0 < row["c2m"]["mean"] < 5, row["c2m"]
s = json.load(open(run + "/tables/sensitivity.json"))
assert len(json.dumps(s)) > 200
info = json.load(open(run + "/run.json"))
assert info["seed"] == 1 and info["toolkit"]["version"] and info["compiler"]
assert [x["status"] for x in info["stages"]] == ["ran"] * len(info["stages"]), info["stages"]
p = json.load(open(run + "/tables/rl-pressure.json"))
assert p["policy"]["episodes"] == 5 and 0 <= p["policy"]["mean_episode_reward"] <= 50, p
assert 0 < p["baselines"]["integral"]["mean_episode_reward"] <= 50, p["baselines"]
s55 = json.load(open(run + "/tables/section-5.5.json"))
assert all(0 <= s55[c][h] <= 1 for c in ("adjusted", "unadjusted") for h in ("plain", "encoder")), s55
t54 = json.load(open(run + "/tables/table-5.4.json"))
assert t54["rows"][0]["adjustment"]["aligned"] > 0 and 0 < t54["rows"][0]["c2m"]["mean"] < 5, t54
PY
grep -q 'data:image/png;base64,' "$tmp/run/report.html"
! grep -q 'src="http' "$tmp/run/report.html" || { echo "report loads from the network"; exit 1; }

second=$(run "$tmp/run")
for stage in table-5.1 sensitivity table-5.2 table-5.3 rl-reach rl-pressure table-5.4 section-5.5; do
  [ "$(status_of "$tmp/run" $stage)" = reused ] || { echo "second run did not reuse $stage"; exit 1; }
done
[ "$second" -lt 10000 ] || { echo "second run took $second ms"; exit 1; }

# One PPO parameter changed: only the PPO stage runs again.
sed 's/iterations: 2/iterations: 3/' "$tmp/ci.yaml" >"$tmp/ci3.yaml"
run "$tmp/run" "$tmp/ci3.yaml" >/dev/null
[ "$(status_of "$tmp/run" rl-reach)" = ran ] || { echo "rl-reach was not rerun"; exit 1; }
[ "$(status_of "$tmp/run" table-5.1)" = reused ] || { echo "table-5.1 was rerun"; exit 1; }
[ "$(status_of "$tmp/run" sensitivity)" = reused ] || { echo "sensitivity was rerun"; exit 1; }
[ "$(status_of "$tmp/run" table-5.2)" = reused ] || { echo "table-5.2 was rerun"; exit 1; }
[ "$(status_of "$tmp/run" rl-pressure)" = reused ] || { echo "rl-pressure was rerun"; exit 1; }
grep -q 'iterations: 3' "$tmp/run/config.yaml"
# A Kinect parameter: only the two Kinect stages run again.
sed 's/iterations: 2/iterations: 3/' "$tmp/ci.yaml" >"$tmp/ci4.yaml"
printf 'kinect:\n  distance_mm: 800\n' >>"$tmp/ci4.yaml"
run "$tmp/run" "$tmp/ci4.yaml" >/dev/null
[ "$(status_of "$tmp/run" table-5.2)" = ran ] || { echo "table-5.2 was not rerun"; exit 1; }
[ "$(status_of "$tmp/run" table-5.3)" = ran ] || { echo "table-5.3 was not rerun"; exit 1; }
[ "$(status_of "$tmp/run" table-5.1)" = reused ] || { echo "table-5.1 was rerun"; exit 1; }
[ "$(status_of "$tmp/run" rl-reach)" = reused ] || { echo "rl-reach was rerun"; exit 1; }
[ "$(status_of "$tmp/run" table-5.4)" = reused ] || { echo "table-5.4 was rerun"; exit 1; }
# A damaged stage output is noticed by its content hash and the stage runs again.
echo damaged >>"$tmp/run/stages/sensitivity/sensitivity.md"
run "$tmp/run" "$tmp/ci3.yaml" >/dev/null
[ "$(status_of "$tmp/run" sensitivity)" = ran ] || { echo "a damaged stage was reused"; exit 1; }
echo "pipeline: first run ${first} ms, second ${second} ms"
