#!/usr/bin/env bash
# The soak run: seekd (a fresh SQLite file, four simulated robots at time_scale 0) serves
# searches back to back (seekd-loadgen --method Searches) for ROUNDS rounds of SECONDS each,
# and its resident memory is read after every round. The figure is the RSS at the end against
# the RSS after the warm-up rounds (the caches, SQLite's pages and the event feeds filled):
# flat within 10 % passes (exit 0), more growth fails (exit 1).
#
#   bash scripts/soak.sh                          # 8 rounds of 40 s (about 6 minutes)
#   bash scripts/soak.sh --rounds 30 --seconds 60 # a long run
#   bash scripts/soak.sh --smoke                  # 3 rounds of 2 s: the script works (a test)
set -euo pipefail
cd "$(dirname "$0")/.."
ROUNDS=8 SECONDS_EACH=40 WARMUP_ROUNDS=2 SMOKE=0
while [ $# -gt 0 ]; do
  case $1 in
    --rounds) ROUNDS=$2; shift 2 ;;
    --seconds) SECONDS_EACH=$2; shift 2 ;;
    --warmup-rounds) WARMUP_ROUNDS=$2; shift 2 ;;
    --smoke) SMOKE=1 ROUNDS=3 SECONDS_EACH=2 WARMUP_ROUNDS=1; shift ;;
    *) echo "soak.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
BUILD_DIR=${BUILD_DIR:-build}
[ "${SEEKD_NO_BUILD:-0}" = "1" ] || bash scripts/build.sh >/dev/null
PORT=${SEEKD_SOAK_PORT:-50191}
WORK=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$WORK"' EXIT

{
  echo "listen: 127.0.0.1:$PORT"
  echo "db: $WORK/seekd.db"
  echo "log_level: warn"
  echo "anonymous: admin"
  echo "robots:"
  for i in 1 2 3 4; do
    echo "  - {id: soak-$i, adapter: sim, start: [8.5, 6.5, 3.14159], time_scale: 0}"
  done
} >"$WORK/seekd.yaml"
"$BUILD_DIR/server/seekd" --config "$WORK/seekd.yaml" >"$WORK/seekd.log" 2>&1 &
PID=$!
SEEKCTL="$BUILD_DIR/client/seekctl --server 127.0.0.1:$PORT"
for _ in $(seq 1 100); do $SEEKCTL --timeout 1 map list >/dev/null 2>&1 && break; sleep 0.1; done
$SEEKCTL map import arena data/arena.yaml >/dev/null
$SEEKCTL location import arena data/arena.geojson >/dev/null

rss_mb() { awk '/^VmRSS/ {printf "%.1f", $2 / 1024}' "/proc/$PID/status"; }
# Of the RSS: anonymous memory (the heap, thread stacks) and file-backed pages (code, libraries).
rss_part_mb() { awk -v k="$1:" '$1 == k {printf "%.1f", $2 / 1024}' "/proc/$PID/status"; }
db_mb() { du -cm "$WORK"/seekd.db* | awk 'END {print $1}'; }
fds() { ls "/proc/$PID/fd" | wc -l; }
echo "round  searches  total  RSS MB  anon MB  file MB  db MB  fds"
total=0 warm=""
for round in $(seq 1 "$ROUNDS"); do
  n=$("$BUILD_DIR/bench/seekd-loadgen" --target "127.0.0.1:$PORT" --method Searches \
    --robots soak-1,soak-2,soak-3,soak-4 --targets glasses,keys,cup --duration "$SECONDS_EACH" \
    --warmup 0 --json - | python3 -c "import json, sys
print([json.loads(l) for l in sys.stdin if l.startswith('{')][0]['count'])")
  total=$((total + n))
  rss=$(rss_mb)
  printf '%5d  %8d  %5d  %6s  %7s  %7s  %5s  %3d\n' "$round" "$n" "$total" "$rss" \
    "$(rss_part_mb RssAnon)" "$(rss_part_mb RssFile)" "$(db_mb)" "$(fds)"
  [ "$round" -eq "$WARMUP_ROUNDS" ] && warm=$rss
done
end=$(rss_mb)
python3 - "$warm" "$end" "$total" "$SMOKE" <<'PY'
import sys
warm, end, total, smoke = float(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
growth = end / warm - 1
print(f"RSS after the warm-up {warm:.1f} MB, at the end {end:.1f} MB ({growth:+.1%}) "
      f"after {total} searches")
if total == 0:
    sys.exit("no search ran")
if smoke == "0" and growth > 0.10:
    sys.exit("RSS grew more than 10 % after the warm-up")
PY
