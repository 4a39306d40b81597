#!/usr/bin/env bash
# Runs a `tactile eval` manifest as a Slurm job array: N shard tasks, each evaluating every
# N-th pair (`tactile eval --manifest M --shard K/N`), and one merge job that starts when
# all of them succeeded (--dependency=afterok) and writes the table and JSON of a serial
# run. See doc/batch.md.
#
# Submit from a login node (this script submits itself twice):
#   bash scripts/slurm/eval-array.sbatch MANIFEST OUTDIR N [tactile eval options...]
# Writes OUTDIR/part_K.json (K = 1..N), OUTDIR/shard-K.log, then OUTDIR/all.json,
# OUTDIR/all.md and OUTDIR/merge.log. Prints "ARRAY_JOB_ID MERGE_JOB_ID" on stdout.
# Environment: TACTILE (the tactile binary; default: tactile on PATH), SBATCH_ARGS (extra
# sbatch arguments for both jobs, e.g. "--partition=cpu --time=01:00:00").
#SBATCH --job-name=tactile-eval
#SBATCH --cpus-per-task=1
set -euo pipefail

stage=${TACTILE_SLURM_STAGE:-submit}
case $stage in
  submit)
    [ $# -ge 3 ] || { echo "usage: $0 MANIFEST OUTDIR N [tactile eval options...]" >&2; exit 2; }
    manifest=$(realpath "$1")
    out=$(realpath -m "$2")
    n=$3
    shift 3
    [[ $n =~ ^[1-9][0-9]*$ ]] || { echo "$0: N must be a positive integer, not '$n'" >&2; exit 2; }
    [ -f "$manifest" ] || { echo "$0: $manifest: no such manifest" >&2; exit 2; }
    mkdir -p "$out"
    self=$(realpath "${BASH_SOURCE[0]}")
    tactile=$(command -v "${TACTILE:-tactile}") || { echo "$0: tactile not found" >&2; exit 2; }
    # sbatch passes the environment on (--export=ALL is its default).
    export TACTILE=$tactile TACTILE_SLURM_MANIFEST=$manifest TACTILE_SLURM_OUT=$out \
      TACTILE_SLURM_SHARDS=$n
    # shellcheck disable=SC2086  # SBATCH_ARGS is a list of words
    array=$(TACTILE_SLURM_STAGE=shard sbatch --parsable ${SBATCH_ARGS:-} --array="1-$n" \
      --output="$out/shard-%a.log" "$self" "$@")
    array=${array%%;*}
    # shellcheck disable=SC2086
    merge=$(TACTILE_SLURM_STAGE=merge sbatch --parsable ${SBATCH_ARGS:-} \
      --job-name=tactile-eval-merge --dependency="afterok:$array" --kill-on-invalid-dep=yes \
      --output="$out/merge.log" "$self")
    echo "${array} ${merge%%;*}"
    ;;
  shard)
    k=${SLURM_ARRAY_TASK_ID:?not inside a Slurm array task}
    exec "$TACTILE" eval --manifest "$TACTILE_SLURM_MANIFEST" --shard "$k/$TACTILE_SLURM_SHARDS" \
      --json "$TACTILE_SLURM_OUT/part_$k.json" -q "$@"
    ;;
  merge)
    parts=()
    for ((k = 1; k <= TACTILE_SLURM_SHARDS; ++k)); do parts+=("$TACTILE_SLURM_OUT/part_$k.json"); done
    exec "$TACTILE" eval merge "${parts[@]}" --json "$TACTILE_SLURM_OUT/all.json" \
      --table "$TACTILE_SLURM_OUT/all.md"
    ;;
  *)
    echo "$0: unknown TACTILE_SLURM_STAGE '$stage'" >&2
    exit 2
    ;;
esac
