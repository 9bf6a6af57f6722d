#!/usr/bin/env bash
# Builds seekd and runs every test with CTest: unit, service, end-to-end, and the slow checks
# (the kill -9 / full-disk / two-server fault tests, the container image and compose stack);
# then the sanitizer and fuzzing checks (scripts/sanitize.sh: ASan+UBSan suite, libFuzzer
# targets, TSan on the executor tests).
#   scripts/test.sh            everything (what CI runs)
#   scripts/test.sh --quick    leaves out the tests labelled 'slow' and the sanitizers (~30 s)
# Any other arguments go to ctest (e.g. -R search_service) and skip the sanitizers too.
set -euo pipefail
cd "$(dirname "$0")/.."
args=()
for a in "$@"; do
  if [ "$a" = "--quick" ]; then args+=(-LE slow); else args+=("$a"); fi
done
bash scripts/build.sh
(cd "${BUILD_DIR:-build}" && ctest --output-on-failure -j"$(nproc)" "${args[@]}")
if [ ${#args[@]} -eq 0 ]; then
  bash scripts/sanitize.sh
fi
