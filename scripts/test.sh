#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite: unit,
# statistical and slow tests alike (CI runs this with no arguments).
# Arguments go to ctest, e.g. `scripts/test.sh -LE slow` to skip the long
# runs or `scripts/test.sh -L unit`; tests/README.md describes the labels.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j"$(nproc)" --timeout 900 "$@"
