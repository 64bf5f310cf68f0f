# Sourced by sanitize.sh and fuzz.sh: sanitizer run-time options and the compiler launcher.
# A finding fails the program; stacks are symbolised when llvm-symbolizer is there.
symbolizer=""
for candidate in "$(command -v llvm-symbolizer || true)" /usr/lib/llvm-14/bin/llvm-symbolizer; do
  if [ -n "$candidate" ] && [ -x "$candidate" ]; then symbolizer=":external_symbolizer_path=$candidate"; break; fi
done
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:check_initialization_order=1:strict_init_order=1$symbolizer}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1$symbolizer}"
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1$symbolizer}"
# ccache speeds up rebuilds where it is installed; nothing depends on it.
labecop_launcher=()
if command -v ccache >/dev/null; then
  labecop_launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
