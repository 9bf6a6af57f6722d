# Prometheus in docker/compose.operations.yaml: scrapes seekd's /metrics on the compose network.
# docker/seekd.yaml lets anonymous callers read; with tokens, add
#   authorization: {credentials_file: /etc/prometheus/seekd.token}
# and mount a viewer token there (docs/operations.md).
global:
  scrape_interval: 5s
  evaluation_interval: 5s
scrape_configs:
  - job_name: seekd
    static_configs: [{targets: ["seekd:8080"]}]
