#!/usr/bin/env bash
# ASan + UBSan run (issue 10): configures build-asan with DUPIN_SANITIZE=ON (the "asan" preset),
# builds the unit tests (and what the integration tests need) and runs ctest there. Any sanitizer
# report fails the test that triggered it (halt_on_error / abort_on_error).
#
# env: DUPIN_ASAN_BUILD_DIR (default ./build-asan), ASAN_TARGETS (ninja targets, default all)
# usage: scripts/sanitize.sh [ctest args, e.g. -R io_ -E pipeline_]
set -euo pipefail
cd "$(dirname "$0")/.."
SRC=$PWD
BUILD=${DUPIN_ASAN_BUILD_DIR:-$SRC/build-asan}
cmake -S "$SRC" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDUPIN_SANITIZE=ON >/dev/null
# shellcheck disable=SC2086
cmake --build "$BUILD" ${ASAN_TARGETS:+--target $ASAN_TARGETS}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Sanitized code is ~3-10x slower: generous timeout, parallel like scripts/test.sh.
ctest --test-dir "$BUILD" --output-on-failure -j "$(nproc)" --timeout 1800 "$@"
