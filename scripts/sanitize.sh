#!/usr/bin/env bash
# The sanitizer and fuzzing checks (docs/reliability.md), run by scripts/test.sh after the main
# suite (left out by --quick):
#   asan  build-asan/: clang-14 with AddressSanitizer + UndefinedBehaviorSanitizer (and
#         libFuzzer's coverage), then the whole test suite but the slow container check;
#   fuzz  the libFuzzer targets of fuzz/, FUZZ_SECONDS each (default 60), from fuzz/corpus/
#         (copied: the repository's seeds are not changed); a crash leaves its input in
#         build-asan/fuzz-artifacts/ and fails the run;
#   tsan  build-tsan/: ThreadSanitizer on the tests that need no gRPC: the executor with its
#         watchers, cancels, shutdowns and a full database (executor_test), the simulator and
#         the store. (Debian's gRPC and abseil are not built with TSan; their own locking is
#         invisible to it, so tests through a gRPC server report races that are not there.)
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
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1"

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
  (cd build-asan && ctest --output-on-failure -j"$jobs" -LE 'slow|figures')
}

fuzz_one() {  # target, seconds: runs one fuzzer from a copy of its seeds, prints its figures
  local name=$1 seconds=$2
  local corpus=build-asan/fuzz-corpus/$name log=build-asan/fuzz-$name.log
  mkdir -p "$corpus" build-asan/fuzz-artifacts
  cp -n fuzz/corpus/"$name"/* "$corpus"/
  if build-asan/fuzz/"$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="build-asan/fuzz-artifacts/$name-" "$corpus" \
    >"$log" 2>&1; then
    local execs cov
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    cov=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$log" | tail -1)
    echo "$name: $execs executions in $seconds s, $cov, corpus $(ls "$corpus" | wc -l) inputs"
  else
    echo "$name: FAILED (log $log, input in build-asan/fuzz-artifacts/)" >&2
    tail -40 "$log" >&2
    return 1
  fi
}

fuzz() {
  configure build-asan -DSEEKD_SANITIZE=address,undefined -DSEEKD_BUILD_FUZZERS=ON
  cmake --build build-asan -j"$jobs"
  # One fuzzer per core at a time.
  local seconds=${FUZZ_SECONDS:-60} failed=0 pids=()
  for seeds in fuzz/corpus/*/; do
    fuzz_one "$(basename "$seeds")" "$seconds" &
    pids+=($!)
    if [ ${#pids[@]} -ge "$jobs" ]; then
      wait "${pids[0]}" || failed=1
      pids=("${pids[@]:1}")
    fi
  done
  for pid in "${pids[@]}"; do wait "$pid" || failed=1; done
  return $failed
}

tsan() {
  configure build-tsan -DSEEKD_SANITIZE=thread
  cmake --build build-tsan -j"$jobs" --target executor_test hw_test storage_test
  for t in executor_test hw_test storage_test; do
    build-tsan/tests/$t --gtest_brief=1
  done
}

for step in "${steps[@]}"; do
  case $step in
    asan | fuzz | tsan) echo "== sanitize: $step" && $step ;;
    *) echo "sanitize.sh: unknown step '$step' (asan, fuzz, tsan)" >&2 && exit 2 ;;
  esac
done
