#!/usr/bin/env bash
# Prints the registry's current digest of every base image that docker/Dockerfile and
# docker/compose.yaml name by tag, as shell exports their digest build args and variables read:
#   eval "$(docker/digests.sh)"
#   docker build -f docker/Dockerfile --build-arg DEBIAN_DIGEST --build-arg DEBIAN_SLIM_DIGEST -t dupin-server .
#   docker compose -f docker/compose.yaml up --build -d
# Needs Docker with buildx and access to the registry; record the output to rebuild the same image.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
# The tags come from the files themselves, so a version bump there is pinned here too.
release="$(sed -n 's/^ARG DEBIAN_RELEASE=\([0-9.]*\)$/\1/p' "$here/Dockerfile")"
nginx="$(sed -n 's/^ *image: nginx:\([0-9.]*\)\$.*/\1/p' "$here/compose.yaml")"
[ -n "$release" ] && [ -n "$nginx" ] || { echo "digests.sh: no ARG DEBIAN_RELEASE in Dockerfile or nginx image in compose.yaml" >&2; exit 1; }
digest() {  # image:tag -> sha256:...
  local d
  d="$(docker buildx imagetools inspect "$1" --format '{{.Manifest.Digest}}')"
  [[ "$d" =~ ^sha256:[0-9a-f]{64}$ ]] || { echo "digests.sh: no digest for $1 (got '$d')" >&2; exit 1; }
  echo "$d"
}
# All looked up before anything is printed: a failed lookup prints no half-pinned set.
debian="$(digest "debian:$release")"
slim="$(digest "debian:$release-slim")"
lb="$(digest "nginx:$nginx")"
echo "export DEBIAN_DIGEST=$debian  # debian:$release"
echo "export DEBIAN_SLIM_DIGEST=$slim  # debian:$release-slim"
echo "export NGINX_DIGEST=$lb  # nginx:$nginx"
