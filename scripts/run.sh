#!/usr/bin/env bash
# The main job: builds seekd, starts it on the embedded default (config/seekd.yaml: a SQLite file
# under var/, the simulated robot sim-1), imports the reference home 'arena' with its furniture
# if it is not stored yet, shows it, runs a simulated search for the glasses and the keys live,
# and keeps serving until Ctrl-C. SEEKD_DEMO_EXIT=1 stops after the search.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh >/dev/null
BUILD_DIR=${BUILD_DIR:-build}
LISTEN=${SEEKD_LISTEN:-127.0.0.1:50051}
DB=${SEEKD_DB:-var/seekd.db}
SEEKD="$BUILD_DIR/server/seekd"
SEEKCTL="$BUILD_DIR/client/seekctl --server $LISTEN"

mkdir -p "$(dirname "$DB")" var
"$SEEKD" --config config/seekd.yaml --listen "$LISTEN" --db "$DB" >>var/seekd.log 2>&1 &
pid=$!
trap 'kill -TERM $pid 2>/dev/null || true; wait $pid 2>/dev/null || true' EXIT INT TERM

for _ in $(seq 1 50); do
  if $SEEKCTL --timeout 1 map list >/dev/null 2>&1; then break; fi
  if ! kill -0 $pid 2>/dev/null; then
    echo "seekd did not start (is $LISTEN in use?); see var/seekd.log" >&2
    tail -3 var/seekd.log >&2
    exit 1
  fi
  sleep 0.1
done

if ! $SEEKCTL map show arena >/dev/null 2>&1; then
  $SEEKCTL map import arena data/arena.yaml >/dev/null
  $SEEKCTL location import arena data/arena.geojson >/dev/null
fi
echo "seekd is serving on $LISTEN (database $DB, log var/seekd.log)."
echo "The caregiver app: http://127.0.0.1:8080/ (config/seekd.yaml's http_listen)."
echo
$SEEKCTL map show arena
echo
$SEEKCTL robot list
echo
echo "Searching for the glasses and the keys with sim-1 (simulated, 20x faster than real time)."
echo "Watch it from another terminal too: $SEEKCTL search watch <id>"
$SEEKCTL search start --map arena --objects glasses,keys --robot sim-1 --watch
echo
if [ "${SEEKD_DEMO_EXIT:-0}" = "1" ]; then exit 0; fi
echo "seekd keeps serving. Try: $SEEKCTL search list ; $SEEKCTL plan --map arena --objects cup --start 8.5,6.5"
echo "Press Ctrl-C to stop."
wait $pid
