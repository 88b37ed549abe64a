# N dupin-server replicas behind nginx. From the repository root:
#   docker compose -f docker/compose.yaml up --build -d --scale dupin=3
# then POST to http://localhost:8080/v1/remesh, or open http://localhost:8080/viewer/ (every
# replica serves the viewer built into its image). `docker compose -f docker/compose.yaml down`
# stops it. Base images by digest: eval "$(docker/digests.sh)" first (README "Deployment").
name: dupin

services:
  dupin:
    build:
      context: ..
      dockerfile: docker/Dockerfile
      args: [DEBIAN_DIGEST, DEBIAN_SLIM_DIGEST]   # from the environment; unset = by tag
    image: dupin-server:latest
    environment:
      DUPIN_PORT: "8080"
      DUPIN_WORKERS: "2"          # = limits.cpus: one pipeline per core (0 would count the host's cores)
      DUPIN_CORES: "2"            # = limits.cpus: what a lone request's parallel loops may use
      DUPIN_QUEUE: "16"
      DUPIN_MAX_BODY_MB: "64"     # keep equal to client_max_body_size in nginx.conf
      DUPIN_MAX_FACES: "1000000"  # 2 workers x 4 kB/triangle + 100 MB within limits.memory (docker/k8s/README.md)
      DUPIN_TIMEOUT_S: "300"      # keep below proxy_read_timeout in nginx.conf
      DUPIN_LOG_FORMAT: "json"
      DUPIN_MAX_CLIENT_CONNECTIONS: "0"  # every request comes from nginx (its keepalive pool and limits apply)
    expose:
      - "8080"
    deploy:
      replicas: 2
      resources:
        limits:
          cpus: "2"
          memory: 8g
    restart: unless-stopped
    stop_grace_period: 310s       # above the 305 s drain (DUPIN_TIMEOUT_S + 5) after SIGTERM

  lb:
    image: nginx:1.22.1${NGINX_DIGEST:+@${NGINX_DIGEST}}   # the nginx tests/deploy runs nginx.conf with
    volumes:
      - ./nginx.conf:/etc/nginx/nginx.conf:ro
    ports:
      - "8080:8080"
    depends_on:
      dupin:
        condition: service_healthy
    restart: unless-stopped
