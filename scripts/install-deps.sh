#!/usr/bin/env bash
# Installs the Debian 12 packages dupin needs (build, tests incl. sanitizers and fuzzing, server smoke tests).
# Idempotent: runs `apt-get update` at most once and installs only what is missing.
# Used by README.md, .ci/run and docker/Dockerfile (one list of packages).
set -euo pipefail

BUILD_PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config git
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libeigen3-dev libopenmesh-dev libdraco-dev libsuitesparse-dev libopenblas0-serial
  libcpp-httplib-dev nlohmann-json3-dev zlib1g-dev libbrotli-dev libssl-dev
  libgtest-dev libgmock-dev
)
# libopenblas0-serial: CHOLMOD (planarization) runs its dense kernels through BLAS; the reference
# BLAS is several times slower, and the serial build never starts threads behind the worker pool.
# clang + libclang-rt-14-dev (libclang_rt.{asan,ubsan_standalone,fuzzer}; clang only recommends it,
# and recommends are not installed): the ASan + UBSan tests and libFuzzer run of scripts/test.sh.
# python3-yaml: tests/deploy/test_manifests.py reads docker/compose.yaml and docker/k8s/*.yaml.
TEST_PACKAGES=(curl python3 python3-yaml nginx-light chromium clang libclang-rt-14-dev)

# build: the C++ build (docker/Dockerfile's build stage); viewer: only node and npm, for the web
# viewer's `npm ci && npm run build` (the Dockerfile's viewer stage); all: everything, tests included.
want=("${BUILD_PACKAGES[@]}")
case "${1:-all}" in
  build) ;;
  viewer) want=() ;;
  all) want+=("${TEST_PACKAGES[@]}") ;;
  *) echo "usage: $0 [build|viewer|all]" >&2; exit 2 ;;
esac

missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# The viewer build and the JS client tests (Node >= 20) need node and npm; machines of this kind
# ship them outside dpkg's view (nodesource), so only ask apt when the commands are absent.
if [ "${1:-all}" != build ] && ! { command -v node && command -v npm; } >/dev/null 2>&1; then
  missing+=(nodejs npm)
fi
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#want[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
