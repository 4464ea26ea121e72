#!/usr/bin/env bash
# A primgrasp batch as a Slurm job array, one shard per task, then a merge job:
#
#   sbatch --array=0-(N-1) scripts/slurm/batch.sbatch OBJECTS OUTDIR [plan options...]
#
# Task I plans the I-th of N slices of OBJECTS (stable by content hash) into
# OUTDIR/shard_I_of_N.sqlite. Task 0 also submits scripts/slurm/merge.sbatch with
# --dependency=afterok on the whole array, which merges the shards into OUTDIR/grasps.sqlite
# once every task has succeeded. OBJECTS and OUTDIR must be on a file system every node sees.
# The primgrasp program is $PRIMGRASP when set, else `primgrasp` on the PATH; merge.sbatch is
# looked for in $PRIMGRASP_SLURM_DIR, else in scripts/slurm/ of the folder sbatch ran in.
#SBATCH --job-name=primgrasp-batch
#SBATCH --output=primgrasp-batch-%A_%a.log
#SBATCH --cpus-per-task=1
set -euo pipefail
if [ $# -lt 2 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "usage: sbatch --array=0-(N-1) $0 OBJECTS OUTDIR [plan options...]" >&2
  exit 2
fi
objects=$1
outdir=$2
shift 2
primgrasp=${PRIMGRASP:-primgrasp}
# Slurm runs a copy of this script from its spool folder: merge.sbatch is found through
# $PRIMGRASP_SLURM_DIR, else in scripts/slurm/ of the folder sbatch was called from.
here=${PRIMGRASP_SLURM_DIR:-${SLURM_SUBMIT_DIR:-.}/scripts/slurm}
tasks=${SLURM_ARRAY_TASK_COUNT}
task=${SLURM_ARRAY_TASK_ID}
mkdir -p "$outdir"
if [ "$task" = "${SLURM_ARRAY_TASK_MIN:-0}" ]; then
  sbatch --dependency="afterok:${SLURM_ARRAY_JOB_ID}" --job-name=primgrasp-merge \
    --output="$outdir/merge.log" --export=ALL,PRIMGRASP="$primgrasp" \
    "$here/merge.sbatch" "$outdir" "$tasks"
fi
exec "$primgrasp" batch "$objects" --db "$outdir/shard_${task}_of_${tasks}.sqlite" \
  --shard "$task/$tasks" --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet "$@"
