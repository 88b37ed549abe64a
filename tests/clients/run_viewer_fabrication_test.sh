#!/usr/bin/env bash
# ctest entry for the viewer's fabrication view: npm ci + npm run build in clients/viewer (as
# run_viewer_test.sh; the two hold one lock on dist/), then its headless-Chromium test. Fails, never skips.
set -euo pipefail
REPO="$(cd "$(dirname "$0")/../.." && pwd)"
command -v node >/dev/null || { echo "FAIL: node (>= 20) not found" >&2; exit 1; }
[ -x "${CHROMIUM:-/usr/bin/chromium}" ] || { echo "FAIL: Chromium not found at ${CHROMIUM:-/usr/bin/chromium}" >&2; exit 1; }
(cd "$REPO/clients/viewer" && npm ci --no-audit --no-fund --loglevel=error && npm run build --silent)
exec node --test "$REPO/tests/clients/viewer_fabrication_e2e.mjs"
