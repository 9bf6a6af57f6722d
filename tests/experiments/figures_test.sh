#!/usr/bin/env bash
# The paper's experiments as docs/experiments shows them: each is rerun with the command
# docs/experiments.md gives, and its runs.csv must match the committed one byte for byte. A
# change that moves a figure regenerates it (and says why in its commit); a refactoring moves
# none.
set -euo pipefail
lab=$1 source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$source"
run() {  # name, then seekd-lab's arguments
  local name=$1
  shift
  "$lab" "$@" --out "$work/$name" > "$work/$name.log" 2>&1 || {
    cat "$work/$name.log"
    echo "FAIL: seekd-lab $* did not finish"
    exit 1
  }
  if ! cmp -s "$work/$name/runs.csv" "docs/experiments/$name/runs.csv"; then
    echo "FAIL: docs/experiments/$name/runs.csv differs from a rerun (seekd-lab $*):"
    diff "docs/experiments/$name/runs.csv" "$work/$name/runs.csv" | head -20
    exit 1
  fi
  echo "ok: docs/experiments/$name/runs.csv ($(($(wc -l < "$work/$name/runs.csv") - 1)) runs)"
}
run strategies --scenarios data/hallway-scenarios.json --repetitions 30 --seed 1
run cost-functions --scenarios data/arena-scenarios.json --repetitions 30 --seed 1
run strategies-measured-detector --scenarios data/hallway-scenarios.json --repetitions 30 \
  --seed 1 --detection-curve data/category-detector.json
