#!/usr/bin/env bash
# scripts/bench-compare.sh [BUILD_DIR]: the same tasks in fesctl (bench/compare/compare_bench.cpp)
# and in GNU Octave with the control package (bench/compare/octave_tasks.m), printed as one table
# of medians with the ratio and the machine. Needs octave and octave-control
# (scripts/install-deps.sh --bench); a Release build (scripts/build.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
command -v octave >/dev/null || { echo "bench-compare: octave not found (scripts/install-deps.sh --bench)" >&2; exit 2; }
cmake --build "$build_dir" --target compare_bench >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build_dir/bench/compare_bench" --write-problems "$work"
"$build_dir/bench/compare_bench" --benchmark_format=json --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true >"$work/fesctl.json" 2>/dev/null
octave --no-gui --quiet --no-window-system \
  --eval "problem_dir = '$work'; source ('bench/compare/octave_tasks.m');" >"$work/octave.txt" 2>"$work/octave.err" ||
  { cat "$work/octave.err" >&2; exit 1; }
python3 bench/compare/compare_table.py "$work/fesctl.json" "$work/octave.txt"
