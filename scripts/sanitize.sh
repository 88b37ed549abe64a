#!/usr/bin/env bash
# ASan + UBSan test run (scripts/test.sh runs it in CI): builds the one sanitized build
# (scripts/sanitized-build.sh, the "asan" preset: clang, also holds the fuzz targets) and runs its
# ctest: every unit test and every integration test except those listed in SANITIZE_EXCLUDE.
# Zero reports: ASan aborts on the first error, UBSan halts on the first finding, LeakSanitizer
# fails the process at exit; and since the integration tests run dupin-server as a child process
# whose stderr a test may not look at, every report is also written under $BUILD/sanitizer-logs/
# and any file there fails this script (printed), whatever the tests said.
#
# env: DUPIN_ASAN_BUILD_DIR (default ./build-asan), SANITIZE_EXCLUDE (ctest -E regex, default below)
# usage: scripts/sanitize.sh [more ctest args, e.g. -R io_]
set -euo pipefail
cd "$(dirname "$0")/.."
SRC=$PWD
BUILD=${DUPIN_ASAN_BUILD_DIR:-$SRC/build-asan}
# Excluded under the sanitizers, because they measure time rather than correctness:
#  - reliability_load: a timed load run whose p99 / throughput bounds are for the Release build
#    (ASan's ~3x slowdown is not a server fault); the same requests run sanitized in
#    reliability_faults and server_integration.
#  - clients_viewer: headless Chromium driving the web viewer (client-side JavaScript, with
#    browser start-up timeouts); the server side of its requests is what clients_js covers.
#  - ServerMemoryPeak.*: the admission estimate against a run's peak resident memory, which
#    ASan's shadow memory and quarantine multiply (the estimate is for the Release build).
# and one that checks the Release binary, not code:
#  - deploy_dockerfile: audits that the Dockerfile's runtime stage installs a package for every
#    shared library dupin-server links; the -O1 clang build links a few more (OpenMesh, gmpxx,
#    mpfr) than the Release binary the image ships.
EXCLUDE=${SANITIZE_EXCLUDE:-^(reliability_load|clients_viewer|deploy_dockerfile|ServerMemoryPeak\..*)$}

bash "$SRC/scripts/sanitized-build.sh"

logs=$BUILD/sanitizer-logs
rm -rf "$logs" && mkdir -p "$logs"
# allocator_may_return_null: a huge allocation throws std::bad_alloc as in Release (the code's
# answer to it is under test), instead of ASan aborting.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0:allocator_may_return_null=1:log_path=$logs/asan}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1:log_path=$logs/ubsan}
export LSAN_OPTIONS=${LSAN_OPTIONS:-log_path=$logs/lsan}
rc=0
# Sanitized code is ~2-5x slower: generous timeout, parallel like scripts/test.sh.
ctest --test-dir "$BUILD" --output-on-failure -j "$(nproc)" --timeout 1800 -E "$EXCLUDE" "$@" || rc=$?
if [ -n "$(ls -A "$logs")" ]; then
  echo "sanitize: sanitizer reports in $logs:" >&2
  for f in "$logs"/*; do echo "--- $f" >&2; head -60 "$f" >&2; done
  rc=1
fi
[ "$rc" -eq 0 ] && echo "sanitize: ASan + UBSan ctest passed, no sanitizer reports"
exit "$rc"
