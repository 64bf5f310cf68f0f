#!/usr/bin/env bash
# Runs an experiment as N shards with GNU parallel on this machine (Debian's
# `parallel`), then merges them: docs/cluster.md. The one line that matters is
# the `parallel` call; the rest names the files.
#
# usage: parallel_shards.sh FILE.toml N OUTDIR [labecop-cli run options...]
#   writes OUTDIR/shard-K.jsonl for K = 1..N and OUTDIR/summary.json
#   environment: LABECOP_CLI (default: labecop-cli on PATH), JOBS (default N)
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,9p' "$0" >&2
  exit 2
fi
file=$1 shards=$2 outdir=$3
shift 3
cli=${LABECOP_CLI:-labecop-cli}
mkdir -p "$outdir"
# --resume: a shard killed half-way (or re-run after a failure) continues
# where it stopped; --halt: the first failing shard stops the others.
parallel --will-cite --halt now,fail=1 -j "${JOBS:-$shards}" -q \
  "$cli" run "$file" --shard "{}/$shards" --out "$outdir/shard-{}.jsonl" --resume -q "$@" \
  ::: $(seq 1 "$shards") > /dev/null
"$cli" summarize "$outdir"/shard-*.jsonl --format json > "$outdir/summary.json"
