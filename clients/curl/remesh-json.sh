#!/usr/bin/env bash
# Remesh an OBJ and print the JSON answer (mesh, per-face planarity, statistics, warnings).
#   clients/curl/remesh-json.sh IN.obj [QUERY] > result.json      QUERY e.g. 'hex_size=1.5&method=tpi'
# Server: $DUPIN_SERVER (default http://localhost:8080). Exit 22 on an HTTP error (body on stderr).
set -euo pipefail
[ $# -ge 1 ] || { echo "usage: $0 IN.obj [QUERY]" >&2; exit 2; }
SERVER="${DUPIN_SERVER:-http://localhost:8080}"
curl -sS --fail-with-body --retry 4 --retry-delay 2 \
  -H 'Content-Type: model/obj' -H 'Accept: application/json' \
  --data-binary @"$1" "$SERVER/v1/remesh?${2:-}"
