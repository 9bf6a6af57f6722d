#!/usr/bin/env bash
# The container check (docs/deployment.md): builds docker/Dockerfile from the binaries given (the
# ones the suite tested: SEEKD_IMAGE_FROM=source compiles them in the image instead, as a user's
# `podman build` does), starts docker/compose.yaml
# under a project name of its own on a free loopback port, waits for health, imports the arena
# and runs a short simulated search from the host with seekctl, restarts the container and checks
# that the map and the search are still there (the volume), then stops it with SIGTERM and
# checks that seekd exited cleanly within 5 s. Prints its measurements; removes what it made.
#   usage: container-test.sh SEEKD SEEKCTL
# Exit 0: passed; 77: skipped (no container engine here; the reason is printed); else failed.
set -euo pipefail
cd "$(dirname "$0")/.."
SEEKD=$(realpath "${1:?usage: container-test.sh SEEKD SEEKCTL}")
SEEKCTL=$(realpath "${2:?usage: container-test.sh SEEKD SEEKCTL}")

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
compose=(podman-compose -f docker/compose.yaml -p "$project")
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
  cp "$SEEKD" "$SEEKCTL" "$ctx/prebuilt/bin/"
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

t0=$(now)
"${compose[@]}" up -d >"$work/up.log" 2>&1 || { cat "$work/up.log"; echo "FAIL: compose up"; exit 1; }
container=$(podman ps -q --filter "label=io.podman.compose.project=$project" | head -1)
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

podman restart -t 10 "$container" >/dev/null 2>&1 || fail "restart"
wait_healthy
"${ctl[@]}" map show arena | grep "5 location(s)" >/dev/null || fail "the map is gone after a restart"
"${ctl[@]}" search show "$search" | grep SUCCEEDED >/dev/null || fail "search $search is gone after a restart"
echo "after restart: map arena and search $search are still there"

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
