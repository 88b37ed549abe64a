#!/usr/bin/env bash
# The test command (README quick start, .ci/run): install packages, then
#  1. Release build in ./build with warnings as errors, every ctest test, and examples/ built
#     against the installed package (scripts/package_example.sh);
#  2. the unit and integration tests again under ASan + UBSan (scripts/sanitize.sh: one clang
#     sanitized build in ./build-asan, zero sanitizer reports);
#  3. a bounded libFuzzer run of every fuzz target in that same build (scripts/fuzz.sh,
#     FUZZ_SECONDS per target, two at a time on two cores); any crash fails.
# DUPIN_TEST_RELEASE_ONLY=1 stops after step 1 (a quick local run).
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$SECONDS
bash scripts/build.sh -DDUPIN_WERROR=ON
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 900
bash scripts/package_example.sh
echo "test.sh: Release build + ctest + installed-package example passed in $((SECONDS - t0)) s"
[ "${DUPIN_TEST_RELEASE_ONLY:-0}" = 1 ] && exit 0

t1=$SECONDS
bash scripts/sanitize.sh
echo "test.sh: ASan + UBSan build + ctest passed in $((SECONDS - t1)) s"

t2=$SECONDS
# A fixed libFuzzer seed fixes the mutation sequence, but the run is bounded in time and coverage
# feedback varies between runs, so what a run reaches still varies (vary FUZZ_SEED to explore;
# run scripts/fuzz.sh longer with FUZZ_KEEP_GOING=1 before a release).
FUZZ_SEED=${FUZZ_SEED:-1} FUZZ_SECONDS=${FUZZ_SECONDS:-45} FUZZ_JOBS=${FUZZ_JOBS:-$(nproc)} bash scripts/fuzz.sh
echo "test.sh: fuzzing passed in $((SECONDS - t2)) s; total $((SECONDS - t0)) s"
