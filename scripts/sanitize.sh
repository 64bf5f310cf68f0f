#!/usr/bin/env bash
# Builds labecop with sanitizers and runs tests under them (docs/testing.md):
#   asan  build-asan, address + undefined behaviour: the fast tests, ctest -LE slow
#   tsan  build-tsan, thread: the tests that run work on several threads
#   fuzz  build-fuzz, clang + libFuzzer: each fuzz target briefly (scripts/fuzz.sh --ci)
# Usage: scripts/sanitize.sh [asan] [tsan] [fuzz]     (no argument: all three)
# A finding fails the stage: ASan, UBSan (-fno-sanitize-recover) and TSan all stop the test.
# The compiler is clang where installed (it builds ASan + UBSan code in less than half GCC's
# time); CC=gcc CXX=g++ scripts/sanitize.sh uses GCC, which works as well.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/sanitizer_env.sh

stages=("$@")
[ ${#stages[@]} -gt 0 ] || stages=(asan tsan fuzz)
jobs=$(nproc)
if command -v clang++ >/dev/null; then
  : "${CC:=clang}" "${CXX:=clang++}"
fi
compilers=()
[ -z "${CC:-}" ] || compilers+=(-DCMAKE_C_COMPILER="$CC")
[ -z "${CXX:-}" ] || compilers+=(-DCMAKE_CXX_COMPILER="$CXX")

# The tests that run work on several threads: the experiment runner (ExperimentTest, the C ABI
# experiments, the CLI runs, all with threads = 2 or all cores), and the cases named *Thread*
# (script models stepped on two threads at once). factory_4dof_test is left out: it
# replaces the global operator new to count allocations, which TSan's runtime also defines.
threaded_tests='ExperimentTest\.|Thread|^c_abi$|^c_lua_abi$|^cli_run_|^cli_lua_run_'

# The executables those tests need; the TSan build makes only these.
threaded_targets=(experiment_test lua_model_test labecop_c_abi_test
                  labecop_lua_abi_test labecop-cli)

# configure_and_build <dir> <sanitizers> [targets...]
configure_and_build() {
  local dir=$1 sanitize=$2
  shift 2
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
        -DLABECOP_SANITIZE="$sanitize" "${compilers[@]}" "${labecop_launcher[@]}" >/dev/null
  if [ $# -gt 0 ]; then
    cmake --build "$dir" -j"$jobs" --target "$@"
  else
    cmake --build "$dir" -j"$jobs"
  fi
}

for stage in "${stages[@]}"; do
  start=$SECONDS
  case $stage in
    asan)
      configure_and_build build-asan address,undefined
      (cd build-asan && ctest --output-on-failure --no-tests=error -j"$jobs" -LE slow) ;;
    tsan)
      configure_and_build build-tsan thread "${threaded_targets[@]}"
      (cd build-tsan && ctest --output-on-failure --no-tests=error -j"$jobs" -R "$threaded_tests") ;;
    fuzz)
      bash scripts/fuzz.sh --ci ;;
    *)
      echo "sanitize.sh: unknown stage '$stage' (valid: asan, tsan, fuzz)" >&2
      exit 2 ;;
  esac
  echo "sanitize.sh: $stage passed in $((SECONDS - start)) s" >&2
done
