# N dupin-server replicas behind nginx. From the repository root:
#   docker compose -f docker/compose.yaml up --build -d --scale dupin=3
# then POST to http://localhost:8080/v1/remesh, or open http://localhost:8080/viewer/.
# `docker compose -f docker/compose.yaml down` stops it.
name: dupin

services:
  dupin:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: dupin-server:latest
    environment:
      DUPIN_PORT: "8080"
      DUPIN_WORKERS: "0"          # 0 = one pipeline worker per core of the container
      DUPIN_QUEUE: "16"
      DUPIN_MAX_BODY_MB: "64"     # keep equal to client_max_body_size in nginx.conf
      DUPIN_MAX_FACES: "2000000"
      DUPIN_TIMEOUT_S: "300"      # keep below proxy_read_timeout in nginx.conf
      DUPIN_LOG_FORMAT: "json"
      DUPIN_MAX_CLIENT_CONNECTIONS: "0"  # every request comes from nginx (its keepalive pool and limits apply)
    expose:
      - "8080"
    deploy:
      replicas: 2
      resources:
        limits:
          memory: 8g
    restart: unless-stopped
    stop_grace_period: 310s       # lets in-flight requests finish after SIGTERM

  lb:
    image: nginx:1.22
    volumes:
      - ./nginx.conf:/etc/nginx/nginx.conf:ro
      # the web viewer at http://localhost:8080/viewer/ (build it first:
      # cd clients/viewer && npm ci && npm run build)
      - ../clients/viewer/dist:/usr/share/dupin/viewer:ro
    ports:
      - "8080:8080"
    depends_on:
      dupin:
        condition: service_healthy
    restart: unless-stopped
