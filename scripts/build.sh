#!/usr/bin/env bash
# Configure and build dupin (Release, Ninja, ccache) into ./build. Installs packages first.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh "${DUPIN_DEPS:-all}"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j "$(nproc)"
