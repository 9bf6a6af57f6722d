#!/usr/bin/env bash
# PostgreSQL 15 for seekd-export: on first start, a cluster in the volume with the user and
# database `seekd`, password login (scram-sha-256) from the container network; then the server.
# POSTGRES_PASSWORD is required.
set -euo pipefail
: "${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD (compose: SEEKD_PG_PASSWORD)}"
data=/var/lib/seekd-postgres/data
bin=/usr/lib/postgresql/15/bin
if [ ! -s "$data/PG_VERSION" ]; then
  "$bin/initdb" -D "$data" -U seekd --pwfile=<(printf '%s' "$POSTGRES_PASSWORD") \
    --auth-local=peer --auth-host=scram-sha-256 >/dev/null
  echo "host all all 0.0.0.0/0 scram-sha-256" >>"$data/pg_hba.conf"
  "$bin/postgres" --single -D "$data" postgres <<<"CREATE DATABASE seekd OWNER seekd;" >/dev/null
fi
exec "$bin/postgres" -D "$data" -c listen_addresses='*' -k /tmp
