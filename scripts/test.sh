#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite: unit,
# statistical and slow tests alike, then the sanitizer stage (scripts/sanitize.sh:
# the fast tests under ASan and UBSan, the threaded ones under TSan, each fuzz
# target briefly). CI runs this with no arguments.
# Arguments go to ctest and skip the sanitizer stage, e.g. `scripts/test.sh -LE
# slow` to skip the long runs or `scripts/test.sh -L unit`; tests/README.md
# describes the labels, docs/testing.md the sanitizer and fuzz builds.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
(cd build && ctest --output-on-failure -j"$(nproc)" --timeout 900 "$@")
if [ $# -eq 0 ]; then
  bash scripts/sanitize.sh
fi
