#!/usr/bin/env bash
# ctest entry for the web viewer: npm ci + npm run build in clients/viewer (the build output is
# made here, never committed), then a headless-Chromium end-to-end test (viewer_e2e.mjs, or the
# one named as the argument). Fails, never skips.
set -euo pipefail
REPO="$(cd "$(dirname "$0")/../.." && pwd)"
command -v node >/dev/null || { echo "FAIL: node (>= 20) not found" >&2; exit 1; }
[ -x "${CHROMIUM:-/usr/bin/chromium}" ] || { echo "FAIL: Chromium not found at ${CHROMIUM:-/usr/bin/chromium} (apt-get install chromium; scripts/install-deps.sh should list it)" >&2; exit 1; }
(cd "$REPO/clients/viewer" && npm ci --no-audit --no-fund --loglevel=error && npm run build --silent)
exec node --test "$REPO/tests/clients/${1:-viewer_e2e.mjs}"
