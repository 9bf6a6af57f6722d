#!/usr/bin/env bash
# Builds seekd and runs every test with CTest: unit, service, end-to-end, and the slow checks
# (the kill -9 / full-disk / two-server fault tests, the container image and compose stack);
# then the sanitizer and fuzzing checks (scripts/sanitize.sh: ASan+UBSan suite, libFuzzer
# targets, TSan on the executor tests). Prints each stage's time at the end.
#   scripts/test.sh            everything (what CI runs)
#   scripts/test.sh --quick    leaves out the tests labelled 'slow' and the sanitizers
# Any other arguments go to ctest (e.g. -R search_service) and skip the sanitizers too.
set -euo pipefail
cd "$(dirname "$0")/.."
args=()
for a in "$@"; do
  if [ "$a" = "--quick" ]; then args+=(-LE slow); else args+=("$a"); fi
done

stages=()
stage() {  # name, command...: runs it, keeps its time for the summary
  local name=$1 t0=$SECONDS rc=0
  shift
  "$@" || rc=$?
  stages+=("$(printf '%-28s %5d s%s' "$name" $((SECONDS - t0)) "$([ $rc -eq 0 ] || echo "  FAILED")")")
  return $rc
}
summary() {
  echo "== stage times"
  printf '%s\n' "${stages[@]}"
  printf '%-28s %5d s\n' "total" "$SECONDS"
}
trap summary EXIT

run_ctest() { (cd "${BUILD_DIR:-build}" && ctest --output-on-failure -j"$(nproc)" "$@"); }

stage "build" bash scripts/build.sh
if [ ${#args[@]} -gt 0 ]; then
  stage "ctest ${args[*]}" run_ctest "${args[@]}"
  exit
fi
# Everything: the suite, then the container check on its own (it builds the image), then the
# sanitizers; a failed stage fails the run after the others have run.
failed=0
stage "ctest" run_ctest -E '^container_test$' || failed=1
stage "ctest: container check" run_ctest -R '^container_test$' || failed=1
for step in asan fuzz tsan; do
  stage "sanitize: $step" bash scripts/sanitize.sh "$step" || failed=1
done
exit $failed
