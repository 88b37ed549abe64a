#!/usr/bin/env bash
# Configure and build dupin (Release, Ninja, ccache) into ./build. Installs packages first.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh "${DUPIN_DEPS:-all}"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j "$(nproc)"
# The web viewer's static files (served by dupin-server at /viewer/), when npm is here.
if command -v npm >/dev/null 2>&1; then
  (cd clients/viewer && npm ci --no-audit --no-fund --loglevel=error && npm run build --silent) ||
    echo "build.sh: web viewer not built (npm failed); /viewer will answer 404" >&2
fi
