#!/usr/bin/env bash
# Opt-in CI parts of the reliability suite (issue 10), run by ctest:
#   ci_opt_in.sh fuzz SRC BUILD_DIR   when DUPIN_CI_FUZZ_SECONDS is set: scripts/fuzz.sh, that many s per target
#   ci_opt_in.sh asan SRC BUILD_DIR   when DUPIN_CI_ASAN=1: scripts/sanitize.sh (ASan + UBSan ctest),
#                                     bounded by DUPIN_CI_ASAN_TARGETS / DUPIN_CI_ASAN_TESTS
# Exits 77 (ctest: skipped) when not asked for.
set -euo pipefail
what=$1 src=$2 dir=$3
case $what in
  fuzz)
    [ -n "${DUPIN_CI_FUZZ_SECONDS:-}" ] || { echo "skipped: set DUPIN_CI_FUZZ_SECONDS"; exit 77; }
    FUZZ_SECONDS=$DUPIN_CI_FUZZ_SECONDS FUZZ_JOBS=${FUZZ_JOBS:-$(nproc)} DUPIN_FUZZ_BUILD_DIR=$dir \
      exec bash "$src/scripts/fuzz.sh" ;;
  asan)
    [ "${DUPIN_CI_ASAN:-}" = 1 ] || { echo "skipped: set DUPIN_CI_ASAN=1"; exit 77; }
    # not recursively, and not the bounded load run (timing-sensitive under ASan)
    # DUPIN_CI_ASAN_TARGETS (ninja targets, default all) and DUPIN_CI_ASAN_TESTS (ctest -R regex)
    # bound the run for CI.
    args=(-E '^reliability_(asan|fuzz|load)$')
    [ -n "${DUPIN_CI_ASAN_TESTS:-}" ] && args+=(-R "$DUPIN_CI_ASAN_TESTS")
    env -u DUPIN_CI_ASAN -u DUPIN_CI_FUZZ_SECONDS DUPIN_ASAN_BUILD_DIR="$dir" ASAN_TARGETS="${DUPIN_CI_ASAN_TARGETS:-}" \
      bash "$src/scripts/sanitize.sh" "${args[@]}" ;;
  *) echo "usage: ci_opt_in.sh fuzz|asan SRC BUILD_DIR" >&2; exit 2 ;;
esac
