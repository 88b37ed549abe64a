#!/usr/bin/env bash
# The main job (README quick start): build, generate a roof-like example, remesh it with the
# full dupin pipeline, print its statistics, then start the server on its defaults
# (`scripts/demo.sh --no-serve` stops after the remesh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out
./build/cli/dupin generate roof --resolution 48 -o out/roof.obj
./build/cli/dupin remesh out/roof.obj -o out/roof-phex.obj --report out/roof-report.json
echo "wrote out/roof-phex.obj and out/roof-report.json"
if [ "${1:-}" != "--no-serve" ]; then
  echo "starting dupin-server on port ${DUPIN_PORT:-8080}; try:"
  echo "  curl -s -H 'Content-Type: model/obj' -H 'Accept: model/obj' --data-binary @out/roof.obj localhost:${DUPIN_PORT:-8080}/v1/remesh -o roof-phex.obj"
  exec ./build/server/dupin-server
fi
