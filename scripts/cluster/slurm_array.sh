#!/usr/bin/env bash
# One shard of an experiment per Slurm array task: docs/cluster.md.
#
#   sbatch --array=1-N scripts/cluster/slurm_array.sh FILE.toml OUTDIR [labecop-cli run options...]
#
# The array's K-th task (K = 1..N, whatever the indices: --array=0-9 and
# --array=1-19:2 work too) runs `labecop-cli run FILE.toml --shard K/N
# --resume` into OUTDIR/shard-K.jsonl with as many threads as Slurm gave it.
# When every task has finished, merge the shards (the summary equals the
# unsharded one):
#
#   sbatch --dependency=afterok:JOBID --wrap \
#     "labecop-cli summarize OUTDIR/shard-*.jsonl --format json > OUTDIR/summary.json"
#
# Environment: LABECOP_CLI (default: labecop-cli on PATH); LABECOP_SHARDS=N
# makes the array indices the shard numbers K of N (--array=3,17 runs shards
# 3 and 17 of N again).
#SBATCH --job-name=labecop-shard
#SBATCH --cpus-per-task=2
#SBATCH --time=24:00:00
#SBATCH --output=labecop-shard-%A_%a.log
set -euo pipefail
usage() {
  sed -n '4,17p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
}
fail() {
  echo "slurm_array.sh: $*" >&2
  exit 2
}
[ $# -ge 2 ] || usage
if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "slurm_array.sh: SLURM_ARRAY_TASK_ID is not set: submit this script with sbatch --array" >&2
  usage
fi
file=$1 outdir=$2
shift 2
number() {
  [[ $2 =~ ^(0|[1-9][0-9]*)$ ]] || fail "$1 is '$2', not a number"
}
id=$SLURM_ARRAY_TASK_ID
number SLURM_ARRAY_TASK_ID "$id"
if [ -n "${LABECOP_SHARDS:-}" ]; then
  # The indices are the shard numbers: any list of them, such as the shards
  # to run again (--array=3,17 --export=ALL,LABECOP_SHARDS=50).
  count=$LABECOP_SHARDS
  number LABECOP_SHARDS "$count"
  [ "$id" -ge 1 ] && [ "$id" -le "$count" ] ||
    fail "array task $id: with LABECOP_SHARDS=$count the indices are shard numbers, 1 to $count"
  shard=$id
else
  for v in MIN MAX COUNT; do
    name=SLURM_ARRAY_TASK_$v
    [ -n "${!name:-}" ] ||
      fail "$name is not set: the script needs the environment of an sbatch --array task"
    number "$name" "${!name}"
  done
  min=$SLURM_ARRAY_TASK_MIN max=$SLURM_ARRAY_TASK_MAX count=$SLURM_ARRAY_TASK_COUNT
  step=${SLURM_ARRAY_TASK_STEP:-1}
  number SLURM_ARRAY_TASK_STEP "$step"
  # Slurm tells a task its index, the array's smallest and largest index, its
  # step and how many tasks it has, not the task's place in the array. The
  # place is (id - min) / step + 1 only when the indices are exactly min,
  # min + step, ..., max; a list with gaps (--array=1,3,4 or 0-6:3,10) cannot
  # be numbered, and numbering it wrongly would run a shard twice and another
  # never: refuse it.
  if [ "$step" -lt 1 ] || [ "$id" -lt "$min" ] || [ "$id" -gt "$max" ] ||
    [ $(((max - min) % step)) -ne 0 ] || [ $(((max - min) / step + 1)) -ne "$count" ] ||
    [ $(((id - min) % step)) -ne 0 ]; then
    fail "array task $id of an array with indices $min to $max, step $step, $count tasks:" \
      "the indices are not one evenly stepped range, so the task's shard cannot be told;" \
      "submit with --array=A-B or --array=A-B:S (a % limit is fine), or give the shard" \
      "count (--export=ALL,LABECOP_SHARDS=N) to make the indices the shard numbers"
  fi
  shard=$(((id - min) / step + 1))
fi
mkdir -p "$outdir"
# --resume: a requeued or pre-empted task continues its own shard file.
exec "${LABECOP_CLI:-labecop-cli}" run "$file" --shard "$shard/$count" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" --out "$outdir/shard-$shard.jsonl" --resume -q "$@"
