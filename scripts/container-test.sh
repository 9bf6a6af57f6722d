#!/usr/bin/env bash
# The container check (docs/deployment.md): builds docker/Dockerfile from the binaries given (the
# ones the suite tested: SEEKD_IMAGE_FROM=source compiles them in the image instead, as a user's
# `podman build` does), starts docker/compose.yaml
# under a project name of its own on a free loopback port, waits for health, imports the arena
# and runs a short simulated search from the host with seekctl, restarts the container and checks
# that the map and the search are still there (the volume), then stops it with SIGTERM and
# checks that seekd exited cleanly within 5 s. Prints its measurements; removes what it made.
# Given seekd-export too, it starts the operations overlay (docker/compose.operations.yaml:
# Prometheus, PostgreSQL and seekd-export) beside seekd and checks, after the search, that
# Prometheus counts it SUCCEEDED (PromQL) and that PostgreSQL holds each of its events once,
# the seekd restart included.
#   usage: container-test.sh SEEKD SEEKCTL [SEEKD_EXPORT]
# Exit 0: passed; 77: skipped (no container engine here; the reason is printed); else failed.
set -euo pipefail
cd "$(dirname "$0")/.."
SEEKD=$(realpath "${1:?usage: container-test.sh SEEKD SEEKCTL}")
SEEKCTL=$(realpath "${2:?usage: container-test.sh SEEKD SEEKCTL}")
SEEKD_EXPORT=${3:+$(realpath "$3")}

if ! engine=$(bash scripts/container-engine.sh 2>&1); then
  echo "SKIPPED: no container engine: $engine"
  exit 77
fi
echo "$engine"

project="seekd-test-$$"
free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
port=$(free_port)
http_port=$(free_port)
image="localhost/seekd:test"
export SEEKD_PORT=$port SEEKD_HTTP_PORT=$http_port SEEKD_IMAGE=$image
files=(-f docker/compose.yaml)
if [ -n "$SEEKD_EXPORT" ]; then
  files+=(-f docker/compose.operations.yaml)
  export SEEKD_PROMETHEUS_PORT=$(free_port) SEEKD_PG_PORT=$(free_port)
  export SEEKD_PG_PASSWORD=$(openssl rand -hex 16) SEEKD_HOME=container-test
  export SEEKD_PROMETHEUS_IMAGE=localhost/seekd-prometheus:test
  export SEEKD_POSTGRES_IMAGE=localhost/seekd-postgres:test
fi
compose=(podman-compose "${files[@]}" -p "$project")
ctl=("$SEEKCTL" --server "127.0.0.1:$port" --timeout 5)
watch=("$SEEKCTL" --server "127.0.0.1:$port" --timeout 120)
work=$(mktemp -d /tmp/seekd-container-test.XXXXXX)
container=""
cleanup() {
  "${compose[@]}" down -v -t 0 >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; podman logs "$container" 2>&1 | tail -20 || true; exit 1; }
now() { date +%s.%N; }
since() { python3 -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" "$1" "$(now)"; }

wait_healthy() {  # the host's seekctl asks through the published port, as a client would
  for _ in $(seq 1 100); do
    "${ctl[@]}" health >/dev/null 2>&1 && return 0
    sleep 0.2
  done
  fail "seekd did not become healthy within 20 s"
}

# A build context with the tested binaries and what they load beyond the base image (gathered
# as the Dockerfile's builder gathers its own), the configuration and the reference homes.
prebuilt_context() {
  local ctx=$work/context
  mkdir -p "$ctx/prebuilt/bin" "$ctx/docker"
  cp "$SEEKD" "$SEEKCTL" $SEEKD_EXPORT "$ctx/prebuilt/bin/"
  strip "$ctx/prebuilt/bin/"*
  podman run --rm debian:bookworm-slim dpkg-query -W -f='${Package}\n' | sort >"$work/base.txt"
  bash scripts/runtime-libs.sh "$work/base.txt" "$ctx/prebuilt/runtime" "$ctx/prebuilt/bin/"*
  cp docker/Dockerfile docker/seekd.yaml "$ctx/docker/"
  bash scripts/install-models.sh  # in place already after scripts/build.sh; checked here
  cp -r models "$ctx/prebuilt/models"
  cp -r data "$ctx/"
  echo "$ctx"
}

t0=$(now)
if [ "${SEEKD_IMAGE_FROM:-binaries}" = source ]; then
  build=(-f docker/Dockerfile .)
else
  context=$(prebuilt_context 2>"$work/context.log") \
    || { cat "$work/context.log"; echo "FAIL: gathering the binaries' libraries"; exit 1; }
  build=(--build-arg SEEKD_BINARIES=prebuilt -f "$context/docker/Dockerfile" "$context")
fi
podman build -q --format docker -t "$image" "${build[@]}" >"$work/build.log" 2>&1 \
  || { tail -30 "$work/build.log"; echo "FAIL: image build"; exit 1; }
echo "image build (${SEEKD_IMAGE_FROM:-binaries}): $(since "$t0") s"
size=$(podman image inspect --format '{{.Size}}' "$image")
echo "image size: $((size / 1000000)) MB"
[ "$size" -lt 250000000 ] || fail "the runtime image is $((size / 1000000)) MB (target < 250 MB)"
# The category detector's model is in the image where docker/seekd.yaml's models_dir says.
model_sha=$(sed -n 's/^MODEL_SHA256=//p' scripts/install-models.sh)
models_dir=$(sed -n 's/^models_dir: *\([^ ]*\).*/\1/p' docker/seekd.yaml)
podman run --rm --entrypoint sha256sum "$image" "$models_dir/ssd_mobilenetv2_oidv4_fp16.tflite" \
  2>&1 | grep -q "^$model_sha " || fail "the image has no category model in $models_dir"
echo "category model in the image: $models_dir"
if [ -n "$SEEKD_EXPORT" ]; then  # the operations images, from a context of their three files
  t0=$(now)
  mkdir -p "$work/ops/docker"
  cp docker/operations.Dockerfile docker/prometheus.yml docker/postgres-entrypoint.sh "$work/ops/docker/"
  for target in prometheus postgres; do
    tag=$SEEKD_PROMETHEUS_IMAGE
    [ $target = postgres ] && tag=$SEEKD_POSTGRES_IMAGE
    podman build -q --format docker --target $target -t "$tag" \
      -f "$work/ops/docker/operations.Dockerfile" "$work/ops" >"$work/ops-build.log" 2>&1 \
      || { tail -30 "$work/ops-build.log"; echo "FAIL: the $target image build"; exit 1; }
  done
  echo "operations images (prometheus, postgres): $(since "$t0") s"
fi

t0=$(now)
"${compose[@]}" up -d >"$work/up.log" 2>&1 || { cat "$work/up.log"; echo "FAIL: compose up"; exit 1; }
container=$(podman ps -q --filter "label=io.podman.compose.project=$project" \
  --filter "label=com.docker.compose.service=seekd" | head -1)
[ -n "$container" ] || fail "compose started no container"
wait_healthy
echo "start to healthy: $(since "$t0") s"
podman healthcheck run "$container" >/dev/null 2>&1 || fail "the image's HEALTHCHECK does not pass"
[ "$(podman exec "$container" id -u)" != 0 ] || fail "seekd runs as root in the container"

"${ctl[@]}" map import arena data/arena.yaml >/dev/null || fail "map import"
"${ctl[@]}" location import arena data/arena.geojson >/dev/null || fail "location import"
"${watch[@]}" search start --map arena --objects glasses --robot sim-1 \
  --stop-when-found --watch >"$work/search.txt" 2>&1 || { cat "$work/search.txt"; fail "search"; }
grep -q SUCCEEDED "$work/search.txt" || { cat "$work/search.txt"; fail "the search did not succeed"; }
search=$("${ctl[@]}" search list | awk 'NR == 2 {print $1}')
# The JSON API on the published HTTP port answers for the same search.
python3 - "$http_port" "$search" <<'EOF' || fail "the JSON API on the HTTP port"
import json, sys, urllib.request
request = urllib.request.Request(
    f"http://127.0.0.1:{sys.argv[1]}/seekd.v1.SearchService/GetSearch",
    data=json.dumps({"id": sys.argv[2]}).encode(), headers={"Content-Type": "application/json"})
sys.exit(0 if json.load(urllib.request.urlopen(request, timeout=5))["state"] == "SUCCEEDED" else 1)
EOF
echo "JSON API on the HTTP port: search $search SUCCEEDED"

promql() {  # the single value of a PromQL query on the published Prometheus, or nothing
  python3 - "$SEEKD_PROMETHEUS_PORT" "$1" <<'EOF' 2>/dev/null
import json, sys, urllib.parse, urllib.request
url = f"http://127.0.0.1:{sys.argv[1]}/api/v1/query?" + urllib.parse.urlencode({"query": sys.argv[2]})
result = json.load(urllib.request.urlopen(url, timeout=5))["data"]["result"]
print(result[0]["value"][1] if len(result) == 1 else "")
EOF
}
pg() {  # a query's rows through the published PostgreSQL port, with the host's psql
  PGPASSWORD=$SEEKD_PG_PASSWORD psql -h 127.0.0.1 -p "$SEEKD_PG_PORT" -U seekd -d seekd -XtAc "$1" \
    2>/dev/null
}
if [ -n "$SEEKD_EXPORT" ]; then
  succeeded=""
  for _ in $(seq 1 60); do
    succeeded=$(promql 'sum(seekd_searches_ended_total{job="seekd",state="SUCCEEDED"})')
    [ "$succeeded" = 1 ] && break
    sleep 0.5
  done
  [ "$succeeded" = 1 ] || fail "Prometheus does not count the search SUCCEEDED (got '$succeeded')"
  echo "operations: Prometheus scraped seekd and counts 1 SUCCEEDED search"
fi

podman restart -t 10 "$container" >/dev/null 2>&1 || fail "restart"
wait_healthy
"${ctl[@]}" map show arena | grep "5 location(s)" >/dev/null || fail "the map is gone after a restart"
"${ctl[@]}" search show "$search" | grep SUCCEEDED >/dev/null || fail "search $search is gone after a restart"
echo "after restart: map arena and search $search are still there"
if [ -n "$SEEKD_EXPORT" ]; then
  last=$(python3 - "$http_port" "$search" <<'EOF'
import json, sys, urllib.request
request = urllib.request.Request(
    f"http://127.0.0.1:{sys.argv[1]}/seekd.v1.SearchService/GetSearch",
    data=json.dumps({"id": sys.argv[2]}).encode(), headers={"Content-Type": "application/json"})
print(json.load(urllib.request.urlopen(request, timeout=5))["lastSequence"])
EOF
)
  rows=""
  for _ in $(seq 1 60); do
    rows=$(pg "SELECT count(*) || ' ' || count(DISTINCT sequence) || ' ' || max(sequence)
               FROM seekd_events WHERE home = 'container-test' AND search_id = '$search'")
    [ "$rows" = "$last $last $last" ] && break
    sleep 0.5
  done
  [ "$rows" = "$last $last $last" ] \
    || fail "PostgreSQL holds '$rows' (rows, distinct, last) of search $search's $last events"
  echo "operations: PostgreSQL holds each of the search's $last events once (seekd-export)"
fi

t0=$(now)
podman stop -t 10 "$container" >/dev/null 2>&1 || fail "stop"
stop_s=$(since "$t0")
echo "SIGTERM to exit: $stop_s s"
code=$(podman inspect --format '{{.State.ExitCode}}' "$container")
[ "$code" = 0 ] || fail "seekd exited with $code on SIGTERM"
# The log goes to a file first: with pipefail, grep -q quitting at its first match would make
# podman logs die of SIGPIPE and the pipeline fail although the line is there.
podman logs "$container" >"$work/seekd.log" 2>&1 || fail "podman logs"
grep -q "database closed" "$work/seekd.log" || fail "no clean shutdown in the log"
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) < 5 else 1)" "$stop_s" \
  || fail "the stop took $stop_s s (limit 5 s)"
echo "container test: 1 passed, 0 failed"
