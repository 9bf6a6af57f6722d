#!/usr/bin/env bash
# The load study: starts seekd (a fresh SQLite file, 20 simulated robots at
# time_scale 0, one paced robot whose search emits events for the watchers, one slow robot
# whose search emits none) and seekd-baseline-server on loopback (constant replies, and a
# constant event fanned out to its watchers), runs seekd-loadgen through the table below and
# writes it into docs/performance.md between the load-study markers.
#
#   bash scripts/load-study.sh            # the full table (about 5 minutes)
#   bash scripts/load-study.sh --smoke    # every row for a moment, nothing written (a test)
#
# Client and server share the machine's cores, as they do in the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
SMOKE=0
[ "${1:-}" = "--smoke" ] && SMOKE=1
BUILD_DIR=${BUILD_DIR:-build}
[ "${SEEKD_NO_BUILD:-0}" = "1" ] || bash scripts/build.sh >/dev/null
BIN="$BUILD_DIR"
LOADGEN="$BIN/bench/seekd-loadgen"
# Three consecutive free loopback ports below Linux's ephemeral range (32768 up), where no
# client connection of a test running beside this one can take them.
free_ports() {
  python3 - <<'PY'
import random, socket
for _ in range(200):
    p, socks = random.randrange(20000, 32000), []
    try:
        for q in (p, p + 1, p + 2):
            socks.append(socket.socket())
            socks[-1].bind(("127.0.0.1", q))
        print(p)
        break
    except OSError:
        pass
    finally:
        for s in socks:
            s.close()
PY
}
PORT=${SEEKD_LOAD_PORT:-$(free_ports)}
BASE_PORT=$((PORT + 1))
FEED_PORT=$((PORT + 2))
WORK=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$WORK"' EXIT

# WD: the watcher rows' duration (events come a few times a second, not on demand).
# ROUNDS: baseline and seekd take turns this many times on each unary method (UD seconds each),
# so that both see the same moments of a shared machine; the share reported is the median.
if [ $SMOKE = 1 ]; then D=0.5; WD=3; W=0.2; WATCHERS=20; MANY=50; ROBOTS=2; ROUNDS=1; UD=0.5; else
  D=10; WD=10; W=2; WATCHERS=1000; MANY=10000; ROBOTS=20; ROUNDS=5; UD=4; fi

write_config() {
  cat <<YAML
listen: 127.0.0.1:$PORT
db: $WORK/seekd.db
log_level: warn
anonymous: admin
robots:
YAML
  for i in $(seq 1 "$ROBOTS"); do
    echo "  - {id: fast-$i, adapter: sim, start: [8.5, 6.5, 3.14159], time_scale: 0, objects: [{object: glasses, xy: [0.55, 3.65]}]}"
  done
  echo "  - {id: paced, adapter: sim, start: [8.5, 6.5, 3.14159], time_scale: 4, pose_updates_hz: 10}"
  echo "  - {id: gentle, adapter: sim, start: [8.5, 6.5, 3.14159], time_scale: 4, pose_updates_hz: 1}"
  echo "  - {id: slow, adapter: sim, start: [8.5, 6.5, 3.14159], time_scale: 0.01, pose_updates_hz: 0}"
}
write_config >"$WORK/seekd.yaml"

"$BIN/server/seekd" --config "$WORK/seekd.yaml" >"$WORK/seekd.log" 2>&1 &
SEEKD_PID=$!
"$BIN/bench/seekd-baseline-server" --listen "127.0.0.1:$BASE_PORT" >/dev/null &
BASE_PID=$!
SEEKCTL="$BIN/client/seekctl --server 127.0.0.1:$PORT"
for _ in $(seq 1 100); do $SEEKCTL --timeout 1 map list >/dev/null 2>&1 && break; sleep 0.1; done
if ! $SEEKCTL --timeout 1 map list >/dev/null 2>&1; then
  echo "load-study: seekd did not answer on 127.0.0.1:$PORT; its log:" >&2
  cat "$WORK/seekd.log" >&2
  exit 1
fi
$SEEKCTL map import arena data/arena.yaml >/dev/null
$SEEKCTL location import arena data/arena.geojson >/dev/null

RESULTS="$WORK/results.jsonl"
run() {  # label, then seekd-loadgen's flags
  local label=$1
  shift
  "$LOADGEN" --label "$label" --duration "$D" --warmup "$W" --json - "$@" | tee -a "$RESULTS"
}
seekd() { run "$@" --target "127.0.0.1:$PORT" --server-pid "$SEEKD_PID"; }
baseline() { run "$@" --target "127.0.0.1:$BASE_PORT" --server-pid "$BASE_PID"; }
start_search() {  # robot -> search id (every object: the search lasts)
  $SEEKCTL search start --map arena --objects glasses,keys,cup,phone,remote,medicine \
    --robot "$1" | awk '{print $2}'
}
wal_mb() { stat -c %s "$WORK/seekd.db-wal" 2>/dev/null | awk '{printf "%.1f", $1 / 1048576}'; }

for method in ListMaps GetMap; do
  for round in $(seq 1 "$ROUNDS"); do
    baseline "baseline $method, round $round" --method "$method" -c 16 --duration "$UD"
    seekd "seekd $method, round $round" --method "$method" -c 16 --duration "$UD"
  done
done
seekd "PlanSearch NORMAL" --method PlanSearch --cost NORMAL --targets glasses -c 1
seekd "PlanSearch EXPECTED_TIME" --method PlanSearch --cost EXPECTED_TIME --targets glasses -c 1
LOCATIONS=$($SEEKCTL location list arena | awk '/^loc-/{print $1}' | paste -sd, -)
for c in 1 16; do
  seekd "CreateObject c=$c" --method CreateObject --prefix "load-$c-" -c $c
  seekd "SetPrior c=$c" --method SetPrior --locations "$LOCATIONS" -c $c
done
FAST=$(seq -f "fast-%g" 1 "$ROBOTS" | paste -sd, -)
( while sleep 0.5; do wal_mb >>"$WORK/wal"; echo >>"$WORK/wal"; done ) &
WAL_SAMPLER=$!
seekd "Searches with $ROBOTS robots" --method Searches --robots "$FAST" --targets glasses,keys,cup
kill $WAL_SAMPLER

PACED=$(start_search paced)
seekd "ListMaps beside the watchers" --method ListMaps -c 1 --duration "$WD" &
BESIDE=$!
seekd "$WATCHERS watchers" --method WatchSearch --search "$PACED" --watchers "$WATCHERS" \
  --duration "$WD"
wait $BESIDE
$SEEKCTL search cancel "$PACED" >/dev/null
# The same on a baseline with the feed: gRPC's fan-out of a constant event at the rate seekd's
# watchers were just sent, nothing stored (its own process: the callback API's threads would
# change the unary rows).
RATE=$(python3 -c "import json, sys; rows = [json.loads(l) for l in open(sys.argv[1])]; \
r = [r for r in rows if r['label'] == sys.argv[2]][-1]; \
print(round(max(0.05, r['events_per_watcher'] / float(sys.argv[3])), 3))" \
  "$RESULTS" "$WATCHERS watchers" "$WD")
echo "seekd's watchers were sent $RATE events/s each; the baseline's feed sends as many"
"$BIN/bench/seekd-baseline-server" --listen "127.0.0.1:$FEED_PORT" --feed \
  --events-per-s "$RATE" >/dev/null &
FEED_PID=$!
feed() { run "$@" --target "127.0.0.1:$FEED_PORT" --server-pid "$FEED_PID"; }
for _ in $(seq 1 50); do "$LOADGEN" --target "127.0.0.1:$FEED_PORT" --method ListMaps \
  --duration 0.1 --warmup 0 >/dev/null 2>&1 && break; sleep 0.1; done
feed "ListMaps beside the baseline's watchers" --method ListMaps -c 1 --duration "$WD" &
BESIDE=$!
feed "baseline $WATCHERS watchers" --method WatchSearch --search search-4 \
  --watchers "$WATCHERS" --duration "$WD"
wait $BESIDE
kill $FEED_PID
GENTLE=$(start_search gentle)
seekd "$MANY watchers, 10 connections" --method WatchSearch --search "$GENTLE" \
  --watchers "$MANY" --connections 10 --duration "$WD"
$SEEKCTL search cancel "$GENTLE" >/dev/null
SLOW=$(start_search slow)
# No events come: the row's figure is the server's CPU time while the watchers wait.
seekd "$WATCHERS watchers, no events" --method WatchSearch --search "$SLOW" \
  --watchers "$WATCHERS" --duration "$WD" || true
$SEEKCTL search cancel "$SLOW" >/dev/null
WAL_PEAK=$(sort -n "$WORK/wal" 2>/dev/null | tail -1)
echo "WAL peak during the searches: ${WAL_PEAK:-0} MB"

[ $SMOKE = 1 ] && exit 0
/usr/bin/env python3 scripts/load-table.py "$RESULTS" "${WAL_PEAK:-0}" docs/performance.md
echo "docs/performance.md: the load-study table is updated"
