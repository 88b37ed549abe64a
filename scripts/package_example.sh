#!/usr/bin/env bash
# The installed package works for another CMake project (scripts/test.sh runs it after the
# Release ctest): installs ./build into a temporary prefix, configures and builds examples/
# against it with CMAKE_PREFIX_PATH, and runs the example (a generated torus remeshed through the
# OpenMesh adapter; it fails on a wrong result).
# env: DUPIN_BUILD_DIR (default ./build)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${DUPIN_BUILD_DIR:-$PWD/build}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$BUILD" --prefix "$tmp/prefix" >/dev/null
cmake -S examples -B "$tmp/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/build"
"$tmp/build/remesh_openmesh" "$tmp/torus-hex.obj"
echo "package_example: examples/ built against the installed package and ran"
