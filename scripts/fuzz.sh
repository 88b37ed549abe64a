#!/usr/bin/env bash
# Bounded libFuzzer run (scripts/test.sh runs it in CI): builds the fuzz/ targets in the
# one sanitized build (scripts/sanitized-build.sh, the "asan" preset: clang, ASan + UBSan,
# libFuzzer; the same build dir as scripts/sanitize.sh), makes the seed corpus
# (fuzz/make_seeds.py), runs each target for FUZZ_SECONDS, FUZZ_JOBS targets at a time.
# Exit 1 when any target found a crash, leak, UBSan finding or timeout; the reproducers are in
# $BUILD/artifacts/ (copy them to tests/fuzz_regressions/<target>/, see its README).
#
# env: FUZZ_SECONDS (per target, default 60), FUZZ_TARGETS (space separated, default all),
#      DUPIN_ASAN_BUILD_DIR (default ./build-asan; DUPIN_FUZZ_BUILD_DIR is accepted too),
#      FUZZ_JOBS (targets run at once, default 1),
#      FUZZ_KEEP_GOING=1 (libFuzzer -fork=1 -ignore_crashes=1: collect every crash, not only the first),
#      FUZZ_SEED (libFuzzer -seed; scripts/test.sh fixes it: same mutations, not the same coverage path)
# usage: scripts/fuzz.sh [extra libFuzzer flags]
set -euo pipefail
cd "$(dirname "$0")/.."
SRC=$PWD
BUILD=${DUPIN_ASAN_BUILD_DIR:-${DUPIN_FUZZ_BUILD_DIR:-$SRC/build-asan}}
SECONDS_PER=${FUZZ_SECONDS:-60}
TARGETS=${FUZZ_TARGETS:-fuzz_mesh_readers fuzz_draco fuzz_json_stream fuzz_json_request fuzz_hops fuzz_hops_data fuzz_pipeline}
JOBS=${FUZZ_JOBS:-1}

# shellcheck disable=SC2086
DUPIN_ASAN_BUILD_DIR=$BUILD bash "$SRC/scripts/sanitized-build.sh" $TARGETS

python3 "$SRC/fuzz/make_seeds.py" "$BUILD/seeds" >/dev/null
mkdir -p "$BUILD/corpus" "$BUILD/artifacts" "$BUILD/logs"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

run_one() {
  local t=$1 timeout=10 maxlen=65536
  case $t in
    fuzz_pipeline) timeout=60 maxlen=2048 ;;
    fuzz_draco) maxlen=16384 ;;
  esac
  mkdir -p "$BUILD/corpus/$t"
  rm -f "$BUILD/artifacts/$t-"*  # this run's findings only
  local start=$SECONDS rc=0 extra=()
  [ "${FUZZ_KEEP_GOING:-0}" = 1 ] && extra=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  [ -n "${FUZZ_SEED:-}" ] && extra+=(-seed="$FUZZ_SEED")
  "$BUILD/fuzz/$t" -max_total_time="$SECONDS_PER" -timeout="$timeout" -max_len="$maxlen" -rss_limit_mb=2560 \
    -malloc_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$BUILD/artifacts/$t-" "${extra[@]}" "${@:2}" \
    "$BUILD/corpus/$t" "$BUILD/seeds/$t" >"$BUILD/logs/$t.log" 2>&1 || rc=$?
  local execs
  execs=$(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$BUILD/logs/$t.log" | grep -o '[0-9]*$' ||
          grep -o '^#[0-9]*' "$BUILD/logs/$t.log" | tail -1 | tr -d '#' || echo '?')
  local crashes
  crashes=$(ls "$BUILD/artifacts" | grep -c "^$t-" || true)
  if [ "$crashes" -gt 0 ] && [ "$rc" -eq 0 ]; then rc=1; fi
  if [ "$rc" -eq 0 ]; then
    echo "fuzz: $t ok ($execs inputs in $((SECONDS - start)) s, corpus $(ls "$BUILD/corpus/$t" | wc -l))"
  else
    echo "fuzz: $t FAILED (exit $rc after $((SECONDS - start)) s, $crashes reproducers in $BUILD/artifacts): see $BUILD/logs/$t.log"
    grep -m3 -E 'ERROR: |SUMMARY: |runtime error|uncaught exception|deadly signal|Test unit written' "$BUILD/logs/$t.log" | sed 's/^/  /'
  fi
  return "$rc"
}

failed=0 running=0
for t in $TARGETS; do
  if [ "$running" -ge "$JOBS" ]; then
    wait -n || failed=1
    running=$((running - 1))
  fi
  run_one "$t" "$@" &
  running=$((running + 1))
done
while [ "$running" -gt 0 ]; do
  wait -n || failed=1
  running=$((running - 1))
done
exit $failed
