#!/usr/bin/env bash
# Remesh an OBJ and print the JSON answer (mesh, per-face planarity, statistics, warnings).
#   clients/curl/remesh-json.sh IN.obj [QUERY] > result.json      QUERY e.g. 'hex_size=0.15&method=tpi'
# Server: $DUPIN_SERVER (default http://localhost:8080). On an HTTP error nothing goes to stdout:
# the error JSON goes to stderr and the exit code is 22. 503 and refused connections are retried
# ($DUPIN_RETRIES times, default 4), nothing else.
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 IN.obj [QUERY]" >&2; exit 2; }
SERVER="${DUPIN_SERVER:-http://localhost:8080}"
. "$(dirname "$0")/post.sh"
tmp="$(mktemp)"
trap 'rm -f "$tmp"' EXIT
dupin_post "$1" model/obj application/json "$SERVER/v1/remesh?${2:-}" "$tmp"
cat "$tmp"
