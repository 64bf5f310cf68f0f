#!/usr/bin/env bash
# Writes the small result and trace files that tests/python/test_plot_*.py draw (quick
# fixed-episode runs, so they are reproducible): bash make_fixtures.sh BUILD_DIR
set -euo pipefail
cli="$1/bindings/cli/labecop-cli"
here="$(cd "$(dirname "$0")" && pwd)"
scenarios="$here/../../../scenarios"
cd "$here"
quick=(--time 0 --threads 1 -q --format json)
"$cli" run "$scenarios/light_dark_1d.toml" --episodes 300 --runs 4 --out light_dark_results.jsonl \
  "${quick[@]}" >/dev/null
"$cli" run "$scenarios/light_dark_1d.toml" --solver labecop --episodes 300 --runs 1 \
  --trace light_dark_trace.jsonl --trace-particles 20 "${quick[@]}" >/dev/null
"$cli" run "$scenarios/passage.toml" --solver despot --episodes 200 --runs 1 \
  --trace passage_trace.jsonl --trace-particles 20 "${quick[@]}" >/dev/null
"$cli" run "$scenarios/factory_4dof.toml" --solver labecop --episodes 100 --runs 1 \
  --out factory_results.csv --trace factory_trace.jsonl --trace-particles 2 "${quick[@]}" \
  >/dev/null
# The discretisation sweep of LightDark1D at a smoke budget, and LABECOP's reference line.
for solver in pomcp abt despot; do
  "$cli" run "$scenarios/sweeps/light_dark_1d_${solver}_width.toml" --episodes 50 --runs 2 \
    --out "sweep_${solver}.jsonl" "${quick[@]}" >/dev/null
done
"$cli" run "$scenarios/light_dark_1d.toml" --solver labecop --episodes 50 --runs 2 \
  --out sweep_labecop.jsonl "${quick[@]}" >/dev/null
