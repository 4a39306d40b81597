#!/usr/bin/env bash
# scripts/slurm/eval-array.sbatch on a real Slurm: starts a single-node cluster on localhost
# (munged, slurmctld and slurmd from Debian's munge and slurm-wlm, a generated slurm.conf in
# a temporary folder: proctrack/linuxproc, task/none, no cgroups, no accounting), submits a
# 20-pair manifest as a 4-task array plus the dependent merge, waits (bounded), checks the
# merge against the serial run (table byte for byte, per-pair JSON without timings), and
# stops every daemon it started. Exits 77 (ctest: skipped) with the reason where Slurm
# cannot start: not root, a package missing, a daemon that does not come up.
#   bash tests/slurm/eval_array.sh TACTILE_BINARY TESTDATA_DIR
set -uo pipefail
tactile=$(realpath "$1")
data=$(realpath "$2")
here=$(cd "$(dirname "$0")" && pwd)
script=$here/../../scripts/slurm/eval-array.sbatch
skip() { echo "SKIP: $*"; exit 77; }

[ "$(id -u)" -eq 0 ] || skip "needs root (slurmd runs jobs as their user; the test runs all as root)"
for tool in munged slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$tool" >/dev/null || skip "$tool not installed (Debian packages munge, slurm-wlm)"
done

tmp=$(mktemp -d /tmp/tactile_slurm.XXXXXX)
chmod 755 "$tmp"
pids=()
cleanup() {
  for ((i = ${#pids[@]} - 1; i >= 0; --i)); do kill "${pids[i]}" 2>/dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
  rm -rf "$tmp"
}
trap cleanup EXIT

# munge: a fresh key and socket of our own, beside any system munged.
dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge.key"
mkdir -p "$tmp/munge" && chmod 700 "$tmp/munge"
munged --foreground --force --key-file="$tmp/munge.key" --socket="$tmp/munge/munge.sock" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" \
  --seed-file="$tmp/munge/munged.seed" >/dev/null 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$tmp/munge/munge.sock" ] && break; sleep 0.1; done
[ -S "$tmp/munge/munge.sock" ] || skip "munged did not start: $(tail -1 "$tmp/munge/munged.log" 2>/dev/null)"

# Ports above the usual 6817/6818, picked from the PID so parallel runs do not collide.
ctl_port=$((20000 + $$ % 20000))
d_port=$((ctl_port + 1))
node=$(hostname -s)
cpus=$(nproc)
mkdir -p "$tmp/state" "$tmp/spool" "$tmp/log"
cat >"$tmp/slurm.conf" <<CONF
ClusterName=tactiletest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctl_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmdTimeout=60
InactiveLimit=0
KillWait=5
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE:4
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -D -i -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$node" >"$tmp/log/slurmd.out" 2>&1 &
pids+=($!)
up=0
for _ in $(seq 60); do
  state=$(sinfo -h -n "$node" -o %T 2>/dev/null)
  case $state in idle*|mixed*|allocated*) up=1; break ;; esac
  sleep 1
done
if [ $up -ne 1 ]; then
  reason=$(grep -hiE 'error|fatal' "$tmp/log/"*.log "$tmp/log/"*.out 2>/dev/null | head -3 | tr '\n' ' ')
  skip "Slurm did not come up in 60 s (node state '${state:-none}'): ${reason:-no log}"
fi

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
done=0
for _ in $(seq 300); do
  # shellcheck disable=SC2086
  if [ -z "$(squeue -h -j "${ids// /,}" 2>/dev/null)" ]; then done=1; break; fi
  sleep 1
done
[ $done -eq 1 ] || { echo "FAIL: jobs still queued after 300 s"; squeue; exit 1; }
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
