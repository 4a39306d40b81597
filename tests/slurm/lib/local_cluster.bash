# Sourced: a single-node Slurm cluster on localhost for tests and benchmarks.
#   start_local_slurm DIR   starts munged (own key and socket), slurmctld and slurmd with a
#                           generated DIR/slurm.conf (proctrack/linuxproc, task/none, no
#                           cgroups, no accounting, ports picked from the PID), exports
#                           SLURM_CONF, and waits (60 s at most) for the node. Returns 1
#                           with the reason in $slurm_reason when it cannot.
#   stop_local_slurm        stops every daemon start_local_slurm started (call from a trap).
# Needs root: slurmd runs each job as its submitting user.
slurm_pids=()
slurm_reason=
stop_local_slurm() {
  local i pid
  for ((i = ${#slurm_pids[@]} - 1; i >= 0; --i)); do kill "${slurm_pids[i]}" 2>/dev/null; done
  for pid in "${slurm_pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
  slurm_pids=()
  return 0
}
start_local_slurm() {
  local tmp=$1 tool
  if [ "$(id -u)" -ne 0 ]; then slurm_reason="needs root (slurmd runs jobs as their user)"; return 1; fi
  for tool in munged slurmctld slurmd sbatch squeue sinfo; do
    command -v "$tool" >/dev/null || { slurm_reason="$tool not installed (Debian packages munge, slurm-wlm)"; return 1; }
  done
  dd if=/dev/urandom of="$tmp/munge.key" bs=1024 count=1 status=none
  chmod 400 "$tmp/munge.key"
  mkdir -p "$tmp/munge" && chmod 700 "$tmp/munge"
  munged --foreground --force --key-file="$tmp/munge.key" --socket="$tmp/munge/munge.sock" \
    --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" \
    --seed-file="$tmp/munge/munged.seed" >/dev/null 2>&1 &
  slurm_pids+=($!)
  for _ in $(seq 50); do [ -S "$tmp/munge/munge.sock" ] && break; sleep 0.1; done
  if [ ! -S "$tmp/munge/munge.sock" ]; then
    slurm_reason="munged did not start: $(tail -1 "$tmp/munge/munged.log" 2>/dev/null)"
    return 1
  fi
  local ctl_port=$((20000 + $$ % 20000))
  local d_port=$((ctl_port + 1))
  local node cpus state=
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
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$tmp/slurm.conf
  slurmctld -D -i -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
  slurm_pids+=($!)
  slurmd -D -f "$SLURM_CONF" -N "$node" >"$tmp/log/slurmd.out" 2>&1 &
  slurm_pids+=($!)
  for _ in $(seq 60); do
    state=$(sinfo -h -n "$node" -o %T 2>/dev/null)
    case $state in idle*|mixed*|allocated*) return 0 ;; esac
    sleep 1
  done
  slurm_reason="Slurm did not come up in 60 s (node state '${state:-none}'): $(grep -hiE 'error|fatal' "$tmp/log/"* 2>/dev/null | head -3 | tr '\n' ' ')"
  return 1
}

# wait_for_jobs "ID ID ..." SECONDS: 0 once none of the jobs is queued or running.
wait_for_jobs() {
  local ids=$1 limit=$2
  for _ in $(seq "$limit"); do
    [ -z "$(squeue -h -j "${ids// /,}" 2>/dev/null)" ] && return 0
    sleep 1
  done
  return 1
}
