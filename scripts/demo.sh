#!/usr/bin/env bash
# The main job (README quick start): build, generate a roof-like example, remesh it with the
# full dupin pipeline, and print its statistics. `scripts/demo.sh serve` then starts the server.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out
./build/cli/dupin generate roof --resolution 48 -o out/roof.obj
./build/cli/dupin remesh out/roof.obj -o out/roof-phex.obj --report out/roof-report.json
echo "wrote out/roof-phex.obj and out/roof-report.json"
if [ "${1:-}" = "serve" ]; then
  exec ./build/server/dupin-server
fi
