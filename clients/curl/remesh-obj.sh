#!/usr/bin/env bash
# Remesh an OBJ and write the PHex mesh as OBJ (Accept: model/obj).
#   clients/curl/remesh-obj.sh IN.obj OUT.obj [QUERY]              QUERY e.g. 'hex_size=1.5'
# Server: $DUPIN_SERVER (default http://localhost:8080). Exit 22 on an HTTP error (error JSON on stderr).
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 IN.obj OUT.obj [QUERY]" >&2; exit 2; }
SERVER="${DUPIN_SERVER:-http://localhost:8080}"
tmp="$(mktemp)"
trap 'rm -f "$tmp"' EXIT
code="$(curl -sS --retry 4 --retry-delay 2 -o "$tmp" -w '%{http_code}' \
  -H 'Content-Type: model/obj' -H 'Accept: model/obj' \
  --data-binary @"$1" "$SERVER/v1/remesh?${3:-}")"
if [ "$code" != 200 ]; then
  cat "$tmp" >&2; echo >&2
  exit 22
fi
mv "$tmp" "$2"
trap - EXIT
