#!/usr/bin/env bash
# Remesh an OBJ and write the PHex mesh as OBJ (Accept: model/obj).
#   clients/curl/remesh-obj.sh IN.obj OUT.obj [QUERY]              QUERY e.g. 'hex_size=0.15'
# Server: $DUPIN_SERVER (default http://localhost:8080). On an HTTP error OUT.obj is not written,
# the error JSON goes to stderr and the exit code is 22. 503 and refused connections are retried
# ($DUPIN_RETRIES times, default 4), nothing else.
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 IN.obj OUT.obj [QUERY]" >&2; exit 2; }
SERVER="${DUPIN_SERVER:-http://localhost:8080}"
. "$(dirname "$0")/post.sh"
tmp="$(mktemp)"
trap 'rm -f "$tmp"' EXIT
dupin_post "$1" model/obj model/obj "$SERVER/v1/remesh?${3:-}" "$tmp"
mv "$tmp" "$2"
trap - EXIT
