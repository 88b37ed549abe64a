#!/usr/bin/env bash
# ctest entry for clients/js: installs its locked dependencies (npm ci) and runs node --test on the
# given test files (default: all of them) against a real dupin-server (DUPIN_SERVER_BIN).
# Fails, never skips, when node or npm is missing.
set -euo pipefail
REPO="$(cd "$(dirname "$0")/../.." && pwd)"
command -v node >/dev/null || { echo "FAIL: node (>= 20) not found" >&2; exit 1; }
command -v npm >/dev/null || { echo "FAIL: npm not found" >&2; exit 1; }
major="$(node -p 'process.versions.node.split(".")[0]')"
[ "$major" -ge 20 ] || { echo "FAIL: node $major found, clients/js needs >= 20" >&2; exit 1; }
(cd "$REPO/clients/js" && npm ci --no-audit --no-fund --loglevel=error)
[ "$#" -gt 0 ] || set -- js_client.test.mjs js_flatness.test.mjs js_progress.test.mjs
files=()
for f in "$@"; do files+=("$REPO/tests/clients/$f"); done
exec node --test "${files[@]}"
