#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test.
# Usage: scripts/test.sh             release build: unit, integration and layering tests, then
#                                    every libFuzzer target for a bounded time (clang ASan build)
#        scripts/test.sh --sanitize  the whole test suite again, built with ASan+UBSan
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh" --test
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Mesa's llvmpipe renders on the calling thread (its images are byte-identical for any thread count,
# docs/building.md): fewer threads for LeakSanitizer's exit-time stop-the-world, whose tracer in
# clang 14's runtime crashes intermittently ("Tracer caught signal 11") in processes with many.
export LP_NUM_THREADS=${LP_NUM_THREADS:-0}
jobs=$(nproc)
if [ "${1:-}" = "--sanitize" ]; then
  "$root/scripts/build.sh" asan
  # A test that fails is run once more: clang 14's LeakSanitizer tracer still crashes now and then
  # at the exit of a GL process even single-threaded (google/sanitizers#1353, docs/building.md); a
  # real finding fails both times.
  ctest --test-dir "$root/build/asan" -j "$jobs" --output-on-failure -LE fuzz --repeat until-pass:2
  exit 0
fi
"$root/scripts/build.sh" release
ctest --test-dir "$root/build/release" -j "$jobs" --output-on-failure
"$root/scripts/build.sh" asan
ctest --test-dir "$root/build/asan" -j "$jobs" --output-on-failure -L fuzz
