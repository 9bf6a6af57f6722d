#!/usr/bin/env bash
# The sanitizer and fuzzing checks (docs/reliability.md), run by scripts/test.sh after the main
# suite (left out by --quick):
#   asan  build-asan/: clang-14 with AddressSanitizer + UndefinedBehaviorSanitizer (and
#         libFuzzer's coverage), then the whole test suite but the slow container check;
#   fuzz  the libFuzzer targets of fuzz/, FUZZ_SECONDS each (default 60), from fuzz/corpus/
#         (copied: the repository's seeds are not changed); a crash leaves its input in
#         build-asan/fuzz-artifacts/ and fails the run;
#   tsan  build-tsan/: ThreadSanitizer, the executor, search and watch tests of server_test.
# usage: scripts/sanitize.sh [asan] [fuzz] [tsan]      (default: all three, in that order)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh build test sanitize
steps=("$@")
[ ${#steps[@]} -eq 0 ] && steps=(asan fuzz tsan)
jobs=$(nproc)
export CC=clang-14 CXX=clang++-14
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:detect_stack_use_after_return=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$PWD/tests/tsan.supp"

configure() {  # dir, extra cmake arguments...
  local dir=$1
  shift
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSEEKD_BUILD_BENCH=OFF \
      "$@" >/dev/null
  fi
}

asan() {
  configure build-asan -DSEEKD_SANITIZE=address,undefined -DSEEKD_BUILD_FUZZERS=ON
  cmake --build build-asan -j"$jobs"
  (cd build-asan && ctest --output-on-failure -j"$jobs" -LE slow)
}

fuzz() {
  configure build-asan -DSEEKD_SANITIZE=address,undefined -DSEEKD_BUILD_FUZZERS=ON
  cmake --build build-asan -j"$jobs"
  local seconds=${FUZZ_SECONDS:-60} artifacts=build-asan/fuzz-artifacts failed=0
  mkdir -p "$artifacts"
  for seeds in fuzz/corpus/*/; do
    local name
    name=$(basename "$seeds")
    local corpus=build-asan/fuzz-corpus/$name
    mkdir -p "$corpus"
    cp -n "$seeds"* "$corpus"/
    local log=build-asan/fuzz-$name.log
    if build-asan/fuzz/"$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$artifacts/$name-" "$corpus" >"$log" 2>&1; then
      local execs cov
      execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
      cov=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$log" | tail -1)
      echo "$name: $execs executions in ${seconds} s, $cov, corpus $(ls "$corpus" | wc -l) inputs"
    else
      echo "$name: FAILED (log $log, input in $artifacts/)" >&2
      tail -40 "$log" >&2
      failed=1
    fi
  done
  return $failed
}

tsan() {
  configure build-tsan -DSEEKD_SANITIZE=thread
  cmake --build build-tsan -j"$jobs" --target server_test
  build-tsan/tests/server_test \
    --gtest_filter='SearchServiceTest.*:ExpectedTimeServiceTest.*:DiskFullTest.*'
}

for step in "${steps[@]}"; do
  case $step in
    asan | fuzz | tsan) echo "== sanitize: $step" && $step ;;
    *) echo "sanitize.sh: unknown step '$step' (asan, fuzz, tsan)" >&2 && exit 2 ;;
  esac
done
