#!/usr/bin/env bash
# Configures (once) and builds one build tree; an up-to-date tree rebuilds nothing.
# Usage: scripts/build.sh release|asan [extra ninja targets...]
#   release: g++, -O2, -Werror, tests and benchmarks            -> build/release
#   asan:    clang, ASan+UBSan, -Werror, unity build, tests and libFuzzer targets -> build/asan
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
kind=${1:-release}
shift || true
jobs=$(nproc)
# ccache hits across clones of the repository (paths are hashed relative to the root).
export CCACHE_BASEDIR="$root"
case "$kind" in
  release)
    dir="$root/build/release"
    if [ ! -f "$dir/CMakeCache.txt" ]; then
      cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPBD_WERROR=ON >/dev/null
    fi ;;
  asan)
    dir="$root/build/asan"
    if [ ! -f "$dir/CMakeCache.txt" ]; then
      # Line tables are all the sanitizers' reports need (file:line in every frame); a unity build
      # (8 files per batch) parses Eigen and GoogleTest once per batch. Together they halve this
      # build on 2 cores (docs/building.md "Build times").
      CC=clang CXX=clang++ cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=None \
        -DCMAKE_CXX_FLAGS="-O1 -gline-tables-only" -DPBD_WERROR=ON -DPBD_SANITIZE=ON -DPBD_FUZZ=ON \
        -DPBD_BENCH=OFF -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=8 >/dev/null
    fi ;;
  *) echo "build.sh: unknown build '$kind' (release|asan)" >&2; exit 2 ;;
esac
if [ $# -gt 0 ]; then
  cmake --build "$dir" -j "$jobs" --target "$@"
else
  cmake --build "$dir" -j "$jobs"
fi
