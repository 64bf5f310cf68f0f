#!/usr/bin/env bash
# Redraws the example figures of this folder from the quick runs in
# tests/python/plot_fixtures (tests/python/plot_fixtures/make_fixtures.sh makes them).
# They show what python3 -m labecop.plot draws (docs/results.md, "Pictures"), not results.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
runs="$here/../../tests/python/plot_fixtures"
export PYTHONPATH="$here/../../bindings/python"
plot() { python3 -m labecop.plot "$@" >/dev/null; }
cd "$runs"
plot results light_dark_results.jsonl -o "$here/example_light_dark_results.png" \
  --title "LightDark1D, quick run: 300 episodes/step, 4 runs (an example, not a result)"
plot returns light_dark_results.jsonl -o "$here/example_light_dark_returns.png" --bins 20 \
  --title "LightDark1D returns, quick run: 300 episodes/step, 4 runs (an example)"
plot run light_dark_trace.jsonl -o "$here/example_light_dark_run.png" \
  --title "LightDark1D, LABECOP run 0, quick run: 300 episodes/step (an example)"
plot run passage_trace.jsonl -o "$here/example_passage_run.png" \
  --title "Passage, DESPOT run 0, quick run: 200 trials/step (an example)"
plot run factory_trace.jsonl -o "$here/example_factory_4dof_run.png" \
  --title "4DOF-Factory, LABECOP run 0, quick run: 100 episodes/step (an example)"
plot sweep sweep_pomcp.jsonl sweep_abt.jsonl sweep_despot.jsonl sweep_labecop.jsonl \
  -o "$here/example_sweep_light_dark_1d" --x-label "observation grid width" \
  --title "LightDark1D, smoke budget (50 episodes/step, 2 runs): the pipeline only"
