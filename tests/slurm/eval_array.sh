#!/usr/bin/env bash
# scripts/slurm/eval-array.sbatch on a real Slurm: starts a single-node cluster on localhost
# (munged, slurmctld and slurmd from Debian's munge and slurm-wlm, a generated slurm.conf in
# a temporary folder: proctrack/linuxproc, task/none, no cgroups, no accounting), submits a
# 20-pair manifest as a 4-task array plus the dependent merge, waits (bounded), checks the
# merge against the serial run (table byte for byte, per-pair JSON without timings); then
# the same for a seed study (scripts/slurm/seeds-array.sbatch: `experiment table-5.1
# --seeds 4` in 2 shards, seeds.md and seeds.json byte for byte); and stops every daemon it
# started. Exits 77 (ctest: skipped) with the reason where Slurm
# cannot start: not root, a package missing, a daemon that does not come up.
#   bash tests/slurm/eval_array.sh TACTILE_BINARY TESTDATA_DIR
set -uo pipefail
tactile=$(realpath "$1")
data=$(realpath "$2")
here=$(cd "$(dirname "$0")" && pwd)
script=$here/../../scripts/slurm/eval-array.sbatch
skip() { echo "SKIP: $*"; exit 77; }

source "$here/lib/local_cluster.bash"
tmp=$(mktemp -d /tmp/tactile_slurm.XXXXXX)
chmod 755 "$tmp"
# (A second rm: a slurmstepd may still write its last file when slurmd is gone.)
trap 'stop_local_slurm; rm -rf "$tmp" 2>/dev/null || { sleep 2; rm -rf "$tmp"; }' EXIT
start_local_slurm "$tmp" || skip "$slurm_reason"

# 20 pairs of the thesis surfaces (mesh vs mesh, sampled with fixed seeds).
m=$tmp/manifest.json
{
  echo '{"pairs": ['
  for i in $(seq 1 20); do
    r=$(( (i - 1) % 5 + 1 )) c=$(( (i + i / 5) % 5 + 1 ))
    [ "$i" -eq 1 ] || echo ','
    printf '{"name": "pair %02d", "reference": "%s/surfaces/surface%d.stl", "compared": "%s/surfaces/surface%d.stl"}' \
      "$i" "$data" "$r" "$data" "$c"
  done
  echo ']}'
} >"$m"
opts=(--sample 1000 --reference-sample 2000 --metrics c2m,c2c --threads 1)
"$tactile" eval --manifest "$m" "${opts[@]}" --json "$tmp/serial.json" --table "$tmp/serial.md" \
  -q >/dev/null || { echo "FAIL: serial run"; exit 1; }

ids=$(cd "$tmp" && TACTILE=$tactile bash "$script" "$m" "$tmp/out" 4 "${opts[@]}") ||
  { echo "FAIL: submission"; exit 1; }
echo "submitted: array and merge jobs $ids"
wait_for_jobs "$ids" 300 || { echo "FAIL: jobs still queued after 300 s"; squeue; exit 1; }
[ -f "$tmp/out/all.md" ] || {
  echo "FAIL: no merged table"; cat "$tmp/out/"*.log 2>/dev/null | tail -20; exit 1
}
cmp "$tmp/serial.md" "$tmp/out/all.md" || { echo "FAIL: merged table differs"; exit 1; }
/usr/bin/python3 - "$tmp/serial.json" "$tmp/out/all.json" <<'PY' || exit 1
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
strip = lambda j: [{k: v for k, v in p.items() if k != "timings_s"} for p in j["pairs"]]
if strip(a) != strip(b):
    print("FAIL: merged JSON differs from the serial run"); sys.exit(1)
PY
echo "slurm eval array: 20 pairs in 4 shards, merge equals the serial run"

# A seed study through scripts/slurm/seeds-array.sbatch: 4 seeds of a small table-5.1 in
# 2 array tasks and the merge, against the same study run serially.
study=(experiment table-5.1 --surfaces 1 --spacing 30 --resolution 2 --eval-samples 1000
  --compare-method none --threads 1 --seeds 4)
"$tactile" "${study[@]}" -o "$tmp/seeds_serial" >/dev/null 2>&1 || { echo "FAIL: serial study"; exit 1; }
ids=$(cd "$tmp" && TACTILE=$tactile bash "$here/../../scripts/slurm/seeds-array.sbatch" \
  "$tmp/seeds" 2 "${study[@]}") || { echo "FAIL: study submission"; exit 1; }
echo "submitted: seed study array and merge jobs $ids"
wait_for_jobs "$ids" 300 || { echo "FAIL: study jobs still queued after 300 s"; squeue; exit 1; }
[ -f "$tmp/seeds/seeds.md" ] || {
  echo "FAIL: no merged study"; cat "$tmp/seeds/"*.log 2>/dev/null | tail -20; exit 1
}
cmp "$tmp/seeds_serial/seeds.md" "$tmp/seeds/seeds.md" || { echo "FAIL: merged study differs"; exit 1; }
cmp "$tmp/seeds_serial/seeds.json" "$tmp/seeds/seeds.json" || { echo "FAIL: merged JSON differs"; exit 1; }
echo "slurm seed study: 4 seeds in 2 shards, merge equals the serial run"
