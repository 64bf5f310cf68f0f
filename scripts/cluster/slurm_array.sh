#!/usr/bin/env bash
# One shard of an experiment per Slurm array task: docs/cluster.md.
#
#   sbatch --array=1-N scripts/cluster/slurm_array.sh FILE.toml OUTDIR [labecop-cli run options...]
#
# Task K of N runs `labecop-cli run FILE.toml --shard K/N` into
# OUTDIR/shard-K.jsonl with as many threads as Slurm gave it. When every task
# has finished, merge the shards (the summary equals the unsharded one):
#
#   sbatch --dependency=afterok:JOBID --wrap \
#     "labecop-cli summarize OUTDIR/shard-*.jsonl --format json > OUTDIR/summary.json"
#
#SBATCH --job-name=labecop-shard
#SBATCH --cpus-per-task=2
#SBATCH --time=24:00:00
#SBATCH --output=labecop-shard-%A_%a.log
set -euo pipefail
if [ $# -lt 2 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  sed -n '4,11p' "$0" >&2
  exit 2
fi
file=$1 outdir=$2
shift 2
# Array indices need not start at 1 (--array=0-9): the shard number is the
# task's place in the array.
shard=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-1} + 1))
count=${SLURM_ARRAY_TASK_COUNT:?run this script with sbatch --array}
mkdir -p "$outdir"
# --resume: a requeued or pre-empted task continues its own shard file.
exec "${LABECOP_CLI:-labecop-cli}" run "$file" --shard "$shard/$count" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --out "$outdir/shard-$shard.jsonl" --resume -q "$@"
