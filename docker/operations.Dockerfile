# The operations stack's two engines, from Debian's own packages on the same base as seekd's
# image (docker/compose.operations.yaml builds them; no image registry is asked):
#   podman build --target prometheus -t localhost/seekd-prometheus:dev -f docker/operations.Dockerfile .
#   podman build --target postgres   -t localhost/seekd-postgres:dev   -f docker/operations.Dockerfile .

FROM debian:bookworm-slim AS prometheus
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends prometheus >/dev/null \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin
COPY docker/prometheus.yml /etc/prometheus/prometheus.yml
USER prometheus
VOLUME /var/lib/prometheus
EXPOSE 9090
ENTRYPOINT ["/usr/bin/prometheus"]
CMD ["--config.file=/etc/prometheus/prometheus.yml", "--storage.tsdb.path=/var/lib/prometheus/metrics2", \
     "--web.listen-address=0.0.0.0:9090"]

FROM debian:bookworm-slim AS postgres
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends postgresql-15 >/dev/null \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin \
 && install -d -o postgres -g postgres -m 0700 /var/lib/seekd-postgres
COPY docker/postgres-entrypoint.sh /usr/local/bin/postgres-entrypoint.sh
USER postgres
VOLUME /var/lib/seekd-postgres
EXPOSE 5432
STOPSIGNAL SIGINT
ENTRYPOINT ["/bin/bash", "/usr/local/bin/postgres-entrypoint.sh"]
