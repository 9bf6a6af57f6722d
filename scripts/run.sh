#!/usr/bin/env bash
# The main job: builds seekd, starts it on the embedded default (SQLite file var/seekd.db),
# imports the reference home 'arena' with its furniture if it is not stored yet, shows it
# with seekctl, and keeps serving until Ctrl-C. SEEKD_DEMO_EXIT=1 stops after showing.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh >/dev/null
BUILD_DIR=${BUILD_DIR:-build}
LISTEN=${SEEKD_LISTEN:-127.0.0.1:50051}
DB=${SEEKD_DB:-var/seekd.db}
SEEKD="$BUILD_DIR/server/seekd"
SEEKCTL="$BUILD_DIR/client/seekctl --server $LISTEN"

mkdir -p "$(dirname "$DB")"
"$SEEKD" --listen "$LISTEN" --db "$DB" &
pid=$!
trap 'kill -TERM $pid 2>/dev/null || true; wait $pid 2>/dev/null || true' EXIT INT TERM

for _ in $(seq 1 50); do
  if $SEEKCTL --timeout 1 map list >/dev/null 2>&1; then break; fi
  if ! kill -0 $pid 2>/dev/null; then echo "seekd did not start (is $LISTEN in use?)" >&2; exit 1; fi
  sleep 0.1
done

if ! $SEEKCTL map show arena >/dev/null 2>&1; then
  $SEEKCTL map import arena data/arena.yaml >/dev/null
  $SEEKCTL location import arena data/arena.geojson >/dev/null
fi
echo
$SEEKCTL map show arena
echo
echo "seekd is serving on $LISTEN with database $DB. Try: $SEEKCTL prior list --object glasses"
if [ "${SEEKD_DEMO_EXIT:-0}" = "1" ]; then exit 0; fi
echo "Press Ctrl-C to stop."
wait $pid
