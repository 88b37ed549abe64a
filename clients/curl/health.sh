#!/usr/bin/env bash
# Liveness and readiness of a dupin server: exit 0 when /livez and /readyz both answer 200.
#   clients/curl/health.sh [SERVER]        (default $DUPIN_SERVER or http://localhost:8080)
set -uo pipefail
SERVER="${1:-${DUPIN_SERVER:-http://localhost:8080}}"
rc=0
for p in livez readyz; do
  out="$(curl -sS --max-time 5 -w ' HTTP %{http_code}' "$SERVER/$p")" || rc=1
  echo "$p: $out"
  case "$out" in *"HTTP 200") ;; *) rc=1 ;; esac
done
exit $rc
