#!/usr/bin/env bash
# scripts/build.sh [BUILD_DIR] [extra cmake args...]: configure (Release) and build.
# FESCTL_TARGETS="fesctl ..." builds only those targets (scripts/run.sh: just the program).
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
build_dir=${1:-build}
shift || true
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
if [ -n "${FESCTL_TARGETS:-}" ]; then
  # shellcheck disable=SC2086  # a list of target names
  cmake --build "$build_dir" -j "$(nproc)" --target ${FESCTL_TARGETS}
else
  cmake --build "$build_dir" -j "$(nproc)"
fi
