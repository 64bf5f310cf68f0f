#!/usr/bin/env bash
# Builds labecop with sanitizers and runs tests under them (docs/testing.md):
#   asan  build-asan, address + undefined behaviour (GCC or $CXX): the fast tests, ctest -LE slow
#   tsan  build-tsan, thread (GCC or $CXX): the tests that run work on several threads
#   fuzz  build-fuzz, clang + libFuzzer: each fuzz target briefly (scripts/fuzz.sh --ci)
# Usage: scripts/sanitize.sh [asan] [tsan] [fuzz]     (no argument: all three)
# A finding fails the stage: ASan, UBSan (-fno-sanitize-recover) and TSan all stop the test.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/sanitizer_env.sh

stages=("$@")
[ ${#stages[@]} -gt 0 ] || stages=(asan tsan fuzz)
jobs=$(nproc)

# The tests that run work on several threads: the experiment runner (ExperimentTest, the C ABI
# experiments, the CLI runs, all with threads = 2 or all cores), and the cases named *Thread*
# (script models and scenarios stepped on two threads at once).
threaded_tests='ExperimentTest\.|Thread|Factory4DofModel\.IdenticalInputs|^c_abi$|^c_lua_abi$|^cli_run_|^cli_lua_run_'

# configure_and_build <dir> <sanitizers> [cmake arguments...]
configure_and_build() {
  local dir=$1 sanitize=$2
  shift 2
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
        -DLABECOP_SANITIZE="$sanitize" "${labecop_launcher[@]}" "$@"
  cmake --build "$dir" -j"$jobs"
}

for stage in "${stages[@]}"; do
  start=$SECONDS
  case $stage in
    asan)
      configure_and_build build-asan address,undefined
      (cd build-asan && ctest --output-on-failure -j"$jobs" -LE slow) ;;
    tsan)
      configure_and_build build-tsan thread
      (cd build-tsan && ctest --output-on-failure -j"$jobs" -R "$threaded_tests") ;;
    fuzz)
      bash scripts/fuzz.sh --ci ;;
    *)
      echo "sanitize.sh: unknown stage '$stage' (valid: asan, tsan, fuzz)" >&2
      exit 2 ;;
  esac
  echo "sanitize.sh: $stage passed in $((SECONDS - start)) s" >&2
done
