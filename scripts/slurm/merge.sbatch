#!/usr/bin/env bash
# The merge job of scripts/slurm/batch.sbatch: OUTDIR/shard_*_of_N.sqlite -> OUTDIR/grasps.sqlite.
#   sbatch --dependency=afterok:ARRAY_JOB scripts/slurm/merge.sbatch OUTDIR N
#SBATCH --job-name=primgrasp-merge
set -euo pipefail
outdir=$1
tasks=$2
primgrasp=${PRIMGRASP:-primgrasp}
shards=()
for ((i = 0; i < tasks; i++)); do shards+=("$outdir/shard_${i}_of_${tasks}.sqlite"); done
exec "$primgrasp" batch-merge "$outdir/grasps.sqlite" "${shards[@]}"
