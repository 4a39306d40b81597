#!/usr/bin/env bash
# 200 evaluation pairs (the thesis surfaces, mesh vs mesh) on this machine: serially in one
# process (all cores, and one thread), with GNU-parallel-style local shards (one process per
# core), and through scripts/slurm/eval-array.sbatch on a single-node Slurm started on
# localhost (tests/slurm/lib/local_cluster.bash; needs root, slurm-wlm and munge).
# Checks each merged table against the serial one and prints wall times.
#   bash apps/bench/bench_eval_array.sh TACTILE TESTDATA [PAIRS=200] [SHARDS=8]
set -euo pipefail
tactile=$(realpath "$1")
data=$(realpath "$2")
pairs=${3:-200}
shards=${4:-8}
here=$(cd "$(dirname "$0")" && pwd)
source "$here/../../tests/slurm/lib/local_cluster.bash"
tmp=$(mktemp -d /tmp/tactile_bench_array.XXXXXX)
chmod 755 "$tmp"
# (A second rm: a slurmstepd may still write its last file when slurmd is gone.)
trap 'stop_local_slurm; rm -rf "$tmp" 2>/dev/null || { sleep 2; rm -rf "$tmp"; }' EXIT

m=$tmp/manifest.json
{
  echo '{"pairs": ['
  for i in $(seq 1 "$pairs"); do
    r=$(( (i - 1) % 5 + 1 )) c=$(( (i + i / 5) % 5 + 1 ))
    [ "$i" -eq 1 ] || echo ','
    printf '{"name": "pair %03d", "reference": "%s/surfaces/surface%d.stl", "compared": "%s/surfaces/surface%d.stl"}' \
      "$i" "$data" "$r" "$data" "$c"
  done
  echo ']}'
} >"$m"
opts=(--sample 5000 --reference-sample 10000 --metrics c2m,c2c)
now() { date +%s.%N; }
echo "load average before: $(cut -d" " -f1-3 /proc/loadavg) on $(nproc) cores"
elapsed() { echo "$2 - $1" | bc; }

t0=$(now)
"$tactile" eval --manifest "$m" "${opts[@]}" --table "$tmp/serial.md" -q >/dev/null
t1=$(now)
echo "serial, one process, all $(nproc) cores: $(elapsed "$t0" "$t1") s"
t0=$(now)
"$tactile" eval --manifest "$m" "${opts[@]}" --threads 1 --table "$tmp/serial1.md" -q >/dev/null
t1=$(now)
echo "serial, one process, one thread: $(elapsed "$t0" "$t1") s"
cmp "$tmp/serial.md" "$tmp/serial1.md"

mkdir -p "$tmp/local"
t0=$(now)
seq 1 "$shards" | xargs -P "$(nproc)" -I{} "$tactile" eval --manifest "$m" --shard "{}/$shards" \
  "${opts[@]}" --threads 1 --json "$tmp/local/part_{}.json" -q >/dev/null
"$tactile" eval merge $(seq -f "$tmp/local/part_%g.json" 1 "$shards") --table "$tmp/local.md" >/dev/null
t1=$(now)
echo "$shards local shards, $(nproc) at a time (xargs -P, as GNU parallel), + merge: $(elapsed "$t0" "$t1") s"
cmp "$tmp/serial.md" "$tmp/local.md"

if start_local_slurm "$tmp"; then
  t0=$(now)
  ids=$(cd "$tmp" && TACTILE=$tactile bash "$here/../../scripts/slurm/eval-array.sbatch" "$m" \
    "$tmp/slurm" "$shards" "${opts[@]}" --threads 1)
  wait_for_jobs "$ids" 3600
  t1=$(now)
  echo "Slurm array of $shards tasks + dependent merge (submit to merged table): $(elapsed "$t0" "$t1") s"
  cmp "$tmp/serial.md" "$tmp/slurm/all.md"
else
  echo "Slurm not measured: $slurm_reason"
fi
echo "all merged tables equal the serial one"
