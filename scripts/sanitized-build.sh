#!/usr/bin/env bash
# The one sanitized build behind scripts/sanitize.sh and scripts/fuzz.sh, same settings
# as the "asan" preset in CMakePresets.json: clang, ASan + UBSan (-fno-sanitize-recover), every
# object also compiled with -fsanitize=fuzzer-no-link (DUPIN_FUZZ=ON), so the same libraries serve
# the tests (linked normally, they run under ASan + UBSan) and the fuzz/ targets (linked with
# libFuzzer). -O1 with line tables only: roughly half the cold compile time of -O2 -g, and
# sanitizer reports still name file:line.
#
# env: DUPIN_ASAN_BUILD_DIR (default ./build-asan)
# usage: scripts/sanitized-build.sh [ninja targets; default all]
set -euo pipefail
cd "$(dirname "$0")/.."
SRC=$PWD
BUILD=${DUPIN_ASAN_BUILD_DIR:-$SRC/build-asan}
# A build-asan from before (GCC, the old "asan" preset) cannot switch compilers in place.
if [ -f "$BUILD/CMakeCache.txt" ] && ! grep -q '^CMAKE_CXX_COMPILER:.*clang' "$BUILD/CMakeCache.txt"; then
  rm -rf "$BUILD/CMakeCache.txt" "$BUILD/CMakeFiles"
fi
cmake -S "$SRC" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" \
  -DDUPIN_FUZZ=ON -DDUPIN_SANITIZE=ON -DDUPIN_BUILD_BENCH=OFF >/dev/null
# shellcheck disable=SC2068
cmake --build "$BUILD" -j "$(nproc)" ${@:+--target "$@"}
