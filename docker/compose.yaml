# seekd with its database on a named volume and its configuration from docker/seekd.yaml.
#   podman-compose -f docker/compose.yaml up -d      (or: docker compose -f docker/compose.yaml up -d)
# The gRPC port is published on the host's loopback only: docker/seekd.yaml serves it without
# TLS or tokens (see docs/security.md to change that).
# The HTTP port (the JSON API and, as it grows, the caregiver web app: docs/web.md) likewise.
# SEEKD_PORT and SEEKD_HTTP_PORT pick other host ports; SEEKD_IMAGE another image tag.
# The robot driver joins this file when it exists.
services:
  seekd:
    image: ${SEEKD_IMAGE:-localhost/seekd:dev}
    build:
      context: ..
      dockerfile: docker/Dockerfile
    restart: unless-stopped
    ports:
      - "127.0.0.1:${SEEKD_PORT:-50051}:50051"
      - "127.0.0.1:${SEEKD_HTTP_PORT:-8080}:8080"
    volumes:
      - seekd-data:/var/lib/seekd
      - ./seekd.yaml:/etc/seekd/seekd.yaml:ro
    stop_signal: SIGTERM
    stop_grace_period: 10s
    healthcheck:
      test: ["CMD", "seekctl", "--server", "127.0.0.1:50051", "--timeout", "2", "health"]
      interval: 10s
      timeout: 3s
      start_period: 5s
      retries: 3

volumes:
  seekd-data:
