#!/usr/bin/env bash
# A seed study run serially in one process and as N shards side by side (one thread each,
# xargs -P as GNU parallel would) plus `tactile experiment merge`; checks that the merged
# seeds.md and seeds.json equal the serial run's byte for byte and prints wall times.
#   bash apps/bench/bench_seed_study.sh TACTILE [SEEDS=6] [SHARDS=2] [EXPERIMENT=table-5.1]
set -euo pipefail
tactile=$(realpath "$1")
seeds=${2:-6}
shards=${3:-2}
experiment=${4:-table-5.1}
tmp=$(mktemp -d /tmp/tactile_bench_seeds.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
now() { date +%s.%N; }
elapsed() { echo "$2 - $1" | bc; }
echo "load average before: $(cut -d" " -f1-3 /proc/loadavg) on $(nproc) cores"
echo "$experiment, $seeds seeds"

t0=$(now)
"$tactile" experiment "$experiment" --seed 1 --seeds "$seeds" -o "$tmp/serial" >/dev/null 2>&1
t1=$(now)
echo "serial, one process, all $(nproc) cores: $(elapsed "$t0" "$t1") s"

t0=$(now)
seq 1 "$shards" | xargs -P "$shards" -I K "$tactile" experiment "$experiment" --seed 1 \
  --seeds "$seeds" --shard "K/$shards" --threads 1 -o "$tmp/sharded" >/dev/null 2>&1
"$tactile" experiment merge "$tmp"/sharded/seeds_part_*_of_"$shards".json \
  --json "$tmp/merged.json" --table "$tmp/merged.md" >/dev/null
t1=$(now)
echo "$shards shards side by side, one thread each, + merge: $(elapsed "$t0" "$t1") s"

cmp "$tmp/serial/seeds.md" "$tmp/merged.md"
cmp "$tmp/serial/seeds.json" "$tmp/merged.json"
echo "merged seeds.md and seeds.json equal the serial ones"
