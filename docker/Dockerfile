# syntax=docker/dockerfile:1
# dupin-server image. From the repository root:
#   docker build -f docker/Dockerfile -t dupin-server .
#   docker run --rm -p 8080:8080 --stop-timeout 310 --cpus 2 --memory 8g \
#     -e DUPIN_WORKERS=2 -e DUPIN_MAX_FACES=1000000 dupin-server
# (the drain after SIGTERM and the sizing rule: README "Deployment", docker/k8s/README.md).
# Build stage: the same package script as README and CI (scripts/install-deps.sh build), then
# CMake/Ninja. Viewer stage: the web viewer's static files (npm, clients/viewer). Runtime stage:
# only the shared libraries dupin-server links (checked against `ldd` by
# tests/deploy/test_dockerfile.sh), the viewer where the binary looks for it, a non-root user, a
# /livez health check.

# Base images: the Debian 12 point release whose packages the runtime list is checked against,
# by exact tag; pin them by digest with --build-arg (README "Deployment": eval "$(docker/digests.sh)").
ARG DEBIAN_RELEASE=12.11
ARG DEBIAN_DIGEST=
ARG DEBIAN_SLIM_DIGEST=

FROM debian:${DEBIAN_RELEASE}${DEBIAN_DIGEST:+@${DEBIAN_DIGEST}} AS build
WORKDIR /src
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh build && rm -rf /var/lib/apt/lists/*
COPY . .
RUN --mount=type=cache,target=/root/.cache/ccache \
    CCACHE_DIR=/root/.cache/ccache cmake -S . -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DDUPIN_BUILD_TESTS=OFF \
 && cmake --build /build --target dupin-server -j"$(nproc)" \
 && strip /build/server/dupin-server

# The viewer's dist/: its page, scripts, the JS client and three.js (runtime dependencies only).
FROM debian:${DEBIAN_RELEASE}${DEBIAN_DIGEST:+@${DEBIAN_DIGEST}} AS viewer
WORKDIR /src
COPY scripts/install-deps.sh scripts/install-deps.sh
RUN bash scripts/install-deps.sh viewer && rm -rf /var/lib/apt/lists/*
COPY clients/viewer/package.json clients/viewer/package-lock.json clients/viewer/
RUN cd clients/viewer && npm ci --omit=dev --no-audit --no-fund
COPY clients/viewer/build.mjs clients/viewer/index.html clients/viewer/
COPY clients/viewer/src clients/viewer/src
COPY clients/js/src clients/js/src
RUN cd clients/viewer && npm run build

FROM debian:${DEBIAN_RELEASE}-slim${DEBIAN_SLIM_DIGEST:+@${DEBIAN_SLIM_DIGEST}} AS runtime
# One package per shared library of dupin-server (ldd + dpkg -S); nothing else.
RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libc6 libgcc-s1 libstdc++6 libgmp10 libmpfr6 zlib1g libssl3 libbrotli1 libdraco7 libcpp-httplib0.11 \
      libcholmod3 libamd2 libcamd2 libcolamd2 libccolamd2 libsuitesparseconfig5 libmetis5 \
      libopenblas0-serial libgomp1 libgfortran5 libquadmath0 \
 && rm -rf /var/lib/apt/lists/*
RUN groupadd --system --gid 10001 dupin \
 && useradd --system --uid 10001 --gid dupin --no-create-home --shell /usr/sbin/nologin dupin
COPY --from=build /build/server/dupin-server /usr/local/bin/dupin-server
# ../share/dupin/viewer from the binary: found without DUPIN_VIEWER_DIR (server/viewer_dir.h).
COPY --from=viewer /src/clients/viewer/dist /usr/local/share/dupin/viewer

# Every setting is an environment variable (README "Deployment" lists them with defaults).
ENV DUPIN_HOST=0.0.0.0 \
    DUPIN_PORT=8080 \
    DUPIN_WORKERS=0 \
    DUPIN_CORES=0 \
    DUPIN_QUEUE=16 \
    DUPIN_HTTP_THREADS=0 \
    DUPIN_MAX_BODY_MB=64 \
    DUPIN_MAX_DECOMPRESSED_MB=512 \
    DUPIN_MAX_FACES=2000000 \
    DUPIN_TIMEOUT_S=300 \
    DUPIN_RETRY_AFTER_S=2 \
    DUPIN_DRAIN_TIMEOUT_S=0 \
    DUPIN_LOG_FORMAT=json

USER 10001:10001
EXPOSE 8080
# A probe without curl: bash's /dev/tcp, one HTTP/1.0 GET of /livez, success on status 200.
HEALTHCHECK --interval=15s --timeout=3s --start-period=5s --retries=3 \
  CMD ["bash", "-c", "exec 3<>/dev/tcp/127.0.0.1/${DUPIN_PORT:-8080} && printf 'GET /livez HTTP/1.0\\r\\nHost: localhost\\r\\n\\r\\n' >&3 && head -n 1 <&3 | grep -q ' 200 '"]
# SIGTERM drains for DUPIN_DRAIN_TIMEOUT_S (default DUPIN_TIMEOUT_S + 5 = 305 s): `docker run` and
# `docker stop` wait only 10 s unless given --stop-timeout / -t (310); compose and k8s set their own.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/local/bin/dupin-server"]
