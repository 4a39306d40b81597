#!/usr/bin/env bash
# Runs a seed study (`tactile rl train --seeds S` or `tactile experiment table-5.x --seeds
# S`) as a Slurm job array: N shard tasks, task K running the study's shard K/N, and one
# merge job that starts when all of them succeeded (--dependency=afterok) and writes the
# seeds.json and seeds.md of a serial run. See doc/batch.md, "Seed studies".
#
# Submit from a login node (this script submits itself twice):
#   bash scripts/slurm/seeds-array.sbatch OUTDIR N rl train --env pressure --seed 1 --seeds 20
#   bash scripts/slurm/seeds-array.sbatch OUTDIR N experiment table-5.1 --seeds 20 [...]
# (everything after N is the tactile command without -o and --shard). Writes OUTDIR/seed_<s>/,
# OUTDIR/seeds_part_K_of_N.json, OUTDIR/shard-K.log, then OUTDIR/seeds.json, OUTDIR/seeds.md
# and OUTDIR/merge.log. Prints "ARRAY_JOB_ID MERGE_JOB_ID" on stdout.
# Environment: TACTILE (the tactile binary; default: tactile on PATH), SBATCH_ARGS (extra
# sbatch arguments for both jobs, e.g. "--partition=cpu --time=01:00:00").
#SBATCH --job-name=tactile-seeds
#SBATCH --cpus-per-task=1
set -euo pipefail

stage=${TACTILE_SLURM_STAGE:-submit}
case $stage in
  submit)
    [ $# -ge 4 ] || { echo "usage: $0 OUTDIR N rl|experiment ... --seeds S" >&2; exit 2; }
    out=$(realpath -m "$1")
    n=$2
    shift 2
    [[ $n =~ ^[1-9][0-9]*$ ]] || { echo "$0: N must be a positive integer, not '$n'" >&2; exit 2; }
    case $1 in
      rl | experiment) ;;
      *) echo "$0: the study must be 'rl train ...' or 'experiment ...', not '$1'" >&2; exit 2 ;;
    esac
    mkdir -p "$out"
    self=$(realpath "${BASH_SOURCE[0]}")
    tactile=$(command -v "${TACTILE:-tactile}") || { echo "$0: tactile not found" >&2; exit 2; }
    # sbatch passes the environment on (--export=ALL is its default).
    export TACTILE=$tactile TACTILE_SLURM_OUT=$out TACTILE_SLURM_SHARDS=$n TACTILE_SLURM_GROUP=$1
    # shellcheck disable=SC2086  # SBATCH_ARGS is a list of words
    array=$(TACTILE_SLURM_STAGE=shard sbatch --parsable ${SBATCH_ARGS:-} --array="1-$n" \
      --output="$out/shard-%a.log" "$self" "$@")
    array=${array%%;*}
    # shellcheck disable=SC2086
    merge=$(TACTILE_SLURM_STAGE=merge sbatch --parsable ${SBATCH_ARGS:-} \
      --job-name=tactile-seeds-merge --dependency="afterok:$array" --kill-on-invalid-dep=yes \
      --output="$out/merge.log" "$self")
    echo "${array} ${merge%%;*}"
    ;;
  shard)
    k=${SLURM_ARRAY_TASK_ID:?not inside a Slurm array task}
    exec "$TACTILE" "$@" --shard "$k/$TACTILE_SLURM_SHARDS" -o "$TACTILE_SLURM_OUT"
    ;;
  merge)
    parts=()
    for ((k = 1; k <= TACTILE_SLURM_SHARDS; ++k)); do
      parts+=("$TACTILE_SLURM_OUT/seeds_part_${k}_of_$TACTILE_SLURM_SHARDS.json")
    done
    exec "$TACTILE" "$TACTILE_SLURM_GROUP" merge "${parts[@]}" \
      --json "$TACTILE_SLURM_OUT/seeds.json" --table "$TACTILE_SLURM_OUT/seeds.md"
    ;;
  *)
    echo "$0: unknown TACTILE_SLURM_STAGE '$stage'" >&2
    exit 2
    ;;
esac
