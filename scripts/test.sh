#!/usr/bin/env bash
# The test command (README quick start, .ci/run): install packages, build, run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 900
