#!/usr/bin/env bash
# Builds seekd and runs every test with CTest: unit, service, end-to-end, and the slow checks
# (the container image and compose stack, which sets up a container engine where it can).
#   scripts/test.sh            everything (what CI runs)
#   scripts/test.sh --quick    leaves out the tests labelled 'slow' (a few seconds, no image build)
# Any other arguments go to ctest (e.g. -R search_service).
set -euo pipefail
cd "$(dirname "$0")/.."
args=()
for a in "$@"; do
  if [ "$a" = "--quick" ]; then args+=(-LE slow); else args+=("$a"); fi
done
bash scripts/build.sh
cd "${BUILD_DIR:-build}"
ctest --output-on-failure -j"$(nproc)" "${args[@]}"
