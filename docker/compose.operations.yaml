# The operations stack beside seekd (docs/operations.md): Prometheus scraping seekd's metrics,
# PostgreSQL, and seekd-export writing every search's events into it. An overlay of
# compose.yaml, so that it stays optional:
#   SEEKD_PG_PASSWORD=... podman-compose -f docker/compose.yaml -f docker/compose.operations.yaml up -d
# Prometheus' UI and API, and PostgreSQL, are published on the host's loopback only
# (SEEKD_PROMETHEUS_PORT, 9090; SEEKD_PG_PORT, 5432). SEEKD_HOME names the home in every row.
services:
  prometheus:
    image: ${SEEKD_PROMETHEUS_IMAGE:-localhost/seekd-prometheus:dev}
    build:
      context: ..
      dockerfile: docker/operations.Dockerfile
      target: prometheus
    restart: unless-stopped
    ports:
      - "127.0.0.1:${SEEKD_PROMETHEUS_PORT:-9090}:9090"
    volumes:
      - prometheus-data:/var/lib/prometheus
  postgres:
    image: ${SEEKD_POSTGRES_IMAGE:-localhost/seekd-postgres:dev}
    build:
      context: ..
      dockerfile: docker/operations.Dockerfile
      target: postgres
    restart: unless-stopped
    environment:
      POSTGRES_PASSWORD: ${SEEKD_PG_PASSWORD:?set SEEKD_PG_PASSWORD}
    ports:
      - "127.0.0.1:${SEEKD_PG_PORT:-5432}:5432"
    volumes:
      - postgres-data:/var/lib/seekd-postgres
    stop_grace_period: 30s
  seekd-export:
    image: ${SEEKD_IMAGE:-localhost/seekd:dev}
    restart: unless-stopped
    depends_on: [seekd, postgres]
    environment:
      PGPASSWORD: ${SEEKD_PG_PASSWORD:?set SEEKD_PG_PASSWORD}
    entrypoint: ["/usr/bin/tini", "--", "/usr/local/bin/seekd-export"]
    command: ["--server", "seekd:50051", "--postgres", "host=postgres dbname=seekd user=seekd",
              "--home", "${SEEKD_HOME:-home}", "--create-schema"]

volumes:
  prometheus-data:
  postgres-data:
