#!/usr/bin/env bash
# Installs what labecop needs on Debian 12 (run as root). Safe to run again.
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config git
          libeigen3-dev libode-dev libfcl-dev libtomlplusplus-dev liblua5.4-dev
          nlohmann-json3-dev libcli11-dev libfmt-dev
          googletest libgtest-dev libbenchmark-dev python3
          # the figure tool (python3 -m labecop.plot) and its tests
          python3-matplotlib python3-numpy
          # the sharded-experiment recipe of docs/cluster.md and its test
          parallel
          # the sanitizer stage (scripts/sanitize.sh): clang with libFuzzer and the sanitizer
          # run-times (libclang-rt-14-dev), llvm-symbolizer for readable stacks (llvm-14)
          clang libclang-rt-14-dev llvm-14)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
