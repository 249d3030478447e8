#!/usr/bin/env bash
# scripts/check-install.sh BUILD_DIR: installs the built fesctl into a temporary prefix,
# builds examples/cpp against the installed package (find_package(fesctl)) and runs them.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
prefix=$(mktemp -d)
examples_build=$(mktemp -d)
trap 'rm -rf "$prefix" "$examples_build"' EXIT
cmake --install "$build_dir" --prefix "$prefix" >/dev/null
cmake -S examples/cpp -B "$examples_build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$examples_build" -j "$(nproc)"
for program in design_m1_lqg rst_loop_step; do
  echo "-- examples/cpp/$program"
  "$examples_build/$program"
done
