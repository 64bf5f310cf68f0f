#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz in build-fuzz (clang, the library instrumented
# for coverage with ASan and UBSan) and fuzzes each, starting from its committed corpus
# (docs/testing.md).
# Usage: scripts/fuzz.sh [--time S | --runs N] [--ci] [--keep-going] [TARGET...] [-- LIBFUZZER-ARGS]
#   --time S      fuzz each target for S seconds (default 60)
#   --runs N      or for N executions each
#   --ci          what CI does: each target for FUZZ_CI_SECONDS (default 30) seconds
#   --keep-going  do not stop at the first crash, timeout or out-of-memory (libFuzzer -fork=1)
#   TARGET        fuzz_experiment_toml, fuzz_lua_model, fuzz_capi_calls, fuzz_result_file
#                 (default: all)
# New inputs go to build-fuzz/corpus/TARGET (the committed corpus is only read), crash
# reproducers to build-fuzz/findings/TARGET; each run's log is build-fuzz/logs/TARGET.log.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/sanitizer_env.sh

all_targets=(fuzz_experiment_toml fuzz_lua_model fuzz_capi_calls fuzz_result_file)
limit=(-max_total_time=60)
keep_going=()
targets=()
extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --time) limit=(-max_total_time="$2"); shift 2 ;;
    --runs) limit=(-runs="$2"); shift 2 ;;
    --ci) limit=(-max_total_time="${FUZZ_CI_SECONDS:-30}"); shift ;;
    --keep-going) keep_going=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1); shift ;;
    --) shift; extra=("$@"); break ;;
    fuzz_*) targets+=("$1"); shift ;;
    *) echo "fuzz.sh: unknown argument '$1' (see the usage at the top of scripts/fuzz.sh)" >&2
       exit 2 ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=("${all_targets[@]}")

# Inputs longer than this are not tried. The experiment files are kept under 4 KB: a dotted key
# of a few thousand levels still overflows the stack (a known bug, docs/testing.md).
max_len_of() {
  case $1 in
    fuzz_lua_model) echo 8192 ;;
    fuzz_capi_calls) echo 512 ;;
    *) echo 4096 ;;
  esac
}

cmake -S . -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
      -DLABECOP_FUZZ=ON "${labecop_launcher[@]}" >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]}"

failed=0
for target in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$target" "build-fuzz/findings/$target" build-fuzz/logs
  log="build-fuzz/logs/$target.log"
  status=0
  # Leaks are checked too (ASan's LeakSanitizer); each input may take 30 s and 2.5 GB at most.
  "build-fuzz/tests/fuzz/$target" "${limit[@]}" "${keep_going[@]}" \
      -dict="tests/fuzz/$target.dict" -max_len="$(max_len_of "$target")" \
      -timeout=30 -rss_limit_mb=2560 -print_final_stats=1 \
      -artifact_prefix="build-fuzz/findings/$target/" "${extra[@]}" \
      "build-fuzz/corpus/$target" "tests/fuzz/corpus/$target" >"$log" 2>&1 || status=$?
  summary=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  echo "$target: ${runs:-?} executions, ${speed:-?} exec/s; last status: ${summary:-none}"
  if [ $status -ne 0 ]; then
    echo "$target FAILED (exit $status); reproducers in build-fuzz/findings/$target/:" >&2
    grep -E 'ERROR|SUMMARY|Test unit written|==[0-9]+==' "$log" | head -20 >&2 || true
    failed=1
  fi
done
exit $failed
